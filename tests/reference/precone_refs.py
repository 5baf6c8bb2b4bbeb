#!/usr/bin/env python3
"""Reference frequencies of preconed rotors for the unit tests of
`elements::rotating_beam::coupled::precone` (precone_tests.rs: the tapered fixture blade, three
blades, free hub and hub on a spring) and for tests/rotor_precone.rs (the Bo105 blades at 2.5 deg,
four blades on a condensed drive train: a spring k_DT to a free inertia J_DT), with the lag share
of the kinetic energy of each collective Bo105 mode (tests/precone_model.rs: lag or flap).

Usage (numpy, scipy):
    /work/main/bench/.venv/bin/python tests/reference/precone_refs.py

Written from the energies, not from rotordrive's code. Blade axis coned by beta from the root
at r0; x from the root, R0 = r0 + x cos(beta) the distance from the axis, v in plane (with the
rotation), w normal to the coned axis, psi the hub rotation, s = sin(beta), c = cos(beta).
Linearised about the straight coned blade (the steady centrifugal flap moment balanced by
thrust), per length:

    T = 1/2 m [(v_t + R0 psi_t)^2 + w_t^2] + m Omega s (v w_t - v_t w) - 2 m Omega s R0 psi_t w
    U = 1/2 u''.E(theta) u'' + 1/2 T_cf (v'^2 + w'^2) - 1/2 m Omega^2 (v^2 + s^2 w^2)
    T_cf(x) = Omega^2 c int_x^L m (r0 + xi c) d xi

With L = 1/2 q_t.M q_t + q_t.A q - 1/2 q.K q the equations are M q_tt + (A - A^T) q_t + K q = 0.
Cubic Hermite v, w per blade (8-point Gauss per element), all N blades and the hub in one
system, scipy.linalg.eig on the first-order form (a general solver: no Hermitian form, no
collective reduction, no elimination of the hub's rigid spin). Meshes of 4, 8 and 16 elements
per station interval, Richardson for h^4; prints the extrapolated frequencies and the
difference of the two extrapolations (the reference's own error).
"""

import json
from pathlib import Path

import numpy as np
from scipy.linalg import eig, solve

OUT = Path(__file__).resolve().parent / "precone"
GX, GW = np.polynomial.legendre.leggauss(8)

# The tapered fixture blade of the coupled unit tests (coupled/mod.rs, fixtures).
CASE = {
    "stations": [0.4, 2.9, 5.4],
    "mass": [12.0, 9.0, 6.0],
    "ei_lag": [6.0e5, 3.0e5, 2.0e5],
    "ei_flap": [2.0e5, 1.5e5, 0.8e5],
    "pitch": [[0.2, 0.1], [0.1, 0.0]],  # rad, start and end of each interval
    "precone": 0.1,
    "speed": 40.0,
    "blades": 3,
    "hub_inertia": 40.0,
}


def props(x):
    """m, EI_lag, EI_flap, theta at x from the root."""
    st = np.array(CASE["stations"]) - CASE["stations"][0]
    i = min(int(np.searchsorted(st, x, side="right")) - 1, len(st) - 2)
    t = (x - st[i]) / (st[i + 1] - st[i])
    lin = lambda a: a[i] + t * (a[i + 1] - a[i])
    p0, p1 = CASE["pitch"][i]
    return lin(CASE["mass"]), lin(CASE["ei_lag"]), lin(CASE["ei_flap"]), p0 + t * (p1 - p0)


def tension(x):
    """T_cf / Omega^2 = c int_x^L m (r0 + xi c) d xi, Gauss per interval piece."""
    st = np.array(CASE["stations"]) - CASE["stations"][0]
    r0, c = CASE["stations"][0], np.cos(CASE["precone"])
    total = 0.0
    for a, b in zip(st[:-1], st[1:]):
        lo = max(a, x)
        if b <= lo:
            continue
        for g, w in zip(GX, GW):
            xi = lo + (g + 1) / 2 * (b - lo)
            total += w * (b - lo) / 2 * props(xi)[0] * (r0 + xi * c)
    return c * total


def hermite(xi, h):
    n = [1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3), 3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)]
    d1 = [(-6 * xi + 6 * xi**2) / h, 1 - 4 * xi + 3 * xi**2, (6 * xi - 6 * xi**2) / h, -2 * xi + 3 * xi**2]
    d2 = [(-6 + 12 * xi) / h**2, (-4 + 6 * xi) / h, (6 - 12 * xi) / h**2, (-2 + 6 * xi) / h]
    return np.array(n), np.array(d1), np.array(d2)


def blade(per_interval):
    """One clamped blade: M, K, A (bilinear q_t.A q, blade part) and the hub rows."""
    st = np.array(CASE["stations"]) - CASE["stations"][0]
    nodes = np.concatenate([np.linspace(a, b, per_interval + 1)[:-1] for a, b in zip(st[:-1], st[1:])] + [[st[-1]]])
    nn = len(nodes)
    size = 4 * nn  # (v, v', w, w') per node; the root's four removed at the end
    M, K, A = (np.zeros((size, size)) for _ in range(3))
    hub_mass, hub_gyro, hub_inertia = np.zeros(size), np.zeros(size), 0.0
    om, s, c, r0 = CASE["speed"], np.sin(CASE["precone"]), np.cos(CASE["precone"]), CASE["stations"][0]
    for e in range(nn - 1):
        xa, xb = nodes[e], nodes[e + 1]
        h = xb - xa
        iv = [4 * e, 4 * e + 1, 4 * e + 4, 4 * e + 5]
        iw = [4 * e + 2, 4 * e + 3, 4 * e + 6, 4 * e + 7]
        for g, wq in zip(GX, GW):
            xi = (g + 1) / 2
            x = xa + xi * h
            dx = wq * h / 2
            m, el, ef, th = props(x)
            n, d1, d2 = hermite(xi, h)
            R0 = r0 + x * c
            E = np.array([[el * np.cos(th)**2 + ef * np.sin(th)**2, (el - ef) * np.sin(th) * np.cos(th)],
                          [(el - ef) * np.sin(th) * np.cos(th), el * np.sin(th)**2 + ef * np.cos(th)**2]])
            nn_ = np.outer(n, n) * m * dx
            t = om**2 * tension(x)
            for (a, ia), (b, ib) in [((0, iv), (0, iv)), ((0, iv), (1, iw)), ((1, iw), (0, iv)), ((1, iw), (1, iw))]:
                K[np.ix_(ia, ib)] += E[a, b] * np.outer(d2, d2) * dx
            for ia in (iv, iw):
                M[np.ix_(ia, ia)] += nn_
                K[np.ix_(ia, ia)] += t * np.outer(d1, d1) * dx
            K[np.ix_(iv, iv)] -= om**2 * nn_
            K[np.ix_(iw, iw)] -= om**2 * s**2 * nn_
            # m Omega s v w_t: row w (velocity), column v; -m Omega s v_t w: row v, column w.
            A[np.ix_(iw, iv)] += om * s * nn_
            A[np.ix_(iv, iw)] -= om * s * nn_
            hub_mass[iv] += m * R0 * n * dx
            hub_gyro[iw] += -2 * om * s * m * R0 * n * dx  # coefficient of psi_t w
            hub_inertia += m * R0**2 * dx
    keep = np.arange(4, size)
    return (M[np.ix_(keep, keep)], K[np.ix_(keep, keep)], A[np.ix_(keep, keep)],
            hub_mass[keep], hub_gyro[keep], hub_inertia)


def first_order_frequencies(M, K, G):
    """The frequencies omega > 0 of M q'' + G q' + K q = 0, scipy.linalg.eig on the first-order form."""
    n = len(M)
    first = np.block([[np.zeros((n, n)), np.eye(n)], [-solve(M, K), -solve(M, G)]])
    lam = eig(first, right=False)
    return np.sort(lam.imag[lam.imag > 1e-3])


def rotor_matrices(parts, hub_spring, drive_train=None):
    """M, K, G of all blades (one blade's `parts` from blade()), the hub (spring hub_spring to
    ground) and, if drive_train = (k, J), an inertia J on a spring k from the hub (free: its
    rigid spin is a zero pair)."""
    M1, K1, A1, hm, hg, hi = parts
    y, nb = len(M1), CASE["blades"]
    h = nb * y
    n = h + 1 + (drive_train is not None)
    M, K, A = (np.zeros((n, n)) for _ in range(3))
    for b in range(nb):
        sl = slice(b * y, (b + 1) * y)
        M[sl, sl], K[sl, sl], A[sl, sl] = M1, K1, A1
        M[sl, h] = M[h, sl] = hm
        A[h, sl] = hg  # psi_t row, blade columns
    M[h, h] = CASE["hub_inertia"] + nb * hi
    K[h, h] = hub_spring
    if drive_train is not None:
        k, j = drive_train
        M[h + 1, h + 1] = j
        K[h:h + 2, h:h + 2] += k * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return M, K, A - A.T


def rotor(per_interval, hub_spring, drive_train=None):
    """The whole rotor's frequencies on `per_interval` elements per station interval."""
    return first_order_frequencies(*rotor_matrices(blade(per_interval), hub_spring, drive_train))


def collective_lag_shares(per_interval, limit, **kw):
    """(omega, lag share) of every collective mode below `limit` rad/s: the blades' kinetic
    energy int m |v|^2 over int m (|v|^2 + |w|^2) of blade 1 in the complex eigenvector (all
    blades alike in a collective mode), scipy.linalg.eig with eigenvectors."""
    M, K, G = rotor_matrices(blade(per_interval), **kw)
    n = len(M)
    first = np.block([[np.zeros((n, n)), np.eye(n)], [-solve(M, K), -solve(M, G)]])
    lam, vec = eig(first)
    y = len(blade(per_interval)[0])
    m1 = M[:y, :y]
    lag = [i for i in range(y) if i % 4 in (0, 1)]
    flap = [i for i in range(y) if i % 4 in (2, 3)]
    out = []
    for k in np.argsort(lam.imag):
        if not 1e-3 < lam[k].imag < limit:
            continue
        b = [vec[j * y:(j + 1) * y, k] for j in range(CASE["blades"])]
        if max(np.linalg.norm(x - b[0]) for x in b) > 1e-6 * np.linalg.norm(b[0]):
            continue  # cyclic: the blades differ
        energy = [float(np.real(np.conj(b[0][s]) @ m1[np.ix_(s, s)] @ b[0][s])) for s in (lag, flap)]
        out.append([float(lam[k].imag), energy[0] / sum(energy)])
    return out


def extrapolated(meshes, count, **kw):
    """Richardson (h^4) over three meshes doubling: the last extrapolation and the
    difference of the two (the reference's own error)."""
    f = [rotor(k, **kw)[:count] for k in meshes]
    e1 = f[1] + (f[1] - f[0]) / 15
    e2 = f[2] + (f[2] - f[1]) / 15
    return e2, float(np.max(np.abs(e2 - e1) / e2))


# The Bo105 blades of models/bo105_elastic.toml at 2.5 deg precone on the hub (8.7 kg m^2) and a
# condensed drive train (k_DT, J_DT: the fit of examples/bo105_precone.rs, rounded as here).
BO105 = {
    "stations": [0.2, 4.91],
    "mass": [5.5634, 5.5634],
    "ei_lag": [96555.0, 96555.0],
    "ei_flap": [33205.0, 33205.0],
    "pitch": [[0.0, 0.0]],
    "precone": float(np.radians(2.5)),
    "speed": 44.4,
    "blades": 4,
    "hub_inertia": 8.7,
}
BO105_DRIVE_TRAIN = (4.57385022e5, 201.345040)  # N m/rad, kg m^2


def main():
    OUT.mkdir(exist_ok=True)
    result = {"case": dict(CASE), "spectra": {}}
    for spring in (0.0, 2.0e5):
        e2, err = extrapolated((4, 8, 16), 12, hub_spring=spring)
        result["spectra"][str(spring)] = {"omega": list(e2), "own_error": err}
        print(f"hub spring {spring}: omega (rad/s) = {np.array2string(e2, precision=10)}; own error {err:.1e}")
    (OUT / "precone_rotor.json").write_text(json.dumps(result, indent=1))
    CASE.update(BO105)
    e2, err = extrapolated((16, 32, 64), 12, hub_spring=0.0, drive_train=BO105_DRIVE_TRAIN)
    shares = collective_lag_shares(32, 150.0, hub_spring=0.0, drive_train=BO105_DRIVE_TRAIN)
    bo105 = {"case": dict(CASE), "drive_train": BO105_DRIVE_TRAIN, "omega": list(e2), "own_error": err,
             "collective_lag_share": shares}
    print(f"Bo105 condensed: collective (omega, lag share) = {shares}")
    print(f"Bo105 condensed: omega (rad/s) = {np.array2string(e2, precision=10)}; own error {err:.1e}")
    (OUT / "precone_bo105.json").write_text(json.dumps(bo105, indent=1))


if __name__ == "__main__":
    main()
