#!/usr/bin/env python3
"""Peer for benches/simulate.rs: the same linear system in scipy's solve_ivp.

Builds the first-order system of models/uh60a.toml (lumped shafts, ideal gears) exactly
as src/simulate/system.rs describes it -- generalized velocities v of the ideal-gear
groups and shaft strains s:  M v' = b(t) - B^T (K s + C B v),  s' = B v  -- integrates
models/scenarios/uh60a_4rev.toml with solve_ivp (Radau and DOP853, rtol 1e-8), times
`rotordrive simulate` on the same scenario in the same run, and compares the mast torque.

Usage: /work/main/bench/.venv/bin/python bench/simulate_peer.py [path/to/rotordrive]
"""
import csv
import json
import math
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parent.parent
MODEL = ROOT / "models" / "uh60a.toml"
SCENARIO = ROOT / "models" / "scenarios" / "uh60a_4rev.toml"


def build(model):
    names = [n["name"] for n in model["node"]]
    idx = {n: i for i, n in enumerate(names)}
    inertia = np.array([n.get("inertia", 0.0) for n in model["node"]])
    # Ideal gears: theta_first = ratio theta_second; group coefficient c (first node 1).
    adj = {i: [] for i in range(len(names))}
    for g in model.get("gear", []):
        a, b = idx[g["between"][0]], idx[g["between"][1]]
        adj[a].append((b, 1.0 / g["ratio"]))
        adj[b].append((a, g["ratio"]))
    group, coeff, n_q = [-1] * len(names), [0.0] * len(names), 0
    for start in range(len(names)):
        if group[start] >= 0:
            continue
        group[start], coeff[start], stack = n_q, 1.0, [start]
        while stack:
            i = stack.pop()
            for j, f in adj[i]:
                if group[j] < 0:
                    group[j], coeff[j] = n_q, coeff[i] * f
                    stack.append(j)
        n_q += 1
    mass = np.zeros((n_q, n_q))
    for i, j in enumerate(inertia):
        mass[group[i], group[i]] += j * coeff[i] ** 2
    rows = []
    for s in model["shaft"]:
        a, b = idx[s["between"][0]], idx[s["between"][1]]
        r = np.zeros(n_q)
        r[group[a]] += coeff[a]
        r[group[b]] -= coeff[b]
        rows.append((s["name"], r, s["stiffness"], s.get("damping", 0.0)))
    return names, idx, group, coeff, mass, rows


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "rotordrive")
    model = tomllib.loads(MODEL.read_text())
    scenario = tomllib.loads(SCENARIO.read_text())
    names, idx, group, coeff, mass, rows = build(model)
    n_q, n_r = mass.shape[0], len(rows)
    b_mat = np.array([r[1] for r in rows])
    k_vec = np.array([r[2] for r in rows])
    c_vec = np.array([r[3] for r in rows])
    m_inv = np.linalg.inv(mass)
    const = np.zeros(n_q)
    sine = np.zeros(n_q)
    freq = 0.0
    for t in scenario["torque"]:
        i = idx[t["node"]]
        if "value" in t:
            const[group[i]] += coeff[i] * t["value"]
        else:
            sine[group[i]] += coeff[i] * t["amplitude"]
            freq = t["frequency"]
    # Steady spin: every node at its speed ratio x 27 rad/s (speeds through shafts equal).
    ref = idx[model["reference"]["node"]]
    omega_ref = scenario["initial"]["speed"]
    speed = {ref: omega_ref}
    for _ in names:
        for s in model["shaft"]:
            a, b = idx[s["between"][0]], idx[s["between"][1]]
            if a in speed and b not in speed:
                speed[b] = speed[a]
            if b in speed and a not in speed:
                speed[a] = speed[b]
        for g in model.get("gear", []):
            a, b = idx[g["between"][0]], idx[g["between"][1]]
            if b in speed and a not in speed:
                speed[a] = g["ratio"] * speed[b]
            if a in speed and b not in speed:
                speed[b] = speed[a] / g["ratio"]
    v0 = np.zeros(n_q)
    for i in range(len(names)):
        v0[group[i]] = speed[i] / coeff[i]
    x0 = np.concatenate([v0, np.zeros(n_r)])
    a_mat = np.zeros((n_q + n_r, n_q + n_r))
    a_mat[:n_q, :n_q] = -m_inv @ b_mat.T @ np.diag(c_vec) @ b_mat
    a_mat[:n_q, n_q:] = -m_inv @ b_mat.T @ np.diag(k_vec)
    a_mat[n_q:, :n_q] = b_mat
    f_const, f_sine = m_inv @ const, m_inv @ sine
    w = 2.0 * math.pi * freq

    def rhs(t, x):
        out = a_mat @ x
        out[:n_q] += f_const + f_sine * math.cos(w * t)
        return out

    duration, step = scenario["simulation"]["duration"], scenario["simulation"]["step"]
    t_eval = np.arange(0, int(round(duration / step)) + 1) * step
    results = {"machine": "2-core VM", "states": n_q + n_r, "duration_s": duration, "step_s": step}
    mast = [r[0] for r in rows].index("mast")
    peers = {}
    for method in ["Radau", "DOP853"]:
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0, duration), x0, method=method, t_eval=t_eval, rtol=1e-8,
                        atol=1e-10, jac=a_mat if method == "Radau" else None)
        elapsed = time.perf_counter() - t0
        peers[method] = sol.y[n_q + mast] * k_vec[mast]
        results[f"scipy_{method}_s"] = elapsed
        results[f"scipy_{method}_realtime_factor"] = duration / elapsed
        results[f"scipy_{method}_nfev"] = int(sol.nfev)
    out_csv = ROOT / "target" / "uh60a_4rev.csv"
    t0 = time.perf_counter()
    subprocess.run([binary, "simulate", str(SCENARIO), "--quiet", "-o", str(out_csv)], check=True)
    elapsed = time.perf_counter() - t0
    results["rotordrive_process_s"] = elapsed
    results["rotordrive_process_realtime_factor"] = duration / elapsed
    with open(out_csv) as f:
        mast_rd = np.array([float(r["mast.torque"]) for r in csv.DictReader(f)])
    span = np.ptp(peers["Radau"])
    results["mast_torque_range_Nm"] = float(span)
    results["max_abs_diff_vs_radau_Nm"] = float(np.max(np.abs(mast_rd - peers["Radau"])))
    results["max_abs_diff_radau_vs_dop853_Nm"] = float(np.max(np.abs(peers["DOP853"] - peers["Radau"])))
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
