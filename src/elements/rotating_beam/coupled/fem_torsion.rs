//! The torsion and mass-axis-offset terms of the coupled element (see the
//! module docs of `coupled::fem` for the matrices and of `coupled` for the
//! energies they come from).

use super::element::{CoupledElement, FLAP_SLOTS, LAG_SLOTS, TORSION_SLOTS};
use super::TorsionSection;

/// What the torsion terms need at one quadrature point of an element.
pub(super) struct TorsionPoint {
    /// Hermite functions N at the point.
    pub n: [f64; 4],
    /// Their x-derivatives N'.
    pub d1: [f64; 4],
    /// Quadrature weight times the piece length, m.
    pub dx: f64,
    /// Mass per length, kg/m.
    pub mass: f64,
    /// Distance r = r0 + x from the rotor axis, m.
    pub radius: f64,
    /// Structural pitch theta, rad.
    pub pitch: f64,
    /// Omega^2, (rad/s)^2.
    pub omega2: f64,
}

/// Adds the point's torsion and offset contributions to the element:
/// I_p N N^T and the offset inertia m e (cos theta, -sin theta) N N^T
/// between flap, lag and torsion (the kinetic cross term
/// m e phi_t (w_t cos theta - v_t sin theta)); GJ N' N'^T and the propeller
/// stiffness Omega^2 c_p cos(2 theta) N N^T; the centrifugal offset terms of
/// Omega^2 m e [r phi (w' cos theta - v' sin theta) + sin theta v phi]; and
/// the hub coupling -m e r sin theta N of the torsion slots.
pub(super) fn add_torsion_terms(
    e: &mut CoupledElement,
    section: &TorsionSection,
    p: &TorsionPoint,
) {
    let (sin, cos) = p.pitch.sin_cos();
    let offset_mass = p.mass * section.mass_offset;
    let propeller = p.omega2 * section.propeller * (2.0 * p.pitch).cos();
    let centrifugal = p.omega2 * offset_mass;
    for a in 0..4 {
        let (va, wa, ta) = (LAG_SLOTS[a], FLAP_SLOTS[a], TORSION_SLOTS[a]);
        for (b, &tb) in TORSION_SLOTS.iter().enumerate() {
            let nn = p.n[a] * p.n[b] * p.dx;
            let d1n = p.d1[a] * p.n[b] * p.dx;
            e.mass[ta][tb] += section.polar * nn;
            e.stiffness[ta][tb] += section.rigidity * p.d1[a] * p.d1[b] * p.dx + propeller * nn;
            let (flap_mass, lag_mass) = (offset_mass * cos * nn, -offset_mass * sin * nn);
            let flap_stiffness = centrifugal * p.radius * cos * d1n;
            let lag_stiffness = centrifugal * sin * (nn - p.radius * d1n);
            for (row, mass, stiffness) in [
                (wa, flap_mass, flap_stiffness),
                (va, lag_mass, lag_stiffness),
            ] {
                e.mass[row][tb] += mass;
                e.mass[tb][row] += mass;
                e.stiffness[row][tb] += stiffness;
                e.stiffness[tb][row] += stiffness;
            }
        }
        e.hub_coupling[ta] -= offset_mass * p.radius * sin * p.n[a] * p.dx;
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::blade::{Bending, Blade, Root};
    use super::super::super::fem::assemble_blade;
    use super::super::super::frequencies::blade_frequencies;
    use super::super::super::sturm;
    use super::super::fem::tests::{frequency_deviation, modes, union};
    use super::super::fem::{
        assemble_coupled_blade, assemble_coupled_collective, coupled_fem_frequencies, Component,
        CoupledMatrices,
    };
    use super::super::fixtures::uh60a_offset_blade;
    use super::super::fixtures::{blade, torsion_blade};
    use super::super::{BladeTorsion, CoupledBlade, TorsionSection};
    use crate::linalg::symmetric::{Dense, StandardForm};
    use std::f64::consts::PI;

    /// Uniform test blade: root radius 0.5 m, length 5 m, 10 kg/m, EI_lag
    /// 6e5, EI_flap 2e5 N m^2, lag clamped and flap hinged, constant pitch.
    const R0: f64 = 0.5;
    const LENGTH: f64 = 5.0;
    const MASS: f64 = 10.0;
    const PITCH: f64 = 0.2;
    /// Its uniform torsion: GJ, I_p, propeller coefficient (low GJ, so that
    /// torsion modes fall among the bending modes).
    const GJ: f64 = 2.0e3;
    const POLAR: f64 = 0.15;
    const PROPELLER: f64 = 0.1;
    const OMEGA_ROT: f64 = 27.0;

    fn uniform_bending() -> CoupledBlade {
        let beam = |ei, root| Blade::uniform(R0, LENGTH, MASS, ei, root).unwrap();
        CoupledBlade::new(
            beam(6.0e5, Root::Clamped),
            beam(2.0e5, Root::Hinged { spring: 0.0 }),
            vec![[PITCH, PITCH]],
        )
        .unwrap()
    }

    fn uniform_torsion(offset: f64, root_spring: Option<f64>) -> CoupledBlade {
        let section = TorsionSection {
            rigidity: GJ,
            polar: POLAR,
            propeller: PROPELLER,
            mass_offset: offset,
        };
        uniform_bending()
            .with_torsion(BladeTorsion {
                sections: vec![[section; 2]],
                root_spring,
            })
            .unwrap()
    }

    /// omega^2 of the uniform torsion rod for wavenumber beta: -GJ phi'' +
    /// Omega^2 c_p cos(2 theta) phi = omega^2 I_p phi with phi = cos(beta (L - x)).
    fn torsion_omega(beta: f64) -> f64 {
        ((GJ * beta * beta + OMEGA_ROT * OMEGA_ROT * PROPELLER * (2.0 * PITCH).cos()) / POLAR)
            .sqrt()
    }

    /// Wavenumbers of the spring-restrained rod, free at the tip: phi =
    /// cos(beta (L - x)) has phi'(L) = 0, and the root condition
    /// GJ phi'(0) = k phi(0) (the boundary term of the variation) reads
    /// beta sin(beta L) = (k / GJ) cos(beta L). Root n lies in
    /// ((n - 1) pi / L, (n - 1/2) pi / L), where that difference changes
    /// sign: bisection to the last bit.
    fn spring_wavenumbers(k: f64, count: usize) -> Vec<f64> {
        let f = |b: f64| b * (b * LENGTH).sin() - k / GJ * (b * LENGTH).cos();
        (1..=count)
            .map(|n| {
                let (mut lo, mut hi) = (
                    (n as f64 - 1.0) * PI / LENGTH,
                    (n as f64 - 0.5) * PI / LENGTH,
                );
                let sign = f(hi).signum();
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid).signum() == sign {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                0.5 * (lo + hi)
            })
            .collect()
    }

    /// Without offset, torsion is its own family: the frequencies are the
    /// bending-only FEM's (same blade without torsion) merged with the
    /// closed forms of the uniform torsion rod, clamped
    /// (beta_k = (2k - 1) pi / 2L) and on a pitch-link spring (k L / GJ = 2,
    /// the tan-equation of `spring_wavenumbers`). Each mode is pure bending
    /// or pure torsion in its kinetic shares.
    #[test]
    fn zero_offset_adds_the_torsion_rod_closed_form() {
        const COUNT: usize = 12;
        let bending = coupled_fem_frequencies(&uniform_bending(), OMEGA_ROT, 80, COUNT);
        let spring = 2.0 * GJ / LENGTH;
        let clamped: Vec<f64> = (1..=COUNT)
            .map(|k| torsion_omega((2 * k - 1) as f64 * PI / (2.0 * LENGTH)))
            .collect();
        let restrained: Vec<f64> = spring_wavenumbers(spring, COUNT)
            .into_iter()
            .map(torsion_omega)
            .collect();
        for (root_spring, rod) in [(None, clamped), (Some(spring), restrained)] {
            let torsion_blade = uniform_torsion(0.0, root_spring);
            let got = coupled_fem_frequencies(&torsion_blade, OMEGA_ROT, 80, COUNT);
            let expect = union(&bending, &rod, COUNT);
            let torsion_modes = expect.iter().filter(|f| rod.contains(f)).count();
            let d = frequency_deviation(&got, &expect);
            eprintln!("e = 0, root spring {root_spring:?}: {torsion_modes} torsion modes of {COUNT}, max relative deviation {d:.1e}");
            assert!(torsion_modes >= 3, "{expect:?}");
            // 1e-8: cubic Hermite on the second-order torsion equation
            // converges as h^6 in the eigenvalue (~1e-10 here for the
            // third torsion mode at 80 elements); the bending modes are the
            // same matrices as the reference's.
            assert!(d < 1e-8, "{got:?} vs {expect:?}");
            let fe = assemble_coupled_blade(&torsion_blade, OMEGA_ROT, 20);
            let (_, shapes) = modes(&fe);
            for q in &shapes[..COUNT] {
                let [lag, flap, torsion] = fe.kinetic_shares(q);
                assert!((lag + flap + torsion - 1.0).abs() < 1e-12);
                // 1e-12: decoupled blocks leave only eigenvector rounding.
                assert!(torsion.min(1.0 - torsion) < 1e-12, "{lag} {flap} {torsion}");
            }
        }
    }

    /// The UH-60A flap-torsion family at 27 rad/s, zero pitch, 200
    /// elements, against the independent Python FEM of the equations (Hz;
    /// 4 and 8 Hermite elements per station interval agreeing to 1e-6), with
    /// the Yeo c.g. offsets, reversed (the spectrum is even in e at zero
    /// pitch) and without them. The lag modes, which the zero pitch leaves
    /// alone, are those of the scalar lag FEM on the same mesh and are
    /// removed.
    ///
    /// The reference is the independent Hermite FEM of
    /// tests/reference/coupled_refs.py (exact tension, Richardson over 2, 4
    /// and 8 elements per interval, its error below 3e-7). The family is
    /// checked three ways: without offset against the TMM flap modes and the
    /// reference's torsion; with it against the reference to 1e-6; and the
    /// offset's effect, each mode's deviation from the reference with the
    /// offset minus without, to 5e-7 on the modes that keep their character
    /// (1, 2, 5, 6; 3 and 4 are the veering flap 3 - torsion 1 pair).
    #[test]
    fn uh60a_flap_torsion_family() {
        const WITH_OFFSET: [f64; 6] = [
            4.4476212, 12.1954175, 20.8498357, 22.3316520, 34.1734927, 49.1944839,
        ];
        const WITHOUT: [f64; 6] = [
            4.4476224, 12.2008795, 21.5661797, 21.6327907, 33.8816918, 49.2637653,
        ];
        const ELEMENTS: usize = 200;
        let plain = uh60a_offset_blade(0.0);
        let lag_fe = assemble_blade(plain.lag(), Bending::Lag, 27.0, ELEMENTS);
        let lag = sturm::frequencies(&lag_fe.stiffness, &lag_fe.mass, 8, 3.0);
        let family = |blade: &CoupledBlade| -> Vec<f64> {
            coupled_fem_frequencies(blade, 27.0, ELEMENTS, 14)
                .into_iter()
                // 1e-6: the two solvers' rounding on the lag modes (5e-7
                // on lag 1, conditioned by the stiff lag spring); the
                // nearest other mode is 3 % away.
                .filter(|f| lag.iter().all(|l| (f - l).abs() > 1e-6 * l))
                .map(|f| f / (2.0 * PI))
                .take(6)
                .collect()
        };
        let relative = |got: &[f64], expect: &[f64]| -> Vec<f64> {
            got.iter().zip(expect).map(|(g, e)| (g - e) / e).collect()
        };
        let without = family(&plain);
        let flap_tmm: Vec<f64> = blade_frequencies(plain.flap(), Bending::Flap, 27.0, 3)
            .iter()
            .map(|f| f / (2.0 * PI))
            .collect();
        let d_tmm = frequency_deviation(&[without[0], without[1], without[3]], &flap_tmm);
        let d_torsion = frequency_deviation(&without[2..3], &WITHOUT[2..3]);
        eprintln!("UH-60A, no offset: {without:.6?} Hz, flap vs TMM {d_tmm:.1e}, torsion vs reference {d_torsion:.1e}");
        // 1e-6: the FEM's own error at 200 elements (3e-7 on flap 3).
        assert!(
            d_tmm < 1e-6 && d_torsion < 1e-6,
            "{without:?} vs {flap_tmm:?}"
        );
        let with = family(&uh60a_offset_blade(1.0));
        let reversed = family(&uh60a_offset_blade(-1.0));
        // 1e-10: the same spectrum up to the eigen solver's rounding.
        assert!(
            frequency_deviation(&reversed, &with) < 1e-10,
            "{reversed:?} vs {with:?}"
        );
        let d = frequency_deviation(&with, &WITH_OFFSET);
        let (dev_with, dev_without) = (relative(&with, &WITH_OFFSET), relative(&without, &WITHOUT));
        let effect: Vec<f64> = dev_with
            .iter()
            .zip(&dev_without)
            .map(|(a, b)| a - b)
            .collect();
        let shown: Vec<String> = effect.iter().map(|v| format!("{v:.1e}")).collect();
        eprintln!("UH-60A, offset: {with:.6?} Hz, max relative deviation {d:.1e}, offset effect against the reference {shown:?}");
        assert!(d < 1e-6, "{with:?} vs {WITH_OFFSET:?}");
        for mode in [0, 1, 4, 5] {
            // 5e-7: the FEM's error at 200 elements on these modes (flap 4
            // at 34 Hz: 6e-7 from the TMM) and the reference's 7 digits.
            assert!(effect[mode].abs() < 5e-7, "mode {}: {effect:?}", mode + 1);
        }
    }

    /// The tapered fixture with pitch (0.3 -> 0.1 rad), a mass-axis offset
    /// (0.03, 0.02, -0.01 m) and a pitch-link spring: every mode couples lag,
    /// flap and torsion.
    fn offset_case() -> CoupledBlade {
        torsion_blade(
            blade(
                [[4.0e6, 2.5e6, 1.0e6], [6.0e5, 3.0e5, 1.5e5]],
                [Root::Hinged { spring: 2.0e4 }, Root::Clamped],
                [[0.3, 0.2], [0.2, 0.1]],
            ),
            [0.03, 0.02, -0.01],
            Some(4.0e4),
        )
    }

    /// The Hermite rate on the fourth-order bending part: observed order
    /// log2((f20 - f40) / (f40 - f80)) of modes 2-8 in [3.5, 4.5] (measured
    /// 3.97-4.47; the band allows for the pre-asymptotic term at 20
    /// elements), from above, with pitch, offset and torsion coupled. The
    /// torsion part alone would converge as h^6; coupled, the bending error
    /// leads.
    #[test]
    fn offset_blade_converges_as_h4() {
        let blade = offset_case();
        let f: Vec<Vec<f64>> = [20, 40, 80]
            .iter()
            .map(|&n| coupled_fem_frequencies(&blade, 27.0, n, 8))
            .collect();
        let fe = assemble_coupled_blade(&blade, 27.0, 20);
        let (_, shapes) = modes(&fe);
        let shares: Vec<[f64; 3]> = shapes[..8].iter().map(|q| fe.kinetic_shares(q)).collect();
        eprintln!("offset case: (lag, flap, torsion) shares {shares:.3?}");
        // Coupled: some mode is neither pure torsion nor without it.
        assert!(
            shares.iter().any(|s| s[2] > 0.01 && s[2] < 0.99),
            "{shares:?}"
        );
        for (mode, ((f20, f40), f80)) in f[0].iter().zip(&f[1]).zip(&f[2]).enumerate() {
            let (a, b) = (f20 - f40, f40 - f80);
            let order = (a / b).log2();
            eprintln!(
                "mode {}: {f20:.10} {f40:.10} {f80:.10}, order {order:.2}",
                mode + 1
            );
            if mode == 0 {
                // Mode 1, lag on its hinge spring, is converged already at 20
                // elements: the changes (2.5e-8 relative) are the rounding of
                // a pencil with lambda_max / lambda_1 ~ 1e8 (the stiff lag
                // beam at 80 elements), no order can be seen.
                assert!(a.abs() < 1e-7 * f20 && b.abs() < 1e-7 * f20, "{a} {b}");
                continue;
            }
            assert!(a > 0.0 && b > 0.0, "FEM converges from above: {a} {b}");
            assert!((3.5..=4.5).contains(&order), "mode {}: {order}", mode + 1);
        }
    }

    fn max_abs(a: &[Vec<f64>]) -> f64 {
        a.iter().flatten().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Held and collective matrices of the offset case are symmetric, and
    /// their mass matrices positive definite (Cholesky succeeds): the offset
    /// cross terms enter both triangles, and I_p > m e^2 holds.
    #[test]
    fn offset_matrices_are_symmetric_and_mass_definite() {
        let blade = offset_case();
        for fe in [
            assemble_coupled_blade(&blade, 27.0, 16),
            assemble_coupled_collective(&blade, 4, 300.0, 27.0, 16),
        ] {
            for a in [&fe.mass, &fe.stiffness] {
                let scale = max_abs(a);
                for (i, row) in a.iter().enumerate() {
                    for (j, value) in row.iter().enumerate().take(i) {
                        // 1e-15: the two triangles differ only in the order
                        // of the factors of each product.
                        assert!((value - a[j][i]).abs() <= 1e-15 * scale, "({i}, {j})");
                    }
                }
            }
            let n = fe.mass.len();
            assert!(StandardForm::new(&Dense::from_fn(n, |i, j| fe.mass[i][j])).is_ok());
            // The torsion slots are in use (a spring keeps phi(0)).
            assert!(fe.dof(0, Component::Torsion).is_some());
        }
    }

    /// Nodal vector of v = `lag`(x) and phi = `torsion`(x) (values and
    /// derivatives), zero hub rotation.
    fn interpolate(
        fe: &CoupledMatrices,
        lag: impl Fn(f64) -> [f64; 2],
        torsion: impl Fn(f64) -> [f64; 2],
    ) -> Vec<f64> {
        let mut q = vec![0.0; fe.mass.len()];
        for (node, &x) in fe.nodes.iter().enumerate() {
            let slots = [
                (Component::Lag, lag(x)[0]),
                (Component::LagSlope, lag(x)[1]),
                (Component::Torsion, torsion(x)[0]),
                (Component::TorsionSlope, torsion(x)[1]),
            ];
            for (component, value) in slots {
                if let Some(i) = fe.dof(node, component) {
                    q[i] = value;
                }
            }
        }
        q
    }

    /// The hub row of the collective mass matrix of N uniform blades with
    /// constant pitch and offset: the rigid inertia J_h + N m ((r0 + L)^3 -
    /// r0^3) / 3, and its product with the interpolants of v = x^2 and of
    /// phi = 1 + x (exact in the Hermite space) the hand integrals
    /// N m int (r0 + x) x^2 dx = N m (r0 L^3 / 3 + L^4 / 4) and
    /// -N m e sin theta int (r0 + x)(1 + x) dx
    /// = -N m e sin theta (r0 L + (r0 + 1) L^2 / 2 + L^3 / 3).
    #[test]
    fn collective_hub_row_is_the_hand_integral() {
        let (blades, hub, offset) = (4, 300.0, 0.05);
        let fe = assemble_coupled_collective(
            &uniform_torsion(offset, Some(1.0e3)),
            blades,
            hub,
            OMEGA_ROT,
            10,
        );
        let n = fe.hub.unwrap();
        let nb = blades as f64;
        let (l, r0) = (LENGTH, R0);
        let inertia = hub + nb * MASS * ((r0 + l).powi(3) - r0.powi(3)) / 3.0;
        let lag = nb * MASS * (r0 * l.powi(3) / 3.0 + l.powi(4) / 4.0);
        let torsion = -nb
            * MASS
            * offset
            * PITCH.sin()
            * (r0 * l + (r0 + 1.0) * l * l / 2.0 + l.powi(3) / 3.0);
        let row = |q: &[f64]| -> f64 { (0..n).map(|i| fe.mass[n][i] * q[i]).sum() };
        let q_lag = interpolate(&fe, |x| [x * x, 2.0 * x], |_| [0.0; 2]);
        let q_torsion = interpolate(&fe, |_| [0.0; 2], |x| [1.0 + x, 1.0]);
        for (got, expect) in [
            (fe.mass[n][n], inertia),
            (row(&q_lag), lag),
            (row(&q_torsion), torsion),
        ] {
            // 1e-13: six Gauss points integrate these degree <= 6
            // polynomials exactly; rounding of a sum over 10 elements.
            assert!(
                (got - expect).abs() < 1e-13 * expect.abs(),
                "{got} vs {expect}"
            );
        }
    }
}
