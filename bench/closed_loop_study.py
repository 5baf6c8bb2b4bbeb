#!/usr/bin/env python3
"""Issue 6 item 6: open against closed loop on the UH-60A elastic model (docs/control.md,
"Closed loop in time"; seed 002 Figs. 11-12 for the qualitative comparison).

1. models/scenarios/uh60a_closed_loop_speed_change.toml, run closed loop and with
   --open-loop: 100 % -> 80 % -> 100 % rotor speed at constant engine speed under the trimmed
   forward-flight torque (mu 0.1). Shaft-torque oscillation RMS and peak, machine torque and
   electric power per phase, shaft-torque spectra (`rotordrive spectrum`) at 80 % and 100 %.
2. At each scheduled speed, a constant-ratio variant with a hub torque pulse and no aero
   load: the drive-train / collective-lag damping ratio fitted to the free decay (damped
   cosine by least squares), open and closed loop, beside the design's values that
   `rotordrive simulate` prints.
Every run goes through `rotordrive simulate`. Writes docs/figures/uh60a_closed_loop_*.svg and
prints the Markdown tables of docs/control.md.

Usage: /work/main/bench/.venv/bin/python bench/closed_loop_study.py [path/to/rotordrive]
Another scenario of the same layout (e.g. the pitched rotor's,
models/scenarios/uh60a_elastic_hover_pitch_closed_loop.toml): STUDY=that file and
FIG_PREFIX=the figures' name prefix (default uh60a_closed_loop).
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.signal import butter, filtfilt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "target" / "release" / "rotordrive"
SCEN = ROOT / "models" / "scenarios"
STUDY = Path(os.environ.get("STUDY", SCEN / "uh60a_closed_loop_speed_change.toml")).resolve()
PREFIX = os.environ.get("FIG_PREFIX", "uh60a_closed_loop")
FIG = ROOT / "docs" / "figures"
RATIO = 22.3014293310387
TORQUE = "mast.torque"
U = "variator.main_gearbox.torque"
PE = "variator.main_gearbox.electric_power"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, data = rows[0], np.array(rows[1:], dtype=float)
    return {h: data[:, i] for i, h in enumerate(head)}


def simulate(text, name, tmp, open_loop=False):
    scen = SCEN / f".closed_loop_{name}.toml"
    scen.write_text(text)
    out = Path(tmp) / f"{name}.csv"
    args = [str(BIN), "simulate", str(scen), "-o", str(out)]
    if open_loop:
        args.append("--open-loop")
    try:
        run = subprocess.run(args, check=True, capture_output=True, text=True)
    finally:
        scen.unlink()
    return read_csv(out), run.stderr, out


def design_lines(stderr):
    pat = re.compile(
        r"at speed ([0-9.]+): targeted mode ([0-9.]+) Hz, open-loop zeta (-?[0-9.]+); "
        r"closed loop ([0-9.]+) Hz, zeta ([0-9.]+)"
    )
    return {float(m[1]): tuple(float(x) for x in m.groups()[1:]) for m in pat.finditer(stderr)}


def fit_decay(t, y, t0, t1):
    """(zeta, damped frequency Hz) of the free decay on [t0, t1]: the signal low-passed at
    3 Hz (4th-order Butterworth, zero phase) about its mean, the log of its positive peaks
    (parabola through three samples) fitted by least squares against time."""
    m = (t >= t0) & (t <= t1)
    tt, yy = t[m], y[m]
    b, a = butter(4, 3.0, fs=1.0 / (tt[1] - tt[0]))
    z = filtfilt(b, a, yy - yy.mean())
    h = tt[1] - tt[0]
    peaks = []
    for i in range(1, len(z) - 1):
        if z[i] > 0 and z[i] >= z[i - 1] and z[i] > z[i + 1]:
            d = 0.5 * (z[i - 1] - z[i + 1]) / (z[i - 1] - 2 * z[i] + z[i + 1])
            peaks.append((tt[i] + d * h, z[i] - 0.25 * (z[i - 1] - z[i + 1]) * d))
    # Leave out the first and last peak (filter start-up and end effects) and peaks below 2 %
    # of the largest (where other modes and rounding take over).
    peaks = np.array(peaks[1:-1])
    peaks = peaks[peaks[:, 1] > 0.02 * peaks[:, 1].max()]
    slope = np.polyfit(peaks[:, 0], np.log(peaks[:, 1]), 1)[0]
    omega = 2 * np.pi * (len(peaks) - 1) / (peaks[-1, 0] - peaks[0, 0])
    return -slope / np.hypot(slope, omega), omega / (2 * np.pi)


def phase_stats(d, t0, t1):
    t = d["time"]
    m = (t >= t0) & (t < t1)
    q = d[TORQUE][m]
    # Oscillation about the 0.5 s moving mean (the slow torque change of a transition removed).
    k = 500
    slow = np.convolve(q, np.ones(k) / k, mode="same")
    osc = (q - slow)[k:-k]
    out = {"rms": np.sqrt(np.mean(osc**2)), "peak": np.max(np.abs(osc))}
    if U in d:
        out["u_rms"] = np.sqrt(np.mean(d[U][m] ** 2))
        out["u_peak"] = np.max(np.abs(d[U][m]))
        out["pe_mean"] = np.mean(d[PE][m])
        out["pe_peak"] = np.max(np.abs(d[PE][m]))
    return out


def spectrum(csv_path, t0, t1):
    run = subprocess.run(
        [str(BIN), "spectrum", str(csv_path), "--column", TORQUE, "--from", str(t0), "--to", str(t1), "--format", "json"],
        check=True, capture_output=True, text=True,
    )
    s = json.loads(run.stdout)
    return np.array(s["frequencies_hz"]), np.array(s["amplitudes"]), s["peaks"]


def main():
    FIG.mkdir(parents=True, exist_ok=True)
    text = STUDY.read_text()
    with tempfile.TemporaryDirectory() as tmp:
        closed, log, closed_csv = simulate(text, "closed", tmp)
        opened, _, open_csv = simulate(text, "open", tmp, open_loop=True)
        plain = re.sub(r"^notch_(orders|quality) = .*\n", "", text, flags=re.M)
        _, _, plain_csv = simulate(plain, "closed_no_notch", tmp)
        design = design_lines(log)

        phases = [("100 %, before", 6, 10), ("100 -> 80 %", 10, 16), ("80 %", 18, 30),
                  ("80 -> 100 %", 36, 42), ("100 %, after", 46, 70)]
        print("| phase | t [s] | open RMS [N m] | open peak | closed RMS | closed peak | machine torque RMS / peak [N m] | electric power mean / peak [kW] |")
        print("|---|---|---|---|---|---|---|---|")
        for name, a, b in phases:
            o, c = phase_stats(opened, a, b), phase_stats(closed, a, b)
            print(f"| {name} | {a}-{b} | {o['rms']:.0f} | {o['peak']:.0f} | {c['rms']:.0f} | {c['peak']:.0f} | "
                  f"{c['u_rms']:.1f} / {c['u_peak']:.1f} | {c['pe_mean'] / 1e3:.2f} / {c['pe_peak'] / 1e3:.1f} |")
        clipped = int(closed["variator.clipped"].sum())
        print(f"\nclipped samples (closed loop): {clipped}")

        # Spectra at 80 % and 100 %.
        fig, axes = plt.subplots(2, 1, figsize=(8, 6.5))
        spec_rows = []
        for ax, (name, a, b) in zip(axes, [("80 %", 18.0, 29.9), ("100 %", 46.0, 69.9)]):
            for label, path, style in [("open loop", open_csv, "C0"), ("closed loop", closed_csv, "C3")]:
                f, amp, peaks = spectrum(path, a, b)
                ax.semilogy(f, np.maximum(amp, 1e-3), style, lw=1, label=label)
                local = [i for i in range(1, len(amp) - 1)
                         if f[i] > 0.5 and amp[i] > amp[i - 1] and amp[i] >= amp[i + 1]]
                top = sorted(({"frequency_hz": f[i], "amplitude": amp[i]} for i in local),
                             key=lambda p: -p["amplitude"])[:4]
                spec_rows.append((name, label, top))
            ax.set_xlim(0.3, 25)
            ax.set_ylabel("mast torque amplitude [N m]")
            ax.set_title(f"{name} rotor speed, mu = 0.1 (t = {a:.0f}-{b:.0f} s)")
            ax.legend()
        axes[-1].set_xlabel("frequency [Hz]")
        fig.tight_layout()
        fig.savefig(FIG / f"{PREFIX}_fft.svg")
        print("\n| speed | loop | strongest mast-torque lines [Hz: N m] |")
        print("|---|---|---|")
        for name, label, top in spec_rows:
            lines = ", ".join(f"{p['frequency_hz']:.2f}: {p['amplitude']:.3g}" for p in top)
            print(f"| {name} | {label} | {lines} |")

        # The blade-passage lines with and without the command notches.
        print("\n| speed | loop | 4/rev [Hz: N m] | 8/rev [Hz: N m] |")
        print("|---|---|---|---|")
        for name, sigma, a, b in [("80 %", 0.8, 18.0, 29.9), ("100 %", 1.0, 46.0, 69.9)]:
            rev = sigma * 27.0 / (2 * np.pi)
            for label, path in [("open loop", open_csv), ("closed, no notch", plain_csv),
                                ("closed, notches", closed_csv)]:
                f, amp, _ = spectrum(path, a, b)
                cells = []
                for n in (4, 8):
                    m = np.abs(f - n * rev) < 0.3
                    i = np.flatnonzero(m)[np.argmax(amp[m])]
                    cells.append(f"{f[i]:.2f}: {amp[i]:.3g}")
                print(f"| {name} | {label} | {cells[0]} | {cells[1]} |")

        fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
        t = closed["time"]
        axes[0].plot(t, closed["variator.speed"] * 100, "k", lw=1)
        axes[0].set_ylabel("rotor speed [%]")
        axes[1].plot(t, opened[TORQUE] / 1e3, "C0", lw=0.6, label="open loop")
        axes[1].plot(t, closed[TORQUE] / 1e3, "C3", lw=0.6, label="closed loop")
        axes[1].set_ylabel("mast torque [kN m]")
        axes[1].legend(loc="lower right")
        axes[2].plot(t, closed[U], "C3", lw=0.6)
        axes[2].set_ylabel("machine torque [N m]")
        axes[3].plot(t, closed[PE] / 1e3, "C3", lw=0.6)
        axes[3].set_ylabel("electric power [kW]")
        axes[3].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(FIG / f"{PREFIX}_time.svg")

        # Per scheduled speed: constant ratio, pulse, no aero load.
        print("\n| speed | design open f [Hz] | design open zeta | design closed f [Hz] | design closed zeta | sim open zeta | sim closed zeta | sim closed f_d [Hz] |")
        print("|---|---|---|---|---|---|---|---|")
        blocks_re = {"ratio": r"back_at = [0-9.]+[^\n]*\n", "aero_torque": r"ramp = [0-9.]+\n",
                     "torque": r"duration = 0.02\n"}
        base = text
        for table, end in blocks_re.items():
            base = re.sub(rf"^\[\[{table}\]\]\n.*?{end}", "", base, flags=re.S | re.M)
        base = base.replace("duration = 80.0", "duration = 10.0")
        for sigma in sorted(design):
            blocks = (f'[[ratio]]\ngear = "main bevel + planetary (lumped)"\nprofile = "constant"\n'
                      f"value = {RATIO / sigma}\n"
                      '[[torque]]\nnode = "hub"\nvalue = 10000.0\nstart = 1.0\nduration = 0.02\n')
            variant = base.replace("[initial]\nspeed = 27.0", f"{blocks}[initial]\nspeed = {27.0 * sigma}")
            c, _, _ = simulate(variant, f"pulse_{sigma}", tmp)
            o, _, _ = simulate(variant, f"pulse_{sigma}_open", tmp, open_loop=True)
            zo, _ = fit_decay(o["time"], o[TORQUE], 1.05, 10.0)
            zc, fc = fit_decay(c["time"], c[TORQUE], 1.05, 10.0)
            f_o, z_o, f_c, z_c = design[sigma]
            print(f"| {sigma:.2f} | {f_o:.4f} | {z_o:.4f} | {f_c:.4f} | {z_c:.4f} | {zo:.4f} | {zc:.4f} | {fc:.4f} |")


if __name__ == "__main__":
    main()
