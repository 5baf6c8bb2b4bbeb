#!/usr/bin/env python3
"""Time LQR designs of python-control (SLICOT SB02MD via slycot) and scipy on the system files
that benches/control.rs times in rotordrive. Writes bench/models/lqr_random_n60.toml if missing.

    bench/.venv/bin/python bench/lqr_peers.py      (numpy, scipy, control, slycot)

Prints one Markdown row per case: minimum over repeated calls (ms), and each solver's relative
CARE residual ||A'S + SA - SGS + Q||_F / (||A'S|| + ||SA|| + ||SGS|| + ||Q||).
"""
import os
import time
import tomllib

import control
import numpy as np
import scipy.linalg as sla

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [
    ("stiff drive-train chain n60 m2", "tests/reference/lqr/stiff_chain_3_n60.toml"),
    ("random n60 m4", "bench/models/lqr_random_n60.toml"),
    ("random n30 m4", "tests/reference/lqr/random_5_n30_m4.toml"),
]


def write_random_n60(path):
    rng = np.random.default_rng(60)
    n, m = 60, 4
    a = rng.standard_normal((n, n)) / np.sqrt(n) - 0.3 * np.eye(n)
    b = rng.standard_normal((n, m))
    q = np.diag(rng.uniform(0.1, 10.0, n))
    x = rng.standard_normal((m, m))
    r = x @ x.T + m * np.eye(m)
    r = (r + r.T) / 2
    with open(path, "w") as fh:
        fh.write("# random 60-state system, numpy default_rng(60), A ~ N(0,1)/sqrt(n) - 0.3 I, written by bench/lqr_peers.py\n")
        for nm, mat in (("a", a), ("b", b), ("q", q), ("r", r)):
            rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in mat)
            fh.write(f"{nm} = [{rows}]\n")


def residual(a, b, q, r, s):
    g = b @ np.linalg.solve(r, b.T)
    ats, sa, sgs = a.T @ s, s @ a, s @ g @ s
    fro = np.linalg.norm
    return fro(ats + sa - sgs + q) / (fro(ats) + fro(sa) + fro(sgs) + fro(q))


def best_time(f, budget=2.0, reps_max=200):
    f()
    times = []
    t_end = time.perf_counter() + budget
    while len(times) < reps_max and (time.perf_counter() < t_end or len(times) < 5):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return 1e3 * min(times), len(times)


def main():
    path = os.path.join(ROOT, "bench/models/lqr_random_n60.toml")
    if not os.path.exists(path):
        write_random_n60(path)
    print("| case | python-control (slycot) ms | residual | scipy `solve_continuous_are` + gain ms | residual |")
    print("|---|---:|---:|---:|---:|")
    for label, rel in CASES:
        with open(os.path.join(ROOT, rel), "rb") as fh:
            d = tomllib.load(fh)
        a, b, q, r = (np.array(d[k], dtype=float) for k in "abqr")
        t_ctl, _ = best_time(lambda: control.lqr(a, b, q, r, method="slycot"))
        _, s_ctl, _ = control.lqr(a, b, q, r, method="slycot")

        def scipy_lqr():
            s = sla.solve_continuous_are(a, b, q, r)
            return s, sla.solve(r, b.T @ s), np.linalg.eigvals(a - b @ sla.solve(r, b.T @ s))

        t_sp, _ = best_time(scipy_lqr)
        s_sp = scipy_lqr()[0]
        print(f"| {label} | {t_ctl:.2f} | {residual(a, b, q, r, np.asarray(s_ctl)):.1e} | {t_sp:.2f} | {residual(a, b, q, r, s_sp):.1e} |")


if __name__ == "__main__":
    main()
