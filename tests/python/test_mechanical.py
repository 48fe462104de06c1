"""drem.mechanical: batch and streaming agree with each other and with `drem estimate mechanical`,
and the coulomb model finds the parameters of an axis integrated here independently of drem."""

import numpy as np
import pytest

import drem
from conftest import read_csv, run_cli, write_csv

integrate = pytest.importorskip("scipy.integrate")

# The axis of docs/mechanical.md: j theta'' = T - f theta' - f_c sign(theta') - tau_L.
J, F, F_C, TAU_L = 2e-4, 1.2e-3, 0.02, 0.008


def torque(t):
    return 0.008 + 0.1 * np.sin(2 * np.pi * 1.1 * t) + 0.03 * np.sin(2 * np.pi * 3.7 * t + 1)


def axis_record(duration=10.0, rate=1000.0):
    """theta and T sampled at `rate` from t = 0 (at rest), integrated by scipy's DOP853 at
    rtol = atol = 1e-10 one direction of motion at a time: each speed zero is an event ending the
    piece, and the next piece moves the way the net torque T - tau_L pushes. The test needs every
    zero to be a reversal, not a stop: |T - tau_L| > f_c there (Coulomb friction cannot hold the
    axis)."""
    t = np.arange(round(duration * rate) + 1) / rate
    theta = np.empty_like(t)

    def direction(t0):
        net = torque(t0) - TAU_L
        assert abs(net) > F_C, f"the axis would stick at t = {t0}"
        return np.sign(net)

    t0, state, sigma, reversals = 0.0, np.array([0.0, 0.0]), direction(0.0), 0
    while True:
        def rhs(tt, x, s=sigma):
            return [x[1], (torque(tt) - F * x[1] - F_C * s - TAU_L) / J]

        def stopped(tt, x, s=sigma):
            return x[1] if tt > t0 else s  # no event at the piece's own start (speed 0)

        stopped.terminal = True
        stopped.direction = -sigma
        sol = integrate.solve_ivp(rhs, (t0, t[-1]), state, method="DOP853", rtol=1e-10,
                                  atol=1e-10, events=stopped, dense_output=True)
        assert sol.success, sol.message
        t1 = sol.t[-1]
        inside = (t >= t0) & (t <= t1)
        theta[inside] = sol.sol(t[inside])[0]
        if sol.status == 0:  # reached the end
            return t, theta, torque(t), reversals
        t0, state = t1, np.array([sol.y[0, -1], 0.0])
        new = direction(t0)
        assert new == -sigma, f"the speed touched zero without reversing at t = {t0}"
        sigma, reversals = new, reversals + 1


@pytest.fixture(scope="module")
def record():
    t, theta, T, reversals = axis_record()
    assert reversals > 15  # the record reverses often: every parameter is determined
    return t, theta, T


def test_the_simulated_record_solves_the_model(record):
    # The integration itself: j theta'' + f theta' + f_c sign(theta') + tau_L = T, with theta''
    # and theta' by central differences away from the reversals (O(h^2), h = 1 ms).
    t, theta, T = record
    h = t[1] - t[0]
    w = (theta[2:] - theta[:-2]) / (2 * h)
    a = (theta[2:] - 2 * theta[1:-1] + theta[:-2]) / h**2
    smooth = np.abs(w) > 0.5  # far from a speed zero
    residual = J * a + F * w + F_C * np.sign(w) + TAU_L - T[1:-1]
    assert np.max(np.abs(residual[smooth])) < 1e-4 * np.max(np.abs(T))


@pytest.mark.parametrize("friction", ["viscous", "coulomb", "asymmetric"])
def test_batch_and_streaming_equal_cli_output_to_1e_12(tmp_path, drem_exe, record, friction):
    t, theta, T = record
    write_csv(tmp_path / "in.csv", {"t": t, "theta": theta, "torque": T})
    run_cli(drem_exe, "estimate", "mechanical", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--set", f'friction="{friction}"')
    cli = read_csv(tmp_path / "out.csv")
    res = drem.mechanical.estimate(t, theta, T, friction=friction)
    assert list(cli) == list(res.columns)
    assert len(cli["t"]) == res.samples == t.size
    for name in res.columns:
        np.testing.assert_allclose(np.asarray(res[name], float), cli[name], rtol=1e-12,
                                   atol=1e-300, err_msg=name)
    est = drem.mechanical.Estimator(friction=friction)
    for k in range(t.size):
        e = est.update(t[k], theta[k], T[k])
        if k % 997 == 0 or k == t.size - 1:
            # the sd columns are NaN before certification: equal as arrays, NaN to NaN
            np.testing.assert_array_equal(np.array(tuple(e), dtype=float),
                                          [res[c][k] for c in res.columns])


def test_config_file_equals_cli_with_the_same_file(tmp_path, drem_exe, record):
    # The command's own TOML file, its input column names included (ignored by Python).
    t, theta, T = record
    write_csv(tmp_path / "in.csv", {"t": t, "angle": theta, "T_meas": T})
    (tmp_path / "m.toml").write_text(
        'preset = "default"\nfriction = "coulomb"\ngamma = 50.0\nstart = 0.2\n'
        'extension = "kreisselmeier"\n[columns]\ntheta = "angle"\ntorque = "T_meas"\n'
    )
    run_cli(drem_exe, "estimate", "mechanical", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--config", tmp_path / "m.toml")
    cli = read_csv(tmp_path / "out.csv")
    res = drem.mechanical.estimate(t, theta, T, config=tmp_path / "m.toml", every=10)
    assert list(cli) == list(res.columns)
    for name in res.columns:
        np.testing.assert_allclose(np.asarray(res[name], float), cli[name][::10], rtol=1e-12,
                                   atol=1e-300, err_msg=name)


def test_coulomb_model_finds_the_axis_within_1_percent(record):
    t, theta, T = record
    res = drem.mechanical.estimate(t, theta, T, friction="coulomb")
    assert res.columns == ("t", "j", "f", "f_c", "tau_L", "w", "converged", "refined", "j_sd",
                           "f_sd", "f_c_sd", "tau_L_sd", "noise_sd", "fit", "j_identified",
                           "f_identified", "f_c_identified", "tau_L_identified")
    for name, truth in [("j", J), ("f", F), ("f_c", F_C), ("tau_L", TAU_L)]:
        assert res[name][-1] == pytest.approx(truth, rel=0.01), name
        assert res[name + "_identified"][-1], name
    assert res.converged[-1] and res.converged.dtype == bool


def test_friction_defaults_to_coulomb_unless_config_names_another(record):
    t, theta, T = record
    n = 500
    assert drem.mechanical.columns == drem.mechanical.Estimator(friction="coulomb").columns
    default = drem.mechanical.estimate(t[:n], theta[:n], T[:n])
    assert default.options["friction"] == "coulomb" and default.columns == drem.mechanical.columns
    viscous = drem.mechanical.estimate(t[:n], theta[:n], T[:n], config={"friction": "viscous"})
    assert viscous.columns == ("t", "j", "f", "tau_L", "w", "converged", "refined", "j_sd", "f_sd",
                               "tau_L_sd", "noise_sd", "fit")
    over = drem.mechanical.estimate(t[:n], theta[:n], T[:n], "asymmetric",
                                    config={"friction": "viscous"})
    assert over.columns[:6] == ("t", "j", "f_pos", "f_neg", "f_c", "tau_L")


def test_run_in_chunks_continues_the_state(record):
    t, theta, T = record
    whole = drem.mechanical.estimate(t, theta, T)
    est = drem.mechanical.Estimator()
    a = est.run(t[:4000], theta[:4000], T[:4000])
    b = est.run(t[4000:], theta[4000:], T[4000:])
    for name in whole.columns:
        np.testing.assert_array_equal(np.concatenate([a[name], b[name]]), whole[name])
    est.reset()
    np.testing.assert_array_equal(est.run(t, theta, T).j, whole.j)


@pytest.mark.parametrize("friction", ["viscous", "coulomb", "asymmetric"])
def test_columns_are_the_commands_header(tmp_path, drem_exe, friction):
    t = np.arange(20) / 1000.0
    write_csv(tmp_path / "in.csv", {"t": t, "theta": np.sin(t), "torque": np.cos(t)})
    run_cli(drem_exe, "estimate", "mechanical", "--input", tmp_path / "in.csv", "--output",
            tmp_path / "out.csv", "--set", f'friction="{friction}"')
    header = (tmp_path / "out.csv").read_text().splitlines()[0].split(",")
    assert list(drem.mechanical.Estimator(friction=friction).columns) == header
    if friction == "viscous":
        assert list(drem._drem.mechanical.columns) == header  # the command's default


@pytest.mark.parametrize("kwargs, match", [
    ({"gama": 1.0}, "unknown keyword argument 'gama' for mechanical"),
    ({"columns_theta": "x"}, "unknown keyword argument 'columns_theta'"),
    ({"stage2_gamma": 1.0}, "unknown keyword argument 'stage2_gamma'"),
    ({"friction": "dry"}, 'friction: expected "viscous", "coulomb" or "asymmetric", got "dry"'),
    ({"rho": 2.0}, "rho: must lie in"),
    ({"start": "later"}, 'start: expected a number'),
    ({"theta_hold": "none"}, "theta_hold: expected"),
    ({"preset": "fast"}, "preset: expected"),
])
def test_bad_option_is_a_value_error_naming_the_key(kwargs, match):
    t = np.arange(10) / 1000.0
    with pytest.raises(ValueError, match=match):
        drem.mechanical.estimate(t, np.sin(t), np.cos(t), **kwargs)


def test_unknown_config_key_is_named_but_the_input_columns_are_ignored():
    t = np.arange(10) / 1000.0
    with pytest.raises(ValueError, match="unknown mechanical config key 'colums.theta'"):
        drem.mechanical.estimate(t, np.sin(t), np.cos(t), config={"colums.theta": "x"})
    res = drem.mechanical.estimate(t, np.sin(t), np.cos(t),
                                   config={"columns": {"theta": "x", "torque": "y"}})
    assert res.samples == 10


def test_rejected_sample_names_the_row_and_leaves_the_state():
    t = np.arange(50) / 1000.0
    theta, T = np.sin(5 * t), np.cos(7 * t)
    bad = T.copy()
    bad[20] = np.nan
    with pytest.raises(ValueError, match=r"row 20: rejected: a value is not finite \(t = 0.02\)"):
        drem.mechanical.estimate(t, theta, bad)
    back = t.copy()
    back[30] = back[29]
    with pytest.raises(ValueError, match=r"row 30: .*\(t = 0.029\)"):
        drem.mechanical.estimate(back, theta, T, friction="viscous", every=7)
    with pytest.raises(ValueError, match=r"torque: must have shape \(50,\)"):
        drem.mechanical.estimate(t, theta, T[:49])
    whole = drem.mechanical.estimate(t, theta, T)
    est = drem.mechanical.Estimator()
    for k in range(30):
        est.update(t[k], theta[k], T[k])
    with pytest.raises(ValueError, match="t does not increase"):
        est.update(t[28], theta[30], T[30])  # t not increasing: refused, the state kept
    with pytest.raises(ValueError, match="not finite"):
        est.update(t[30], np.inf, T[30])
    for k in range(30, 50):
        e = est.update(t[k], theta[k], T[k])
    np.testing.assert_array_equal(np.array(tuple(e), dtype=float),
                                  [whole[c][-1] for c in whole.columns])
