"""drem.timevarying: batch and streaming agree with each other and with `drem estimate timevarying`."""

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import drem
from conftest import read_csv, run_cli, write_csv

pytestmark = pytest.mark.skipif(not hasattr(drem, "timevarying"),
                                reason="drem built without timevarying")

# y' = a(t) y|y| + b(t) u(t), a = -0.5 - 0.1 t (degree 1), b = 0.8 + 0.2 sin(0.7 t) (sinusoid),
# u logged in degrees (the regressor converts it: "u*deg").
OMEGA = 0.7
CONFIG = f"""
[model]
output = "y"
[[parameter]]
name = "a"
regressor = "y*abs(y)"
degree = 1
[[parameter]]
name = "b"
regressor = "u*deg"
generator = "sinusoid"
omega = {OMEGA}
"""
CONFIG_DICT = {
    "model": {"output": "y"},
    "parameter": [
        {"name": "a", "regressor": "y*abs(y)", "degree": 1},
        {"name": "b", "regressor": "u*deg", "generator": "sinusoid", "omega": OMEGA},
    ],
}


def a_true(t):
    return -0.5 - 0.1 * t


def b_true(t):
    return 0.8 + 0.2 * np.sin(OMEGA * t)


def u_deg(t):
    return 30.0 + 20.0 * np.sin(1.3 * t)


def record(rate=200.0, t_end=10.0, sub=5):
    """y by RK4 at h = 1 / (rate sub); samples at `rate`."""
    def f(t, y):
        return a_true(t) * y * abs(y) + b_true(t) * np.deg2rad(u_deg(t))

    h = 1.0 / (rate * sub)
    n = int(round(t_end * rate))
    y, ys = 0.2, [0.2]
    for k in range(n * sub):
        t = k * h
        k1 = f(t, y)
        k2 = f(t + h / 2, y + h / 2 * k1)
        k3 = f(t + h / 2, y + h / 2 * k2)
        k4 = f(t + h, y + h * k3)
        y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if (k + 1) % sub == 0:
            ys.append(y)
    t = np.arange(n + 1) / rate
    return t, np.array(ys), u_deg(t)


@pytest.fixture(scope="module")
def data():
    return record()


def assert_columns_close(res, expected: dict, tol=1e-12):
    assert list(expected) == list(res.columns)
    for name in res.columns:
        np.testing.assert_allclose(np.asarray(res[name], dtype=float), expected[name], rtol=tol,
                                   atol=tol, err_msg=name, equal_nan=True)


def test_batch_and_streaming_equal_cli_output_to_1e_12(tmp_path, drem_exe, data):
    t, y, u = data
    write_csv(tmp_path / "in.csv", {"t": t, "y": y, "u": u})
    (tmp_path / "tv.toml").write_text(CONFIG)
    run_cli(drem_exe, "estimate", "timevarying", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--config", tmp_path / "tv.toml")
    cli = read_csv(tmp_path / "out.csv")
    res = drem.timevarying.estimate(t, {"y": y, "u": u}, tmp_path / "tv.toml")
    assert res.columns == ("t", "a", "a_d1", "b", "b_d1", "b_d2", "w", "delta", "converged",
                           "refined", "a_sd", "a_d1_sd", "b_sd", "b_d1_sd", "b_d2_sd", "noise_sd")
    assert res.samples == t.size and res.converged.dtype == bool
    assert_columns_close(res, cli)
    # it estimates: max error over t in [5, 10] measured 1.94e-5 (a) and 9.3e-6 (b), at 200 Hz
    late = res.t >= 5
    assert np.max(np.abs(res.a[late] - a_true(res.t[late]))) < 3e-5
    assert np.max(np.abs(res.b[late] - b_true(res.t[late]))) < 1.5e-5
    est = drem.timevarying.Estimator(CONFIG_DICT)
    assert est.inputs == ("y", "u")
    rows = [est.update(t[k], y=y[k], u=u[k]) for k in range(t.size)]
    for j, name in enumerate(res.columns):
        streamed = np.array([r[j] for r in rows], dtype=float)
        np.testing.assert_allclose(streamed, cli[name], rtol=1e-12, atol=1e-12, err_msg=name)
        np.testing.assert_array_equal(streamed, np.asarray(res[name], dtype=float), err_msg=name)
    assert rows[-1].converged is True


def test_keywords_dotted_keys_held_and_every_equal_cli_with_set(tmp_path, drem_exe, data):
    t, y, u = data
    write_csv(tmp_path / "in.csv", {"t": t, "y": y, "u": u})
    (tmp_path / "tv.toml").write_text(CONFIG)
    run_cli(drem_exe, "estimate", "timevarying", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--config", tmp_path / "tv.toml", "--every", 7,
            "--set", "estimator.preset=paper", "--set", "estimator.gamma=500",
            "--set", "model.held=['u']", "--set", "parameter.0.degree=2")
    cli = read_csv(tmp_path / "out.csv")
    kw = dict(preset="paper", gamma=500, held=["u"], **{"parameter.0.degree": 2})
    res = drem.timevarying.estimate(t, {"y": y, "u": u}, tmp_path / "tv.toml", every=7, **kw)
    assert_columns_close(res, cli)
    assert res.columns[1:4] == ("a", "a_d1", "a_d2")
    est = drem.timevarying.Estimator(CONFIG_DICT, **kw)
    np.testing.assert_array_equal(est.run(t, np.vstack([y, u]), every=7).a, res.a)


def test_config_forms_are_the_same_options(tmp_path, data):
    t, y, u = data
    (tmp_path / "tv.toml").write_text(CONFIG + "[estimator]\ngamma = 2.0\n")
    ref = drem.timevarying.estimate(t, {"y": y, "u": u}, tmp_path / "tv.toml")
    flat = {"model.output": "y", "parameter": CONFIG_DICT["parameter"], "estimator.gamma": 2}
    for r in (drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT, gamma=2.0),
              drem.timevarying.estimate(t, {"y": y, "u": u}, flat),
              drem.timevarying.estimate(t, {"y": y, "u": u}, parameters=CONFIG_DICT["parameter"],
                                        gamma=np.float64(2)),
              drem.timevarying.estimate(t, np.vstack([y, u]), CONFIG_DICT, gamma=2.0),
              drem.timevarying.estimate(t, {"y": y[None, :], "u": list(u)}, CONFIG_DICT,
                                        gamma=2.0)):
        for c in ref.columns:
            np.testing.assert_array_equal(r[c], ref[c])


def test_theta0_still_sets_the_prior_with_a_deprecation_warning(data):
    t, y, u = data
    prior = [0.1, -0.2, 0.3, 0.05, -0.1]  # a, a', b, b', b''
    new = drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT, prior=prior)
    with pytest.warns(DeprecationWarning, match="'estimator.theta0' is deprecated: it is now "
                                                "'estimator.prior'"):
        old = drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT, theta0=prior)
    zeros = drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT)
    for c in new.columns:
        np.testing.assert_array_equal(old[c], new[c])
    assert not np.array_equal(zeros.a, new.a)  # the prior was applied


def test_regressor_expression_of_t_is_not_a_signal(data):
    t, y, u = data
    cfg = {"parameter": [{"name": "a", "regressor": "y*abs(y)", "degree": 1},
                         {"name": "c", "regressor": "sin(t)*u/u"}]}
    est = drem.timevarying.Estimator(cfg)
    assert est.inputs == ("y", "u")
    res = est.run(t, {"y": y, "u": u})
    assert np.all(np.isfinite(res.c))


def test_run_in_chunks_continues_the_state_and_reset_replays(data):
    t, y, u = data
    whole = drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT)
    est = drem.timevarying.Estimator(CONFIG_DICT)
    a = est.run(t[:500], {"y": y[:500], "u": u[:500]})
    b = est.run(t[500:], {"y": y[500:], "u": u[500:]})
    for c in whole.columns:
        np.testing.assert_array_equal(np.concatenate([a[c], b[c]]), whole[c])
    est.reset()
    np.testing.assert_array_equal(est.run(t, {"y": y, "u": u}).b, whole.b)


@pytest.mark.parametrize("kwargs, match", [
    ({"gama": 1.0}, "unknown keyword argument 'gama' for timevarying"),
    ({"estimator.gama": 1.0}, r"unknown key 'estimator.gama' \(did you mean 'estimator.gamma'"),
    ({"gamma": -1.0}, "config key 'estimator.gamma': must be finite and > 0"),
    ({"gamma": "big"}, "config key 'estimator.gamma': expected a number"),
    ({"lambdas": [1.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}, "estimator.lambdas.*distinct"),
    ({"preset": "fast"}, "config key 'estimator.preset': must be \"default\" or \"paper\""),
    ({"parameter.1.omega": -2.0}, "config key 'parameter.1.omega': omega must be finite and > 0"),
    ({"parameter.0.regressor": "y*("}, "config key 'parameter.0.regressor': cannot parse 'y\\*\\('"),
    ({"parameter.0.regressor": "2*3"}, "'2\\*3' names no input column"),
    ({"output": "t"}, "config key 'model.output': must name the input column"),
    ({"gamma": object()}, "config key 'estimator.gamma': a value of type object"),
])
def test_bad_option_is_a_value_error_naming_the_key(kwargs, match, data):
    t, y, u = data
    with pytest.raises(ValueError, match=match):
        drem.timevarying.estimate(t[:10], {"y": y[:10], "u": u[:10]}, CONFIG_DICT, **kwargs)


def test_bad_config_file_names_file_and_line(tmp_path):
    text = CONFIG + "[estimator]\ngamma = \"big\"\n"
    line = text.count("\n")  # the last line's number
    (tmp_path / "bad.toml").write_text(text)
    with pytest.raises(ValueError,
                       match=rf"config key 'estimator.gamma': expected a number.*bad.toml:{line}"):
        drem.timevarying.Estimator(tmp_path / "bad.toml")
    (tmp_path / "syntax.toml").write_text("[model\n")
    with pytest.raises(ValueError, match=r"syntax.toml:1:"):
        drem.timevarying.Estimator(tmp_path / "syntax.toml")
    with pytest.raises(ValueError, match="needs a config"):
        drem.timevarying.Estimator()
    with pytest.raises(ValueError, match="at least one \\[\\[parameter\\]\\] table"):
        drem.timevarying.Estimator({"model": {"output": "y"}})


def test_bad_signals_and_shapes_are_value_errors(data):
    t, y, u = data
    n = t.size
    est = drem.timevarying.Estimator(CONFIG_DICT)
    with pytest.raises(ValueError, match=r"missing signal 'u' \(this model's signals: y, u\)"):
        est.run(t, {"y": y})
    with pytest.raises(ValueError, match="unknown signal 'v'"):
        est.run(t, {"y": y, "u": u, "v": u})
    with pytest.raises(ValueError, match=rf"u: must have shape \({n},\) or \(1, {n}\) like t, "
                                         rf"got shape \(2, {n}\)"):
        est.run(t, {"y": y, "u": np.vstack([u, u])})
    with pytest.raises(ValueError, match=rf"signals: must have shape \(2, {n}\).*got shape "
                                         rf"\({n}, 2\)"):
        est.run(t, np.vstack([y, u]).T)
    with pytest.raises(ValueError, match=r"t: must have shape \(N,\)"):
        est.run(t[None, :], {"y": y, "u": u})
    with pytest.raises(ValueError, match="unknown signal 'v'"):
        est.update(0.0, y=0.1, v=1.0)
    with pytest.raises(ValueError, match="missing signal 'y'"):
        est.update(0.0, u=1.0)


def test_bad_sample_is_a_value_error_naming_the_row(data):
    t, y, u = data
    bad = u.copy()
    bad[17] = np.nan
    with pytest.raises(ValueError, match=r"row 17: t or y or u is not finite "
                                         r"\(t = 0.085, y = .*, u = nan\)"):
        drem.timevarying.estimate(t, {"y": y, "u": bad}, CONFIG_DICT)
    tb = t.copy()
    tb[30] = tb[29]
    with pytest.raises(ValueError, match=r"row 30: t = 0.145 is not greater than the previous "
                                         r"t = 0.145"):
        drem.timevarying.estimate(tb, {"y": y, "u": u}, CONFIG_DICT)
    # a regressor that is not finite at a sample (the CLI's message)
    with pytest.raises(ValueError, match=r"row 0: regressor of parameter 'b' is inf at t = 0"):
        drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT,
                                  **{"parameter.1.regressor": "u/t"})


def test_streaming_rejected_sample_raises_and_leaves_the_state(data):
    t, y, u = data
    est, ref = drem.timevarying.Estimator(CONFIG_DICT), drem.timevarying.Estimator(CONFIG_DICT)
    for k in range(300):
        est.update(t[k], y=y[k], u=u[k])
        ref.update(t[k], y=y[k], u=u[k])
    with pytest.raises(ValueError, match="not finite"):
        est.update(t[300], y=float("inf"), u=u[300])
    with pytest.raises(ValueError, match="not greater than the previous t"):
        est.update(t[200], y=y[200], u=u[200])
    assert est.update(t[300], y=y[300], u=u[300]) == ref.update(t[300], y=y[300], u=u[300])


def test_batch_releases_the_gil():
    n = 200_000
    t = np.arange(n) / 1000.0
    y = 0.5 + 0.1 * np.sin(t)
    u = 10.0 + np.cos(0.3 * t)
    count, stop = [0], threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    th = threading.Thread(target=spin)
    th.start()
    try:
        before = count[0]
        drem.timevarying.estimate(t, {"y": y, "u": u}, CONFIG_DICT, every=1000)
        during = count[0] - before
    finally:
        stop.set()
        th.join()
    assert during > 10000, f"another thread ran only {during} steps during estimate()"


def test_estimate_files_timevarying(tmp_path, data):
    t, y, u = data
    paths = []
    for k in range(3):
        p = tmp_path / f"log{k}.csv"
        write_csv(p, {"t": t, "u": u * (1 + 0.1 * k), "y": y, "extra": t})
        paths.append(p)
    (tmp_path / "tv.toml").write_text(CONFIG)
    recs = drem.batch.estimate_files(paths, "timevarying", tmp_path / "tv.toml", max_workers=2)
    for r, p in zip(recs, paths):
        assert r.ok, r.error
        cols = drem.batch.read_csv(p, ["y", "u"])
        direct = drem.timevarying.estimate(cols["t"], {"y": cols["y"], "u": cols["u"]}, CONFIG_DICT)
        for c in direct.columns:
            np.testing.assert_array_equal(r.result[c], direct[c])
    (rec,) = drem.batch.estimate_files(paths[:1], "timevarying", {"parameter": []})
    assert not rec.ok and "at least one [[parameter]] table" in rec.error


def test_example_script_runs_and_saves_its_figure(repo, tmp_path):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run(
        [sys.executable, str(repo / "examples" / "python" / "timevarying_example.py"),
         str(tmp_path / "tv.png")], capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "tv.png").read_bytes()[:4] == b"\x89PNG"
    assert "a' = -0.5000, b' = -0.2000" in p.stdout and "converged = True" in p.stdout
    # the paper's figure at 1 kHz (docs/timevarying.md: 2.54e-6, 7.26e-7; w = 0.956216)
    assert "a 2.54e-06, b 7.26e-07" in p.stdout and "w = 0.956216" in p.stdout
