#!/usr/bin/env python3
"""Reference LQR designs for `rotordrive lqr` (tests/lqr_cli.rs).

Usage (numpy, scipy, python-control with slycot):
    /work/main/bench/.venv/bin/pip install control slycot
    /work/main/bench/.venv/bin/python tests/reference/lqr_refs.py

For every case writes
    tests/reference/lqr/<case>.toml   the system file exactly as `rotordrive lqr` reads it
                                      (inputs printed with repr(): the doubles the solvers used)
    tests/reference/lqr/<case>.json   the answers of three independent solvers:
        "scipy":  scipy.linalg.solve_continuous_are (Schur vectors of the Hamiltonian pencil)
        "slycot": python-control control.lqr(method="slycot") (SLICOT SB02MD, Schur method)
        "newton": the better of the two after two Newton-Kleinman steps with scipy's
                  Bartels-Stewart Lyapunov solver (defect correction)
    each with k, s, poles (numpy eig of A - B K) and the relative residual
        ||A'S + SA - S G S + Q||_F / (||A'S||_F + ||SA||_F + ||SGS||_F + ||Q||_F), G = B R^-1 B'
    evaluated in numpy longdouble (80-bit) so that it measures the solution, not the check.
The Rust test compares against the reference with the smallest residual ("best").

Cases: random stabilizable systems (stable and unstable, m = 1..4, singular Q, dense R),
the same systems under a diagonal state scaling over 10^+-4 (badly scaled: the solution S
changes as D S D, the gain as K D, the poles not at all), stiff drive-train chains (inertias
and stiffnesses over 5-8 decades), lightly damped oscillators with cross-coupled inputs,
R spanning 1e-6..1e6, and a double integrator (marginal modes).
"""

import json
import os

import control
import numpy as np
import scipy
import scipy.linalg as sla
import slycot

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "lqr")


def rnd(x, digits=4):
    """Round to `digits` significant digits so the TOML text is short and exact."""
    x = np.asarray(x, dtype=float)
    return np.vectorize(lambda v: float(f"{v:.{digits - 1}e}"))(x) if x.size else x


def sym(m):
    return np.triu(m) + np.triu(m, 1).T


def residual_ld(a, b, q, r, s):
    ld = np.longdouble
    a, b, q, s = (np.asarray(m, dtype=ld) for m in (a, b, q, s))
    rinv = np.linalg.inv(np.asarray(r, dtype=np.float64)).astype(ld)
    rl = np.asarray(r, dtype=ld)
    eye = np.eye(rl.shape[0], dtype=ld)
    for _ in range(2):  # Newton steps on the inverse to extended precision
        rinv = rinv @ (2 * eye - rl @ rinv)
    g = b @ rinv @ b.T
    ats, sa, sgs = a.T @ s, s @ a, s @ g @ s
    res = ats + sa - sgs + q

    def fro(m):
        return np.sqrt(np.sum(m * m))

    return float(fro(res) / (fro(ats) + fro(sa) + fro(sgs) + fro(q)))


def answer(a, b, q, r, s):
    s = (s + s.T) / 2
    k = sla.solve(r, b.T @ s)
    poles = sorted(np.linalg.eigvals(a - b @ k), key=lambda z: (z.real, z.imag))
    return {
        "k": k.tolist(),
        "s": s.tolist(),
        "poles": [{"re": float(z.real), "im": float(z.imag)} for z in poles],
        "residual": residual_ld(a, b, q, r, s),
    }


def newton(a, b, q, r, s, steps=2):
    g = b @ sla.solve(r, b.T)
    for _ in range(steps):
        res = a.T @ s + s @ a - s @ g @ s + q
        d = sla.solve_continuous_lyapunov((a - g @ s).T, -res)
        s = (s + d + (s + d).T) / 2
    return s


def toml_matrix(name, m):
    rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in m)
    return f"{name} = [{rows}]\n"


def write_case(name, comment, a, b, q, r, extra=None):
    a, b, q, r = (np.asarray(m, dtype=float) for m in (a, b, q, r))
    q, r = sym(q), sym(r)
    refs = {}
    s_scipy = sla.solve_continuous_are(a, b, q, r)
    refs["scipy"] = answer(a, b, q, r, s_scipy)
    _, s_sly, _ = control.lqr(a, b, q, r, method="slycot")
    s_sly = np.asarray(s_sly)
    refs["slycot"] = answer(a, b, q, r, s_sly)
    start = s_scipy if refs["scipy"]["residual"] <= refs["slycot"]["residual"] else s_sly
    refs["newton"] = answer(a, b, q, r, newton(a, b, q, r, start))
    best = min(refs, key=lambda k: refs[k]["residual"])
    assert all(p["re"] < 0 for p in refs[best]["poles"]), name
    for ans in refs.values():
        ans["stabilizing"] = all(p["re"] < 0 for p in ans["poles"])
    doc = {
        "case": name,
        "comment": comment,
        "generated_by": f"tests/reference/lqr_refs.py, scipy {scipy.__version__}, "
        f"control {control.__version__}, slycot {slycot.__version__}, numpy {np.__version__}",
        "best": best,
        "cond_a": float(min(np.linalg.cond(a), 1e300)),
        "norm_s": float(np.linalg.norm(refs[best]["s"])),
        "solvers_agree_s": float(
            np.linalg.norm(np.array(refs["scipy"]["s"]) - np.array(refs["slycot"]["s"]))
            / np.linalg.norm(refs[best]["s"])
        ),
        **refs,
        **(extra or {}),
    }
    with open(os.path.join(OUT, f"{name}.toml"), "w") as fh:
        fh.write("".join(f"# {line}\n" for line in comment.splitlines()))
        fh.write(f'name = "{name}"\n')
        for nm, m in (("a", a), ("b", b), ("q", q), ("r", r)):
            fh.write(toml_matrix(nm, m))
    with open(os.path.join(OUT, f"{name}.json"), "w") as fh:
        json.dump(doc, fh)
    print(f"{name:28s} n={a.shape[0]:3d} m={b.shape[1]} best={best:6s} "
          + " ".join(f"{k}:{v['residual']:.1e}" for k, v in refs.items())
          + f"  scipy-vs-slycot {doc['solvers_agree_s']:.1e} cond(A) {doc['cond_a']:.1e}")


def random_system(rng, n, m, shift):
    a = rnd(rng.standard_normal((n, n)) / np.sqrt(n) + shift * np.eye(n))
    b = rnd(rng.standard_normal((n, m)))
    qd = rnd(rng.uniform(0.1, 10.0, n))
    if n > 3:
        qd[rng.choice(n, n // 3, replace=False)] = 0.0
    x = rng.standard_normal((m, m))
    r = rnd(x @ x.T + m * np.eye(m))
    return a, b, np.diag(qd), sym(r)


def scaled(a, b, q, d):
    """State x = D x': A' = D^-1 A D, B' = D^-1 B, Q' = D Q D. D holds powers of two, so the
    products are exact and the scaled problem is exactly equivalent: S' = D S D, K' = K D and the
    same closed-loop poles as the unscaled twin."""
    di = 1.0 / d
    return di[:, None] * a * d[None, :], di[:, None] * b, d[:, None] * q * d[None, :]


def chain(rng, n, jlog, klog, beta, inputs):
    """n inertias, shaft i between i and i+1, last to ground; x = [twists, speeds]."""
    inertia = rnd(10.0 ** rng.uniform(*jlog, n))
    stiff = rnd(10.0 ** rng.uniform(*klog, n))
    damp = rnd(beta * stiff)
    a = np.zeros((2 * n, 2 * n))
    for i in range(n):
        a[i, n + i] = 1.0
        if i + 1 < n:
            a[i, n + i + 1] = -1.0
    for j in range(n):
        for i, sgn in ((j, -1.0), (j - 1, 1.0)):
            if i < 0:
                continue
            a[n + j, i] += sgn * stiff[i] / inertia[j]
            a[n + j, n + i] += sgn * damp[i] / inertia[j]
            if i + 1 < n:
                a[n + j, n + i + 1] -= sgn * damp[i] / inertia[j]
    a = rnd(a, 5)
    b = np.zeros((2 * n, len(inputs)))
    for c, j in enumerate(inputs):
        b[n + j, c] = rnd(1.0 / inertia[j], 5)
    q = np.diag(np.concatenate([stiff, inertia]))
    return a, b, q


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = np.random.default_rng(20261212)
    # random, well scaled, stable and unstable
    for idx, (n, m, shift) in enumerate(((3, 1, 0.3), (5, 2, -0.2), (8, 1, 0.1), (12, 3, -0.1),
                                         (20, 2, -0.4), (30, 4, -0.5))):
        a, b, q, r = random_system(rng, n, m, shift)
        write_case(f"random_{idx}_n{n}_m{m}", f"random system n = {n}, m = {m}, A ~ N(0,1)/sqrt(n) + {shift} I", a, b, q, r)
        if n <= 20:
            d = 2.0 ** np.round(rng.uniform(-13, 13, n))  # 10^+-4, exact powers of two
            a2, b2, q2 = scaled(a, b, q, d)
            write_case(f"badly_scaled_{idx}_n{n}_m{m}",
                       f"random_{idx} under the state scaling x = D x', D = 2^k, |k| <= 13 (1e-4 .. 1e4)",
                       a2, b2, q2, r, extra={"twin": f"random_{idx}_n{n}_m{m}", "d": d.tolist()})
    # stiff, badly scaled drive-train chains
    for idx, (n, jlog, klog, beta, inputs) in enumerate((
            (4, (-2, 2), (3, 7), 1e-4, [0]),
            (10, (-2, 3), (3, 8), 1e-5, [0, 5]),
            (20, (-3, 3), (2, 8), 1e-5, [0, 10]),
            (30, (-2, 3), (3, 8), 1e-5, [0, 15]))):
        a, b, q = chain(rng, n, jlog, klog, beta, inputs)
        r = np.diag(rnd(10.0 ** rng.uniform(-4, -1, len(inputs))))
        write_case(f"stiff_chain_{idx}_n{2 * n}",
                   f"drive-train chain of {n} inertias 10^{jlog} kg m^2, shafts 10^{klog} N m/rad, damping {beta} s * k,\n"
                   f"energy weighting Q = diag(k, J), torque inputs on inertias {inputs}", a, b, q, r)
    # lightly damped oscillators, wide R
    n_osc = 6
    w = rnd(10.0 ** rng.uniform(0, 3, n_osc))
    zeta = 1e-3
    a = np.zeros((2 * n_osc, 2 * n_osc))
    for i in range(n_osc):
        a[2 * i, 2 * i + 1] = 1.0
        a[2 * i + 1, 2 * i] = -w[i] ** 2
        a[2 * i + 1, 2 * i + 1] = -2 * zeta * w[i]
    a = rnd(a, 5)
    b = np.zeros((2 * n_osc, 2))
    b[1::2, 0] = rnd(rng.standard_normal(n_osc))
    b[1::2, 1] = rnd(rng.standard_normal(n_osc))
    q = np.diag(np.ravel([[wi ** 2, 1.0] for wi in w]))
    write_case("light_oscillators_n12", "six oscillators 1..1000 rad/s, damping ratio 1e-3, two shared inputs,\nR = diag(1e-6, 1e6)",
               a, b, rnd(q), np.diag([1e-6, 1e6]))
    # double integrator (two poles at 0): the Hamiltonian is well posed, Q observes both
    write_case("double_integrator", "x'' = u, Q = diag(1, 0), R = 1: S = [[sqrt2, 1], [1, sqrt2]]",
               [[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0], [0.0, 0.0]], [[1.0]])
    # the contract example
    write_case("issue_example", "the example of issue 6",
               [[0.0, 1.0], [-2.0, -0.1]], [[0.0], [1.0]], [[1.0, 0.0], [0.0, 1.0]], [[0.01]])


if __name__ == "__main__":
    main()
