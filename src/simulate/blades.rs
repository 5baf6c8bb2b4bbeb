//! Elastic blades in the time domain: the collective lag of a `[[rotor]]` reduced to a
//! few Ritz coordinates whose stiffness follows the instantaneous rotor speed.
//!
//! # Lag equation with hub coupling
//! A blade of the rotor (x from the lag hinge or the clamped root at radius r0, r = r0 + x)
//! deflects in the plane of rotation by v(x, t) relative to the line that turns with the
//! hub, whose angle is theta(t) and speed Omega = theta_t. In the rotating frame, with
//! Coriolis and axial coupling neglected as in the modal model (docs/rotor.md), the
//! tangential displacement is u = v + r theta and Newton's law per length reads
//!
//! ```text
//! m v_tt + (EI v'')'' - (T v')' - m Omega^2 v = -m r theta_tt + f(x, t),
//! T(x) = Omega^2 int_x^L m (r0 + s) ds,
//! v(0) = 0 and EI v''(0) = K_h v'(0) + C_h v_t'(0) (hinge), or v(0) = v'(0) = 0 (clamped);
//! free tip EI v'' = (EI v'')' = 0.
//! ```
//!
//! -m r theta_tt is the Euler load of an accelerating hub; f is an applied lag load.
//! The hub, of inertia J_h, takes the root torque of each of the N blades:
//! `J_h theta_tt + N int m r (v_tt + r theta_tt) dx = Q_hub + N int f r dx`.
//! Collective motion (every blade alike) is the only pattern that loads the hub, so the
//! N blades are carried as one: mass, stiffness, damping and hub coupling times N.
//!
//! # Ritz reduction
//! v = phi(x)^T eta on the cubic-Hermite mesh of the modal model (80 elements, the
//! [`crate::assembly::constrained::BLADE_ELEMENTS`] FEM), with the basis phi fixed:
//! the first [`RITZ_MODES`] held-hub lag modes at the hub's reference speed, plus the
//! static deflection under the Euler load (K^-1 c, mass-orthogonalised against the
//! modes): the residual flexibility that the truncated modes leave in the hub-coupled
//! response and in the m r-distributed blade load. Galerkin projection of the FEM
//! matrices gives
//!
//! ```text
//! N Phi^T M Phi eta_tt + N C_h phi_s phi_s^T eta_t + N (K_el + Omega^2 K_cf) eta
//!     + N Phi^T c theta_tt = N Phi^T f,
//! c = int m r N_i dx,   K_el = K(0),   K_cf = K(1) - K(0)
//! ```
//!
//! exactly, because the FEM stiffness is affine in Omega^2 (tension and the -m Omega^2
//! term both scale with it): the stiffness follows the rotor speed with no
//! interpolation. The hub row gains N c^T Phi eta_tt and the rigid blade inertia
//! N (int m r^2 + inboard part), as in [`crate::assembly::constrained`]. Why these
//! vectors: the coupled rotor-drivetrain frequencies below lag 3 of the shipped
//! models are reproduced to 1e-4 or better against the full FEM/TMM of
//! `analysis::modes` (tests/simulate_rotor.rs), and the highest retained blade
//! frequency (lag 4, 90 Hz for the UH-60A, 150 Hz for the Bo105 blade at speed) keeps
//! more than 10 steps per period at the seeds' 1 ms only for the UH-60A; the Bo105
//! needs `substeps` or `retain_below` (the resolution check says so).
//!
//! # Computing the basis
//! The FEM matrices are banded (half-bandwidth 3) and only the lowest modes are wanted,
//! so everything stays on the band: Sturm bisection isolates each eigenvalue and inverse
//! iteration at its lower bound gives the mode, with the sign of its M-product with a
//! fixed start vector (`band_modes`). The static correction is K^-1 (c - M Phi Phi^T c),
//! which is K^-1 c M-orthogonalised against the modes, computed without subtracting the
//! modes' large share after the solve (for the UH-60A blade that subtraction amplified
//! the solve's rounding to 7e-7 of the vector). These pencils are stiff
//! (lambda_max / lambda_1 = 3e11 for the UH-60A blade): the basis vectors carry
//! rounding of 1e-11 relative, and the time responses move by up to ~1e-8 relative
//! with it (docs/simulate.md).
//!
//! # Which Omega a step uses
//! Omega^2 K_cf is the one nonlinear term. A step from t_n to t_n + h evaluates it at the
//! prescribed hub speed at t_n + alpha_f h when the hub's speed is prescribed (exact),
//! otherwise at the hub speed of the state at t_n (explicit: the stiffness lags the
//! speed by a step, an error of order h Omega_t / Omega in the centrifugal stiffness,
//! 4e-5 per step for a 100 % to 80 % change in 2 s at 1 ms, and of order
//! (delta Omega / Omega) for the torsional vibration of a free hub at constant mean
//! speed). Since the stiffness changes, every step with a new Omega refactors the
//! (small) iteration matrix.
//!
//! # Energy
//! With the state's energy E = v^T M v / 2 + sum k s^2 / 2 + N eta^T K(Omega) eta / 2,
//! `dE/dt = power of the sources - dampers + (N / 2) d(Omega^2)/dt eta^T K_cf eta`: the
//! last term is the parametric work of a speed-dependent stiffness, zero at constant
//! speed and fourth order in the amplitude for free vibration about rest. Flap and
//! torsion do not enter: in this linear model they take no torque about the rotor axis
//! (the torsional drive train does not load them), so they are not simulated. A
//! pitched blade whose lag and flap are coupled, or whose mass-axis offset couples
//! torsion (`RotorBeams::coupled`), loads the hub through flap and torsion as well: its
//! basis is built on the coupled FEM instead (`simulate::blades_coupled`).

use crate::assembly::constrained::BLADE_ELEMENTS;
use crate::elements::rotating_beam::fem::{
    dof_map, element, element_dofs, element_nodes, free_dofs,
};
use crate::elements::rotating_beam::{Bending, Blade, Root};
use crate::model::{Model, Rotor};

use super::band_modes::{lowest_eigenpairs, PencilError};
use super::banded::{BandLu, SymmetricBand};
use super::blades_coupled::reduce_coupled;
use super::reduced_blade::{dot, hinge_damping, norm_m, normalize, orthogonalize, project_on};
pub use super::reduced_blade::{ReducedBlade, ONE_ROTOR, RITZ_MODES};
use super::SimulateError;

/// The reduced collective lag of every rotor of `model`.
///
/// # Errors
/// [`SimulateError::Setup`] when a blade has no stiffness against lag at its reference
/// speed (a hinge at the axis without a spring), so that no static basis exists.
pub fn reduce_rotors(model: &Model) -> Result<Vec<ReducedBlade>, SimulateError> {
    model
        .rotors
        .iter()
        .enumerate()
        .map(|(i, r)| reduce(model, i, r))
        .collect()
}

/// One blade's lag FEM ([`BLADE_ELEMENTS`] elements) in band form, summed element by
/// element in the order of `assemble_blade` and `assemble_collective`: every entry of
/// the lower triangle, c and the inertia equal theirs to the last bit.
struct LagMesh {
    /// Consistent mass M.
    mass: SymmetricBand,
    /// K(0): bending and hinge spring.
    at_rest: SymmetricBand,
    /// K(1): K(0) plus tension and -M at a rotor speed of 1 rad/s.
    at_unit_speed: SymmetricBand,
    /// c = int m r N dx, kg m.
    coupling: Vec<f64>,
    /// int m r^2 dx over the elastic span, kg m^2.
    inertia: f64,
    /// DOF map of the mesh ([`dof_map`]).
    dofs: Vec<[Option<usize>; 2]>,
}

impl LagMesh {
    fn new(blade: &Blade) -> Self {
        let nodes = element_nodes(blade, BLADE_ELEMENTS);
        let dofs = dof_map(blade, nodes.len());
        let n = free_dofs(&dofs);
        let mut mesh = LagMesh {
            mass: SymmetricBand::zeros(n),
            at_rest: SymmetricBand::zeros(n),
            at_unit_speed: SymmetricBand::zeros(n),
            coupling: vec![0.0; n],
            inertia: 0.0,
            dofs,
        };
        for (k, w) in nodes.windows(2).enumerate() {
            let rest = element(blade, Bending::Lag, 0.0, w[0], w[1]);
            let unit = element(blade, Bending::Lag, 1.0, w[0], w[1]);
            let map = element_dofs(&mesh.dofs, k);
            for (i, a) in map.iter().enumerate() {
                let Some(a) = *a else { continue };
                for (j, b) in map.iter().enumerate() {
                    match *b {
                        Some(b) if b <= a => {
                            mesh.mass.add_lower(a, b, rest.mass[i][j]);
                            mesh.at_rest.add_lower(a, b, rest.stiffness[i][j]);
                            mesh.at_unit_speed.add_lower(a, b, unit.stiffness[i][j]);
                        }
                        _ => {}
                    }
                }
                mesh.coupling[a] += rest.hub_coupling[i];
            }
            mesh.inertia += rest.hub_inertia;
        }
        if let (Root::Hinged { spring }, Some(a)) = (blade.root(), mesh.dofs[0][1]) {
            mesh.at_rest.add_lower(a, a, spring);
            mesh.at_unit_speed.add_lower(a, a, spring);
        }
        mesh
    }
}

fn reduce(model: &Model, index: usize, rotor: &Rotor) -> Result<ReducedBlade, SimulateError> {
    if let Some(coupled) = &rotor.beams.coupled {
        return reduce_coupled(model, index, rotor, coupled);
    }
    let blade = &rotor.beams.lag;
    let speed = model.node_speed(rotor.hub).abs();
    let nb = rotor.blades as f64;
    let mesh = LagMesh::new(blade);
    let n = mesh.coupling.len();
    let m = &mesh.mass;
    let k_cf = mesh.at_unit_speed.plus_scaled(-1.0, &mesh.at_rest);
    let k_ref = mesh.at_rest.plus_scaled(speed * speed, &k_cf);
    let c = &mesh.coupling;
    let unusable = |why: &str| {
        SimulateError::setup(
            format!(
                "rotor `{}` ({}): the blade's lag basis cannot be built: {why}",
                rotor.name, rotor.origin
            ),
            "give the lag hinge a spring or an offset from the axis, or check the blade sections",
        )
    };
    // Every inverse iteration starts from this vector: its M-product with each mode
    // fixes the mode's sign.
    let start: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
    let modes = lowest_eigenpairs(&k_ref, m, RITZ_MODES, &start).map_err(|e| match e {
        PencilError::NotPositiveDefinite => unusable("the held-hub lag stiffness is not positive"),
        PencilError::Singular { .. } => unusable("singular stiffness"),
    })?;
    let mut basis = modes.vectors;
    let lu = BandLu::new(&k_ref).map_err(|_| unusable("singular stiffness"))?;
    let mut full = c.clone();
    lu.solve(&mut full);
    // The static correction is K^-1 c M-orthogonalised against the modes, which equals
    // K^-1 (c - M Phi Phi^T c): the modes' share of the load is removed before the
    // solve. Removed after it, the modes would cancel all but a small part of K^-1 c
    // (the UH-60A blade's lag 1 carries nearly all of it) and leave the solve's rounding
    // amplified in what remains.
    let mut correction = c.clone();
    for p in &basis {
        let share = dot(p, c);
        correction
            .iter_mut()
            .zip(m.apply(p))
            .for_each(|(v, mp)| *v -= share * mp);
    }
    lu.solve(&mut correction);
    let mass = |x: &[f64]| m.apply(x);
    let before = norm_m(&full, &mass);
    orthogonalize(&mut correction, &basis, &mass);
    // Drop the correction when the modes already span it (to 1e-8).
    if norm_m(&correction, &mass) > 1e-8 * before {
        normalize(&mut correction, &mass);
        basis.push(correction);
    }
    let project = |a: &SymmetricBand| -> Vec<Vec<f64>> {
        let ap: Vec<Vec<f64>> = basis.iter().map(|p| a.apply(p)).collect();
        project_on(&basis, &ap, nb)
    };
    let slope = match blade.root() {
        Root::Hinged { .. } => mesh.dofs[0][1],
        Root::Clamped => None,
    };
    let tip_dof = mesh.dofs.last().and_then(|d| d[0]).unwrap_or(n - 1);
    let coupling: Vec<f64> = basis.iter().map(|p| nb * dot(p, c)).collect();
    Ok(ReducedBlade {
        rotor: index,
        hub: rotor.hub,
        mass: project(m),
        elastic: project(&mesh.at_rest),
        centrifugal: project(&k_cf),
        damping: hinge_damping(&basis, slope, rotor, nb),
        load: coupling.iter().map(|x| x / mesh.inertia).collect(),
        coupling,
        rigid_inertia: nb * (mesh.inertia + rotor.beams.inboard_inertia),
        tip: basis.iter().map(|p| p[tip_dof]).collect(),
        length: blade.length(),
        reference_speed: speed,
        basis_hz: modes
            .values
            .iter()
            .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
            .collect(),
        shapes: basis,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::rotating_beam::{assemble_blade, assemble_collective};
    use crate::linalg::symmetric::{symmetric_definite_eigenvalues, Dense};
    use crate::simulate::dense::{Lu, Matrix};

    /// The Ritz basis by dense matrices (a second method): the dense assembly, faer's
    /// eigenvalues of the whole pencil, inverse iteration by dense LU 1e-7 below each
    /// (3 steps), and the static correction by the dense LU. Returns the eigenvalues,
    /// the largest one, and the basis.
    fn dense_basis(model: &Model, rotor: &Rotor) -> (Vec<f64>, f64, Vec<Vec<f64>>) {
        let blade = &rotor.beams.lag;
        let speed = model.node_speed(rotor.hub).abs();
        let zero = assemble_blade(blade, Bending::Lag, 0.0, BLADE_ELEMENTS);
        let one = assemble_blade(blade, Bending::Lag, 1.0, BLADE_ELEMENTS);
        let n = zero.mass.len();
        let m = &zero.mass;
        let k = |i: usize, j: usize| {
            let cf = one.stiffness[i][j] - zero.stiffness[i][j];
            zero.stiffness[i][j] + speed * speed * cf
        };
        let values = symmetric_definite_eigenvalues(
            &Dense::from_fn(n, k),
            &Dense::from_fn(n, |i, j| m[i][j]),
        )
        .unwrap();
        let lu = |sigma: f64| {
            let mut a = Matrix::zeros(n);
            for (r, row) in m.iter().enumerate() {
                for (c, mass) in row.iter().enumerate() {
                    a.add(r, c, k(r, c) + sigma * mass);
                }
            }
            Lu::new(&a).unwrap()
        };
        let m_times = |x: &[f64]| -> Vec<f64> { m.iter().map(|row| dot(row, x)).collect() };
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for &lambda in &values[..RITZ_MODES] {
            let shifted = lu(-lambda * (1.0 - 1e-7));
            let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
            for _ in 0..3 {
                let mut y = m_times(&x);
                shifted.solve(&mut y);
                orthogonalize(&mut y, &basis, &m_times);
                normalize(&mut y, &m_times);
                x = y;
            }
            basis.push(x);
        }
        let collective = assemble_collective(blade, 1, 0.0, 0.0, BLADE_ELEMENTS);
        let mut load: Vec<f64> = (0..n).map(|i| collective.mass[i][n]).collect();
        for p in &basis {
            let share = dot(p, &load);
            let mp = m_times(p);
            load.iter_mut().zip(mp).for_each(|(v, q)| *v -= share * q);
        }
        lu(0.0).solve(&mut load);
        orthogonalize(&mut load, &basis, &m_times);
        normalize(&mut load, &m_times);
        basis.push(load);
        (values[..RITZ_MODES].to_vec(), values[n - 1], basis)
    }

    /// The banded lag FEM is the dense assembly's lower triangle, c and I_e to the bit
    /// (the same element matrices summed in the same order): the basis is computed from
    /// the same matrices as before.
    #[test]
    fn banded_assembly_is_the_dense_one() {
        for file in ["uh60a_elastic.toml", "bo105_elastic.toml"] {
            let path = format!("{}/models/{file}", env!("CARGO_MANIFEST_DIR"));
            let model = crate::input::load_file(path).unwrap();
            let blade = &model.rotors[0].beams.lag;
            let mesh = LagMesh::new(blade);
            let zero = assemble_blade(blade, Bending::Lag, 0.0, BLADE_ELEMENTS);
            let one = assemble_blade(blade, Bending::Lag, 1.0, BLADE_ELEMENTS);
            let collective = assemble_collective(blade, 1, 0.0, 0.0, BLADE_ELEMENTS);
            let n = zero.mass.len();
            assert_eq!(mesh.coupling.len(), n);
            for i in 0..n {
                for j in 0..=i {
                    assert_eq!(mesh.mass.get(i, j), zero.mass[i][j], "{file} M {i} {j}");
                    assert_eq!(mesh.at_rest.get(i, j), zero.stiffness[i][j], "{file} K0");
                    assert_eq!(
                        mesh.at_unit_speed.get(i, j),
                        one.stiffness[i][j],
                        "{file} K1"
                    );
                }
                assert_eq!(mesh.coupling[i], collective.mass[i][n], "{file} c {i}");
            }
            assert_eq!(mesh.inertia, collective.mass[n][n], "{file} I_e");
            assert_eq!(mesh.dofs, zero.dofs);
        }
    }

    /// The banded basis of the shipped UH-60A and Bo105 blades against the dense one.
    /// Tolerances: eigenvalues within 10 eps lambda_max of faer's (the error bound of a
    /// backward-stable dense eigen solver on the standard form, 3e-2 and 1e-2 absolute:
    /// these pencils have lambda_max / lambda_1 = 3e11 and 6e9); basis vectors within
    /// 5e-8 of the largest entry (ten times the dense path's own error, measured at
    /// 5e-9 at most against a 50-digit solution of the same matrices); the static
    /// correction, which both build as K^-1 of the load without its modal part, the
    /// same. Sign, order and M-normalization of every vector therefore agree.
    #[test]
    fn banded_basis_matches_the_dense_one() {
        for file in ["uh60a_elastic.toml", "bo105_elastic.toml"] {
            let path = format!("{}/models/{file}", env!("CARGO_MANIFEST_DIR"));
            let model = crate::input::load_file(path).unwrap();
            let rotor = &model.rotors[0];
            let (values, largest, dense) = dense_basis(&model, rotor);
            let reduced = reduce(&model, 0, rotor).unwrap();
            assert_eq!(reduced.shapes.len(), RITZ_MODES + 1, "{file}");
            for (j, (&f, &l)) in reduced.basis_hz.iter().zip(&values).enumerate() {
                let lambda = (2.0 * std::f64::consts::PI * f).powi(2);
                let tolerance = 10.0 * f64::EPSILON * largest;
                assert!(
                    (lambda - l).abs() < tolerance,
                    "{file} mode {j}: {lambda} vs {l}"
                );
            }
            for (j, (band, full)) in reduced.shapes.iter().zip(&dense).enumerate() {
                let big = full.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
                let worst = band
                    .iter()
                    .zip(full)
                    .fold(0.0_f64, |s, (p, q)| s.max((p - q).abs()));
                assert!(
                    worst < 5e-8 * big,
                    "{file} vector {j}: {worst:e} of {big:e}"
                );
            }
        }
    }
}
