"""drem.chirp: batch and streaming agree with each other and with `drem estimate chirp`."""

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import drem
from conftest import read_csv, run_cli, write_csv

N_EXP = 2.5


def chirp_record(rate=1000.0, t_end=6.0, t0=1.0, noise=0.0):
    t = t0 + np.arange(int(round((t_end - t0) * rate)) + 1) / rate
    y = 1.5 * np.sin(2.1 * t**N_EXP + 0.3)
    if noise:
        y = y + noise * np.random.default_rng(1).standard_normal(t.size)
    return t, y


def assert_columns_close(res, expected: dict, tol=1e-12):
    assert list(expected) == ["t", *res.columns[1:]]
    for name in res.columns:
        np.testing.assert_allclose(
            np.asarray(res[name], dtype=float), expected[name], rtol=tol, atol=tol, err_msg=name
        )


def test_batch_equals_cli_output_to_1e_12(tmp_path, drem_exe):
    t, y = chirp_record(noise=0.01)
    write_csv(tmp_path / "in.csv", {"t": t, "y": y})
    run_cli(drem_exe, "estimate", "chirp", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--set", f"signal.n={N_EXP}", "--set", "estimator.gamma=5")
    cli = read_csv(tmp_path / "out.csv")
    res = drem.chirp.estimate(t, y, n=N_EXP, gamma=5)
    assert res.samples == t.size
    assert_columns_close(res, cli)
    assert res.settled[-1]


def test_streaming_equals_cli_output_with_config_file_and_every(tmp_path, drem_exe):
    t, y = chirp_record()
    write_csv(tmp_path / "in.csv", {"t": t, "y": y})
    cfg = tmp_path / "chirp.toml"
    cfg.write_text(
        f"[signal]\nn = {N_EXP}\nt0 = 1.0\n\n[estimator]\na = 1.0\ngamma = [4.0, 4.0, 4.0]\n"
        'prior = [0.0, 0.0, 2.0]\nnodes = 6\nclock = "tau"\nreanchor = 2.0\n'
    )
    run_cli(drem_exe, "estimate", "chirp", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--config", cfg, "--every", 7)
    cli = read_csv(tmp_path / "out.csv")
    est = drem.chirp.Estimator(cfg)
    rows = [est.update(tk, yk) for tk, yk in zip(t, y)][::7]
    streamed = {c: np.array([getattr(r, c) for r in rows], dtype=float) for c in drem.chirp.columns}
    for name in drem.chirp.columns:
        np.testing.assert_allclose(streamed[name], cli[name], rtol=1e-12, atol=1e-12, err_msg=name)
    assert_columns_close(drem.chirp.estimate(t, y, config=cfg, every=7), cli)


def test_every_nth_row_is_the_full_runs_row_bit_for_bit():
    # run(every=N) advances the state alone between its rows and recovers A, omega0, phi at them
    # (update_state, recovered): the rows must be the full run's, with the defaults' refinement.
    t, y = chirp_record(t_end=8.0, noise=0.01)
    full = drem.chirp.estimate(t, y, n=N_EXP)
    every = drem.chirp.estimate(t, y, n=N_EXP, every=13)
    assert bool(full.refined[-1])
    for name in full.columns:
        a = np.asarray(full[name], dtype=float)[::13]
        b = np.asarray(every[name], dtype=float)
        assert a.shape == b.shape, name
        assert np.array_equal(a, b, equal_nan=True), name


def test_streaming_update_equals_batch_exactly():
    t, y = chirp_record(t_end=4.0)
    res = drem.chirp.estimate(t, y, n=N_EXP, decorrelate=False, gamma=[3.0, 4.0, 5.0])
    est = drem.chirp.Estimator(n=N_EXP, decorrelate=False, gamma=[3.0, 4.0, 5.0])
    for k, (tk, yk) in enumerate(zip(t, y)):
        e = est.update(tk, yk)
        if k % 97 == 0 or k == t.size - 1:
            # the sd columns are NaN before a refinement: equal as arrays, NaN to NaN
            np.testing.assert_array_equal(np.array(tuple(e), dtype=float),
                                          [res[c][k] for c in res.columns])


def test_run_in_chunks_continues_the_state():
    t, y = chirp_record(t_end=4.0)
    whole = drem.chirp.estimate(t, y, n=N_EXP)
    est = drem.chirp.Estimator(n=N_EXP)
    parts = [est.run(t[a:b], y[a:b]) for a, b in ((0, 1000), (1000, 1001), (1001, t.size))]
    for c in whole.columns:
        np.testing.assert_array_equal(np.concatenate([p[c] for p in parts]), whole[c])
    est.reset()
    np.testing.assert_array_equal(est.run(t, y).A, whole.A)


def test_keywords_dotted_keys_dict_and_toml_are_the_same_options(tmp_path):
    t, y = chirp_record(t_end=3.0)
    a = drem.chirp.estimate(t, y, n=N_EXP, a=0.7, gamma=4.0)
    b = drem.chirp.estimate(t, y, **{"signal.n": N_EXP, "estimator.a": 0.7, "estimator.gamma": 4})
    c = drem.chirp.estimate(t, y, config={"signal": {"n": N_EXP}, "estimator": {"a": 0.7}},
                            gamma=[4, 4, 4])
    (tmp_path / "c.toml").write_text(f"[signal]\nn = {N_EXP}\n[estimator]\na = 0.3\ngamma = 4.0\n")
    d = drem.chirp.estimate(t, y, config=tmp_path / "c.toml", a=0.7)  # keyword overrides file
    for r in (b, c, d):
        np.testing.assert_array_equal(r.A, a.A)
    assert d.options["a"] == 0.7 and d.options["gamma"] == [4.0] * 3


def test_result_is_named_columns_unpacks_as_tuple_and_to_dict():
    t, y = chirp_record(t_end=2.0)
    res = drem.chirp.estimate(t, y, n=N_EXP)
    assert res.columns == ("t", "A", "omega0", "phi", "theta1", "theta2", "theta3", "delta",
                           "settled", "w", "anchor", "refined", "A_sd", "omega0_sd", "phi_sd",
                           "noise_sd")
    tt, A, omega0, phi, *rest = res
    assert len(rest) == 12 and A is res.A and phi is res["phi"] and omega0 is res[2]
    np.testing.assert_array_equal(tt, t)
    d = res.to_dict()
    assert list(d) == list(res.columns) and d["w"] is res.w
    assert res.settled.dtype == bool and res.refined.dtype == bool
    with pytest.raises(AttributeError, match="no column 'R'"):
        res.R


def test_the_defaults_refine_with_error_bars_and_the_paper_preset_does_not():
    t, noisy = chirp_record(t_end=6.0, noise=0.015)
    res = drem.chirp.estimate(t, noisy, n=N_EXP)  # the defaults refine
    plain = drem.chirp.estimate(t, noisy, n=N_EXP, preset="paper")
    unrefined = drem.chirp.estimate(t, noisy, n=N_EXP, refine="none")
    assert res.refined[-1] and not plain.refined.any() and not unrefined.refined.any()
    assert np.isnan(plain.A_sd).all()
    np.testing.assert_array_equal(res.theta1, unrefined.theta1)  # the finite-time estimate's
    assert abs(res.A[-1] - 1.5) < 4 * res.A_sd[-1] < 4e-3
    assert abs(res.noise_sd[-1] / 0.015 - 1) < 0.05


def test_y_as_one_row_python_control_convention():
    t, y = chirp_record(t_end=2.0)
    np.testing.assert_array_equal(drem.chirp.estimate(t, y[None, :], n=N_EXP).A,
                                  drem.chirp.estimate(t, list(y), n=N_EXP).A)


@pytest.mark.parametrize("kwargs, match", [
    ({"gamm": 3.0}, "unknown keyword argument 'gamm'"),
    ({"estimator.gama": 3.0}, "unknown keyword argument 'estimator.gama'"),
    ({"config": {"estimator": {"alpha": 1}}}, "unknown chirp config key 'estimator.alpha'"),
    ({"gamma": [1.0, 2.0]}, "gamma: needs one number or 3, got 2"),
    ({"nodes": 2.5}, "nodes: must be an integer"),
    ({"clock": "s"}, 'clock: must be "t" or "tau"'),
    ({"gamma": -1.0}, "gamma: every gain must be finite and > 0"),
    ({"nodes": 9}, "nodes: must be in 2..8"),
    ({"gamma": [1.0, 2.0, 3.0]}, "decorrelate: needs equal gains"),
])
def test_bad_option_is_a_value_error_naming_the_key(kwargs, match):
    t, y = chirp_record(t_end=1.1)
    with pytest.raises(ValueError, match=match):
        drem.chirp.estimate(t, y, n=N_EXP, **kwargs)
    with pytest.raises(ValueError, match=match):
        drem.chirp.Estimator(n=N_EXP, **kwargs)


def test_missing_n_names_the_key():
    with pytest.raises(ValueError, match=r"n \(signal.n\) is required"):
        drem.chirp.estimate([1.0, 2.0], [0.0, 1.0])


@pytest.mark.parametrize("t, y, match", [
    (np.ones((2, 5)), np.ones(5), r"t: must have shape \(N,\), got shape \(2, 5\)"),
    (np.arange(1.0, 6.0), np.ones((2, 5)), r"y: must have shape \(5,\) or \(1, 5\)"),
    (np.arange(1.0, 6.0), np.ones(4), r"y: must have shape \(5,\).*got shape \(4,\)"),
    (np.arange(1.0, 6.0), ["a"] * 5, "y: not an array of numbers"),
])
def test_bad_shape_is_a_value_error(t, y, match):
    with pytest.raises(ValueError, match=match):
        drem.chirp.estimate(t, y, n=N_EXP)


def test_bad_sample_is_a_value_error_naming_the_row():
    t, y = chirp_record(t_end=2.0)
    bad = y.copy()
    bad[17] = np.nan
    with pytest.raises(ValueError, match=r"row 17: t or y is not finite \(t = 1.017, y = nan\)"):
        drem.chirp.estimate(t, bad, n=N_EXP)
    tb = t.copy()
    tb[30] = tb[29]
    with pytest.raises(ValueError, match="row 30: t = 1.029 is not greater than the previous t"):
        drem.chirp.estimate(tb, y, n=N_EXP)
    with pytest.raises(ValueError, match="row 0: t = 1.0 is before t0 = 1.5"):
        drem.chirp.estimate(t, y, n=N_EXP, t0=1.5)
    with pytest.raises(ValueError, match="row 0: t = -1.0 must be > 0"):
        drem.chirp.estimate(t - 2.0, y, n=N_EXP)


def test_streaming_rejected_sample_raises_and_leaves_the_state():
    t, y = chirp_record(t_end=2.0)
    est, ref = drem.chirp.Estimator(n=N_EXP), drem.chirp.Estimator(n=N_EXP)
    for k in range(500):
        est.update(t[k], y[k])
        ref.update(t[k], y[k])
    with pytest.raises(ValueError, match="not finite"):
        est.update(t[500], float("inf"))
    with pytest.raises(ValueError, match="not greater than the previous t"):
        est.update(t[400], y[400])
    np.testing.assert_array_equal(np.array(tuple(est.update(t[500], y[500])), dtype=float),
                                  np.array(tuple(ref.update(t[500], y[500])), dtype=float))


def test_batch_releases_the_gil():
    t, y = chirp_record(rate=100000.0, t_end=11.0)  # 1e6 samples
    count, stop = [0], threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    th = threading.Thread(target=spin)
    th.start()
    try:
        before = count[0]
        drem.chirp.estimate(t, y, n=N_EXP, every=1000)
        during = count[0] - before
    finally:
        stop.set()
        th.join()
    assert during > 10000, f"another thread ran only {during} steps during estimate()"


def test_example_script_runs(repo):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run([sys.executable, str(repo / "examples" / "python" / "chirp_example.py")],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "A = 1.5" in p.stdout and "omega0 = 2.1" in p.stdout


def test_result_survives_pickle_for_worker_processes():
    import pickle

    t, y = chirp_record(t_end=1.5)
    res = drem.chirp.estimate(t, y, n=N_EXP)
    back = pickle.loads(pickle.dumps(res))
    assert back.columns == res.columns and back.options == res.options
    np.testing.assert_array_equal(back.A, res.A)


def test_theta0_still_sets_the_prior_with_a_deprecation_warning():
    t, y = chirp_record(t_end=2.0)
    new = drem.chirp.estimate(t, y, n=N_EXP, prior=[0.0, 0.0, 2.0])
    with pytest.warns(DeprecationWarning, match="'theta0' is deprecated: it is now 'prior'"):
        old = drem.chirp.estimate(t, y, n=N_EXP, theta0=[0.0, 0.0, 2.0])
    assert new.options["prior"] == [0.0, 0.0, 2.0]
    for c in new.columns:
        np.testing.assert_array_equal(old[c], new[c])
    default = drem.chirp.estimate(t, y, n=N_EXP)
    assert not np.array_equal(default.theta3, new.theta3)  # the prior was applied

