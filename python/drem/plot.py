"""drem.plot: the drem command's figures, from a result object (matplotlib).

The figures are drawn by the CLI's own figure code (python/drem_plot.py, ``draw``), from a
figure spec built here for the result's model:

    fig = drem.plot.estimates(res, truth={"A": 1.5, "omega0": 2.1})   # estimates against truth
    fig = drem.plot.errors(res, truth={"A": 1.5, "omega0": 2.1})      # |error| on a log scale
    fig = drem.plot.convergence(res)                                  # w and |Delta| (log)
    fig.savefig("estimates.png")

Each returns the matplotlib Figure. ``truth`` maps a column to its true value: a number or an
array like ``res.t``. ``columns`` picks the estimates (default: the model's parameters; for
timevarying each parameter without its derivatives). ``ax`` draws into existing axes: one Axes
for all the columns together, or one Axes per column. The backend is matplotlib's default
(set ``MPLBACKEND=Agg`` for files only).
"""

from __future__ import annotations

import re
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from . import drem_plot
from ._result import Result

__all__ = ["estimates", "errors", "convergence", "PARAMETERS", "UNITS"]

#: Estimate columns shown by default, per model (timevarying: from the result's columns).
PARAMETERS = {
    "chirp": ("A", "omega0", "phi"),
    "pmsm": ("R", "L", "lambda_m", "j", "f", "tau_L"),
}

#: Units of the columns, as the CLI's figures label them.
UNITS = {
    "A": "[-]", "omega0": "[rad/s^n]", "phi": "[rad]",
    "R": "[Ohm]", "L": "[H]", "lambda_m": "[Wb]", "j": "[kg m^2]", "f": "[N m s/rad]",
    "tau_L": "[N m]",
}


def _parameters(res: Result) -> tuple[str, ...]:
    if res.model in PARAMETERS:
        return PARAMETERS[res.model]
    if res.model == "timevarying":
        body = res.columns[1:res.columns.index("w")]
        return tuple(c for c in body if not re.search(r"_d\d+$", c))
    raise ValueError(f"drem.plot: no figures for model '{res.model}'")


def _columns(res: Result, truth: Optional[Mapping[str, Any]]):
    """column(name) over the result, NAME_true for each truth, abs_delta."""
    data = {c: np.asarray(res[c], dtype=float) for c in res.columns}
    if "delta" in data:
        data["abs_delta"] = np.abs(data["delta"])
    for name, v in (truth or {}).items():
        if name not in res.columns:
            raise ValueError(f"truth: the result has no column '{name}' (columns: "
                             + ", ".join(res.columns) + ")")
        a = np.broadcast_to(np.asarray(v, dtype=float), data["t"].shape)
        data[name + "_true"] = a

    def column(name: str) -> np.ndarray:
        return data[name]

    return column


def _check(res: Any) -> None:
    if not isinstance(res, Result):
        raise TypeError(f"drem.plot needs a result of drem.MODEL.estimate, got {type(res).__name__}")


def _draw(res: Result, truth, spec: dict, ax) -> Any:
    column = _columns(res, truth)
    panels = spec["panels"]
    if ax is not None and not isinstance(ax, (Sequence, np.ndarray)):
        merged = [s for p in panels for s in p["series"]]  # one axes: every series in it
        spec = dict(spec, panels=[dict(panels[0], ylabel=spec.get("ylabel", ""), series=merged)])
    return drem_plot.draw(spec, column, ax)


def _picked(res: Result, columns: Optional[Sequence[str]]) -> tuple[str, ...]:
    _check(res)
    cols = tuple(columns) if columns is not None else _parameters(res)
    for c in cols:
        if c not in res.columns:
            raise ValueError(f"the {res.model} result has no column '{c}' (columns: "
                             + ", ".join(res.columns) + ")")
    return cols


def _label(c: str) -> str:
    return f"{c} {UNITS[c]}" if c in UNITS else c


def estimates(res: Result, truth: Optional[Mapping[str, Any]] = None, ax: Any = None,
              columns: Optional[Sequence[str]] = None, title: Optional[str] = None):
    """Each estimate against time, with its truth dashed when given (the CLI's figures 3-4)."""
    cols = _picked(res, columns)
    panels = []
    for c in cols:
        series = []
        if truth and c in truth:
            series.append({"column": c + "_true", "label": c, "style": "truth"})
        series.append({"column": c, "label": f"{c} estimate", "style": "estimate"})
        panels.append({"ylabel": _label(c), "series": series})
    spec = {"title": title if title is not None else f"drem {res.model}: estimates",
            "ylabel": "estimate", "panels": panels}
    return _draw(res, truth, spec, ax)


def errors(res: Result, truth: Mapping[str, Any], ax: Any = None, relative: bool = True,
           title: Optional[str] = None):
    """|estimate - truth| (divided by |truth| when relative) on a log scale, one line each."""
    _check(res)
    if not truth:
        raise ValueError("errors: needs truth, a dict column -> true value (or array)")
    series = [{"column": c, "minus": c + "_true", "relative": relative, "style": "error",
               "label": f"|{c} error|" + (f" / |{c}|" if relative else "")}
              for c in truth]
    _picked(res, list(truth))
    label = "relative error" if relative else "|error|"
    spec = {"title": title if title is not None else f"drem {res.model}: errors",
            "ylabel": label, "panels": [{"ylabel": label, "log_y": True, "series": series}]}
    return _draw(res, truth, spec, ax)


def convergence(res: Result, ax: Any = None, title: Optional[str] = None):
    """w, the share of the prior left (log), and |Delta| when the model reports it."""
    _check(res)
    ws = [c for c in res.columns if c == "w" or re.fullmatch(r"stage\d_w", c)]
    panels = [{"ylabel": "w [-]", "log_y": True,
               "series": [{"column": c, "label": c, "style": "signal"} for c in ws]}]
    if "delta" in res.columns:
        panels.append({"ylabel": "|Delta| [-]", "log_y": True,
                       "series": [{"column": "abs_delta", "label": "|Delta|", "style": "signal"}]})
    spec = {"title": title if title is not None else f"drem {res.model}: convergence",
            "ylabel": "[-]", "panels": panels}
    return _draw(res, None, spec, ax)
