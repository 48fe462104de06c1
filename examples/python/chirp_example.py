"""A, omega0 and phi of y = A sin(omega0 t^n + phi) with drem.chirp (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/chirp_example.py
"""

import numpy as np

import drem

# The paper's example ([Korotina2020]): n = 3, A = 1.5, omega0 = 2.1, from t0 = 1 s, here at 1 kHz
# without noise (on noise see docs/chirp.md).
n, A, omega0, phi = 3.0, 1.5, 2.1, 0.0
t = 1.0 + np.arange(7001) / 1000.0
y = A * np.sin(omega0 * t**n + phi)

# Batch: the whole record in C++ (the defaults: only n is needed; preset="paper" for the paper's
# settings a = 0.5, gamma = 3.5).
res = drem.chirp.estimate(t, y, n=n)
k = int(np.argmax(res.settled)) if res.settled.any() else None
print(f"{res.samples} samples; settled at t = {res.t[k]:.3f} s" if k is not None else "not settled")
print(f"A = {res.A[-1]:.4f}   omega0 = {res.omega0[-1]:.4f}   phi = {res.phi[-1]:.4f} "
      f"(true {A}, {omega0}, {phi})")

# Streaming: one sample at a time, the same numbers.
est = drem.chirp.Estimator(n=n)
for tk, yk in zip(t, y):
    e = est.update(tk, yk)
assert e.A == res.A[-1] and e.omega0 == res.omega0[-1]
print(f"streaming, last sample: A = {e.A:.4f}, omega0 = {e.omega0:.4f}, settled = {e.settled}")
