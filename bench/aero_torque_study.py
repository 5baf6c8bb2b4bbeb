#!/usr/bin/env python3
"""Issue 5 item 5: the trimmed rotor's aerodynamic torque through a fast slow-down
100 % -> 80 % (models/scenarios/uh60a_aero_slowdown.toml, transition time T substituted),
every run through `rotordrive simulate` and every spectrum through `rotordrive spectrum`.
Prints the Markdown table of docs/aerodynamics.md and writes docs/figures/aero_slowdown.svg.

Usage: /work/main/bench/.venv/bin/python bench/aero_torque_study.py [path/to/rotordrive]
"""
import csv
import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "release" / "rotordrive"
SCEN = ROOT / "models" / "scenarios" / "uh60a_aero_slowdown.toml"
TORQUE = "hub.drive_torque"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array(rows[1:], dtype=float)
    return {h: data[:, i] for i, h in enumerate(rows[0])}


def peaks(path, t0, t1, speed):
    out = subprocess.run([BIN, "spectrum", path, "--column", TORQUE, "--from", str(t0),
                          "--to", str(t1), "--rotor-speed", str(speed), "--threshold", "1e-7",
                          "--max-peaks", "8", "--format", "json"],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["peaks"]


def near(ps, f):
    """The peak closest to f (within 0.5 Hz), as (frequency, amplitude)."""
    best = min(ps, key=lambda p: abs(p["frequency_hz"] - f), default=None)
    if best is None or abs(best["frequency_hz"] - f) > 0.5:
        return (float("nan"), 0.0)
    return (best["frequency_hz"], best["amplitude"])


def main():
    text = SCEN.read_text().replace('model = "../uh60a_elastic.toml"',
                                    f'model = "{ROOT / "models" / "uh60a_elastic.toml"}"')
    text = text.replace('aero = "../uh60a_rotor.toml"',
                        f'aero = "{ROOT / "models" / "uh60a_rotor.toml"}"')
    rows, curves = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for T in [1.0, 2.0, 3.0, 4.0, 6.0]:
            scen = tmp / f"T{T}.toml"
            scen.write_text(re.sub(r"(?m)^duration = 2\.0 ", f"duration = {T} ", text))
            out = tmp / f"T{T}.csv"
            subprocess.run([BIN, "simulate", scen, "--output", out, "--quiet"], check=True)
            d = read_csv(out)
            t, q = d["time"], d[TORQUE]
            rev100 = 2 * math.pi / 27.0
            before = q[(t > 10 - rev100) & (t <= 10)].mean()
            after = q[(t > 18) & (t <= 20)].mean()
            during = q[(t >= 10) & (t <= 10 + T)]
            p100 = peaks(out, 6.0, 10.0, 27.0)
            p80 = peaks(out, max(14.0, 12.0 + T), 20.0, 21.6)
            rows.append((T, before, after, during.min(), near(p100, 4 * 27 / (2 * math.pi)),
                         near(p80, 4 * 21.6 / (2 * math.pi))))
            curves[T] = (t, q)
    print("| T [s] | mean over the last revolution at 100 % [kN m] | mean over 18-20 s at 80 % [kN m] | minimum during the change [kN m] | 4/rev at 100 % [Hz, N m] | 4/rev at 80 % [Hz, N m] |")
    print("|---:|---:|---:|---:|---:|---:|")
    for T, b, a, m, f100, f80 in rows:
        print(f"| {T:g} | {b / 1e3:.2f} | {a / 1e3:.2f} | {m / 1e3:.2f} | "
              f"{f100[0]:.3f}, {f100[1]:.3g} | {f80[0]:.3f}, {f80[1]:.3g} |")
    fig, ax = plt.subplots(figsize=(7, 4))
    for T, (t, q) in curves.items():
        sel = (t >= 8) & (t <= 18)
        ax.plot(t[sel], q[sel] / 1e3, lw=0.8, label=f"T = {T:g} s")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("hub drive torque [kN m]")
    ax.set_title("UH-60A-like rotor, 100 % -> 80 %, trimmed aerodynamic torque (mu 0.1, C_T/sigma 0.07)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "figures" / "aero_slowdown.svg")


if __name__ == "__main__":
    main()
