"""drem.pmsm: batch and streaming agree with each other and with `drem estimate pmsm`."""

import numpy as np
import pytest

import drem
from conftest import read_csv, run_cli, write_csv

pytestmark = pytest.mark.skipif(not hasattr(drem, "pmsm"), reason="drem built without pmsm")

NP = 4


def pmsm_record(n=6000, rate=20000.0, R=2.0, L=0.01, lam=0.1):
    """A surface PMSM's currents and voltages along a given angle (u = R i + L i' + e)."""
    t = np.arange(n) / rate
    theta = 15 * t - 5 / 3 * np.cos(3 * t) + 5 / 3
    w_e = NP * (15 + 5 * np.sin(3 * t))
    c, s = np.cos(NP * theta), np.sin(NP * theta)
    d, q = 0.5 * np.sin(50 * t), 1.0
    i = np.vstack([d * c - q * s, d * s + q * c])
    di = np.gradient(i, t, axis=1)
    u = R * i + L * di + w_e * lam * np.vstack([-s, c])
    return t, theta, i, u


def test_batch_and_streaming_equal_cli_output_to_1e_12(tmp_path, drem_exe):
    t, theta, i, u = pmsm_record()
    write_csv(tmp_path / "in.csv", {"t": t, "theta": theta, "i_alpha": i[0], "i_beta": i[1],
                                    "u_alpha": u[0], "u_beta": u[1]})
    (tmp_path / "p.toml").write_text(
        f"[motor]\npole_pairs = {NP}\n[stage1]\ngamma = 300.0\nalphas = [40.0, 90.0]\n"
        '[stage2]\nstart = 0.05\nextension = "kreisselmeier"\n'
    )
    run_cli(drem_exe, "estimate", "pmsm", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--config", tmp_path / "p.toml")
    cli = read_csv(tmp_path / "out.csv")
    res = drem.pmsm.estimate(t, theta, i, u, config=tmp_path / "p.toml")
    assert list(cli) == list(res.columns)
    for name in res.columns:
        np.testing.assert_allclose(np.asarray(res[name], float), cli[name], rtol=1e-12,
                                   atol=1e-12, err_msg=name)
    est = drem.pmsm.Estimator(pole_pairs=NP, stage1_gamma=300.0, stage1_alphas=[40, 90],
                              **{"stage2.start": 0.05})
    for k in range(t.size):
        e = est.update(t[k], theta[k], i[0, k], i[1, k], u[0, k], u[1, k])
        if k % 503 == 0 or k == t.size - 1:
            assert tuple(e) == tuple(res[c][k] for c in res.columns)


def test_run_in_chunks_continues_the_state():
    t, theta, i, u = pmsm_record(n=3000)
    whole = drem.pmsm.estimate(t, theta, i, u, NP)
    est = drem.pmsm.Estimator(pole_pairs=NP)
    a = est.run(t[:1000], theta[:1000], i[:, :1000], u[:, :1000])
    b = est.run(t[1000:], theta[1000:], i[:, 1000:], u[:, 1000:])
    np.testing.assert_array_equal(np.concatenate([a.R, b.R]), whole.R)


def salient_record(n=20000, rate=20000.0, R=2.0, Ld=0.006, Lq=0.014, lam=0.1):
    """A salient PMSM's currents and voltages along a given angle: u = R i + lambda',
    lambda = R(theta_e) (Ld i_d + lam, Lq i_q), i_d and i_q both varying; u_k held over
    [t_k, t_k+1) as an inverter holds it (its integral over the step is lambda's increment plus
    R times the current's, by the trapezoid)."""
    t = np.arange(n) / rate
    theta = 15 * t - 5 / 3 * np.cos(3 * t) + 5 / 3
    c, s = np.cos(NP * theta), np.sin(NP * theta)
    d, q = 0.5 * np.sin(50 * t), 1.0 + 0.3 * np.sin(20 * t)
    i = np.vstack([d * c - q * s, d * s + q * c])
    fd, fq = Ld * d + lam, Lq * q
    flux = np.vstack([fd * c - fq * s, fd * s + fq * c])
    h = 1 / rate
    u = np.empty_like(i)
    u[:, :-1] = np.diff(flux, axis=1) / h + R * (i[:, :-1] + i[:, 1:]) / 2
    u[:, -1] = u[:, -2]
    return t, theta, i, u


def test_salient_equals_cli_and_identifies_Ld_and_Lq(tmp_path, drem_exe):
    t, theta, i, u = salient_record()
    write_csv(tmp_path / "in.csv", {"t": t, "theta": theta, "i_alpha": i[0], "i_beta": i[1],
                                    "u_alpha": u[0], "u_beta": u[1]})
    run_cli(drem_exe, "estimate", "pmsm", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--set", f"motor.pole_pairs={NP}", "--set", "motor.salient=true")
    cli = read_csv(tmp_path / "out.csv")
    res = drem.pmsm.estimate(t, theta, i, u, pole_pairs=NP, salient=True)
    assert list(res.columns)[:5] == ["t", "R", "Ld", "Lq", "lambda_m"]
    assert "Ld_identified" in res.columns
    assert list(cli) == list(res.columns)
    for name in res.columns:
        np.testing.assert_allclose(np.asarray(res[name], float), cli[name], rtol=1e-12,
                                   atol=1e-12, err_msg=name)
    # Measured: R 4e-9, Ld 4.6e-6, Lq 2.0e-6, lambda_m 1.5e-9 (the trapezoid's error in u).
    truth = {"R": 2.0, "Ld": 0.006, "Lq": 0.014, "lambda_m": 0.1}
    for name, value in truth.items():
        assert abs(res[name][-1] / value - 1) < 1e-4, name
        assert bool(res[name + "_identified"][-1]), name
    assert drem.pmsm.Estimator(pole_pairs=NP, salient=True).columns == tuple(res.columns)


def test_temperature_column_and_drift_tracking_options():
    t, theta, i, u = salient_record(n=12000)
    res = drem.pmsm.estimate(t, theta, i, u, pole_pairs=NP, salient=True, motor_R_ref=1.6,
                             motor_T_ref=25.0, stage1_track_drift=True)
    cols = list(res.columns)
    assert cols.index("T_winding") == cols.index("tau_L") + 1
    assert cols.index("T_winding") + 1 == cols.index("stage1_w")
    # The record's R is 2.0 Ohm: 0.4 / 1.6 / 3.93e-3 = 63.6 K above 25 deg C.
    np.testing.assert_allclose(res.T_winding[-1], 25.0 + (res.R[-1] / 1.6 - 1) / 3.93e-3,
                               rtol=1e-12)
    assert abs(res.T_winding[-1] - (25.0 + 0.25 / 3.93e-3)) < 0.5
    with pytest.raises(ValueError, match="stage1.track_drift"):
        drem.pmsm.Estimator(pole_pairs=NP, stage1_track_drift=True,
                            stage1_extension="normal_equations")


@pytest.mark.parametrize("kwargs, match", [
    ({"stage1_gama": 1.0}, "unknown keyword argument 'stage1_gama'"),
    ({"gamma": 1.0}, "unknown keyword argument 'gamma'"),
    ({"stage1_rho": 2.0}, "stage1.rho: must lie in"),
    ({"stage2_start": "later"}, 'stage2_start: expected a number'),
    ({"stage1_voltage_hold": "none"}, "stage1.voltage_hold: expected"),
    ({"preset": "fast"}, "preset: expected"),
])
def test_bad_option_is_a_value_error_naming_the_key(kwargs, match):
    t, theta, i, u = pmsm_record(n=10)
    with pytest.raises(ValueError, match=match):
        drem.pmsm.estimate(t, theta, i, u, pole_pairs=NP, **kwargs)


def test_missing_pole_pairs_and_bad_shapes_and_nan():
    t, theta, i, u = pmsm_record(n=50)
    with pytest.raises(ValueError, match=r"pole_pairs \(motor.pole_pairs\) is required"):
        drem.pmsm.estimate(t, theta, i, u)
    with pytest.raises(ValueError, match=r"i: must have shape \(2, 50\).*got shape \(50, 2\)"):
        drem.pmsm.estimate(t, theta, i.T, u, pole_pairs=NP)
    with pytest.raises(ValueError, match=r"u: must have shape \(2, 50\)"):
        drem.pmsm.estimate(t, theta, i, u[0], pole_pairs=NP)
    bad = u.copy()
    bad[1, 20] = np.nan
    with pytest.raises(ValueError, match="row 20: .*t = 0.001"):
        drem.pmsm.estimate(t, theta, i, bad, pole_pairs=NP)


def test_example_script_runs(repo):
    import os
    import subprocess
    import sys

    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    p = subprocess.run([sys.executable, str(repo / "examples" / "python" / "pmsm_example.py")],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "stage 1 converged" in p.stdout and "R = 2.000 Ohm" in p.stdout
