"""drem.plot: the CLI's figures from result objects; each writes a PNG with non-empty axes."""

import os
import subprocess
import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import drem  # noqa: E402


def chirp_result():
    t = 1.0 + np.arange(4001) / 1000.0
    return drem.chirp.estimate(t, 1.5 * np.sin(2.1 * t**2.5 + 0.3), n=2.5)


def pmsm_result():
    NP, rate = 4, 20000.0
    t = np.arange(4000) / rate
    theta = 15 * t - 5 / 3 * np.cos(3 * t) + 5 / 3
    c, s = np.cos(NP * theta), np.sin(NP * theta)
    i = np.vstack([0.5 * np.sin(50 * t) * c - s, 0.5 * np.sin(50 * t) * s + c])
    u = 2.0 * i + 0.01 * np.gradient(i, t, axis=1) + NP * (15 + 5 * np.sin(3 * t)) * 0.1 * np.vstack(
        [-s, c])
    return drem.pmsm.estimate(t, theta, i, u, pole_pairs=NP)


def timevarying_result():
    t = np.arange(3001) / 1000.0
    y = 0.3 + 0.2 * np.sin(t)
    cfg = {"parameter": [{"name": "a", "regressor": "y", "degree": 1},
                         {"name": "b", "regressor": "u"}]}
    return drem.timevarying.estimate(t, {"y": y, "u": np.cos(2 * t)}, cfg)


MODELS = {"chirp": chirp_result}
if hasattr(drem, "pmsm"):
    MODELS["pmsm"] = pmsm_result
if hasattr(drem, "timevarying"):
    MODELS["timevarying"] = timevarying_result


def lines_of(fig):
    return [len(ax.get_lines()) for ax in fig.axes]


def saved_png(fig, path):
    fig.savefig(path, dpi=60)
    plt.close(fig)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000
    return data


@pytest.mark.parametrize("model", list(MODELS))
def test_estimates_and_convergence_one_panel_per_parameter(model, tmp_path):
    res = MODELS[model]()
    fig = drem.plot.estimates(res)
    expected = {"chirp": ["A", "omega0", "phi"], "pmsm": ["R", "L", "lambda_m", "j", "f", "tau_L"],
                "timevarying": ["a", "b"]}[model]
    assert [ax.get_ylabel().split()[0] for ax in fig.axes] == expected
    assert lines_of(fig) == [1] * len(expected)
    for ax, c in zip(fig.axes, expected):
        np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), res[c])
    saved_png(fig, tmp_path / "est.png")
    fig = drem.plot.convergence(res)
    assert all(n >= 1 for n in lines_of(fig)) and fig.axes[0].get_yscale() == "log"
    saved_png(fig, tmp_path / "conv.png")


def test_truth_is_dashed_and_errors_are_the_cli_error_series(tmp_path):
    res = chirp_result()
    fig = drem.plot.estimates(res, truth={"A": 1.5})
    truth_line, est_line = fig.axes[0].get_lines()
    assert truth_line.get_linestyle() == "--" and np.all(truth_line.get_ydata() == 1.5)
    assert lines_of(fig) == [2, 1, 1]
    saved_png(fig, tmp_path / "truth.png")
    fig = drem.plot.errors(res, truth={"A": 1.5, "omega0": 2.1})
    (ax,) = fig.axes
    assert ax.get_yscale() == "log" and len(ax.get_lines()) == 2
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), np.abs(res.A - 1.5) / 1.5)
    saved_png(fig, tmp_path / "err.png")


def test_into_given_axes(tmp_path):
    res = chirp_result()
    fig, ax = plt.subplots()
    assert drem.plot.estimates(res, ax=ax, columns=["A", "omega0"]) is fig
    assert len(ax.get_lines()) == 2
    plt.close(fig)
    fig, axes = plt.subplots(2, 1)
    assert drem.plot.estimates(res, ax=axes, columns=["A", "phi"]) is fig
    assert lines_of(fig) == [1, 1]
    saved_png(fig, tmp_path / "axes.png")


def test_bad_arguments_are_clear_errors():
    res = chirp_result()
    with pytest.raises(ValueError, match="no column 'R'"):
        drem.plot.estimates(res, columns=["R"])
    with pytest.raises(ValueError, match="truth: the result has no column 'B'"):
        drem.plot.estimates(res, truth={"B": 1.0})
    with pytest.raises(ValueError, match="errors: needs truth"):
        drem.plot.errors(res, truth={})
    with pytest.raises(TypeError, match="needs a result"):
        drem.plot.estimates({"A": [1.0]})


def test_cli_figure_script_still_writes_its_figures(tmp_path, repo):
    """python/drem_plot.py (drem simulate's figures) draws through the same code."""
    (tmp_path / "est.csv").write_text("t,A,A_true\n0,1,1.5\n1,1.4,1.5\n2,1.5,1.5\n")
    (tmp_path / "figures.json").write_text(
        '{"csv": "est.csv", "figures": [{"file": "f.png", "title": "A", "panels": [{"ylabel": "A",'
        ' "series": [{"column": "A_true", "style": "truth"}, {"column": "A"}]}, {"ylabel": "err",'
        ' "log_y": true, "series": [{"column": "A", "minus": "A_true", "relative": true}]}]}]}')
    p = subprocess.run([sys.executable, str(repo / "python" / "drem_plot.py"),
                        str(tmp_path / "figures.json")], capture_output=True, text=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"

