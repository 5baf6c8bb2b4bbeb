//! The time-domain blade basis of a rotor whose structural pitch or mass-axis offset
//! couples lag, flap and torsion (`RotorBeams::coupled`): the lag-only reduction of
//! [`super::blades`] on the coupled blade FEM of the modal analyses.
//!
//! # Equations
//! The coupled FEM (cubic Hermite v, w and, with torsion data, phi, on
//! [`BLADE_ELEMENTS`] elements, `coupled::fem`) has the same structure as the lag one:
//! a fixed mass M, a stiffness K(Omega) = K(0) + Omega^2 (K(1) - K(0)) exactly (the
//! pitch, twist and offset are fixed; tension, the propeller moment, -Omega^2 m in the
//! plane and every offset term scale with Omega^2), and the mass coupling with the hub
//! angle c = int m r N_v - int m e r sin(theta) N_phi (an offset mass axis turns with
//! the hub too). So the reduced equations of [`super::blades`] hold unchanged, with
//! every blade degree of freedom in place of the lag ones. Coriolis terms are left out,
//! as in the modal model.
//!
//! # Basis
//! Held-hub modes and the static correction K^-1 c (M-orthogonalised against them), as
//! for lag. Which modes: of the lowest [`CANDIDATES`] held-hub modes at the reference
//! speed, take the [`RITZ_MODES`] with the largest hub load c^T x (unit modal mass),
//! those the hub's rotation excites most (on the shipped rotors, lag 1 to 4), and keep
//! every mode up to the highest of them that loads the hub at all. Collective modes
//! couple only through the hub, but a small load still matters next to a coupled
//! mode: with the four most loading modes alone, the pitched UH-60A's RD_L2 came out at
//! 13.73 Hz instead of 13.86 Hz, since its flap 2 (12 Hz) was left out. Modes that do
//! not load the hub at all (to [`AT_REST`]: flap and torsion of an unpitched offset
//! blade) are left out; they are not excited by the drive train.
//!
//! The modes come from the coupled FEM's eigenvalues (`coupled_fem_frequencies`, faer's
//! symmetric-definite path on the same matrices) and inverse iteration on the banded
//! factors ([`BandLu`]), shifted 1e-9 below each eigenvalue.

use crate::assembly::constrained::BLADE_ELEMENTS;
use crate::elements::rotating_beam::coupled::fem::{
    assemble_coupled_blade, assemble_coupled_collective, coupled_fem_frequencies,
};
use crate::elements::rotating_beam::coupled::{Component, CoupledBlade};
use crate::elements::rotating_beam::Root;
use crate::linalg::band_lu::{band_product, bandwidths, BandLu};
use crate::model::{Model, Rotor};

use super::reduced_blade::{
    dot, hinge_damping, norm_m, normalize, orthogonalize, project_on, ReducedBlade, RITZ_MODES,
};
use super::SimulateError;

/// Held-hub modes the basis is chosen from (the lowest ones at the reference speed).
pub const CANDIDATES: usize = 4 * RITZ_MODES;

/// A held-hub mode whose hub load c^T x is below this fraction of its largest possible
/// value sqrt(I_e) (unit modal mass) does not load the hub: flap and torsion of an
/// unpitched blade with a mass-axis offset, to rounding (as `analysis::rotor_coupled`).
const AT_REST: f64 = 1e-9;

/// Inverse-iteration steps per mode: the shift is within 1e-9 of the eigenvalue, so one
/// step converges; three remove any doubt.
const INVERSE_STEPS: usize = 3;

/// The reduced collective motion of `rotor` (index `index`), whose blade `blade` is
/// coupled. Errors as [`super::blades::reduce_rotors`].
pub(super) fn reduce_coupled(
    model: &Model,
    index: usize,
    rotor: &Rotor,
    blade: &CoupledBlade,
) -> Result<ReducedBlade, SimulateError> {
    let speed = model.node_speed(rotor.hub).abs();
    let nb = rotor.blades as f64;
    let rest = assemble_coupled_blade(blade, 0.0, BLADE_ELEMENTS);
    let unit = assemble_coupled_blade(blade, 1.0, BLADE_ELEMENTS);
    let collective = assemble_coupled_collective(blade, 1, 0.0, 0.0, BLADE_ELEMENTS);
    let n = rest.mass.len();
    let m = &rest.mass;
    let centrifugal: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| unit.stiffness[i][j] - rest.stiffness[i][j])
                .collect()
        })
        .collect();
    let w2 = speed * speed;
    let k_ref = |i: usize, j: usize| rest.stiffness[i][j] + w2 * centrifugal[i][j];
    let c: Vec<f64> = (0..n).map(|i| collective.mass[i][n]).collect();
    let axis_inertia = collective.mass[n][n];
    let unusable = |why: &str| {
        SimulateError::setup(
            format!(
                "rotor `{}` ({}): the coupled blade basis cannot be built: {why}",
                rotor.name, rotor.origin
            ),
            "give the lag and flap hinges springs or offsets from the axis, or check the blade sections",
        )
    };
    // Every entry of M, K(0) and K(1) lies in this band (the FEM's element coupling).
    let band = bandwidths(n, |i, j| {
        [m[i][j], rest.stiffness[i][j], unit.stiffness[i][j]]
            .into_iter()
            .find(|a| *a != 0.0)
            .unwrap_or(0.0)
    });
    let omegas = coupled_fem_frequencies(blade, speed, BLADE_ELEMENTS, CANDIDATES);
    if omegas.len() < RITZ_MODES.min(n) || omegas.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(unusable("the held-hub stiffness is not positive"));
    }
    let mass = |x: &[f64]| band_product(m, band, x);
    let start: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
    let mut modes: Vec<(f64, Vec<f64>)> = Vec::new();
    for &omega in &omegas {
        let shift = omega * omega * (1.0 - 1e-9);
        let lu = BandLu::new(n, band, |i, j| k_ref(i, j) - shift * m[i][j])
            .ok_or_else(|| unusable("singular shifted stiffness"))?;
        let found: Vec<Vec<f64>> = modes.iter().map(|(_, x)| x.clone()).collect();
        let mut x = start.clone();
        for _ in 0..INVERSE_STEPS {
            let mut y = lu
                .solve(&band_product(m, band, &x))
                .ok_or_else(|| unusable("non-finite inverse iteration"))?;
            orthogonalize(&mut y, &found, &mass);
            normalize(&mut y, &mass);
            x = y;
        }
        if dot(&x, &band_product(m, band, &start)) < 0.0 {
            x.iter_mut().for_each(|v| *v = -*v);
        }
        modes.push((omega, x));
    }
    // Every mode that loads the hub, up to the highest of the RITZ_MODES it loads most.
    let load = |k: usize| dot(&modes[k].1, &c).abs();
    let mut ranked: Vec<usize> = (0..modes.len()).collect();
    ranked.sort_by(|&a, &b| load(b).total_cmp(&load(a)));
    let highest = ranked.iter().take(RITZ_MODES).copied().max().unwrap_or(0);
    let kept: Vec<usize> = (0..=highest)
        .filter(|&k| load(k) > AT_REST * axis_inertia.sqrt())
        .collect();
    let mut basis: Vec<Vec<f64>> = kept.iter().map(|&k| modes[k].1.clone()).collect();
    let basis_hz: Vec<f64> = kept
        .iter()
        .map(|&k| modes[k].0 / (2.0 * std::f64::consts::PI))
        .collect();
    // Static correction: K^-1 (c - M Phi Phi^T c), as for lag (super::blades).
    let lu = BandLu::new(n, band, k_ref).ok_or_else(|| unusable("singular stiffness"))?;
    let mut load = c.clone();
    for p in &basis {
        let share = dot(p, &c);
        load.iter_mut()
            .zip(band_product(m, band, p))
            .for_each(|(v, mp)| *v -= share * mp);
    }
    let full = lu.solve(&c).ok_or_else(|| unusable("singular stiffness"))?;
    let mut correction = lu
        .solve(&load)
        .ok_or_else(|| unusable("singular stiffness"))?;
    orthogonalize(&mut correction, &basis, &mass);
    if norm_m(&correction, &mass) > 1e-8 * norm_m(&full, &mass) {
        normalize(&mut correction, &mass);
        basis.push(correction);
    }
    let project = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let ap: Vec<Vec<f64>> = basis.iter().map(|p| band_product(a, band, p)).collect();
        project_on(&basis, &ap, nb)
    };
    let slope = match blade.lag().root() {
        Root::Hinged { .. } => rest.dof(0, Component::LagSlope),
        Root::Clamped => None,
    };
    let last = rest.nodes.len() - 1;
    let tip = rest
        .dof(last, Component::Lag)
        .ok_or_else(|| unusable("the blade tip has no lag degree of freedom"))?;
    let coupling: Vec<f64> = basis.iter().map(|p| nb * dot(p, &c)).collect();
    Ok(ReducedBlade {
        rotor: index,
        hub: rotor.hub,
        mass: project(m),
        elastic: project(&rest.stiffness),
        centrifugal: project(&centrifugal),
        damping: hinge_damping(&basis, slope, rotor, nb),
        load: coupling.iter().map(|x| x / axis_inertia).collect(),
        coupling,
        rigid_inertia: nb * (axis_inertia + rotor.beams.inboard_inertia),
        tip: basis.iter().map(|p| p[tip]).collect(),
        length: blade.lag().length(),
        reference_speed: speed,
        basis_hz,
        shapes: basis,
    })
}
