//! Rotors whose blades' lag and flap are coupled by the structural pitch,
//! and their torsion too by a mass-axis offset (`RotorBeams::coupled`): the
//! held-hub family and which motion dominates each mode.
//!
//! With the coupling, lag and flap (and torsion) are one held-hub family
//! (its N - 1 cyclic copies are modes of the whole system, as for lag
//! alone), and every collective mode that moves the blades in the rotor
//! plane loads the hub. A mode is called lag, flap or torsion by its blades'
//! kinetic energy: the motion with the largest share (int m v^2, int m w^2,
//! int I_p phi^2; for lag and flap alone, lag when the in-plane motion
//! carries at least half of it). The shape comes from
//! the coupled FEM on [`SHAPE_ELEMENTS`] elements at the mode's frequency
//! (inverse iteration with the hub held; the response to the hub's rotation
//! for a collective mode on a free hub), whichever method gave the frequency:
//! a share needs no more accuracy than that.

use super::fem_gyroscopic::real_form;
use super::gyroscopic_count::GyroscopicCount;
use super::modes::{AnalysisError, BladeMotion, Method};
use crate::assembly::constrained::BLADE_ELEMENTS;
use crate::elements::rotating_beam::branch::hub_dynamic_stiffness;
use crate::elements::rotating_beam::coupled::fem::{
    assemble_coupled_blade, assemble_coupled_collective, coupled_fem_frequencies, CoupledMatrices,
};
use crate::elements::rotating_beam::coupled::precone::assemble_coupled_gyroscopic;
use crate::elements::rotating_beam::coupled::{
    coupled_blade_frequencies, coupled_modes_below, Component, CoupledBlade, CoupledBranch,
};
use crate::elements::rotating_beam::{clamped_modes_below, Bending};
use crate::linalg::band_lu::{band_product as product, bandwidths, BandLu};
use crate::model::{Model, Rotor};

/// Elements of the FEM that tells lag from flap (the share is read to a few
/// per cent; 40 cubic elements put the lowest modes within 1e-6).
pub(crate) const SHAPE_ELEMENTS: usize = 40;

/// Inverse-iteration steps for a held-hub shape: the shift sits within
/// rounding of the eigenvalue, so one step converges; two remove any doubt.
const INVERSE_STEPS: usize = 2;

/// A collective mode within this relative distance (in omega^2) of a
/// held-hub eigenvalue of the shape FEM is that held-hub mode: the coupling
/// to the hub moves every coupled mode much further, and the shape FEM is
/// within 1e-6 of the solvers' frequencies for the lowest modes.
const HELD_MATCH: f64 = 1e-5;

/// A collective mode within this relative distance (in omega) of a
/// held-hub frequency of the solver's own family (same method, same mesh)
/// is that held-hub mode: a held-hub mode that does not load the hub is a
/// mode of the whole system to rounding (the TMM meets it as a pole), which
/// the shape FEM's [`HELD_MATCH`] cannot see once its own eigenvalue is off
/// by more (higher flap-torsion modes of a 46-station blade on 40 elements).
const SAME_FREQUENCY: f64 = 1e-9;

/// Relative distance of the shift from the shape FEM's eigenvalue within
/// which one inverse iteration leaves the other modes at rounding.
const SHIFT_ROUNDING: f64 = 1e-9;

/// Most shifts of [`MotionSplit::converged_held_mode`]: the Rayleigh
/// quotient iteration converges cubically, two or three shifts settle it.
const MAX_RESHIFTS: usize = 5;

/// A held-hub mode whose hub load c^T x is below this fraction of its
/// largest possible value sqrt(x^T M x I) does not move the drive train:
/// at pitch pi/2, or for a round section, flap is exactly decoupled and the
/// fraction is rounding (1e-16).
const AT_REST: f64 = 1e-9;

/// What the blades do in a collective mode.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct CollectiveMotion {
    /// Lag or flap.
    pub(crate) motion: BladeMotion,
    /// The mode is a held-hub blade mode that leaves the drive train at
    /// rest (to rounding): the solvers' drive-train shape is meaningless.
    pub(crate) drive_train_at_rest: bool,
    /// The blade's degrees of freedom in the mode (shape FEM).
    pub(crate) deflection: Deflection,
}

/// A blade's degrees of freedom in a mode of the shape FEM.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Deflection {
    /// The response to a unit hub rotation (relative to the turning hub):
    /// scaled by the mode's hub angle, it is the blades' part of the mode.
    PerHubRotation(Vec<f64>),
    /// A held-hub mode, of no scale relative to the drive train: the blades
    /// carry (nearly) all of the mode.
    Held(Vec<f64>),
}

/// Held-hub coupled bending frequencies (rad/s): every one below `limit`,
/// or the first `count`.
pub(crate) fn coupled_family(
    method: Method,
    blade: &CoupledBlade,
    speed: f64,
    limit: Option<f64>,
    count: usize,
) -> Result<Vec<f64>, AnalysisError> {
    if blade.precone() != 0.0 {
        // Only the FEM takes precone (the TMM refuses it before this).
        return precone_family(blade, speed, limit, count);
    }
    match method {
        Method::Tmm => {
            let wanted = limit.map_or(count, |w| coupled_modes_below(blade, speed, w));
            Ok(coupled_blade_frequencies(blade, speed, wanted))
        }
        Method::Fem => {
            let all = limit.map_or(count, |_| usize::MAX);
            let omegas = coupled_fem_frequencies(blade, speed, BLADE_ELEMENTS, all);
            if omegas.is_empty() && (limit.is_some() || count > 0) {
                return Err(AnalysisError::EigenSolver {
                    dofs: 4 * BLADE_ELEMENTS,
                });
            }
            Ok(match limit {
                Some(w) => omegas.into_iter().filter(|&o| o < w).collect(),
                None => omegas,
            })
        }
    }
}

/// Held-hub blade frequencies below `omega` (J0) of `rotor`'s in-plane
/// family: the coupled one when pitched, lag alone otherwise.
pub(crate) fn held_count(rotor: &Rotor, speed: f64, omega: f64) -> usize {
    match &rotor.beams.coupled {
        Some(c) => coupled_modes_below(c, speed, omega),
        None => clamped_modes_below(&rotor.beams.lag, Bending::Lag, speed, omega),
    }
}

/// Per-blade hub dynamic stiffness D(omega) of `rotor`, N m/rad.
pub(crate) fn hub_stiffness(rotor: &Rotor, speed: f64, omega: f64) -> f64 {
    match &rotor.beams.coupled {
        Some(c) => {
            CoupledBranch::new(c, speed, omega)
                .hub_contribution(omega)
                .stiffness
        }
        None => hub_dynamic_stiffness(&rotor.beams.lag, speed, omega),
    }
}

/// Held-hub frequencies (rad/s) of a preconed blade on [`BLADE_ELEMENTS`]
/// elements, Coriolis terms included: every one below `limit`, or the
/// first `count`, by Sturm counts on the real-form dynamic stiffness
/// (`gyroscopic_count`; the held blade has no rigid motion).
fn precone_family(
    blade: &CoupledBlade,
    speed: f64,
    limit: Option<f64>,
    count: usize,
) -> Result<Vec<f64>, AnalysisError> {
    let held = assemble_coupled_blade(blade, speed, BLADE_ELEMENTS);
    let coriolis = RealCoriolis::new(blade, speed, &held, BLADE_ELEMENTS);
    let n = held.mass.len();
    let triplets = |a: &[Vec<f64>]| -> Vec<(usize, usize, f64)> {
        (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter(|&(i, j)| a[i][j] != 0.0)
            .map(|(i, j)| (i, j, a[i][j]))
            .collect()
    };
    let [k, m, s] = [&held.stiffness, &held.mass, &coriolis.matrix].map(|a| triplets(a));
    let mut sturm = GyroscopicCount::new(n, [&k, &m, &s], &[]);
    match limit {
        Some(w) => sturm.below(w),
        None => sturm.lowest(count),
    }
    .map_err(|e| e.in_system(n))
}

/// Tells lag from flap in the modes of one coupled rotor at one speed.
///
/// A preconed blade's modes are taken in the real form of
/// `fem_gyroscopic` (flap w = i u): its held-hub dynamic stiffness is
/// K - omega^2 M + omega S, and a unit hub rotation loads it with
/// omega^2 c - omega s (`coriolis`).
pub(crate) struct MotionSplit {
    held: CoupledMatrices,
    /// The real-form Coriolis terms of a preconed blade.
    coriolis: Option<RealCoriolis>,
    /// int m (r0 + x) N_v per blade DOF: the load of a unit hub rotation per omega^2.
    coupling: Vec<f64>,
    /// int m (r0 + x)^2: the blade's inertia about the axis, kg m^2.
    axis_inertia: f64,
    /// The solver's held-hub frequencies of this family, rad/s.
    held_frequencies: Vec<f64>,
    /// Lower and upper bandwidths of the held-hub stiffness and mass
    /// together (node-major DOFs: two nodes' worth).
    band: (usize, usize),
    /// Per node of the shape FEM: its radius from the rotor axis (m) and
    /// the square roots of its lumped mass (kg) and polar inertia (kg m^2).
    nodes: Vec<NodeWeight>,
}

/// One preconed blade's Coriolis terms in the real form (`fem_gyroscopic`).
struct RealCoriolis {
    /// S on the held blade's DOFs, kg/s.
    matrix: Vec<Vec<f64>>,
    /// `S[i][hub]` per blade DOF, kg m/s.
    hub: Vec<f64>,
}

impl RealCoriolis {
    /// The terms of `blade` at rotor speed `speed` on the DOFs of `held`,
    /// assembled on `elements` elements.
    fn new(blade: &CoupledBlade, speed: f64, held: &CoupledMatrices, elements: usize) -> Self {
        let g = assemble_coupled_gyroscopic(blade, speed, elements);
        let n = held.mass.len();
        let flap = held.flap_dofs();
        let matrix = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| real_form(flap[i], flap[j], g.matrix[i][j]))
                    .collect()
            })
            .collect();
        // The hub is in-plane: `S[f][hub]` = `G[f][hub]` for a flap DOF f.
        RealCoriolis { matrix, hub: g.hub }
    }
}

/// Weights of one node of the shape FEM in [`MotionSplit::weighted`].
struct NodeWeight {
    radius: f64,
    sqrt_mass: f64,
    sqrt_polar: f64,
}

impl MotionSplit {
    /// The split for `blade` at rotor speed `speed` (rad/s).
    pub(crate) fn new(blade: &CoupledBlade, speed: f64) -> Self {
        let held = assemble_coupled_blade(blade, speed, SHAPE_ELEMENTS);
        let one = assemble_coupled_collective(blade, 1, 0.0, speed, SHAPE_ELEMENTS);
        let n = held.mass.len();
        let coupling = (0..n).map(|i| one.mass[i][n]).collect();
        let coriolis = (blade.precone() != 0.0)
            .then(|| RealCoriolis::new(blade, speed, &held, SHAPE_ELEMENTS));
        let band = bandwidths(n, |i, j| {
            let s = coriolis.as_ref().map_or(0.0, |c| c.matrix[i][j]);
            if held.mass[i][j] != 0.0 {
                held.mass[i][j]
            } else if s != 0.0 {
                s
            } else {
                held.stiffness[i][j]
            }
        });
        let nodes = node_weights(blade, &held.nodes);
        MotionSplit {
            held,
            coriolis,
            coupling,
            axis_inertia: one.mass[n][n],
            held_frequencies: Vec::new(),
            band,
            nodes,
        }
    }

    /// The blade's inertia about the rotor axis (coned when preconed), kg m^2.
    pub(crate) fn axis_inertia(&self) -> f64 {
        self.axis_inertia
    }

    /// Length of [`Self::weighted`]: three entries per node.
    pub(crate) fn weighted_len(&self) -> usize {
        3 * self.nodes.len()
    }

    /// One blade's part of a mode shape for following modes by their
    /// shape: per node sqrt(m) (v + r hub), sqrt(m) w and sqrt(I_p) phi,
    /// with m and I_p lumped (trapezoidal), so that dot products approximate
    /// the kinetic inner product of the blade's total motion. `q` is in the
    /// shape FEM's degrees of freedom, `hub` the hub's rotation (rad).
    pub(crate) fn weighted(&self, q: &[f64], hub: f64) -> Vec<f64> {
        let [v, w, phi] =
            [Component::Lag, Component::Flap, Component::Torsion].map(|c| self.held.nodal(q, c));
        self.nodes
            .iter()
            .enumerate()
            .flat_map(|(i, n)| {
                [
                    n.sqrt_mass * (v[i] + n.radius * hub),
                    n.sqrt_mass * w[i],
                    n.sqrt_polar * phi[i],
                ]
            })
            .collect()
    }

    /// The split that knows the solver's held-hub frequencies (rad/s) of
    /// the family (see [`SAME_FREQUENCY`]).
    pub(crate) fn with_held_frequencies(mut self, frequencies: &[f64]) -> Self {
        self.held_frequencies = frequencies.to_vec();
        self
    }

    /// The dominant motion of the held-hub mode at `omega` (rad/s), and
    /// the mode (shape FEM degrees of freedom, any scale).
    pub(crate) fn held(&self, omega: f64) -> (BladeMotion, Vec<f64>) {
        let x = self.held_mode(omega).0;
        (self.motion(&x), x)
    }

    /// The held-hub mode nearest `omega` (rad/s) and its eigenvalue (the
    /// Rayleigh quotient), by inverse iteration.
    fn held_mode(&self, omega: f64) -> (Vec<f64>, f64) {
        self.held_mode_near(omega * omega)
    }

    /// The held-hub dynamic stiffness K - w2 M (+ omega S when preconed),
    /// factored.
    fn dynamic(&self, w2: f64) -> Option<BandLu> {
        let n = self.held.mass.len();
        let omega = w2.max(0.0).sqrt();
        BandLu::new(n, self.band, |i, j| {
            let s = self
                .coriolis
                .as_ref()
                .map_or(0.0, |c| omega * c.matrix[i][j]);
            self.held.stiffness[i][j] - w2 * self.held.mass[i][j] + s
        })
    }

    /// The squared frequency of the held-hub vector `x`: the Rayleigh
    /// quotient, or for a preconed blade the square of the positive root of
    /// x^T (K - omega^2 M + omega S) x = 0.
    fn quotient(&self, x: &[f64]) -> f64 {
        let (k, m) = (
            quadratic(&self.held.stiffness, self.band, x),
            quadratic(&self.held.mass, self.band, x),
        );
        match &self.coriolis {
            None => k / m,
            Some(c) => {
                let s = quadratic(&c.matrix, self.band, x);
                let omega = (s + (s * s + 4.0 * m * k.max(0.0)).sqrt()) / (2.0 * m);
                omega * omega
            }
        }
    }

    /// The load of a unit hub rotation on the held blade per omega^2 at
    /// `omega`: c, less s / omega for a preconed blade.
    fn hub_load(&self, omega: f64) -> Vec<f64> {
        match &self.coriolis {
            None => self.coupling.clone(),
            Some(c) => self
                .coupling
                .iter()
                .zip(&c.hub)
                .map(|(a, s)| a - s / omega)
                .collect(),
        }
    }

    /// Per-blade hub dynamic stiffness of a preconed blade at `omega`
    /// (rad/s), N m/rad: -omega^2 I_axis - omega^2 l^T q with l the
    /// [`Self::hub_load`] and q the blades' response to the hub rotation.
    pub(crate) fn preconed_hub_stiffness(&self, omega: f64) -> Option<f64> {
        let w2 = omega * omega;
        let load = self.hub_load(omega);
        let rhs: Vec<f64> = load.iter().map(|l| w2 * l).collect();
        let q = self.dynamic(w2)?.solve(&rhs)?;
        let work: f64 = load.iter().zip(&q).map(|(l, x)| l * x).sum();
        Some(-w2 * (self.axis_inertia + work))
    }

    /// The held-hub mode nearest the eigenvalue `w2` (rad^2/s^2) and its
    /// Rayleigh quotient, by inverse iteration on one factorization.
    fn held_mode_near(&self, w2: f64) -> (Vec<f64>, f64) {
        let n = self.held.mass.len();
        // Shifted just below the eigenvalue: the system is regular and the
        // nearest mode dominates the solution by the ratio of the gaps.
        let shift = w2 * (1.0 - 1e-9);
        let a = self.dynamic(shift);
        let mut x = vec![1.0; n];
        for _ in 0..INVERSE_STEPS {
            let rhs = product(&self.held.mass, self.band, &x);
            match a.as_ref().and_then(|a| a.solve(&rhs)) {
                Some(y) => {
                    let scale = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    x = y.iter().map(|v| v / scale).collect();
                }
                // Exactly singular: x already spans the null space's neighbourhood.
                None => break,
            }
        }
        let lambda = self.quotient(&x);
        (x, lambda)
    }

    /// The held-hub mode at the shape FEM's eigenvalue nearest `w2`: inverse
    /// iteration shifted again at each Rayleigh quotient until two
    /// quotients agree to [`SHIFT_ROUNDING`] (at most [`MAX_RESHIFTS`]
    /// shifts). One shift is not enough where another held-hub mode is
    /// close: on `uh60a_elastic_offset.toml` at 1.0825 x, L2 lies 1.5e-4
    /// below T1 in the shape FEM, the first quotient was 1.1e-7 off, and
    /// one more shift left 6.5e-5 of L2's amplitude in the T1 vector: a
    /// hub load 2.3e-6 of its largest value, read as a mode that moves the
    /// drive train (labelled RD_TR2 by the TMM, RD_T1 with a modal inertia
    /// of 1.4e58 by the FEM).
    fn converged_held_mode(&self, w2: f64) -> Vec<f64> {
        let (mut x, mut lambda) = self.held_mode_near(w2);
        for _ in 1..MAX_RESHIFTS {
            let (next, quotient) = self.held_mode_near(lambda);
            let settled = (quotient - lambda).abs() <= SHIFT_ROUNDING * lambda.abs();
            (x, lambda) = (next, quotient);
            if settled {
                break;
            }
        }
        x
    }

    /// What the blades do in a collective mode at `omega` (rad/s) on a free
    /// hub: the held-hub mode there if `omega` is one (see [`HELD_MATCH`]
    /// and [`SAME_FREQUENCY`]), else the blades' response to the hub's
    /// rotation, (K - omega^2 M) q = omega^2 c (with the Coriolis terms
    /// of [`Self::hub_load`] when preconed).
    pub(crate) fn collective(&self, omega: f64) -> CollectiveMotion {
        let w2 = omega * omega;
        let (mut x, lambda) = self.held_mode(omega);
        let held = self
            .held_frequencies
            .iter()
            .any(|&h| (h - omega).abs() <= SAME_FREQUENCY * omega);
        let near = (lambda - w2).abs() <= HELD_MATCH * w2;
        if (held || near) && (lambda - w2).abs() > SHIFT_ROUNDING * w2 {
            // The shape FEM's own eigenvalue is further off than the shift's
            // rounding: shift again at its Rayleigh quotient, so that the
            // neighbouring modes (the decoupled lag of a flap-torsion mode)
            // fall to rounding before the hub load is read.
            x = self.converged_held_mode(lambda);
        }
        if held || near {
            let load: f64 = x
                .iter()
                .zip(&self.hub_load(omega))
                .map(|(a, c)| a * c)
                .sum();
            let mass = quadratic(&self.held.mass, self.band, &x);
            return CollectiveMotion {
                motion: self.motion(&x),
                drive_train_at_rest: load.abs() <= AT_REST * (mass * self.axis_inertia).sqrt(),
                deflection: Deflection::Held(x),
            };
        }
        let rhs: Vec<f64> = self.hub_load(omega).iter().map(|c| w2 * c).collect();
        let response = self.dynamic(w2).and_then(|a| a.solve(&rhs));
        let (motion, deflection) = match response {
            Some(q) => (self.motion(&q), Deflection::PerHubRotation(q)),
            None => (self.motion(&x), Deflection::Held(x)),
        };
        CollectiveMotion {
            motion,
            drive_train_at_rest: false,
            deflection,
        }
    }

    /// The motion with the largest share of the blades' kinetic energy, lag
    /// then flap on a tie (for lag and flap alone: lag from half of it).
    fn motion(&self, q: &[f64]) -> BladeMotion {
        let [lag, flap, torsion] = self.held.kinetic_shares(q);
        if lag >= flap && lag >= torsion {
            BladeMotion::Lag
        } else if flap >= torsion {
            BladeMotion::Flap
        } else {
            BladeMotion::Torsion
        }
    }
}

/// Each rotor's blade part of a mode's tracking shape
/// ([`super::tracking::tracking_shape`]): `motions[r]` is what the blades of
/// coupled rotor r do (`None` for a rotor without a split), `hub_angle(r)`
/// its hub's rotation in the mode. All N blades move alike, so a part is
/// sqrt(N) times [`MotionSplit::weighted`]. The flag says whether the drive
/// train's shape belongs to the mode's tracking shape: not where a rotor's
/// blades are in a held-hub mode, whose scale relative to the drive train is
/// unknown (and whose drive train is at rest or nearly so), so that the
/// blades alone then say what the mode is.
pub(crate) fn blade_parts(
    model: &Model,
    splits: &[Option<MotionSplit>],
    motions: &[Option<&CollectiveMotion>],
    hub_angle: impl Fn(usize) -> f64,
) -> (Vec<Option<Vec<f64>>>, bool) {
    let held = motions
        .iter()
        .any(|m| m.is_some_and(|m| matches!(m.deflection, Deflection::Held(_))));
    let parts = splits
        .iter()
        .enumerate()
        .map(|(r, split)| {
            let split = split.as_ref()?;
            let scale = (model.rotors[r].blades as f64).sqrt();
            let part = match motions[r].map(|m| &m.deflection) {
                Some(Deflection::Held(x)) => split.weighted(x, 0.0),
                Some(Deflection::PerHubRotation(q)) if !held => {
                    let angle = hub_angle(r);
                    let moved: Vec<f64> = q.iter().map(|v| v * angle).collect();
                    split.weighted(&moved, angle)
                }
                _ => vec![0.0; split.weighted_len()],
            };
            Some(part.into_iter().map(|v| scale * v).collect())
        })
        .collect();
    (parts, !held)
}

/// The weights of the shape FEM's nodes at `nodes` (m from the root):
/// mass and polar inertia per length times half the adjoining elements'
/// lengths.
fn node_weights(blade: &CoupledBlade, nodes: &[f64]) -> Vec<NodeWeight> {
    let lag = blade.lag();
    let r0 = lag.root_radius();
    (0..nodes.len())
        .map(|i| {
            let x = nodes[i];
            let before = if i > 0 { x - nodes[i - 1] } else { 0.0 };
            let after = nodes.get(i + 1).map_or(0.0, |next| next - x);
            let length = 0.5 * (before + after);
            let interval = lag.interval_index(x);
            let mass = lag.intervals()[interval].mass_at(x);
            let polar = blade.torsion_in(interval, x).map_or(0.0, |s| s.polar);
            NodeWeight {
                radius: r0 + x,
                sqrt_mass: (mass.max(0.0) * length).sqrt(),
                sqrt_polar: (polar.max(0.0) * length).sqrt(),
            }
        })
        .collect()
}

/// x^T A x for A zero outside `band`.
fn quadratic(a: &[Vec<f64>], band: (usize, usize), x: &[f64]) -> f64 {
    product(a, band, x)
        .iter()
        .zip(x)
        .map(|(y, xi)| xi * y)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::dense::solve;
    use crate::linalg::matrix::Matrix;

    /// K - w2 M of the held-hub shape FEM, dense.
    fn shifted(split: &MotionSplit, w2: f64) -> Matrix {
        let n = split.held.mass.len();
        Matrix::from_fn(n, n, |i, j| {
            split.held.stiffness[i][j] - w2 * split.held.mass[i][j]
        })
    }
    use crate::elements::rotating_beam::blade::Root;
    use crate::elements::rotating_beam::coupled::fixtures::{blade, torsion_blade};

    /// The kept factorization solves the shifted held-hub system of an
    /// offset blade as well as the dense solver (faer's LU) does: a normwise
    /// backward error ||b - A x|| / (||A|| ||x|| + ||b||) (infinity norms)
    /// below 1e-13 (n eps times a modest growth factor, n ~ 200), and the
    /// same solution as the dense solver to 1e-8 of its largest entry (the
    /// FEM matrix's condition, ~1e5 at these shifts, times that rounding).
    #[test]
    fn factored_solve_matches_the_dense_solver() {
        let b = blade(
            [[4.0e6, 2.5e6, 1.0e6], [6.0e5, 3.0e5, 1.5e5]],
            [Root::Clamped, Root::Clamped],
            [[0.35, 0.2], [0.2, -0.1]],
        );
        let b = torsion_blade(b, [0.04, -0.02, 0.06], None);
        let split = MotionSplit::new(&b, 27.0);
        let n = split.held.mass.len();
        for w2 in [0.0, 900.0, 3600.0] {
            let rhs: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
            let a = shifted(&split, w2);
            let dense = solve(&a, &Matrix::from_vec(n, 1, rhs.clone())).expect("regular shift");
            let kept = BandLu::new(n, bandwidths(n, |i, j| a[(i, j)]), |i, j| a[(i, j)])
                .and_then(|f| f.solve(&rhs))
                .expect("regular shift");
            let norm = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let a_norm = (0..n)
                .map(|i| (0..n).map(|j| a[(i, j)].abs()).sum::<f64>())
                .fold(0.0f64, f64::max);
            let residual: Vec<f64> = (0..n)
                .map(|i| rhs[i] - (0..n).map(|j| a[(i, j)] * kept[j]).sum::<f64>())
                .collect();
            let backward = norm(&residual) / (a_norm * norm(&kept) + norm(&rhs));
            assert!(backward <= 1e-13, "w2 {w2}: backward error {backward:e}");
            let size = dense.max_abs();
            for (d, k) in dense.as_slice().iter().zip(&kept) {
                assert!((d - k).abs() <= 1e-8 * size, "w2 {w2}: {d} vs {k}");
            }
        }
    }
}
