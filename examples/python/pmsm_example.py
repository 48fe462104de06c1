"""R, L, lambda_m (and j, f, tau_L) of a surface PMSM with drem.pmsm (docs/python.md).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/pmsm_example.py
"""

import numpy as np

import drem

# Electrical data of a 4-pole-pair motor along a given angle: u = R i + L di/dt + back-EMF.
NP, R, L, LAM = 4, 2.0, 0.01, 0.1
rate = 20000.0
t = np.arange(10000) / rate
theta = 15 * t - 5 / 3 * np.cos(3 * t) + 5 / 3           # mechanical angle [rad]
w_e = NP * (15 + 5 * np.sin(3 * t))                      # electrical speed [rad/s]
c, s = np.cos(NP * theta), np.sin(NP * theta)
i_d, i_q = 0.5 * np.sin(50 * t), 1.0                     # injection on d, constant q current
i = np.vstack([i_d * c - i_q * s, i_d * s + i_q * c])    # rows alpha, beta
u = R * i + L * np.gradient(i, t, axis=1) + w_e * LAM * np.vstack([-s, c])

res = drem.pmsm.estimate(t, theta, i, u, pole_pairs=NP)
k = int(np.argmax(res.stage1_converged)) if res.stage1_converged.any() else None
print("stage 1 converged at t = %.4f s" % res.t[k] if k is not None else "stage 1 not converged")
print(f"R = {res.R[-1]:.3f} Ohm   L = {res.L[-1]:.5f} H   lambda_m = {res.lambda_m[-1]:.4f} Wb "
      f"(true {R}, {L}, {LAM})")
