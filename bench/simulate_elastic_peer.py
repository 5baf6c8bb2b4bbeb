#!/usr/bin/env python3
"""Peer for the elastic-blade case of benches/simulate.rs: the same linear system in
scipy's solve_ivp, timed side by side with `rotordrive simulate` in the same run.

The system is exported from Rust (examples/export_linear_system.rs): generalized
coordinates of src/simulate/system.rs with the Ritz-reduced blades,
M v' + D v + K(Omega) x = f0 + f1 cos(2 pi f t), x' = v, where the blades' centrifugal
stiffness follows the hub speed of the state, K(Omega) = K + (Omega^2 - Omega_ref^2) K_cf,
Omega = c_hub v[hub_q]: the system rotordrive integrates (it evaluates Omega at the state
at the start of each step). Radau gets the exact Jacobian of this right-hand side.
Compares the mast torque. Then times rotordrive on one core (taskset -c 0): the peer's
one column and the scenario's 11 columns, alternating, min and median of 30 runs each
(child CPU time, and wall time).

Usage: /work/main/bench/.venv/bin/python bench/simulate_elastic_peer.py [rotordrive] [export.json]
"""
import csv
import json
import math
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.signal import butter, sosfiltfilt

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "models" / "scenarios" / "uh60a_elastic_4rev.toml"


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "target" / "release" / "rotordrive")
    export = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "target" / "uh60a_elastic_4rev.json"
    if not export.exists():
        out = subprocess.run(["cargo", "run", "--release", "--quiet", "--example", "export_linear_system",
                              str(SCENARIO), "mast"], check=True, capture_output=True, cwd=ROOT).stdout
        export.write_bytes(out)
    s = json.loads(export.read_text())
    n = s["n"]
    m, d, k = (np.array(s[x]) for x in ("mass", "damping", "stiffness"))
    m_inv = np.linalg.inv(m)
    kcf = m_inv @ np.array(s["centrifugal"])
    omega_ref, hub_q, c_hub = s["reference_speed"], s["hub_q"], s["hub_coefficient"]
    a = np.zeros((2 * n, 2 * n))
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -m_inv @ k
    a[n:, n:] = -m_inv @ d
    f0, f1 = m_inv @ np.array(s["f0"]), m_inv @ np.array(s["f1"])
    w = 2 * math.pi * s["frequency_hz"]
    y0 = np.concatenate([np.zeros(n), np.array(s["v0"])])
    row = np.array(s["torque_row"])

    def rhs(t, y):
        out = a @ y
        omega = c_hub * y[n + hub_q]
        out[n:] += f0 + f1 * math.cos(w * t) - (omega * omega - omega_ref * omega_ref) * (kcf @ y[:n])
        return out

    def jac(t, y):
        omega = c_hub * y[n + hub_q]
        j = a.copy()
        j[n:, :n] -= (omega * omega - omega_ref * omega_ref) * kcf
        j[n:, n + hub_q] -= 2.0 * omega * c_hub * (kcf @ y[:n])
        return j

    duration, step = s["duration"], s["step"]
    t_eval = np.arange(0, int(round(duration / step)) + 1) * step
    eig = np.linalg.eigvals(a)
    results = {"machine": "2-core VM", "states": 2 * n, "duration_s": duration, "step_s": step,
               "highest_mode_hz": float(np.max(np.abs(eig.imag)) / (2 * math.pi))}
    peers = {}
    for method in ["Radau", "DOP853"]:
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0, duration), y0, method=method, t_eval=t_eval, rtol=1e-8,
                        atol=1e-10, jac=jac if method == "Radau" else None)
        elapsed = time.perf_counter() - t0
        peers[method] = row @ sol.y[:n]
        results[f"scipy_{method}_s"] = elapsed
        results[f"scipy_{method}_realtime_factor"] = duration / elapsed
        results[f"scipy_{method}_nfev"] = int(sol.nfev)
    # The scenario at the seeds' step (substeps = 1, the 175 Hz coordinate left to the
    # numerical damping) and with automatic substeps (every retained mode resolved).
    auto = ROOT / "target" / "uh60a_elastic_4rev_auto.toml"
    auto.write_text(SCENARIO.read_text().replace("substeps = 1", "")
                    .replace("retain_below = 100.0", "")
                    .replace('model = "../uh60a_elastic.toml"',
                             f'model = "{ROOT / "models" / "uh60a_elastic.toml"}"'))
    sos = butter(4, 30.0, fs=1.0 / step, output="sos")
    low = sosfiltfilt(sos, peers["Radau"])
    results["mast_torque_range_Nm"] = float(np.ptp(peers["Radau"]))
    results["max_abs_diff_radau_vs_dop853_Nm"] = float(np.max(np.abs(peers["DOP853"] - peers["Radau"])))
    for tag, scen in [("substeps_1", SCENARIO), ("substeps_auto", auto)]:
        out_csv = ROOT / "target" / f"uh60a_elastic_4rev_{tag}.csv"
        t0 = time.perf_counter()
        subprocess.run([binary, "simulate", str(scen), "--quiet", "-o", str(out_csv)], check=True)
        elapsed = time.perf_counter() - t0
        results[f"rotordrive_{tag}_process_s"] = elapsed
        results[f"rotordrive_{tag}_process_realtime_factor"] = duration / elapsed
        with open(out_csv) as f:
            mast = np.array([float(r["mast.torque"]) for r in csv.DictReader(f)])
        results[f"rotordrive_{tag}_max_abs_diff_vs_radau_Nm"] = float(np.max(np.abs(mast - peers["Radau"])))
        # Below 30 Hz (zero-phase 4th-order Butterworth on both): the resolved dynamics.
        results[f"rotordrive_{tag}_max_abs_diff_below_30Hz_Nm"] = float(
            np.max(np.abs(sosfiltfilt(sos, mast) - low)))
    results.update(one_core(binary, duration))
    print(json.dumps(results, indent=2))


def one_core(binary, duration, runs=30):
    """The whole rotordrive process pinned to one core (taskset -c 0), the peer's one
    column (mast torque) and the scenario's 11 columns, alternating, `runs` each: min and
    median of the child's CPU time (user + system, what `perf stat -e task-clock` counts)
    and of the wall time (Python's spawn included)."""
    if shutil.which("taskset") is None:
        return {"one_core": "taskset not found: not measured"}
    mast = ROOT / "target" / "uh60a_elastic_4rev_mast.toml"
    lines = []
    for line in SCENARIO.read_text().splitlines():
        if line.startswith("nodes = ") or line.startswith("rotors = "):
            continue
        if line.startswith("shafts = "):
            line = 'shafts = ["mast"]'
        if line.startswith("model = "):
            line = f'model = "{ROOT / "models" / "uh60a_elastic.toml"}"'
        lines.append(line)
    mast.write_text("\n".join(lines) + "\n")
    cases = {"one_column": mast, "eleven_columns": SCENARIO}
    cpu = {tag: [] for tag in cases}
    wall = {tag: [] for tag in cases}
    out_csv = ROOT / "target" / "uh60a_elastic_4rev_one_core.csv"
    for _ in range(runs):
        for tag, scen in cases.items():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(["taskset", "-c", "0", binary, "simulate", str(scen), "--quiet", "-o",
                            str(out_csv)], check=True, stderr=subprocess.DEVNULL)
            wall[tag].append(time.perf_counter() - t0)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu[tag].append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    out = {"one_core_runs": runs}
    for tag in cases:
        for kind, t in (("cpu", cpu[tag]), ("wall", wall[tag])):
            lo, mid = min(t), float(np.median(t))
            out[f"rotordrive_one_core_{tag}_{kind}_min_median_s"] = [lo, mid]
            out[f"rotordrive_one_core_{tag}_{kind}_realtime_factor_min_median"] = [
                duration / lo, duration / mid]
    return out


if __name__ == "__main__":
    main()
