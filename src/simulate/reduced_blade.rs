//! One rotor's blades in Ritz coordinates (`ReducedBlade`), and the basis algebra the
//! lag ([`super::blades`]) and coupled (`blades_coupled`) reductions share: M-products,
//! orthonormalization, the symmetric Galerkin projection and the lag damper's matrix.

use crate::model::Rotor;

/// Held-hub lag modes in the Ritz basis (the static correction comes on top).
pub const RITZ_MODES: usize = 4;

/// Coordinates of one rotor's block (the held-hub modes and the static correction): the
/// size for which the step's small kernels are compiled.
pub const ONE_ROTOR: usize = RITZ_MODES + 1;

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
    /// Tip lag (in-plane) deflection per coordinate, m.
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
    /// The Ritz basis on the DOFs of the [`crate::assembly::constrained::BLADE_ELEMENTS`]-element blade mesh (the lag
    /// mesh, or the coupled one of a coupled rotor), one vector per coordinate: the
    /// blade's FE deflection is `sum_j shapes[j] eta_j`.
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

/// N p_i^T A p_j for a basis p and its products `ap` (A p_j), made exactly symmetric:
/// the mean of the two triangles. A is symmetric, but the products cancel against
/// entries far larger than the result (up to 1e10 in the blade FEMs against modal
/// stiffnesses of 1e2), and on the pitched UH-60A's coupled blade the two triangles
/// differed by up to 2e-7 relative; a reduced stiffness that asymmetric made the
/// undamped energy at rest drift by 1e-9 relative, where the trapezoidal rule conserves
/// it exactly (1.7e-13 with the mean, tests/simulate_rotor.rs).
pub(super) fn project_on(basis: &[Vec<f64>], ap: &[Vec<f64>], nb: f64) -> Vec<Vec<f64>> {
    let raw: Vec<Vec<f64>> = basis
        .iter()
        .map(|p| ap.iter().map(|q| nb * dot(p, q)).collect())
        .collect();
    (0..raw.len())
        .map(|i| {
            (0..raw.len())
                .map(|j| 0.5 * (raw[i][j] + raw[j][i]))
                .collect()
        })
        .collect()
}

/// N C_h s s^T, s the lag hinge slope (DOF `slope`, `None` without a hinge) of each
/// basis vector: the lag damper acts on the slope relative to the hub.
pub(super) fn hinge_damping(
    basis: &[Vec<f64>],
    slope: Option<usize>,
    rotor: &Rotor,
    nb: f64,
) -> Vec<Vec<f64>> {
    let damper = rotor.lag_hinge.map_or(0.0, |h| h.damper);
    let hinge: Vec<f64> = basis.iter().map(|p| slope.map_or(0.0, |s| p[s])).collect();
    hinge
        .iter()
        .map(|a| hinge.iter().map(|b| nb * damper * a * b).collect())
        .collect()
}

/// The product M x of a basis's mass matrix.
pub(super) type MassProduct<'a> = dyn Fn(&[f64]) -> Vec<f64> + 'a;

pub(super) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

pub(super) fn norm_m(x: &[f64], m: &MassProduct<'_>) -> f64 {
    dot(x, &m(x)).sqrt()
}

pub(super) fn normalize(x: &mut [f64], m: &MassProduct<'_>) {
    let s = norm_m(x, m);
    x.iter_mut().for_each(|v| *v /= s);
}

/// Remove the M-projection of x on each (unit-mass) basis vector (twice, for rounding).
pub(super) fn orthogonalize(x: &mut [f64], basis: &[Vec<f64>], m: &MassProduct<'_>) {
    for _ in 0..2 {
        for p in basis {
            let a = dot(p, &m(x));
            x.iter_mut().zip(p).for_each(|(v, q)| *v -= a * q);
        }
    }
}
