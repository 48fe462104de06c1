#!/usr/bin/python3
"""Regenerates the tables and figures of docs/real-data.md from the measured data.

    /usr/bin/python3 scripts/real_data.py --drem build/release/drem [--data ../shared/data/real]

drem does every estimate (drem estimate mechanical / timevarying, as a user would run it); this
script only runs it, simulates the identified ship model in free run, computes the fits and the
least-squares baseline, and writes the tables between the <!-- BEGIN name --> and <!-- END name -->
markers of docs/real-data.md and the figures docs/real-data/*.png. scripts/real-data wraps it.
"""
import argparse
import io
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# HSM150 (hsm150/README in the data): catalogue values and the four runs.
J_CAT, B_CAT = 1.2e-4, 7.03e-5
HSM_RUNS = ["idf_pos_0.06_1", "idf_pos_0.065_1", "idf_neg_0.04_1", "idf_neg_0.045_1"]
HSM_COLUMNS = "t,theta_ref,theta,omega,torque_in,torque_meas,current"
KV_RUNS = ["zigzag_10_10_p", "zigzag_10_10_s", "zigzag_20_10_p", "zigzag_20_10_s"]
KV_CONFIGS = {0: "examples/real-data/kvlcc2_constant.toml",
              1: "examples/real-data/kvlcc2_linear.toml"}


def run_drem(drem, args):
    out = subprocess.run([drem] + args, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit("drem %s failed (%d): %s" % (" ".join(args), out.returncode, out.stderr))
    return np.genfromtxt(io.StringIO(out.stdout), delimiter=",", names=True)


def load_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True)


# ---------------------------------------------------------------------------------------------
# HSM150


def mechanical(drem, data, run, sets=(), every=1):
    args = ["estimate", "mechanical", "--input", os.path.join(data, "hsm150", run + ".csv"),
            "--set", "columns.torque=torque_meas", "--every", str(every)]
    for s in sets:
        args += ["--set", s]
    return run_drem(drem, args)


def errors(e):
    return e["j"] / J_CAT - 1.0, e["f"] / B_CAT - 1.0


def settle_time(e, tol_j=0.15, tol_f=0.10):
    """First time after which j stays within tol_j and f within tol_f of the catalogue."""
    ej, ef = errors(e)
    bad = np.nonzero(~((np.abs(ej) <= tol_j) & (np.abs(ef) <= tol_f)))[0]
    if len(bad) == 0:
        return e["t"][0]
    if bad[-1] + 1 >= len(e):
        return np.inf
    return e["t"][bad[-1] + 1]


def hsm150(drem, data, figdir):
    tables = {}
    est = {run: mechanical(drem, data, run) for run in HSM_RUNS}
    rows = ["| run | j [kg m^2] | j error | j_sd | f [N m s] | f error | f_sd | tau_L [N m] | "
            "noise_sd [N m] | fit | within 15 % / 10 % from |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    for run in HSM_RUNS:
        e = est[run]
        ej, ef = errors(e)
        rows.append("| %s | %.3e | %+.1f %% | %.1f %% | %.3e | %+.1f %% | %.1f %% | %+.4f | %.1e | "
                    "%.2f | %.2f s |" % (
                        run, e["j"][-1], 100 * ej[-1], 100 * e["j_sd"][-1] / e["j"][-1],
                        e["f"][-1], 100 * ef[-1], 100 * e["f_sd"][-1] / e["f"][-1],
                        e["tau_L"][-1], e["noise_sd"][-1], e["fit"][-1], settle_time(e)))
    js = np.array([est[r]["j"][-1] for r in HSM_RUNS])
    fs = np.array([est[r]["f"][-1] for r in HSM_RUNS])
    rows.append("| spread | %.3e .. %.3e (sd %.1f %%) | | | %.3e .. %.3e (sd %.1f %%) | | | | | | |" % (
        js.min(), js.max(), 100 * js.std(ddof=1) / J_CAT, fs.min(), fs.max(),
        100 * fs.std(ddof=1) / B_CAT))
    tables["hsm150-defaults"] = "\n".join(rows)

    # How the filters and the gains trade noise against speed.
    variants = [
        ("betas 10, 20, 40", ["betas=[10,20,40]"]),
        ("betas 20, 40, 80 (default)", []),
        ("betas 50, 75, 100 (PMSM stage 2)", ["betas=[50,75,100]"]),
        ("betas 100, 150, 200", ["betas=[100,150,200]"]),
        ("gamma 5", ["gamma=5"]),
        ("gamma 5000", ["gamma=5000"]),
        ("forgetting 0.1 /s", ["forgetting=0.1"]),
        ("forgetting 1 /s", ["forgetting=1"]),
        ("instantaneous (normal_equations)", ["extension=\"normal_equations\""]),
    ]
    rows = ["| settings | start [s] | max \\|j error\\| | max \\|f error\\| | within 15 % / 10 % "
            "from [s] (mean of 4) | sd of j, f over 15..20 s |", "|---|---|---|---|---|---|"]
    for name, sets in variants:
        es = [mechanical(drem, data, run, sets, every=10) for run in HSM_RUNS]
        ejs = [errors(e)[0][-1] for e in es]
        efs = [errors(e)[1][-1] for e in es]
        settles = np.array([settle_time(e) for e in es])
        late = [e["t"] >= 15.0 for e in es]
        sdj = np.mean([np.std(e["j"][m]) / J_CAT for e, m in zip(es, late)])
        sdf = np.mean([np.std(e["f"][m]) / B_CAT for e, m in zip(es, late)])
        betas = re.search(r"betas=\[(\d+)", " ".join(sets))
        start = 15.0 / (float(betas.group(1)) if betas else 20.0)
        n_inf = int(np.sum(~np.isfinite(settles)))
        settle = "%.2f" % settles[np.isfinite(settles)].mean() if n_inf < 4 else "never"
        if 0 < n_inf < 4:
            settle += " (%d of 4 never)" % n_inf
        rows.append("| %s | %.2f | %.1f %% | %.1f %% | %s | %.1f %%, %.1f %% |" % (
            name, start, 100 * max(map(abs, ejs)), 100 * max(map(abs, efs)), settle,
            100 * sdj, 100 * sdf))
    tables["hsm150-tradeoff"] = "\n".join(rows)

    # The encoder: the smallest angle step in the data, and the velocity it quantises to.
    d = load_csv(os.path.join(data, "hsm150", HSM_RUNS[0] + ".csv"))
    steps = np.abs(np.diff(d["theta"]))
    q = steps[steps > 1e-9].min()
    h = np.median(np.diff(d["t"]))
    tables["hsm150-encoder"] = (
        "Smallest angle step in %s: %.3e rad (2 pi / %.0f); at h = %.0f ms that is a velocity "
        "step of %.2f rad/s." % (HSM_RUNS[0], q, 2 * np.pi / q, 1e3 * h, q / h))

    # .mat against the CSV of the same run.
    mat = run_drem(drem, ["estimate", "mechanical", "--input",
                          os.path.join(data, "hsm150", "idf_pos_0.06_1.mat"), "--mat-variable",
                          "data", "--mat-columns", HSM_COLUMNS, "--set",
                          "columns.torque=torque_meas"])
    csv = est["idf_pos_0.06_1"]
    rel = [abs(mat[k][-1] / csv[k][-1] - 1) for k in ("j", "f", "tau_L")]
    tables["hsm150-mat"] = (
        "End of idf_pos_0.06_1, .mat against .csv: relative differences %.1e (j), %.1e (f), "
        "%.1e (tau_L): the CSV holds 9 to 10 significant digits, the .mat the full doubles." %
        tuple(rel))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for run in HSM_RUNS:
        e = est[run]
        ax[0].plot(e["t"], e["j"], label=run, lw=1)
        ax[1].plot(e["t"], e["f"], label=run, lw=1)
    for a, cat, tol, name in ((ax[0], J_CAT, 0.15, "j [kg m^2]"), (ax[1], B_CAT, 0.10,
                                                                 "f [N m s]")):
        a.axhline(cat, color="k", lw=1.5, label="catalogue")
        a.axhspan(cat * (1 - tol), cat * (1 + tol), color="0.85", label="+-%d %%" % (100 * tol))
        a.set_ylim(0, 2.5 * cat)
        a.set_ylabel(name)
        a.grid(True, lw=0.3)
    ax[0].legend(fontsize=7, ncol=3)
    ax[1].set_xlabel("t [s]")
    ax[0].set_title("HSM150, drem estimate mechanical (defaults), measured torque")
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "hsm150_j_f.png"), dpi=110)
    plt.close(fig)
    return tables


# ---------------------------------------------------------------------------------------------
# KVLCC2


def simulate(t, delta, r0, par):
    """Free run of r' = a1 r + a2 r|r| + b delta, par(t) = (a1, a2, b); RK4, 4 steps per sample,
    delta linear between samples (first-order hold)."""
    r = np.empty_like(t)
    r[0] = x = r0
    n = 4

    def f(tt, x):
        a1, a2, b = par(tt)
        return a1 * x + a2 * x * abs(x) + b * np.interp(tt, t, delta)

    for k in range(len(t) - 1):
        h = (t[k + 1] - t[k]) / n
        tt = t[k]
        for _ in range(n):
            k1 = f(tt, x)
            k2 = f(tt + h / 2, x + h / 2 * k1)
            k3 = f(tt + h / 2, x + h / 2 * k2)
            k4 = f(tt + h, x + h * k3)
            x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            tt += h
        if not np.isfinite(x) or abs(x) > 1e3:
            r[k + 1:] = np.nan
            break
        r[k + 1] = x
    return r


def fit(r, r_sim):
    """The data README's fit: 100 (1 - |r_sim - r| / |r - mean r|); -inf if the run diverges."""
    if not np.all(np.isfinite(r_sim)):
        return -np.inf
    return 100 * (1 - np.linalg.norm(r_sim - r) / np.linalg.norm(r - r.mean()))


def least_squares(d, smooth=0.5):
    """Constant-parameter least squares on smoothed signals: r, delta smoothed by a zero-phase
    Gaussian kernel (sd `smooth` seconds), r' by central differences."""
    t = d["t"]
    h = t[1] - t[0]
    s = smooth / h
    k = np.arange(-int(4 * s), int(4 * s) + 1)
    g = np.exp(-0.5 * (k / s) ** 2)
    g /= g.sum()

    def sm(x):
        return np.convolve(np.pad(x, len(k) // 2, mode="edge"), g, "valid")

    r, dl = sm(d["r"]), sm(d["delta"])
    A = np.c_[r, r * np.abs(r), dl]
    return np.linalg.lstsq(A, np.gradient(r, h), rcond=None)[0]


def kv_estimate(drem, data, run, degree):
    return run_drem(drem, ["estimate", "timevarying", "--config",
                           os.path.join(ROOT, KV_CONFIGS[degree]), "--input",
                           os.path.join(data, "kvlcc2_hsva", run + ".csv")])


def kv_model(e, degree):
    """The identified parameters as functions of time on a validation run: constants, or for
    degree 1 the line a(T) + a'(T) (t - T) of the final estimate, held at its end value a(T) past
    the training run's end T (no extrapolation)."""
    end = np.array([e["a1"][-1], e["a2"][-1], e["b"][-1]])
    if degree == 0:
        return lambda tt: end
    slope = np.array([e["a1_d1"][-1], e["a2_d1"][-1], e["b_d1"][-1]])
    T = e["t"][-1]
    return lambda tt: end + slope * (min(tt, T) - T)


def fit_table(models, data_runs):
    rows = ["| trained on \\ validated on | " + " | ".join(KV_RUNS) + " |",
            "|---|" + "---|" * len(KV_RUNS)]
    fits = {}
    for tr in KV_RUNS:
        cells = []
        for va in KV_RUNS:
            d = data_runs[va]
            f = fit(d["r"], simulate(d["t"], d["delta"], d["r"][0], models[tr]))
            fits[(tr, va)] = f
            cells.append(("**%.1f**" if tr == va else "%.1f") % f if np.isfinite(f) else
                         "diverges")
        rows.append("| %s | %s |" % (tr, " | ".join(cells)))
    return "\n".join(rows), fits


def kvlcc2(drem, data, figdir):
    tables = {}
    runs = {r: load_csv(os.path.join(data, "kvlcc2_hsva", r + ".csv")) for r in KV_RUNS}
    ls = {r: least_squares(runs[r]) for r in KV_RUNS}
    tables["kvlcc2-ls"], fits_ls = fit_table({r: (lambda p: lambda tt: p)(ls[r]) for r in KV_RUNS},
                                             runs)
    est = {deg: {r: kv_estimate(drem, data, r, deg) for r in KV_RUNS} for deg in (0, 1)}
    tables["kvlcc2-constant"], fits0 = fit_table(
        {r: kv_model(est[0][r], 0) for r in KV_RUNS}, runs)
    tables["kvlcc2-linear"], fits1 = fit_table({r: kv_model(est[1][r], 1) for r in KV_RUNS}, runs)

    rows = ["| run | LS a1, a2, b | drem constant a1, a2, b | drem degree 1 a1(T), a2(T), b(T) |",
            "|---|---|---|---|"]
    for r in KV_RUNS:
        e0, e1 = est[0][r], est[1][r]
        rows.append("| %s | %.4f, %.3f, %.4f | %.4f, %.3f, %.4f | %.4f, %.3f, %.4f |" % (
            r, *ls[r], e0["a1"][-1], e0["a2"][-1], e0["b"][-1], e1["a1"][-1], e1["a2"][-1],
            e1["b"][-1]))
    tables["kvlcc2-parameters"] = "\n".join(rows)

    diag = lambda fits: [fits[(r, r)] for r in KV_RUNS]
    tables["kvlcc2-summary"] = "\n".join([
        "| fit on the training run | " + " | ".join(KV_RUNS) + " |",
        "|---|" + "---|" * len(KV_RUNS),
        "| least squares (this page) | " + " | ".join("%.1f" % f for f in diag(fits_ls)) + " |",
        "| drem, constant | " + " | ".join("%.1f" % f for f in diag(fits0)) + " |",
        "| drem, degree 1 | " + " | ".join("%.1f" % f for f in diag(fits1)) + " |"])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(4, 1, figsize=(9, 10))
    for ax, r in zip(axes, KV_RUNS):
        d = runs[r]
        ax.plot(d["t"], d["r"], "k", lw=1.2, label="measured r")
        for deg, style in ((0, "C0--"), (1, "C3-")):
            rs = simulate(d["t"], d["delta"], d["r"][0], kv_model(est[deg][r], deg))
            ax.plot(d["t"], rs, style, lw=1, label="free run, %s (fit %.1f %%)" % (
                "constant" if deg == 0 else "degree 1", fit(d["r"], rs)))
        ax.set_ylabel("r [rad/s]")
        ax.set_title(r + " (trained on itself)", fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(True, lw=0.3)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "kvlcc2_yaw_rate.png"), dpi=100)
    plt.close(fig)

    fig, ax = plt.subplots(1, 1, figsize=(9, 3.5))
    d = runs["zigzag_10_10_s"]
    for tr, style in (("zigzag_10_10_p", "C0-"), ("zigzag_20_10_s", "C2-")):
        rs = simulate(d["t"], d["delta"], d["r"][0], kv_model(est[1][tr], 1))
        ax.plot(d["t"], rs, style, lw=1, label="degree 1 trained on %s (fit %.1f %%)" % (
            tr, fit(d["r"], rs)))
    ax.plot(d["t"], d["r"], "k", lw=1.2, label="measured r, zigzag_10_10_s")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("r [rad/s]")
    ax.legend(fontsize=7)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(figdir, "kvlcc2_validation.png"), dpi=100)
    plt.close(fig)
    return tables


def replace_tables(page, tables):
    text = open(page).read()
    for name, body in tables.items():
        pattern = re.compile(r"(<!-- BEGIN %s -->\n).*?(<!-- END %s -->)" % (name, name), re.S)
        if not pattern.search(text):
            sys.exit("%s: no <!-- BEGIN %s --> ... <!-- END %s --> markers" % (page, name, name))
        text = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)
    open(page, "w").write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--drem", default=os.path.join(ROOT, "build", "release", "drem"))
    ap.add_argument("--data", default=os.path.join(os.path.dirname(ROOT), "shared", "data",
                                                   "real"))
    ap.add_argument("--page", default=os.path.join(ROOT, "docs", "real-data.md"))
    args = ap.parse_args()
    figdir = os.path.join(os.path.dirname(args.page), "real-data")
    os.makedirs(figdir, exist_ok=True)
    tables = {}
    tables.update(hsm150(args.drem, args.data, figdir))
    tables.update(kvlcc2(args.drem, args.data, figdir))
    replace_tables(args.page, tables)
    for name, body in tables.items():
        print("## %s\n%s\n" % (name, body))


if __name__ == "__main__":
    main()
