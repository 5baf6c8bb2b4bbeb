//! Precone: the blade axis turned out of the rotor plane by the angle beta
//! (positive up, towards the rotor thrust), and the Coriolis coupling it
//! brings.
//!
//! # Equations
//! In the frame turning with the hub at Omega (radial e_r, in-plane
//! tangential e_t in the direction of rotation, axial e_k) the blade axis is
//! e_x = cos beta e_r + sin beta e_k from the root at hub radius r0; lag v
//! is along e_t and flap w along e_z = -sin beta e_r + cos beta e_k, normal
//! to the coned axis. A point at x from the root lies at the distance
//! R = r0 + (x + u) cos beta - w sin beta from the axis (u = -int (v'^2 +
//! w'^2) / 2 the foreshortening). The linearisation is about the straight
//! coned blade: the steady flap moment of the centrifugal force,
//! -m Omega^2 R sin beta, is taken as balanced by the rotor's thrust (the
//! precone is the trim coning, as a hingeless hub's precone is chosen to
//! be). In vacuum the blade would bend towards the rotor plane; that steady
//! deflection, and the couplings it would bring, are not modelled.
//!
//! Kinetic energy in the rotating frame, to second order per length, with
//! the hub rotation psi (terms linear in a velocity with a constant
//! coefficient dropped; m Omega sin beta (v w_t - v_t w) the Coriolis term):
//!
//! ```text
//! T = m/2 [ v_t^2 + w_t^2 + 2 R0 v_t psi_t + R0^2 psi_t^2 ]
//!     + m Omega sin beta (v w_t - v_t w) - 2 m Omega sin beta R0 psi_t w,   R0 = r0 + x cos beta
//! ```
//!
//! Potential energy: bending as without precone, the centrifugal
//! -m Omega^2 (R^2 + v^2) / 2 to second order, which gives the tension
//! acting on (v'^2 + w'^2) / 2 and the in-plane softening of both motions
//! (flap moves radially by -w sin beta):
//!
//! ```text
//! U = (bending) + T(x) (v'^2 + w'^2) / 2 - m Omega^2 (v^2 + sin^2 beta w^2) / 2
//! T(x) = Omega^2 cos beta int_x^L m (r0 + s cos beta) ds = (Omega cos beta)^2 int_x^L m (r0 / cos beta + s) ds
//! ```
//!
//! The equations are M q_tt + G q_t + K q = 0 with the skew G:
//! `G[v][w]` = -2 Omega sin beta int m N N^T (`G[w][v]` its negative), and the
//! hub coupled to flap by `G[psi][w]` = -2 Omega sin beta int m R0 N. (The
//! hub term is the v-w term with the hub's in-plane displacement R0 psi in
//! v, as it must be.) The Coriolis terms are first order in beta; the
//! changes of tension and softening are second order. The torsion-bending
//! terms of a coned blade are not derived: precone and torsion data are not
//! taken together ([`CoupledBladeError::PreconeWithTorsion`]).
//!
//! # Solution
//! With G the frequencies are those of the Hermitian K - omega^2 M +
//! i omega G (`linalg::gyroscopic`). On a held hub K is positive definite.
//! On a free hub the rigid spin psi is eliminated by its conserved angular
//! momentum (Routh): with mu = `M[psi][psi]`, c = `M[y][psi]` and g = `G[psi][y]`
//! over the blade coordinates y,
//!
//! ```text
//! M_r = M_yy - c c^T / mu,   G_r = G_yy - (c g - g^T c^T) / mu,   K_r = K_yy + g^T g / mu
//! ```
//!
//! the last term the stiffening of collective flap by the rotor speed
//! change it causes (it changes the rotor's moment of inertia). A hub on a
//! spring k_DT to a free inertia J_DT (angle phi) is first written in the
//! relative twist r = psi - phi and the spin a = phi; a is then cyclic and
//! eliminated the same way.

use super::super::blade::Blade;
use super::super::fem::element_nodes;
use super::fem::{
    assemble_coupled_blade, assemble_coupled_collective, coupled_dof_map, coupled_element,
    element_map,
};
use super::{CoupledBlade, CoupledBladeError};
use crate::linalg::gyroscopic::{gyroscopic_frequencies, routh_reduction};
use crate::linalg::symmetric::{Dense, LinalgError};

/// A blade's precone: its angle and the tension of its in-plane geometry.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Precone {
    /// beta, rad.
    angle: f64,
    /// The lag beam with its root at r0 / cos beta: at rotor speed
    /// Omega cos beta its tension is the preconed blade's (module docs).
    tension: Blade,
}

impl CoupledBlade {
    /// The blade with its axis turned out of the rotor plane by `angle`
    /// (rad, positive up); 0 gives the blade without precone. Refused with
    /// torsion (see the module docs).
    pub fn with_precone(mut self, angle: f64) -> Result<Self, CoupledBladeError> {
        if !(angle.is_finite() && angle.abs() < std::f64::consts::FRAC_PI_2) {
            return Err(CoupledBladeError::BadPrecone { angle });
        }
        if self.torsion.is_some() {
            return Err(CoupledBladeError::PreconeWithTorsion);
        }
        self.precone = (angle != 0.0).then(|| Precone {
            angle,
            tension: self
                .lag
                .with_root_radius(self.lag.root_radius() / angle.cos()),
        });
        Ok(self)
    }

    /// The precone angle beta, rad (0 without).
    pub fn precone(&self) -> f64 {
        self.precone.as_ref().map_or(0.0, |p| p.angle)
    }

    /// Centrifugal tension per Omega^2 at `x` (m from the root) in station
    /// interval `i`, kg m: int_x^L m (r0 + s) ds, with precone
    /// cos beta int_x^L m (r0 + s cos beta) ds.
    pub(crate) fn tension_per_omega2(&self, i: usize, x: f64) -> f64 {
        match &self.precone {
            None => self.lag.intervals()[i].tension_per_omega2(self.lag.root_radius(), x),
            Some(p) => {
                let c = p.angle.cos();
                c * c * p.tension.intervals()[i].tension_per_omega2(p.tension.root_radius(), x)
            }
        }
    }
}

/// The Coriolis terms of a preconed blade on the degrees of freedom of
/// [`assemble_coupled_blade`] (same blade, speed and mesh).
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledGyroscopic {
    /// The blade's gyroscopic matrix G (skew; lag-flap), kg/s.
    pub matrix: Vec<Vec<f64>>,
    /// The Coriolis coupling with the hub rotation psi: `G[i][psi]` =
    /// `hub[i]`, `G[psi][i]` = -`hub[i]` (flap degrees of freedom only), kg m/s.
    pub hub: Vec<f64>,
}

/// The gyroscopic terms of `blade` at rotor speed `omega_rot` (rad/s) about
/// `elements` elements (all zero without precone); see `precone`.
pub fn assemble_coupled_gyroscopic(
    blade: &CoupledBlade,
    omega_rot: f64,
    elements: usize,
) -> CoupledGyroscopic {
    let nodes = element_nodes(blade.lag(), elements);
    let dofs = coupled_dof_map(blade, nodes.len());
    let n = dofs.iter().flatten().flatten().count();
    let mut out = CoupledGyroscopic {
        matrix: vec![vec![0.0; n]; n],
        hub: vec![0.0; n],
    };
    for k in 0..nodes.len() - 1 {
        let e = coupled_element(blade, omega_rot, nodes[k], nodes[k + 1]);
        let map = element_map(&dofs, k);
        for (i, gi) in map.iter().enumerate() {
            let Some(gi) = *gi else { continue };
            for (j, gj) in map.iter().enumerate() {
                if let Some(gj) = *gj {
                    out.matrix[gi][gj] += e.gyroscopic[i][j];
                }
            }
            out.hub[gi] += e.hub_gyroscopic[i];
        }
    }
    out
}

/// The first `count` natural frequencies (rad/s, ascending) of a preconed
/// blade with the hub held, at rotor speed `omega_rot` (rad/s), from about
/// `elements` coupled elements, Coriolis terms included.
pub fn precone_held_frequencies(
    blade: &CoupledBlade,
    omega_rot: f64,
    elements: usize,
    count: usize,
) -> Result<Vec<f64>, PreconeError> {
    check_speed_and_mesh(omega_rot, elements)?;
    let fe = assemble_coupled_blade(blade, omega_rot, elements);
    let g = assemble_coupled_gyroscopic(blade, omega_rot, elements);
    let n = fe.mass.len();
    let mut omegas = gyroscopic_frequencies(
        &Dense::from_fn(n, |i, j| fe.stiffness[i][j]),
        &Dense::from_fn(n, |i, j| fe.mass[i][j]),
        &Dense::from_fn(n, |i, j| g.matrix[i][j]),
    )
    .map_err(|e| PreconeError::from_solver(e, omega_rot))?;
    omegas.truncate(count);
    Ok(omegas)
}

/// What holds the hub of a preconed rotor besides its own inertia: the
/// condensed drive train of seed 001, section 4.4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HubSupport {
    /// Nothing: the rotor turns freely (its rigid spin is left out).
    Free,
    /// A torsional spring to ground, N m/rad (> 0).
    Grounded {
        /// N m/rad.
        stiffness: f64,
    },
    /// A spring k_DT to a free inertia J_DT, both referred to the hub's
    /// speed (seed 001, section 4.4); the rigid spin is left out.
    Condensed {
        /// k_DT, N m/rad (> 0).
        stiffness: f64,
        /// J_DT, kg m^2 (> 0).
        inertia: f64,
    },
}

/// Why a preconed blade or rotor could not be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PreconeError {
    /// A parameter outside its range.
    #[error("{name} = {value} is not allowed: {fix}")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What to give instead.
        fix: &'static str,
    },
    /// The held blade's stiffness, centrifugal softening included, is not
    /// positive definite: the blade has a rigid or statically unstable mode.
    #[error(
        "the blade's stiffness at {speed} rad/s is not positive definite \
         (a free hinge on the axis, or a speed beyond a static instability): \
         give the hinge a spring or an offset"
    )]
    NotPositiveDefinite {
        /// Rotor speed, rad/s.
        speed: f64,
    },
    /// The Hermitian eigen-solver did not converge.
    #[error("the Hermitian eigen-solver did not converge on the preconed system")]
    NoConvergence,
}

impl PreconeError {
    fn from_solver(e: LinalgError, speed: f64) -> Self {
        match e {
            LinalgError::NotPositiveDefinite => PreconeError::NotPositiveDefinite { speed },
            LinalgError::NoConvergence => PreconeError::NoConvergence,
        }
    }
}

/// `Err` unless `ok`.
fn check(ok: bool, name: &'static str, value: f64, fix: &'static str) -> Result<(), PreconeError> {
    if ok {
        Ok(())
    } else {
        Err(PreconeError::BadParameter { name, value, fix })
    }
}

/// The speed and mesh of either solve.
fn check_speed_and_mesh(omega_rot: f64, elements: usize) -> Result<(), PreconeError> {
    check(
        omega_rot.is_finite() && omega_rot >= 0.0,
        "rotor speed",
        omega_rot,
        "give the speed in rad/s, finite and >= 0",
    )?;
    check(
        elements >= 1,
        "elements",
        elements as f64,
        "give at least one element per blade",
    )
}

/// The first `count` natural frequencies (rad/s, ascending, the rigid spin
/// of a free rotor left out) of `blades` identical preconed blades in
/// collective motion on a hub of `hub_inertia` (kg m^2, without the blades)
/// held by `support`, at rotor speed `omega_rot` (rad/s), from about
/// `elements` coupled elements per blade. Parameters out of range are
/// refused by name.
pub fn precone_collective_frequencies(
    blade: &CoupledBlade,
    blades: usize,
    hub_inertia: f64,
    support: HubSupport,
    omega_rot: f64,
    elements: usize,
    count: usize,
) -> Result<Vec<f64>, PreconeError> {
    check_speed_and_mesh(omega_rot, elements)?;
    check(
        blades >= 1,
        "blades",
        blades as f64,
        "give at least one blade",
    )?;
    check(
        hub_inertia.is_finite() && hub_inertia >= 0.0,
        "hub inertia",
        hub_inertia,
        "give the hub's own inertia in kg m^2, finite and >= 0",
    )?;
    let positive =
        |name, value: f64, fix| check(value.is_finite() && value > 0.0, name, value, fix);
    match support {
        HubSupport::Free => {}
        HubSupport::Grounded { stiffness } => positive(
            "support stiffness",
            stiffness,
            "give k in N m/rad, finite and > 0 (HubSupport::Free for none)",
        )?,
        HubSupport::Condensed { stiffness, inertia } => {
            positive("k_DT", stiffness, "give k_DT in N m/rad, finite and > 0")?;
            positive("J_DT", inertia, "give J_DT in kg m^2, finite and > 0")?;
        }
    }
    let fe = assemble_coupled_collective(blade, blades, hub_inertia, omega_rot, elements);
    let gyro = assemble_coupled_gyroscopic(blade, omega_rot, elements);
    let nb = blades as f64;
    let y = gyro.matrix.len();
    // Blade coordinates, the hub psi at y, and the drive-train inertia phi
    // at y + 1 when condensed.
    let n = y + 1 + usize::from(matches!(support, HubSupport::Condensed { .. }));
    let within = |i: usize, j: usize| i <= y && j <= y;
    let mut k = square(n, |i, j| {
        if within(i, j) {
            fe.stiffness[i][j]
        } else {
            0.0
        }
    });
    let mut m = square(n, |i, j| if within(i, j) { fe.mass[i][j] } else { 0.0 });
    let mut g = square(n, |i, j| match (i < y, j < y) {
        (true, true) => nb * gyro.matrix[i][j],
        (true, false) if j == y => nb * gyro.hub[i],
        (false, true) if i == y => -nb * gyro.hub[j],
        _ => 0.0,
    });
    let [k, m, g] = match support {
        HubSupport::Grounded { stiffness } => {
            k[y][y] += stiffness;
            [k, m, g].map(|x| Dense::from_fn(n, |i, j| x[i][j]))
        }
        HubSupport::Free => routh(&k, &m, &g, omega_rot)?,
        HubSupport::Condensed { stiffness, inertia } => {
            let phi = y + 1;
            m[phi][phi] = inertia;
            for (i, j, s) in [(y, y, 1.0), (phi, phi, 1.0), (y, phi, -1.0), (phi, y, -1.0)] {
                k[i][j] += s * stiffness;
            }
            // psi = r + a, phi = a: the spin a is cyclic (K's row a is zero).
            for x in [&mut k, &mut m, &mut g] {
                congruence_with_shared_spin(x, y, phi);
            }
            routh(&k, &m, &g, omega_rot)?
        }
    };
    let mut omegas =
        gyroscopic_frequencies(&k, &m, &g).map_err(|e| PreconeError::from_solver(e, omega_rot))?;
    omegas.truncate(count);
    Ok(omegas)
}

fn square(n: usize, f: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    (0..n).map(|i| (0..n).map(|j| f(i, j)).collect()).collect()
}

/// T^T X T for the coordinates q = T q' that keep every coordinate but
/// write `from` as q'_from + q'_to (q_to = q'_to): column `to` gains column
/// `from`, then row `to` gains row `from`.
fn congruence_with_shared_spin(x: &mut [Vec<f64>], from: usize, to: usize) {
    for row in x.iter_mut() {
        row[to] += row[from];
    }
    let added = x[from].clone();
    for (t, a) in x[to].iter_mut().zip(added) {
        *t += a;
    }
}

/// Routh elimination of the last coordinate, cyclic (no stiffness), by its
/// conserved momentum (module docs): the reduced [K, M, G].
fn routh(
    k: &[Vec<f64>],
    m: &[Vec<f64>],
    g: &[Vec<f64>],
    speed: f64,
) -> Result<[Dense; 3], PreconeError> {
    let n = k.len();
    let spin: Vec<f64> = (0..n).map(|i| if i == n - 1 { 1.0 } else { 0.0 }).collect();
    routh_reduction(k, m, g, &[spin]).map_err(|e| PreconeError::from_solver(e, speed))
}

#[cfg(test)]
#[path = "precone_tests.rs"]
mod tests;
