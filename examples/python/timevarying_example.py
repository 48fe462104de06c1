"""a(t), b(t) of Nomoto ship steering y' = a(t) y|y| + b(t) u with drem.timevarying (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/timevarying_example.py [out.png]

The paper's example ([Dang2021]; scenarios/nomoto.toml): a = -0.5 t, b = -0.2 t, u = 15, y(0) = 0,
sampled at 1 kHz for 10 s, the paper's settings. With a file name it also saves the estimates'
figure (drem.plot).
"""

import sys

import numpy as np

import drem

# The plant, by RK4 at 10 kHz (u constant), sampled at 1 kHz.
rate, sub, t_end, U = 1000.0, 10, 10.0, 15.0
h = 1.0 / (rate * sub)


def f(t, y):
    return -0.5 * t * y * abs(y) - 0.2 * t * U


y, ys = 0.0, [0.0]
for k in range(int(t_end * rate * sub)):
    tk = k * h
    k1 = f(tk, y)
    k2 = f(tk + h / 2, y + h / 2 * k1)
    k3 = f(tk + h / 2, y + h / 2 * k2)
    k4 = f(tk + h, y + h * k3)
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    if (k + 1) % sub == 0:
        ys.append(y)
t = np.arange(len(ys)) / rate
y = np.array(ys)
u = np.full_like(t, U)

# The config drem estimate timevarying reads (a dict here; a TOML file path works the same).
config = {
    "model": {"output": "y"},
    "parameter": [{"name": "a", "regressor": "y*abs(y)", "degree": 1},
                  {"name": "b", "regressor": "u", "degree": 1}],
    "estimator": {"preset": "paper"},
}
res = drem.timevarying.estimate(t, {"y": y, "u": u}, config)   # one C++ loop, GIL released
late = res.t >= 3.0
err_a = np.max(np.abs(res.a[late] + 0.5 * res.t[late]))
err_b = np.max(np.abs(res.b[late] + 0.2 * res.t[late]))
print(f"{res.samples} samples; w = {res.w[-1]:.6f} at t = {res.t[-1]:.0f} s")
print(f"a' = {res.a_d1[-1]:.4f}, b' = {res.b_d1[-1]:.4f} (true -0.5, -0.2)")
print(f"max error over t in [3, 10]: a {err_a:.2e}, b {err_b:.2e}")

# Streaming: one sample at a time, the same numbers.
est = drem.timevarying.Estimator(config)
for tk, yk, uk in zip(t, y, u):
    e = est.update(tk, y=yk, u=uk)
assert e.a == res.a[-1] and e.b_d1 == res.b_d1[-1]
print(f"streaming, last sample: a = {e.a:.4f}, b = {e.b:.4f}, converged = {e.converged}")

if len(sys.argv) > 1:
    import matplotlib

    matplotlib.use("Agg")
    fig = drem.plot.estimates(res, truth={"a": -0.5 * res.t, "b": -0.2 * res.t})
    fig.savefig(sys.argv[1], dpi=100)
    print(f"figure: {sys.argv[1]}")
