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
//! (the torsional drive train does not load them), so they are not simulated.

use crate::analysis::linalg::{symmetric_definite_eigenvalues, Dense};
use crate::assembly::constrained::BLADE_ELEMENTS;
use crate::elements::rotating_beam::{assemble_blade, assemble_collective, Bending, Root};
use crate::model::{Model, Rotor};

use super::dense::{Lu, Matrix};
use super::SimulateError;

/// Held-hub lag modes in the Ritz basis (the static correction comes on top).
pub const RITZ_MODES: usize = 4;

/// One rotor's collective lag in Ritz coordinates (all matrices N times one blade's).
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedBlade {
    /// Index into `model.rotors`.
    pub rotor: usize,
    /// Hub node.
    pub hub: usize,
    /// N Phi^T M Phi, kg m^2 per coordinate pair (Phi has unit modal mass per blade).
    pub mass: Vec<Vec<f64>>,
    /// N Phi^T K(0) Phi: bending and hinge spring.
    pub elastic: Vec<Vec<f64>>,
    /// N Phi^T (K(1) - K(0)) Phi: centrifugal stiffness per (rad/s)^2.
    pub centrifugal: Vec<Vec<f64>>,
    /// N C_h phi_s phi_s^T: the lag damper on the hinge slope.
    pub damping: Vec<Vec<f64>>,
    /// N Phi^T c, c = int m r N dx: mass coupling with the hub angle, kg m.
    pub coupling: Vec<f64>,
    /// N (int m r^2 over the elastic span + inboard rigid part), kg m^2, on the hub.
    pub rigid_inertia: f64,
    /// Tip lag deflection per coordinate, m.
    pub tip: Vec<f64>,
    /// Blade length from the lag hinge (or clamped root) to the tip, m.
    pub length: f64,
    /// Generalized force per coordinate of a 1 N m lag moment on each blade,
    /// distributed in proportion to m r: N Phi^T c / I_e.
    pub load: Vec<f64>,
    /// Hub speed at which the basis modes were computed, rad/s.
    pub reference_speed: f64,
    /// Held-hub frequencies of the basis at the reference speed, Hz (ascending).
    pub basis_hz: Vec<f64>,
    /// The Ritz basis on the DOFs of the [`BLADE_ELEMENTS`]-element blade mesh, one vector
    /// per coordinate: the blade's FE deflection is `sum_j shapes[j] eta_j`.
    pub shapes: Vec<Vec<f64>>,
}

impl ReducedBlade {
    /// Number of Ritz coordinates.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// Whether the basis is empty (never, for a built blade).
    pub fn is_empty(&self) -> bool {
        self.mass.is_empty()
    }

    /// Stiffness N Phi^T K(omega) Phi at rotor speed `omega` (rad/s), entry (i, j).
    pub fn stiffness(&self, i: usize, j: usize, omega: f64) -> f64 {
        self.elastic[i][j] + omega * omega * self.centrifugal[i][j]
    }
}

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

fn reduce(model: &Model, index: usize, rotor: &Rotor) -> Result<ReducedBlade, SimulateError> {
    let blade = &rotor.beams.lag;
    let speed = model.node_speed(rotor.hub).abs();
    let nb = rotor.blades as f64;
    let zero = assemble_blade(blade, Bending::Lag, 0.0, BLADE_ELEMENTS);
    let one = assemble_blade(blade, Bending::Lag, 1.0, BLADE_ELEMENTS);
    let n = zero.mass.len();
    let m = &zero.mass;
    let k_cf: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| one.stiffness[i][j] - zero.stiffness[i][j])
                .collect()
        })
        .collect();
    let k_ref: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| zero.stiffness[i][j] + speed * speed * k_cf[i][j])
                .collect()
        })
        .collect();
    let collective = assemble_collective(blade, 1, 0.0, 0.0, BLADE_ELEMENTS);
    let c: Vec<f64> = (0..n).map(|i| collective.mass[i][n]).collect();
    let elastic_inertia = collective.mass[n][n];
    let unusable = |why: &str| {
        SimulateError::setup(
            format!(
                "rotor `{}` ({}): the blade's lag basis cannot be built: {why}",
                rotor.name, rotor.origin
            ),
            "give the lag hinge a spring or an offset from the axis, or check the blade sections",
        )
    };
    let triplets = |a: &[Vec<f64>]| -> Vec<(usize, usize, f64)> {
        (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j, a[i][j])))
            .collect()
    };
    let values = symmetric_definite_eigenvalues(
        &Dense::from_triplets(n, &triplets(&k_ref)),
        &Dense::from_triplets(n, &triplets(m)),
    )
    .map_err(|e| unusable(&e.to_string()))?;
    if !values.first().is_some_and(|&l| l > 0.0) {
        return Err(unusable("the held-hub lag stiffness is not positive"));
    }
    let count = RITZ_MODES.min(n);
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for &lambda in &values[..count] {
        let shifted = combine(&k_ref, m, -lambda * (1.0 - 1e-7));
        let lu = Lu::new(&shifted).map_err(|_| unusable("singular shifted stiffness"))?;
        // Three inverse iterations at a shift 1e-7 below the eigenvalue converge to
        // rounding (error ratio 1e-7 / gap per iteration); the earlier modes are
        // projected out so that a poor start cannot fall back on them.
        let mut x: Vec<f64> = (0..n).map(|i| 1.0 + 0.1 * (i as f64).sin()).collect();
        for _ in 0..3 {
            let mut y = mat_vec(m, &x);
            lu.solve(&mut y);
            orthogonalize(&mut y, &basis, m);
            x = y;
            normalize(&mut x, m);
        }
        basis.push(x);
    }
    let lu = Lu::new(&combine(&k_ref, m, 0.0)).map_err(|_| unusable("singular stiffness"))?;
    let mut correction = c.clone();
    lu.solve(&mut correction);
    let before = norm_m(&correction, m);
    orthogonalize(&mut correction, &basis, m);
    // Drop the correction when the modes already span it (to 1e-8).
    if norm_m(&correction, m) > 1e-8 * before {
        normalize(&mut correction, m);
        basis.push(correction);
    }
    let project = |a: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let ap: Vec<Vec<f64>> = basis.iter().map(|p| mat_vec(a, p)).collect();
        basis
            .iter()
            .map(|p| ap.iter().map(|q| nb * dot(p, q)).collect())
            .collect()
    };
    // Hinge slope per coordinate (the damper acts on the slope relative to the hub).
    let mut hinge = vec![0.0; basis.len()];
    let mut damper = 0.0;
    if let (Root::Hinged { .. }, Some(s)) = (blade.root(), zero.dofs[0][1]) {
        damper = rotor.lag_hinge.map_or(0.0, |h| h.damper);
        hinge = basis.iter().map(|p| p[s]).collect();
    }
    let tip_dof = zero.dofs.last().and_then(|d| d[0]).unwrap_or(n - 1);
    let coupling: Vec<f64> = basis.iter().map(|p| nb * dot(p, &c)).collect();
    Ok(ReducedBlade {
        rotor: index,
        hub: rotor.hub,
        mass: project(m),
        elastic: project(&zero.stiffness),
        centrifugal: project(&k_cf),
        damping: hinge
            .iter()
            .map(|a| hinge.iter().map(|b| nb * damper * a * b).collect())
            .collect(),
        load: coupling.iter().map(|x| x / elastic_inertia).collect(),
        coupling,
        rigid_inertia: nb * (elastic_inertia + rotor.beams.inboard_inertia),
        tip: basis.iter().map(|p| p[tip_dof]).collect(),
        length: blade.length(),
        reference_speed: speed,
        basis_hz: values[..count]
            .iter()
            .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
            .collect(),
        shapes: basis,
    })
}

/// K + sigma M as a dense matrix for the LU.
fn combine(k: &[Vec<f64>], m: &[Vec<f64>], sigma: f64) -> Matrix {
    let mut out = Matrix::zeros(k.len());
    for (i, (kr, mr)) in k.iter().zip(m).enumerate() {
        for (j, (a, b)) in kr.iter().zip(mr).enumerate() {
            out.add(i, j, a + sigma * b);
        }
    }
    out
}

fn mat_vec(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    a.iter().map(|row| dot(row, x)).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm_m(x: &[f64], m: &[Vec<f64>]) -> f64 {
    dot(x, &mat_vec(m, x)).sqrt()
}

fn normalize(x: &mut [f64], m: &[Vec<f64>]) {
    let s = norm_m(x, m);
    x.iter_mut().for_each(|v| *v /= s);
}

/// Remove the M-projection of x on each (unit-mass) basis vector (twice, for rounding).
fn orthogonalize(x: &mut [f64], basis: &[Vec<f64>], m: &[Vec<f64>]) {
    for _ in 0..2 {
        for p in basis {
            let a = dot(p, &mat_vec(m, x));
            x.iter_mut().zip(p).for_each(|(v, q)| *v -= a * q);
        }
    }
}
