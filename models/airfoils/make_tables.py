#!/usr/bin/env python3
"""Write the public substitute airfoil tables naca0012.c81 and naca23012.c81.

The UH-60A's SC1095 and SC1094R8 tables are not public. These tables are
built from published NACA section data with simple, stated models (see
README.md in this folder for every number's source and tag):

  attached lift   c_l = a(M) (alpha - alpha_0), a(M) = a_0 / sqrt(1 - M^2)
                  (Prandtl-Glauert) up to M = 0.72, then falling linearly to
                  0.6 a(0.72) at M = 0.9 (E), limited by c_l,max(M)
  attached drag   c_d = d_0 + d_1 |alpha_e| + d_2 alpha_e^2, alpha_e = alpha - alpha_0
                  (Gessow & Myers' NACA 0012 polar), plus Lock's drag rise
                  20 (M - M_crit)^4 above M_crit = M_dd(c_l) - (0.1/80)^(1/3)
  post stall      blends over 8 deg to the flat plate of Critzos et al.
                  (c_l = 1.05 sin 2 alpha, c_d = 0.02 + 2.0 sin^2 alpha)
  moment          c_m0 attached; -0.4 sin(alpha) * (blend) after stall (E)

Run: python3 make_tables.py  (writes both files next to this script).
"""
import math
from pathlib import Path

MACH = [0.0, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0]
ALPHA = (list(range(-180, -30, 10)) + [-30, -25] + list(range(-20, 21)) + [25, 30]
         + list(range(40, 181, 10)))

# c_l,max against Mach, (M, c_l,max): NACA 0012 at Re ~ 6e6 (R: McCroskey 1987,
# NASA TM-100019, Fig. of maximum lift; Leishman, Principles of Helicopter
# Aerodynamics, 2nd ed., ch. 7).
CLMAX_0012 = [(0.0, 1.50), (0.2, 1.45), (0.3, 1.30), (0.4, 1.15), (0.5, 1.00),
              (0.6, 0.90), (0.7, 0.80), (0.8, 0.72), (0.9, 0.65), (1.0, 0.60)]

AIRFOILS = {
    "naca0012": dict(
        title="NACA 0012 (rotordrive)",
        a0=0.105 * 180 / math.pi,   # R: Abbott & von Doenhoff, Theory of Wing Sections, App. IV, Re 6e6
        alpha0=0.0,
        d=(0.0087, -0.0216, 0.400),  # R: Gessow & Myers, Aerodynamics of the Helicopter (1952)
        mdd0=0.74,                   # R: McCroskey 1987, drag divergence at c_l = 0
        mdd_slope=0.15,              # E: M_dd falls 0.15 per unit |c_l|
        clmax_scale=1.0,
        cm0=0.0,
    ),
    "naca23012": dict(
        title="NACA 23012 (rotordrive)",
        a0=0.104 * 180 / math.pi,   # R: Abbott & von Doenhoff, App. IV
        alpha0=math.radians(-1.2),   # R: Abbott & von Doenhoff, zero-lift angle
        d=(0.0080, -0.0216, 0.400),  # R/E: d_0 of 23012 with standard roughness, 0012 shape
        mdd0=0.72,                   # E: 2 points below the 0012 (camber)
        mdd_slope=0.15,              # E
        clmax_scale=1.6 / 1.45,      # R: c_l,max ~ 1.6 at low Mach (Abbott & von Doenhoff, Re 6e6)
        cm0=-0.010,                  # R: Abbott & von Doenhoff, c_m,c/4
    ),
}


def interp(table, x):
    for (x0, y0), (x1, y1) in zip(table, table[1:]):
        if x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return table[-1][1]


def lift_slope(p, m):
    beta = lambda mm: math.sqrt(1.0 - mm * mm)
    a72 = p["a0"] / beta(0.72)
    if m <= 0.72:
        return p["a0"] / beta(m)
    if m <= 0.9:
        return a72 * (1.0 - 0.4 * (m - 0.72) / 0.18)
    return 0.6 * a72


def coefficients(p, alpha_deg, m):
    a = math.radians(alpha_deg)
    slope = lift_slope(p, m)
    clmax = p["clmax_scale"] * interp(CLMAX_0012, m)
    ae = a - p["alpha0"]
    stall = clmax / slope                       # |alpha_e| at c_l,max
    blend_width = math.radians(8.0)
    flat_cl = 1.05 * math.sin(2.0 * a)
    flat_cd = 0.02 + 2.0 * math.sin(a) ** 2

    def attached(ae_):
        cl = slope * ae_
        d0, d1, d2 = p["d"]
        cd = d0 + d1 * abs(ae_) + d2 * ae_ * ae_
        mdd = p["mdd0"] - p["mdd_slope"] * abs(cl)
        mcrit = mdd - (0.1 / 80.0) ** (1.0 / 3.0)
        if m > mcrit:
            cd += 20.0 * (m - mcrit) ** 4
        return cl, cd

    if abs(ae) <= stall:
        cl, cd = attached(ae)
        cm = p["cm0"]
    else:
        s = math.copysign(1.0, ae)
        cl_s, cd_s = attached(s * stall)
        t = min(1.0, (abs(ae) - stall) / blend_width)
        if abs(a) > math.pi / 2:
            t = 1.0
        # Blend from the stall point to the flat plate, never above c_l,max.
        cl = (1.0 - t) * cl_s + t * flat_cl
        cd = max((1.0 - t) * cd_s + t * flat_cd, cd_s)
        cm = (1.0 - t) * p["cm0"] - t * 0.4 * math.sin(a)
    return cl, cd, cm


def block(values, mach, alpha, fmt_value):
    lines = []
    def fields(head, items):
        out = [head + "".join(items[:9])]
        for k in range(9, len(items), 9):
            out.append(" " * 7 + "".join(items[k:k + 9]))
        return out
    lines += fields(" " * 7, [f"{m:7.3f}" for m in mach])
    for i, al in enumerate(alpha):
        lines += fields(f"{al:7.2f}", [fmt_value(v) for v in values[i]])
    return lines


def write(name, p, folder):
    cl = [[coefficients(p, al, m)[0] for m in MACH] for al in ALPHA]
    cd = [[coefficients(p, al, m)[1] for m in MACH] for al in ALPHA]
    cm = [[coefficients(p, al, m)[2] for m in MACH] for al in ALPHA]
    nm, na = len(MACH), len(ALPHA)
    head = f"{p['title']:<30.30}" + "".join(f"{n:2d}" for n in (nm, na, nm, na, nm, na))
    fmt = lambda v: f"{v:7.4f}"
    lines = [head] + block(cl, MACH, ALPHA, fmt) + block(cd, MACH, ALPHA, fmt) + block(cm, MACH, ALPHA, fmt)
    (folder / f"{name}.c81").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    here = Path(__file__).resolve().parent
    for name, p in AIRFOILS.items():
        write(name, p, here)
