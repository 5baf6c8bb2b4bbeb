#!/usr/bin/env python3
"""Reference spectra of rotors whose blades couple lag, flap and torsion (pitch, twist and a
mass-axis offset) for `rotordrive modes` (tests/rotor_offset.rs).

Usage (numpy, scipy):
    /work/main/bench/.venv/bin/python tests/reference/coupled_refs.py

An independent solution of the whole rotor-drive-train system, written from the energies
(not from rotordrive's code), with its own quadrature, mesh and eigen solver. Per blade, x from
the root r0, r = r0 + x, v in plane (positive with the rotation), w flap, phi torsion (nose up),
theta(x) = pitch + twist(x) the structural pitch, psi the hub rotation (Coriolis neglected):

    T = 1/2 m (v_t + r psi_t)^2 + 1/2 m w_t^2 + 1/2 I_p phi_t^2
        + m e phi_t (w_t cos theta - (v_t + r psi_t) sin theta)
    U = 1/2 u''.E(theta) u'' + 1/2 T_cf (v'^2 + w'^2) - 1/2 m Omega^2 v^2
        + 1/2 GJ phi'^2 + 1/2 Omega^2 c cos(2 theta) phi^2
        + Omega^2 m e [ r phi (w' cos theta - v' sin theta) + sin theta v phi ]

E(theta) = R diag(EI_lag, EI_flap) R^T (principal axes turned by theta), T_cf the centrifugal
tension, e the chordwise mass-axis offset (positive towards the leading edge), c the propeller
coefficient, all linear between stations (twist too). The offset terms follow from the mass
point at (v + e cos(theta + phi), w + e sin(theta + phi)) and the centrifugal potential
-Omega^2/2 int rho (X^2 + Y^2), X = r - e (v' cos(theta + phi) + w' sin(theta + phi)), to
second order.

Cubic Hermite elements for v, w and phi (8-point Gauss per element: theta is linear, so the
integrands are not polynomials), all N blades, the hub and the drive train in one pencil
K x = omega^2 M x, scipy.linalg.eigh. Three meshes (n, 2n, 4n elements per station interval)
and Richardson extrapolation for h^4; the JSON holds the extrapolated frequencies, the
difference between the two extrapolations (the reference's own error estimate), and the
counts of modes by dominant blade motion (kinetic energy int m v^2, int m w^2, int I_p phi^2
summed over the blades; the offset cross term left out). It also prints the held-hub
frequencies of one blade of models/uh60a_elastic_offset.toml with and without its offsets
(the constants of tests/rotor_offset.rs and of the coupled solvers' unit tests).
"""

import json
import math
from pathlib import Path

import numpy as np
from scipy.linalg import eigh

OUT = Path(__file__).resolve().parent / "coupled"
GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(8)


def interp(case, key, r):
    rs = [s["r"] for s in case["sections"]]
    return float(np.interp(r, rs, [s.get(key, 0.0) for s in case["sections"]]))


def tension_per_om2(case, r):
    """int_r^R m(s) s ds (exact Gauss on the quadratic integrand of each interval)."""
    rs = sorted({s["r"] for s in case["sections"]} | {r})
    total = 0.0
    for a, b in zip(rs[:-1], rs[1:]):
        if b <= r:
            continue
        for xi, wi in zip(GAUSS_X, GAUSS_W):
            s = 0.5 * (a + b) + 0.5 * (b - a) * xi
            total += 0.5 * (b - a) * wi * interp(case, "mass", s) * s
    return total


def hermite(xi, h):
    n = np.array([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)])
    d1 = np.array([-6 * xi + 6 * xi**2, h * (1 - 4 * xi + 3 * xi**2),
                   6 * xi - 6 * xi**2, h * (-2 * xi + 3 * xi**2)]) / h
    d2 = np.array([-6 + 12 * xi, h * (-4 + 6 * xi), 6 - 12 * xi, h * (-2 + 6 * xi)]) / h**2
    return n, d1, d2


def blade(case, per_interval):
    """One blade: M, K, hub coupling vector, rigid inertia, and the DOF index sets of v, w,
    phi, after the root conditions. Nodal DOFs (v, v', w, w', phi, phi')."""
    om = case["speed"]
    rs = [s["r"] for s in case["sections"]]
    nodes = []
    for a, b in zip(rs[:-1], rs[1:]):
        nodes.extend(np.linspace(a, b, per_interval + 1)[:-1])
    nodes.append(rs[-1])
    ndof = 6 * len(nodes)
    m_mat = np.zeros((ndof, ndof))
    k_mat = np.zeros((ndof, ndof))
    c_vec = np.zeros(ndof)
    inertia = 0.0
    pitch = case.get("pitch", 0.0)
    for e in range(len(nodes) - 1):
        ra, rb = nodes[e], nodes[e + 1]
        h = rb - ra
        iv = [6 * e + k for k in (0, 1, 6, 7)]
        iw = [6 * e + k for k in (2, 3, 8, 9)]
        ip = [6 * e + k for k in (4, 5, 10, 11)]
        for xg, wg in zip(GAUSS_X, GAUSS_W):
            xi = 0.5 * (xg + 1)
            r = ra + h * xi
            w = 0.5 * h * wg
            n, d1, d2 = hermite(xi, h)
            m = interp(case, "mass", r)
            eil, eif = interp(case, "ei_lag", r), interp(case, "ei_flap", r)
            gj, pol = interp(case, "gj", r), interp(case, "polar_inertia", r)
            prop = interp(case, "propeller_inertia", r)
            off = interp(case, "mass_offset", r)
            th = pitch + interp(case, "twist", r)
            s, c = math.sin(th), math.cos(th)
            evv = eil * c * c + eif * s * s
            eww = eil * s * s + eif * c * c
            evw = (eil - eif) * s * c
            t = om**2 * tension_per_om2(case, r)
            nn, d11, d22 = np.outer(n, n), np.outer(d1, d1), np.outer(d2, d2)
            blocks_k = {
                (0, 0): evv * d22 + t * d11 - om**2 * m * nn,
                (1, 1): eww * d22 + t * d11,
                (0, 1): evw * d22,
                (2, 2): gj * d11 + om**2 * prop * math.cos(2 * th) * nn,
                # Omega^2 m e [r phi (w' c - v' s) + s v phi]: rows of (v, w), columns phi.
                (0, 2): om**2 * m * off * (-r * s * np.outer(d1, n) + s * nn),
                (1, 2): om**2 * m * off * r * c * np.outer(d1, n),
            }
            blocks_m = {
                (0, 0): m * nn, (1, 1): m * nn, (2, 2): pol * nn,
                (0, 2): -m * off * s * nn, (1, 2): m * off * c * nn,
            }
            sets = (iv, iw, ip)
            for blocks, mat in ((blocks_k, k_mat), (blocks_m, m_mat)):
                for (a, b), blk in blocks.items():
                    mat[np.ix_(sets[a], sets[b])] += w * blk
                    if a != b:
                        mat[np.ix_(sets[b], sets[a])] += w * blk.T
            c_vec[iv] += w * m * r * n
            c_vec[ip] += -w * m * off * r * s * n
            inertia += w * m * r * r
    drop = []
    for key, (disp, slope) in (("lag_hinge", (0, 1)), ("flap_hinge", (2, 3))):
        hinge = case.get(key)
        if hinge is None:
            drop += [disp, slope]
        else:
            k_mat[slope, slope] += hinge.get("spring", 0.0)
            drop.append(disp)
    if "pitch_link_stiffness" in case:
        k_mat[4, 4] += case["pitch_link_stiffness"]
    else:
        drop.append(4)
    keep = [i for i in range(ndof) if i not in drop]
    sets = [[keep.index(i) for i in keep if i % 6 in (k, k + 1)] for k in (0, 2, 4)]
    # Displacement DOFs only, for the kinetic shares.
    disp = [[keep.index(i) for i in keep if i % 6 == k] for k in (0, 2, 4)]
    return (m_mat[np.ix_(keep, keep)], k_mat[np.ix_(keep, keep)], c_vec[keep], inertia,
            sets, disp)


def spectrum(case, per_interval):
    mb, kb, cb, inertia, sets, _ = blade(case, per_interval)
    nb, n1 = case["blades"], len(kb)
    extra = 0 if case.get("hub_fixed") else (2 if "drive_train" in case else 1)
    n = nb * n1 + extra
    k_mat = np.zeros((n, n))
    m_mat = np.zeros((n, n))
    for b in range(nb):
        s = slice(b * n1, (b + 1) * n1)
        k_mat[s, s] += kb
        m_mat[s, s] += mb
    if extra:
        hub = nb * n1
        m_mat[hub, hub] += case["hub_inertia"] + nb * inertia
        for b in range(nb):
            s = slice(b * n1, (b + 1) * n1)
            m_mat[s, hub] += cb
            m_mat[hub, s] += cb
        if "drive_train" in case:
            dt = hub + 1
            k = case["drive_train"]["stiffness"]
            m_mat[dt, dt] += case["drive_train"]["inertia"]
            k_mat[np.ix_([hub, dt], [hub, dt])] += k * np.array([[1, -1], [-1, 1]])
    lam, vec = eigh(k_mat, m_mat)
    lam = np.where(np.abs(lam) < 1.0, 0.0, lam)
    freqs = np.sqrt(np.maximum(lam, 0.0)) / (2 * math.pi)
    keep = freqs < case["max_frequency_hz"]
    motions = []
    for f, x in zip(freqs[keep], vec[:, keep].T):
        energy = []
        for k in range(3):
            e = 0.0
            for b in range(nb):
                idx = [b * n1 + i for i in sets[k]]
                blk = mb[np.ix_(sets[k], sets[k])]
                e += x[idx] @ blk @ x[idx]
            energy.append(e)
        motions.append(("lag", "flap", "torsion")[int(np.argmax(energy))] if f > 0 else None)
    return freqs[keep], motions


def reference(case):
    n = case["per_interval"]
    runs = [spectrum(case, n * s) for s in (1, 2, 4)]
    count = len(runs[2][0])
    assert all(len(r[0]) == count for r in runs), [len(r[0]) for r in runs]
    f0, f1, f2 = (r[0] for r in runs)
    coarse = f1 + (f1 - f0) / 15
    fine = f2 + (f2 - f1) / 15
    motions = runs[2][1]
    return {
        "max_frequency_hz": case["max_frequency_hz"],
        "frequencies_hz": [repr(float(f)) for f in fine],
        "error_estimate": [repr(float(abs(a - b))) for a, b in zip(fine, coarse)],
        "motion_counts": {m: motions.count(m) for m in ("lag", "flap", "torsion")},
    }


def toml_text(case):
    def table(d):
        return "{ " + ", ".join(f"{k} = {repr(float(v))}" for k, v in d.items()) + " }"

    lines = [f'name = "{case["name"]}"', "[reference]", 'node = "hub"',
             f"speed = {repr(float(case['speed']))}", "[[node]]", 'name = "hub"',
             f"inertia = {repr(float(case.get('hub_inertia', 0.0)))}"]
    if case.get("hub_fixed"):
        lines.append("fixed = true")
    if "drive_train" in case:
        lines += ["[[node]]", 'name = "drive train"',
                  f"inertia = {repr(float(case['drive_train']['inertia']))}",
                  "[[shaft]]", 'name = "mast"', 'between = ["hub", "drive train"]',
                  f"stiffness = {repr(float(case['drive_train']['stiffness']))}"]
    root, tip = case["sections"][0]["r"], case["sections"][-1]["r"]
    lines += ["[[rotor]]", 'name = "rotor"', 'hub = "hub"', f"blades = {case['blades']}",
              f"root = {repr(float(root))}", f"tip = {repr(float(tip))}"]
    if "pitch" in case:
        lines.append(f"pitch = {repr(float(case['pitch']))}")
    if "pitch_link_stiffness" in case:
        lines.append(f"pitch_link_stiffness = {repr(float(case['pitch_link_stiffness']))}")
    for key in ("lag_hinge", "flap_hinge"):
        if key in case:
            lines.append(f"{key} = {table({'offset': root, **case[key]})}")
    lines.append("sections = [")
    for s in case["sections"]:
        lines.append("  " + table(s) + ",")
    lines.append("]")
    return "\n".join(lines) + "\n"


def section(r, m, eil, eif, gj, pol, prop, off, twist=0.0):
    return dict(r=r, mass=m, ei_lag=eil, ei_flap=eif, gj=gj, polar_inertia=pol,
                propeller_inertia=prop, mass_offset=off, twist=twist)


CASES = [
    # Tapered hingeless blade with pitch, twist and a mass-axis offset on a drive train:
    # lag, flap and torsion are one family, and every collective mode loads the hub.
    dict(name="pitched_offset_drive_train", blades=3, speed=38.0, pitch=0.2,
         hub_inertia=80.0, drive_train=dict(inertia=650.0, stiffness=2.4e6),
         sections=[section(0.6, 14.0, 7.5e5, 2.2e5, 1.6e5, 0.20, 0.16, -0.03, 0.1),
                   section(2.5, 9.5, 4.0e5, 1.4e5, 1.1e5, 0.15, 0.12, -0.02, -0.05),
                   section(6.1, 6.0, 1.6e5, 0.6e5, 0.7e5, 0.10, 0.08, 0.01, -0.25)],
         per_interval=10, max_frequency_hz=70.0),
    # Articulated blade (lag spring, flap hinge) with a pitch-link spring and an offset,
    # no pitch, on a free hub: flap and torsion couple, lag stays with the hub.
    dict(name="articulated_offset_free_hub", blades=4, speed=30.0, hub_inertia=40.0,
         lag_hinge=dict(spring=2.0e4), flap_hinge=dict(), pitch_link_stiffness=4.0e4,
         sections=[section(0.35, 11.0, 5.0e5, 1.5e5, 9.0e4, 0.12, 0.09, -0.02),
                   section(5.0, 8.0, 3.0e5, 1.0e5, 6.0e4, 0.09, 0.07, -0.04)],
         per_interval=12, max_frequency_hz=60.0),
]


def uh60a_held_blade(offset_scale):
    """Held-hub flap-torsion-lag frequencies (Hz) of one blade of
    models/uh60a_elastic_offset.toml (flap hinge at 0.381 m, lag hinge spring
    20 419 N m/rad, torsion clamped, 27 rad/s, zero pitch) with its offsets
    times `offset_scale`: the first 12, Richardson over 2, 4, 8 elements per
    interval, and the difference of the two extrapolations."""
    csv = Path(__file__).resolve().parents[2] / "models/uh60a/blade_yeo_offset.csv"
    rows = [line.split(",") for line in csv.read_text().splitlines() if line[:1].isdigit()]
    # Columns: r, mass, ei_flap, ei_lag, gj, polar_inertia, propeller_inertia, mass_offset.
    sections = [section(float(a[0]), float(a[1]), float(a[3]), float(a[2]), float(a[4]),
                        float(a[5]), float(a[6]), offset_scale * float(a[7])) for a in rows]
    case = dict(speed=27.0, lag_hinge=dict(spring=20419.0), flap_hinge=dict(),
                sections=sections)
    runs = []
    for n in (2, 4, 8):
        mb, kb, *_ = blade(case, n)
        lam = eigh(kb, mb, eigvals_only=True)[:12]
        runs.append(np.sqrt(np.abs(lam)) / (2 * math.pi))
    fine = runs[2] + (runs[2] - runs[1]) / 15
    coarse = runs[1] + (runs[1] - runs[0]) / 15
    return fine, np.abs(fine - coarse)


def main():
    for scale in (1.0, 0.0):
        f, err = uh60a_held_blade(scale)
        print(f"UH-60A blade, offset x {scale}: " + ", ".join(f"{x:.7f}" for x in f))
        print("  error estimate: " + ", ".join(f"{x:.1e}" for x in err / f))
    OUT.mkdir(exist_ok=True)
    for case in CASES:
        (OUT / f"{case['name']}.toml").write_text(toml_text(case))
        ref = reference(case)
        (OUT / f"{case['name']}.json").write_text(json.dumps(ref, indent=1) + "\n")
        worst = max(float(e) / max(float(f), 1e-300)
                    for e, f in zip(ref["error_estimate"], ref["frequencies_hz"]) if float(f) > 0)
        print(f"{case['name']}: {len(ref['frequencies_hz'])} modes, {ref['motion_counts']}, "
              f"worst relative error estimate {worst:.1e}")


if __name__ == "__main__":
    main()
