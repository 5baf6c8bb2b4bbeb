//! Checks of the lag-flap-torsion branch against closed forms, the
//! 8-state lag-flap branch, a published-data reference and an independent
//! finite-element model (below).

use super::super::blade::{Bending, Blade, Root};
use super::super::frequencies::blade_frequencies;
use super::fixtures::{blade, hermite, torsion_blade, uh60a_offset_blade};
use super::{
    coupled_blade_frequencies, coupled_modes_below, BladeTorsion, CoupledBlade, CoupledBranch,
    TorsionSection,
};
use std::f64::consts::PI;

const LAG: [f64; 3] = [4.0e6, 2.5e6, 1.0e6];
const FLAP: [f64; 3] = [6.0e5, 3.0e5, 1.5e5];
const HINGED: Root = Root::Hinged { spring: 2.0e4 };
const OMEGA_ROT: f64 = 27.0;

/// `blade` with the same torsion section over every interval.
fn uniform_torsion(
    b: CoupledBlade,
    section: TorsionSection,
    root_spring: Option<f64>,
) -> CoupledBlade {
    let n = b.lag().intervals().len();
    b.with_torsion(BladeTorsion {
        sections: vec![[section; 2]; n],
        root_spring,
    })
    .unwrap()
}

/// e = 0 on a uniform blade at constant pitch, torsion clamped at the
/// root: the spectrum is the 8-state lag-flap spectrum (same blade without
/// torsion, its own tests) union the clamped-free torsion closed form
/// omega_k^2 = (GJ / I_p) ((2k - 1) pi / 2L)^2 + Omega^2 c_p cos(2 theta) / I_p.
/// 1e-9 relative: both sides are exact to rounding (transfers to 1e-13,
/// Brent to 4 ulps; the closed form is exact).
#[test]
fn zero_offset_spectrum_is_bending_union_torsion() {
    let (l, m, theta) = (5.0, 10.0, 0.3);
    let beam = |ei| Blade::uniform(0.4, l, m, ei, Root::Clamped).unwrap();
    let bending = CoupledBlade::new(beam(3.0e6), beam(4.0e5), vec![[theta; 2]]).unwrap();
    let section = TorsionSection {
        rigidity: 1.0e5,
        polar: 0.12,
        propeller: 0.09,
        mass_offset: 0.0,
    };
    let b = uniform_torsion(bending.clone(), section, None);
    let count = 10;
    let mut want = coupled_blade_frequencies(&bending, OMEGA_ROT, count);
    for k in 1..=count {
        let beta = (2 * k - 1) as f64 * PI / (2.0 * l);
        let w2 = section.rigidity / section.polar * beta * beta
            + OMEGA_ROT * OMEGA_ROT * section.propeller * (2.0 * theta).cos() / section.polar;
        want.push(w2.sqrt());
    }
    want.sort_by(f64::total_cmp);
    want.truncate(count);
    let got = coupled_blade_frequencies(&b, OMEGA_ROT, count);
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g - w).abs() < 1e-9 * w,
            "mode {i}: {g} against {w}\n{got:?}\n{want:?}"
        );
    }
}

/// e = 0 on the tapered, pitched fixture (hinged lag, torsion on a spring):
/// torsion does not load the hub, so the hub torque is the 8-state one
/// (1e-10 relative, as the 8-state branch against the scalar one).
#[test]
fn zero_offset_hub_torque_is_the_lag_flap_one() {
    let bending = blade(
        [LAG, FLAP],
        [HINGED, Root::Clamped],
        [[0.35, 0.2], [0.2, -0.1]],
    );
    let b = torsion_blade(bending.clone(), [0.0; 3], Some(3.0e4));
    let mut with = CoupledBranch::new(&b, OMEGA_ROT, 100.0);
    let mut without = CoupledBranch::new(&bending, OMEGA_ROT, 100.0);
    for omega in [0.5, 17.0, 45.0, 130.0, 410.0, 900.0] {
        let (c, s) = (
            with.hub_contribution(omega),
            without.hub_contribution(omega),
        );
        assert!(
            (c.stiffness - s.stiffness).abs() < 1e-10 * s.stiffness.abs(),
            "{omega}: {} against {}",
            c.stiffness,
            s.stiffness
        );
    }
}

/// The flap-torsion frequencies (Hz) of the UH-60A blade at 27 rad/s: the
/// held-hub spectrum without the lag family (at zero pitch lag does not
/// couple; its frequencies from the scalar lag solver are removed).
fn flap_torsion_hz(b: &CoupledBlade, count: usize) -> Vec<f64> {
    let all = coupled_blade_frequencies(b, OMEGA_ROT, count + 8);
    let lag = blade_frequencies(b.lag(), Bending::Lag, OMEGA_ROT, count + 8);
    let out: Vec<f64> = all
        .into_iter()
        .filter(|w| lag.iter().all(|l| (l - w).abs() > 1e-7 * w))
        .take(count)
        .map(|w| w / (2.0 * PI))
        .collect();
    assert_eq!(out.len(), count);
    out
}

/// Against an independent Hermite FEM of the whole blade (the `blade`
/// function of tests/reference/coupled_refs.py: cubic v, w, phi, exact
/// tension, 2, 4 and 8 elements per station interval, Richardson; its own
/// error estimate below 3e-7 on these modes): six flap-torsion frequencies
/// (Hz) with the Yeo c.g. offsets and without them, to 1e-6. (An earlier
/// reference with a trapezoidal tension sat 2e-6 to 8e-6 low on the flap
/// modes; this test and the scalar flap solver found it.) The offset case is
/// also held to the FEM of this module, 8 elements per interval, to 1e-6
/// (its h^4 error: 9e-7 and 1e-7 at 4 and 8 per interval on the sixth mode,
/// measured).
#[test]
fn uh60a_flap_torsion_matches_the_reference() {
    let with = [
        4.4476212, 12.1954175, 20.8498357, 22.3316520, 34.1734927, 49.1944839,
    ];
    let without = [
        4.4476224, 12.2008795, 21.5661797, 21.6327907, 33.8816918, 49.2637653,
    ];
    let blade = uh60a_offset_blade(1.0);
    let got_with = flap_torsion_hz(&blade, 6);
    let got_without = flap_torsion_hz(&uh60a_offset_blade(0.0), 6);
    for i in 0..6 {
        for (g, w) in [(got_with[i], with[i]), (got_without[i], without[i])] {
            assert!((g - w).abs() < 1e-6 * w, "mode {i}: {g} against {w}");
        }
    }
    // The FEM spectrum holds the lag modes too: match each TMM value to
    // its nearest FEM value.
    let fem: Vec<f64> = Fem::new(&blade, OMEGA_ROT, 8)
        .held_eigenvalues()
        .iter()
        .take(12)
        .map(|v| v.sqrt() / (2.0 * PI))
        .collect();
    for (i, g) in got_with.iter().enumerate() {
        let nearest = fem.iter().fold(f64::INFINITY, |n, f| {
            if (f - g).abs() < (n - g).abs() {
                *f
            } else {
                n
            }
        });
        assert!(
            (g - nearest).abs() < 1e-6 * g,
            "mode {i}: {g} against FEM {nearest}"
        );
    }
}

/// An independent finite-element model of a blade with torsion and its hub
/// rotation psi: cubic Hermite functions for v, w and phi (node dofs
/// v, v', w, w', phi, phi'), `per_interval` equal elements per station
/// interval, the energies of lft-math (module docs of `coupled`) by 6-point
/// Gauss per element (exact for the polynomial parts; theta enters through
/// sin and cos), root v = w = 0, each slope clamped or on its hinge spring,
/// phi clamped or on the pitch-link spring; psi the last dof, with the
/// mass couplings int m r N_v and -int m e r sin(theta) N_phi and the rigid
/// inertia int m r^2.
struct Fem {
    k: Vec<Vec<f64>>,
    m: Vec<Vec<f64>>,
}

impl Fem {
    fn new(b: &CoupledBlade, omega_rot: f64, per_interval: usize) -> Self {
        use super::super::gauss::GaussRule;
        let o2 = omega_rot * omega_rot;
        let r0 = b.lag().root_radius();
        let mut elements = Vec::new();
        for (i, iv) in b.lag().intervals().iter().enumerate() {
            let h = iv.length() / per_interval as f64;
            elements.extend((0..per_interval).map(|e| (i, iv.x0 + e as f64 * h, h)));
        }
        let nodes = elements.len() + 1;
        let n = 6 * nodes + 1;
        let psi = n - 1;
        let (mut k, mut m) = (vec![vec![0.0; n]; n], vec![vec![0.0; n]; n]);
        let rule = GaussRule::new(6);
        for (e, &(i, x0, h)) in elements.iter().enumerate() {
            let iv = &b.lag().intervals()[i];
            for (xi, wt) in rule.nodes.iter().zip(&rule.weights) {
                let x = x0 + xi * h;
                let dx = wt * h;
                let [f, d1, d2] = hermite(*xi, h);
                let (mass, r) = (iv.mass_at(x), r0 + x);
                let t = b.lag().tension(omega_rot, x);
                let tensor = b.tensor_in(i, x);
                let theta = b.pitch_in(i, x);
                let (s, c) = theta.sin_cos();
                let sec = b.torsion_in(i, x).unwrap();
                let me = mass * sec.mass_offset;
                // Field f (0 v, 1 w, 2 phi), Hermite function a: global dof.
                let dof = |field: usize, a: usize| 6 * (e + a / 2) + 2 * field + a % 2;
                for a in 0..4 {
                    for q in 0..4 {
                        let mut add_k = |p: usize, q_field: usize, v: f64| {
                            k[dof(p, a)][dof(q_field, q)] += v * dx;
                        };
                        // Bending, tension, centrifugal softening of v.
                        for (d, row) in tensor.iter().enumerate() {
                            for (g, e) in row.iter().enumerate() {
                                add_k(d, g, e * d2[a] * d2[q]);
                            }
                            add_k(d, d, t * d1[a] * d1[q]);
                        }
                        add_k(0, 0, -o2 * mass * f[a] * f[q]);
                        // Torsion and propeller moment.
                        add_k(
                            2,
                            2,
                            sec.rigidity * d1[a] * d1[q]
                                + o2 * sec.propeller * (2.0 * theta).cos() * f[a] * f[q],
                        );
                        // Omega^2 m e [r phi (w' c - v' s) + s v phi], both orders.
                        let cross_w = o2 * me * r * c * f[a] * d1[q];
                        let cross_v = o2 * me * (s * f[a] * f[q] - r * s * f[a] * d1[q]);
                        add_k(2, 1, cross_w);
                        add_k(2, 0, cross_v);
                        k[dof(1, q)][dof(2, a)] += cross_w * dx;
                        k[dof(0, q)][dof(2, a)] += cross_v * dx;
                        // Mass: m |u|^2 + I_p phi^2 + 2 m e phi (w c - v s).
                        let ff = f[a] * f[q] * dx;
                        m[dof(0, a)][dof(0, q)] += mass * ff;
                        m[dof(1, a)][dof(1, q)] += mass * ff;
                        m[dof(2, a)][dof(2, q)] += sec.polar * ff;
                        for (field, coef) in [(1, me * c), (0, -me * s)] {
                            m[dof(2, a)][dof(field, q)] += coef * ff;
                            m[dof(field, q)][dof(2, a)] += coef * ff;
                        }
                    }
                    // Hub rotation: v_t + r psi_t and -m e r s phi psi.
                    let (pv, pp) = (mass * r * f[a] * dx, -me * r * s * f[a] * dx);
                    for (field, v) in [(0, pv), (2, pp)] {
                        m[psi][dof(field, a)] += v;
                        m[dof(field, a)][psi] += v;
                    }
                }
                m[psi][psi] += mass * r * r * dx;
            }
        }
        // Root: v, w held; slopes and phi clamped or on springs.
        let mut removed = vec![0, 2];
        let springs = [(1, b.lag().root()), (3, b.flap().root())];
        for (d, root) in springs {
            match root {
                Root::Clamped => removed.push(d),
                Root::Hinged { spring } => k[d][d] += spring,
            }
        }
        match b.torsion().unwrap().root_spring {
            None => removed.push(4),
            Some(spring) => k[4][4] += spring,
        }
        let kept: Vec<usize> = (0..n).filter(|p| !removed.contains(p)).collect();
        let select = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
            kept.iter()
                .map(|&p| kept.iter().map(|&q| a[p][q]).collect())
                .collect()
        };
        Fem {
            k: select(&k),
            m: select(&m),
        }
    }

    /// Number of blade dofs (psi is the last).
    fn blade_dofs(&self) -> usize {
        self.k.len() - 1
    }

    /// Held-hub eigenvalues omega^2, ascending (psi removed).
    fn held_eigenvalues(&self) -> Vec<f64> {
        use crate::linalg::symmetric::{symmetric_definite_eigenvalues, Dense};
        let n = self.blade_dofs();
        let k = Dense::from_fn(n, |i, j| self.k[i][j]);
        let m = Dense::from_fn(n, |i, j| self.m[i][j]);
        symmetric_definite_eigenvalues(&k, &m).unwrap()
    }

    /// Hub torque per unit hub rotation: (K - omega^2 M) condensed on psi.
    fn hub_stiffness(&self, omega: f64) -> f64 {
        let n = self.blade_dofs();
        let w2 = omega * omega;
        let mut a: Vec<f64> = (0..n * n)
            .map(|p| self.k[p / n][p % n] - w2 * self.m[p / n][p % n])
            .collect();
        let coupling: Vec<f64> = (0..n).map(|i| -w2 * self.m[i][n]).collect();
        let mut x = coupling.clone();
        super::super::dense::lu_solve(n, &mut a, &mut x, 1);
        -w2 * self.m[n][n] - coupling.iter().zip(&x).map(|(c, x)| c * x).sum::<f64>()
    }
}

/// The tapered fixture with pitch and offset: lag hinged on a spring, flap
/// clamped, torsion on a pitch-link spring; and all clamped.
fn pitched_offset_blades() -> [CoupledBlade; 2] {
    let pitch = [[0.35, 0.2], [0.2, -0.1]];
    [
        torsion_blade(
            blade([LAG, FLAP], [HINGED, Root::Clamped], pitch),
            [0.04, -0.02, 0.06],
            Some(3.0e4),
        ),
        torsion_blade(
            blade([LAG, FLAP], [Root::Clamped, Root::Clamped], pitch),
            [-0.03, 0.05, 0.02],
            None,
        ),
    ]
}

/// Held-hub frequencies with pitch and offset against the FEM, first 8
/// modes, to 1e-6. 40 elements per interval: the FEM error falls as h^4
/// (measured 3.1e-6, 1.9e-7 on the eighth mode at 20, 40 per interval)
/// and the rounding of its eigenvalues grows like the condition (L/h)^4
/// (4.2e-7 on the first, hinged mode at 40, 2.7e-9 at 20).
#[test]
fn pitched_offset_spectrum_matches_fem() {
    let [a, b] = pitched_offset_blades();
    for b in [a, b, soft_torsion_blade()] {
        let tmm = coupled_blade_frequencies(&b, OMEGA_ROT, 8);
        let fem = Fem::new(&b, OMEGA_ROT, 40).held_eigenvalues();
        for (i, (t, f)) in tmm.iter().zip(&fem).enumerate() {
            let f = f.sqrt();
            assert!(
                (t - f).abs() < 1e-6 * f,
                "mode {i}: {t} against FEM {f}\n{tmm:?}"
            );
        }
    }
}

/// The tapered fixture with a soft torsion (GJ 1200 -> 800 N m^2, so
/// that a segment of the lag-flap mesh, clamped, has torsion frequencies
/// far below the mesh limit) and a large offset (eps = |e| sqrt(m / I_p)
/// up to 0.9), pitched, lag hinged, torsion on a spring.
fn soft_torsion_blade() -> CoupledBlade {
    let b = blade(
        [LAG, FLAP],
        [HINGED, Root::Clamped],
        [[0.35, 0.2], [0.2, -0.1]],
    );
    let section = |k: usize| TorsionSection {
        rigidity: [1.2e3, 1.0e3, 0.8e3][k],
        polar: [0.15, 0.125, 0.10][k],
        propeller: [0.12, 0.10, 0.08][k],
        mass_offset: [0.1, -0.08, 0.1][k],
    };
    b.with_torsion(BladeTorsion {
        sections: vec![[section(0), section(1)], [section(1), section(2)]],
        root_spring: Some(500.0),
    })
    .unwrap()
}

/// The Wittrick-Williams count (held hub, from `coupled_modes_below` and
/// the hub contribution) equals the number of FEM eigenvalues below omega,
/// below the first and between each pair of the first 13 FEM frequencies
/// that lie more than 2 % apart (at their geometric mean, so at least 1 %
/// from both: the FEM error, below 1e-4 there, cannot move one across).
/// This checks the segment mesh bound: a segment with a clamped-clamped
/// frequency below omega would be missed by the count (the soft-torsion
/// blade fails without the torsion bound).
#[test]
fn count_matches_fem_eigenvalue_count() {
    let [a, b] = pitched_offset_blades();
    for b in [a, b, soft_torsion_blade()] {
        let fem: Vec<f64> = Fem::new(&b, OMEGA_ROT, 20)
            .held_eigenvalues()
            .iter()
            .map(|v| v.sqrt())
            .collect();
        let mut trials = vec![(0.5 * fem[0], 0)];
        trials.extend(
            (0..12)
                .filter(|&i| fem[i + 1] > 1.02 * fem[i])
                .map(|i| ((fem[i] * fem[i + 1]).sqrt(), i + 1)),
        );
        let mut branch = CoupledBranch::new(&b, OMEGA_ROT, 10.0);
        for (omega, want) in trials {
            assert_eq!(coupled_modes_below(&b, OMEGA_ROT, omega), want, "{omega}");
            assert_eq!(branch.hub_contribution(omega).poles, want, "{omega}");
        }
    }
}

/// The hub torque with pitch and offset against the FEM condensed on psi,
/// Richardson-extrapolated from 20 and 40 elements per interval (error
/// h^4: 5.6e-6 and 3.6e-7 at 800 rad/s, measured), to 1e-6, at
/// frequencies away from the zeros and poles of D (where a relative
/// comparison loses its meaning); and the rigid limit
/// D / (-omega^2) -> int m r^2 (`Blade::axis_inertia`, an independent
/// quadrature) to 1e-9 at 5e-6 rad/s (the correction is O((omega /
/// omega_1)^2), 1.6e-9 at 5e-4 rad/s with the hinged lag mode at
/// 12.5 rad/s, measured), and
/// the dynamic mass at 0 to 1e-7 (the difference quotient's error).
#[test]
fn hub_torque_matches_fem_and_rigid_inertia() {
    for b in pitched_offset_blades() {
        let (coarse, fine) = (Fem::new(&b, OMEGA_ROT, 20), Fem::new(&b, OMEGA_ROT, 40));
        let mut branch = CoupledBranch::new(&b, OMEGA_ROT, 100.0);
        for omega in [3.0, 17.0, 64.0, 130.0, 270.0, 400.0, 600.0, 800.0] {
            let (c, f) = (coarse.hub_stiffness(omega), fine.hub_stiffness(omega));
            let f = f + (f - c) / 15.0;
            let t = branch.hub_contribution(omega).stiffness;
            assert!(
                (t - f).abs() < 1e-6 * f.abs(),
                "{omega}: {t} against FEM {f}"
            );
        }
        let inertia = b.lag().axis_inertia();
        let omega = 5e-6;
        let ratio = branch.hub_contribution(omega).stiffness / (-omega * omega * inertia);
        assert!((ratio - 1.0).abs() < 1e-9, "{ratio}");
        let mass = branch.hub_dynamic_mass(0.0);
        assert!(
            (mass / inertia - 1.0).abs() < 1e-7,
            "{mass} against {inertia}"
        );
    }
}

/// Symmetries (derived from the energies): every offset term is linear in
/// e and in phi, so (e, phi) -> (-e, -phi) leaves them unchanged and the
/// held-hub spectrum and hub torque are even in e at any pitch, not only
/// at zero pitch; (theta, v, psi) -> (-theta, -v, -psi) flips sin theta,
/// the off-diagonal of E and every lag coupling together, so they are
/// even in theta too. 1e-10: both sides are solved to rounding (the
/// meshes are the same, the data differ in sign only).
#[test]
fn spectrum_is_even_in_offset_and_in_pitch() {
    let offset = [0.04, -0.02, 0.06];
    let case = |pitch: [[f64; 2]; 2], sign: f64| {
        torsion_blade(
            blade([LAG, FLAP], [HINGED, Root::Clamped], pitch),
            offset.map(|e| sign * e),
            Some(3.0e4),
        )
    };
    let pitch = [[0.35, 0.2], [0.2, -0.1]];
    let flipped = pitch.map(|p| p.map(|t| -t));
    for (a, b) in [
        (case([[0.0; 2]; 2], 1.0), case([[0.0; 2]; 2], -1.0)),
        (case(pitch, 1.0), case(pitch, -1.0)),
        (case(pitch, 1.0), case(flipped, 1.0)),
    ] {
        let (fa, fb) = (
            coupled_blade_frequencies(&a, OMEGA_ROT, 8),
            coupled_blade_frequencies(&b, OMEGA_ROT, 8),
        );
        for (x, y) in fa.iter().zip(&fb) {
            assert!((x - y).abs() < 1e-10 * x, "{fa:?}\n{fb:?}");
        }
        let (mut ba, mut bb) = (
            CoupledBranch::new(&a, OMEGA_ROT, 100.0),
            CoupledBranch::new(&b, OMEGA_ROT, 100.0),
        );
        for omega in [17.0, 130.0, 480.0] {
            let (x, y) = (ba.hub_contribution(omega), bb.hub_contribution(omega));
            assert!(
                (x.stiffness - y.stiffness).abs() < 1e-10 * x.stiffness.abs(),
                "{omega}"
            );
            assert_eq!(x.poles, y.poles);
        }
    }
    // The offset matters with pitch: the spectrum is not that of e = 0.
    let zero = coupled_blade_frequencies(&case(pitch, 0.0), OMEGA_ROT, 8);
    let with = coupled_blade_frequencies(&case(pitch, 1.0), OMEGA_ROT, 8);
    assert!(zero
        .iter()
        .zip(&with)
        .any(|(z, w)| (z - w).abs() > 1e-4 * w));
}

/// The hub torque from the root stiffness, all roots clamped: the hub
/// rotation as a rigid root motion rho = (r0, 0, 0, 1, 0) on
/// (v, w, phi, v', w') (it does not twist the blade), so
/// D = rho^T R rho + r0 T(0) as without torsion (the prestress work of the
/// tension; the offset terms of the potential cancel under v -> v + r psi).
/// 1e-8 of the largest term: the total form cancels terms of the size of R.
#[test]
fn hub_torque_is_the_rigid_root_motion_on_the_root_stiffness() {
    let [_, b] = pitched_offset_blades();
    let mut branch = CoupledBranch::new(&b, OMEGA_ROT, 100.0);
    let r0 = b.lag().root_radius();
    let rho = [r0, 0.0, 0.0, 1.0, 0.0];
    for omega in [17.0, 64.0, 130.0, 270.0, 600.0] {
        let d = branch.hub_contribution(omega).stiffness;
        let r = branch.root_stiffness(omega);
        assert_eq!(r.len(), 5);
        let mut total = r0 * b.lag().tension(OMEGA_ROT, 0.0);
        let mut size = total.abs();
        for (i, row) in r.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                total += rho[i] * v * rho[j];
                size = size.max((rho[i] * v * rho[j]).abs());
                assert!((v - r[j][i]).abs() <= 1e-12 * size.max(v.abs()), "symmetry");
            }
        }
        assert!(
            (d - total).abs() < 1e-8 * size,
            "{omega}: {d} against {total}"
        );
    }
}
