"""Batch speed of drem.chirp, drem.pmsm and drem.timevarying estimate() (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/batch_speed.py \
        [N [REPEAT [EVERY]]]

Times the batch call alone (arrays made beforehand), N samples (default 1e6), best of REPEAT
(default 3), keeping output rows 0, EVERY, 2 EVERY, ... (default 1: every row). Prints the
wall time and, in brackets, the CPU time of this process for the call (the call is one thread:
on a machine loaded by other work, the CPU time is closer to what it takes on an idle one).
"""

import sys
import time

import numpy as np

import drem

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
REPEAT = int(sys.argv[2]) if len(sys.argv) > 2 else 3
EVERY = int(sys.argv[3]) if len(sys.argv) > 3 else 1


class Timing(float):
    """Wall seconds (a float), with .cpu the CPU seconds."""

    def __format__(self, spec):
        return f"{float(self):{spec}} s (CPU {self.cpu:{spec}} s)" if spec.endswith("f") else \
            format(float(self), spec)


def best(f, repeat=REPEAT):
    walls, cpus = [], []
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        f()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    r = Timing(min(walls))
    r.cpu = min(cpus)
    return r


t = 1.0 + np.arange(n) / 1e5
y = 1.5 * np.sin(2.1 * t**2.5 + 0.3)
s = best(lambda: drem.chirp.estimate(t, y, n=2.5, every=EVERY))
print(f"chirp: {n} samples in {s:.3f} ({s / n * 1e9:.0f} ns/sample)")

if hasattr(drem, "pmsm"):
    tp = np.arange(n) / 2e4
    theta = 15 * tp
    c, sn = np.cos(4 * theta), np.sin(4 * theta)
    i = np.vstack([-sn, c])
    u = 2.0 * i + 6.0 * np.vstack([-sn, c])
    s = best(lambda: drem.pmsm.estimate(tp, theta, i, u, pole_pairs=4, every=EVERY))
    print(f"pmsm:  {n} samples in {s:.3f} ({s / n * 1e9:.0f} ns/sample); 10 million would take "
          f"about {s / n * 1e7:.1f} s (CPU {s.cpu / n * 1e7:.1f} s)")
    s = best(lambda: drem.pmsm.estimate(tp, theta, i, u, pole_pairs=4, preset="paper",
                                          every=EVERY))
    print(f"pmsm, preset paper: {n} samples in {s:.3f} ({s / n * 1e9:.0f} ns/sample)")

if hasattr(drem, "timevarying"):  # the paper's Nomoto example's config: 2 parameters, degree 1
    tt = np.arange(n) / 1e3
    yy = -np.tanh(0.5 * tt)
    cfg = {"parameter": [{"name": "a", "regressor": "y*abs(y)", "degree": 1},
                         {"name": "b", "regressor": "u", "degree": 1}],
           "estimator": {"preset": "paper"}}
    sig = {"y": yy, "u": np.full_like(tt, 15.0)}
    s = best(lambda: drem.timevarying.estimate(tt, sig, cfg, every=EVERY))
    print(f"timevarying: {n} samples in {s:.3f} ({s / n * 1e9:.0f} ns/sample)")
