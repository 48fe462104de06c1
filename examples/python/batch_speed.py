"""Batch speed of drem.chirp.estimate and drem.pmsm.estimate (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/batch_speed.py [N]

Times the batch call alone (arrays made beforehand), N samples (default 1e6), best of 3.
"""

import sys
import time

import numpy as np

import drem

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


t = 1.0 + np.arange(n) / 1e5
y = 1.5 * np.sin(2.1 * t**2.5 + 0.3)
s = best(lambda: drem.chirp.estimate(t, y, n=2.5))
print(f"chirp: {n} samples in {s:.3f} s ({s / n * 1e9:.0f} ns/sample)")

if hasattr(drem, "pmsm"):
    tp = np.arange(n) / 2e4
    theta = 15 * tp
    c, sn = np.cos(4 * theta), np.sin(4 * theta)
    i = np.vstack([-sn, c])
    u = 2.0 * i + 6.0 * np.vstack([-sn, c])
    s = best(lambda: drem.pmsm.estimate(tp, theta, i, u, pole_pairs=4))
    print(f"pmsm:  {n} samples in {s:.3f} s ({s / n * 1e9:.0f} ns/sample); "
          f"10 million would take about {s / n * 1e7:.1f} s")
