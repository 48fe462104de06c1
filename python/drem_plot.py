#!/usr/bin/env python3
"""Figures of a drem scenario run, from DIR/estimates.csv and the figure spec DIR/figures.json.

Usage: drem_plot.py DIR/figures.json

`drem simulate` writes the spec and calls this script; it can be rerun by hand on the same
directory. The spec, as written by the scenario (src/cli/scenario.hpp):

    {"csv": "estimates.csv",
     "figures": [{"file": "fig1.png", "title": "...", "xlabel": "t [s]", "x": "t",
                  "panels": [{"ylabel": "R [Ohm]", "log_y": false,
                              "series": [{"column": "R", "label": "R estimate",
                                          "style": "estimate", "minus": "", "relative": false}]}]}]}

A series plots its column against x; with "minus" set it plots |column - minus| (divided by
|minus| when "relative"), the error of an estimate against its truth. Styles: truth (dashed,
dark), estimate (solid), error (solid), signal (thin). Panels of a figure are stacked and share x.

Exit status: 0 figures written; 10 matplotlib (or numpy) cannot be imported; 1 anything else.
"""

import json
import os
import sys

NO_MATPLOTLIB = 10
MAX_POINTS = 200_000  # longer series are thinned by a constant stride before plotting


STYLES = {
    "truth": dict(linestyle="--", color="black", linewidth=1.2, alpha=0.8),
    "estimate": dict(linestyle="-", linewidth=1.5),
    "error": dict(linestyle="-", linewidth=1.2),
    "signal": dict(linestyle="-", linewidth=0.8),
}


def draw(fig_spec, column, axes=None):
    """Draws one figure of a spec (the "figures" items above) and returns its Figure.

    column(name) returns the array of a column. With axes (one per panel) the panels are drawn
    there, in their figure; else a new figure is made. Also used by the Python package: drem.plot.
    """
    import matplotlib.pyplot as plt
    import numpy as np

    panels = fig_spec.get("panels", [])
    x = column(fig_spec.get("x", "t"))
    if axes is None:
        fig, grid = plt.subplots(
            len(panels), 1, sharex=True, squeeze=False,
            figsize=(8, 2.2 + 2.3 * len(panels)), constrained_layout=True)
        axes = list(grid[:, 0])
    else:
        axes = list(np.atleast_1d(axes))
        if len(axes) != len(panels):
            raise ValueError(f"{len(panels)} panels need as many axes, got {len(axes)}")
        fig = axes[0].figure
    for ax, panel in zip(axes, panels):
        for s in panel.get("series", []):
            y = column(s["column"])
            if s.get("minus"):
                ref = column(s["minus"])
                y = np.abs(y - ref)
                if s.get("relative"):
                    with np.errstate(divide="ignore", invalid="ignore"):
                        y = y / np.abs(ref)
            style = STYLES.get(s.get("style", "estimate"), STYLES["estimate"])
            ax.plot(x, y, label=s.get("label") or s["column"], **style)
        if panel.get("log_y"):
            ax.set_yscale("log")
        ax.set_ylabel(panel.get("ylabel", ""))
        ax.grid(True, which="major", alpha=0.3)
        if panel.get("series"):
            ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel(fig_spec.get("xlabel", "t [s]"))
    if fig_spec.get("title"):
        fig.suptitle(fig_spec["title"])
    return fig


def main(argv):
    if len(argv) != 2:
        print("usage: drem_plot.py DIR/figures.json", file=sys.stderr)
        return 1
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        return NO_MATPLOTLIB

    spec_path = argv[1]
    base = os.path.dirname(os.path.abspath(spec_path))
    with open(spec_path, encoding="utf-8") as f:
        spec = json.load(f)

    csv_path = os.path.join(base, spec["csv"])
    with open(csv_path, encoding="utf-8") as f:
        header = [h.strip().strip('"') for h in f.readline().rstrip("\r\n").split(",")]
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[0] > MAX_POINTS:
        data = data[:: -(-data.shape[0] // MAX_POINTS)]
    index = {name: i for i, name in enumerate(header)}

    def column(name):
        if name not in index:
            raise KeyError(f"figure spec names column '{name}', which {csv_path} does not have")
        return data[:, index[name]]

    for fig_spec in spec["figures"]:
        fig = draw(fig_spec, column)
        fig.savefig(os.path.join(base, fig_spec["file"]), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except Exception as e:  # reported by drem as a failed figure step
        print(f"drem_plot.py: {e}", file=sys.stderr)
        sys.exit(1)
