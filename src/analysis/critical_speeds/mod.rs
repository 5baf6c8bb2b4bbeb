//! Bending critical speeds of bearing-supported drive shafts (seed 000,
//! eqs. 10-13, with the distributed mass the printed eq. 10 lacks).
//!
//! Model: Euler-Bernoulli beam segments with distributed mass (no rotary
//! inertia of the shaft section, no gyroscopic moments, no shear
//! deformation), isotropic bearings, lumped masses with diametral inertia,
//! flexible couplings. Without gyroscopic terms forward and backward whirl
//! coincide and a critical speed is a bending natural frequency, in rad/s,
//! of either lateral plane (each is listed once).
//!
//! Roots (method [`Method::Tmm`]): the Wittrick-Williams count J(omega)
//! (number of natural frequencies below omega, from the exact dynamic
//! stiffness) brackets each root alone by bisection, so close and even
//! repeated roots are never missed; inside its bracket each root is refined
//! by the Illinois method on the sign of the TMM boundary determinant and
//! then checked by the count on both sides (relative width 1e-10); if that
//! check fails, bisection on the count alone finishes it.

mod count;
mod fem;
mod layout;
mod tmm;

use std::f64::consts::PI;

use crate::model::drive_shaft::DriveShaft;
use crate::model::Origin;
use layout::Layout;

/// Which critical speeds to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Selection {
    /// The lowest N critical speeds (zero-frequency mechanism modes excluded).
    Count(usize),
    /// Every critical speed up to this speed, rad/s.
    MaxSpeed(f64),
}

/// Solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// Exact transfer matrices, Wittrick-Williams isolation.
    Tmm,
    /// Cubic-Hermite finite elements, this many per span (the check).
    Fem {
        /// Elements per span between stations.
        elements_per_span: usize,
    },
}

/// One critical speed.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalSpeed {
    /// 1-based index among the elastic (non-zero) critical speeds.
    pub index: usize,
    /// rad/s.
    pub omega: f64,
    /// Operating speed divided by this critical speed, if an operating speed is known.
    pub speed_ratio: Option<f64>,
}

impl CriticalSpeed {
    /// rpm.
    pub fn rpm(&self) -> f64 {
        self.omega * 30.0 / PI
    }

    /// Whirl frequency, Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.omega / (2.0 * PI)
    }
}

/// How much work the solution took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Evaluations {
    /// Wittrick-Williams counts.
    pub counts: usize,
    /// Boundary-determinant evaluations.
    pub determinants: usize,
    /// Roots finished by count bisection because the determinant check failed.
    pub fallbacks: usize,
}

/// Critical speeds of one shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalSpeeds {
    /// Shaft name.
    pub shaft: String,
    /// Method used.
    pub method: Method,
    /// Zero-frequency modes per plane (a shaft not held, or a hinge between bearings).
    pub rigid_body_modes: usize,
    /// Operating speed, rad/s, if the file gives one.
    pub operating_speed: Option<f64>,
    /// Critical speeds, ascending; a repeated one is listed once per multiplicity.
    pub speeds: Vec<CriticalSpeed>,
    /// Work done.
    pub evaluations: Evaluations,
}

/// Why critical speeds could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CriticalSpeedError {
    /// The speed limit is not a positive finite number.
    #[error(
        "the speed limit {0} rad/s is not a positive finite number; give --max-speed > 0 (rpm)"
    )]
    BadSpeedLimit(f64),
    /// The FEM mesh size is zero.
    #[error("--elements must be at least 1")]
    BadElementCount,
    /// More critical speeds asked for than the root isolation is made for.
    #[error("--count {0} asks for more than {MAX_CRITICAL_SPEEDS} critical speeds per shaft; give a smaller --count")]
    TooManyRequested(usize),
    /// The speed limit lies above more critical speeds than the root isolation is made for.
    #[error("drive shaft `{shaft}` ({origin}): --max-speed {limit_rpm:.4e} rpm lies above about {estimated:.3e} critical speeds (at most {MAX_CRITICAL_SPEEDS} per shaft); give --max-speed below {suggested_rpm:.4e} rpm")]
    SpeedLimitTooHigh {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
        /// The requested limit, rpm.
        limit_rpm: f64,
        /// Estimated critical speeds below it.
        estimated: f64,
        /// A limit with about [`MAX_CRITICAL_SPEEDS`] critical speeds below it, rpm.
        suggested_rpm: f64,
    },
    /// The FEM mesh is too large for the dense eigen solver.
    #[error("drive shaft `{shaft}` ({origin}): --elements {elements} gives {dofs} degrees of freedom, more than the {MAX_FEM_DOFS} of the dense FEM check; give --elements {max_elements} or fewer")]
    TooManyElements {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
        /// Requested elements per span.
        elements: usize,
        /// Resulting degrees of freedom.
        dofs: usize,
        /// The largest element count within the limit.
        max_elements: usize,
    },
    /// The FEM check gave an elastic eigenvalue that is not a positive finite number.
    #[error("drive shaft `{shaft}` ({origin}): the finite-element check gave omega^2 = {value:.4e} for an elastic critical speed, not a positive finite number; the stiffness or mass ratios are too extreme for it (beyond 1e15): use --method tmm or moderate the values")]
    FemNotPositive {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
        /// The offending eigenvalue, (rad/s)^2.
        value: f64,
    },
    /// The count could not be evaluated (singular at every nearby trial).
    #[error("drive shaft `{shaft}` ({origin}): the critical speeds cannot be counted near {omega:.6e} rad/s ({:.6e} rpm): the dynamic stiffness matrix is singular to rounding at every trial speed there, as with stiffness or mass ratios beyond 1e15; check the shaft for extreme values, or ask for critical speeds below that speed (--max-speed, --count)", .omega * 30.0 / PI)]
    NonFinite {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
        /// Trial speed, rad/s.
        omega: f64,
    },
    /// Fewer critical speeds than requested below the largest trial speed.
    #[error("drive shaft `{shaft}` ({origin}): only {found} of {requested} critical speeds found below {limit_rpm:.3e} rpm")]
    NotBracketed {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
        /// Requested.
        requested: usize,
        /// Found.
        found: usize,
        /// Highest trial speed, rpm.
        limit_rpm: f64,
    },
    /// The finite-element eigen solver failed.
    #[error("drive shaft `{shaft}` ({origin}): the finite-element eigen solver failed (mass matrix not positive definite or no convergence); use --method tmm")]
    Eigen {
        /// Shaft name.
        shaft: String,
        /// Where it was defined.
        origin: Origin,
    },
}

/// Most critical speeds per shaft one call computes: the count bisects every
/// root on a mesh that grows with the speed, so the work grows about
/// quadratically with the number of roots.
pub const MAX_CRITICAL_SPEEDS: usize = 2000;

/// Most degrees of freedom of the dense FEM check (its eigen solver needs
/// O(n^2) memory and O(n^3) work).
pub const MAX_FEM_DOFS: usize = 3000;

/// Critical speeds of `shaft`.
pub fn critical_speeds(
    shaft: &DriveShaft,
    method: Method,
    selection: Selection,
) -> Result<CriticalSpeeds, CriticalSpeedError> {
    let layout = Layout::new(shaft);
    match selection {
        Selection::MaxSpeed(w) => {
            if !(w.is_finite() && w > 0.0) {
                return Err(CriticalSpeedError::BadSpeedLimit(w));
            }
            // The estimate grows as sqrt(omega); scaling the one at 1 rad/s
            // keeps it finite where omega^2 itself would overflow.
            let at_one = count::estimated_modes_below(&layout, 1.0);
            let estimated = at_one * w.sqrt();
            if estimated > MAX_CRITICAL_SPEEDS as f64 {
                let suggested = (MAX_CRITICAL_SPEEDS as f64 / at_one).powi(2);
                return Err(CriticalSpeedError::SpeedLimitTooHigh {
                    shaft: shaft.name.clone(),
                    origin: shaft.origin.clone(),
                    limit_rpm: w * 30.0 / PI,
                    estimated,
                    suggested_rpm: suggested * 30.0 / PI,
                });
            }
        }
        Selection::Count(n) if n > MAX_CRITICAL_SPEEDS => {
            return Err(CriticalSpeedError::TooManyRequested(n));
        }
        Selection::Count(_) => {}
    }
    let rigid = layout.rigid_body_modes();
    let mut solver = Solver {
        shaft,
        layout: &layout,
        rigid,
        evaluations: Evaluations::default(),
    };
    let omegas = match method {
        Method::Tmm => solver.tmm(selection)?,
        Method::Fem { elements_per_span } => solver.fem(selection, elements_per_span)?,
    };
    let speeds = omegas
        .into_iter()
        .enumerate()
        .map(|(i, omega)| CriticalSpeed {
            index: i + 1,
            omega,
            speed_ratio: shaft.operating_speed.map(|op| op / omega),
        })
        .collect();
    Ok(CriticalSpeeds {
        shaft: shaft.name.clone(),
        method,
        rigid_body_modes: rigid,
        operating_speed: shaft.operating_speed,
        speeds,
        evaluations: solver.evaluations,
    })
}

/// Relative width to which a root's bracket is checked by the count.
const CHECK_WIDTH: f64 = 1e-10;
/// Relative width below which a bracket holding several roots is a repeated root.
const REPEATED_WIDTH: f64 = 1e-12;

struct Solver<'a> {
    shaft: &'a DriveShaft,
    layout: &'a Layout,
    rigid: usize,
    evaluations: Evaluations,
}

impl Solver<'_> {
    /// Elastic critical speeds below omega (J(omega) minus the rigid-body modes).
    fn below(&mut self, omega: f64) -> Result<usize, CriticalSpeedError> {
        self.evaluations.counts += 1;
        // K is singular or infinite only at isolated speeds: step off them.
        for k in 0..8 {
            let trial = omega * (1.0 + 1e-13 * f64::from(k) * if k % 2 == 0 { 1.0 } else { -1.0 });
            if let Some(j) = count::modes_below(self.layout, trial) {
                return Ok(j.saturating_sub(self.rigid));
            }
        }
        Err(CriticalSpeedError::NonFinite {
            shaft: self.shaft.name.clone(),
            origin: self.shaft.origin.clone(),
            omega,
        })
    }

    fn delta(&mut self, omega: f64) -> f64 {
        self.evaluations.determinants += 1;
        tmm::boundary_determinant(self.layout, omega)
    }

    /// A first trial speed: the pinned-pinned frequency of the whole length
    /// with the softest and heaviest section (any positive value would do).
    fn scale(&self) -> f64 {
        let ei = self
            .layout
            .spans
            .iter()
            .map(|s| s.ei)
            .fold(f64::INFINITY, f64::min);
        let m = self
            .layout
            .spans
            .iter()
            .map(|s| s.mass_per_length)
            .fold(0.0, f64::max);
        (PI / self.layout.length).powi(2) * (ei / m).sqrt()
    }

    fn tmm(&mut self, selection: Selection) -> Result<Vec<f64>, CriticalSpeedError> {
        let (hi, wanted) = match selection {
            Selection::MaxSpeed(w) => (w, None),
            Selection::Count(0) => return Ok(Vec::new()),
            Selection::Count(n) => {
                let mut hi = self.scale();
                let mut doublings = 0;
                while self.below(hi)? < n {
                    hi *= 2.0;
                    doublings += 1;
                    if doublings > 200 || !hi.is_finite() {
                        let found = self.below(hi.min(f64::MAX))?;
                        return Err(CriticalSpeedError::NotBracketed {
                            shaft: self.shaft.name.clone(),
                            origin: self.shaft.origin.clone(),
                            requested: n,
                            found,
                            limit_rpm: hi * 30.0 / PI,
                        });
                    }
                }
                (hi, Some(n))
            }
        };
        let n_hi = self.below(hi)?;
        let mut roots = Vec::new();
        // Brackets (a, b, count(a), count(b)), lowest first.
        let mut stack = vec![(0.0, hi, 0, n_hi)];
        while let Some((a, b, ca, cb)) = stack.pop() {
            if cb == ca {
                continue;
            }
            if cb == ca + 1 {
                roots.push(self.refine(a, b, ca, cb)?);
            } else if b - a <= REPEATED_WIDTH * b {
                roots.extend(std::iter::repeat(0.5 * (a + b)).take(cb - ca));
            } else {
                let mid = 0.5 * (a + b);
                let cm = self.below(mid)?;
                // Upper half first on the stack so the lower half pops first.
                stack.push((mid, b, cm, cb));
                stack.push((a, mid, ca, cm));
            }
            if wanted.is_some_and(|n| roots.len() >= n) {
                break;
            }
        }
        roots.sort_by(f64::total_cmp);
        if let Some(n) = wanted {
            roots.truncate(n);
        }
        Ok(roots)
    }

    /// The single root in (a, b): Illinois on sign(Delta), checked by the count.
    fn refine(&mut self, a: f64, b: f64, ca: usize, cb: usize) -> Result<f64, CriticalSpeedError> {
        if let Some(x) = self.illinois(a, b) {
            let lo = (x * (1.0 - CHECK_WIDTH)).max(a);
            let hi = (x * (1.0 + CHECK_WIDTH)).min(b);
            if self.below(lo)? == ca && self.below(hi)? == cb {
                return Ok(x);
            }
        }
        self.evaluations.fallbacks += 1;
        let (mut lo, mut hi) = (a, b);
        while hi - lo > 1e-14 * hi {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            match self.below(mid) {
                Ok(c) if c == ca => lo = mid,
                Ok(_) => hi = mid,
                // Within rounding of the root K is singular, and a pivot may come
                // out exactly zero at every trial (seen on the xv15 interconnect
                // shaft at 4.4e4 and 1.0e5 rad/s). The bracket holds exactly this
                // one root, so once it is as narrow as the check width, mid is the
                // root to that accuracy.
                Err(CriticalSpeedError::NonFinite { .. }) if hi - lo <= CHECK_WIDTH * hi => {
                    return Ok(mid)
                }
                Err(e) => return Err(e),
            }
        }
        Ok(0.5 * (lo + hi))
    }

    fn illinois(&mut self, a: f64, b: f64) -> Option<f64> {
        // The count bracket may start at omega = 0 (a mechanism's Delta is 0 there).
        let (mut x0, mut x1) = (if a > 0.0 { a } else { 1e-9 * b }, b);
        let (mut f0, mut f1) = (self.delta(x0), self.delta(x1));
        if !(f0.is_finite() && f1.is_finite()) || f0.signum() == f1.signum() || f0 == 0.0 {
            return None;
        }
        for _ in 0..200 {
            if f1 == 0.0 || (x1 - x0).abs() <= 4.0 * f64::EPSILON * x1.abs() {
                return Some(x1);
            }
            let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
            let x2 = if x2 > x0.min(x1) && x2 < x0.max(x1) {
                x2
            } else {
                0.5 * (x0 + x1)
            };
            let f2 = self.delta(x2);
            if !f2.is_finite() {
                return None;
            }
            if f2.signum() == f1.signum() {
                f0 *= 0.5;
            } else {
                x0 = x1;
                f0 = f1;
            }
            x1 = x2;
            f1 = f2;
        }
        Some(x1)
    }

    fn fem(
        &mut self,
        selection: Selection,
        elements: usize,
    ) -> Result<Vec<f64>, CriticalSpeedError> {
        if elements == 0 {
            return Err(CriticalSpeedError::BadElementCount);
        }
        let spans = self.layout.spans.len();
        let dofs = fem::dof_count(self.layout, elements);
        if dofs > MAX_FEM_DOFS {
            return Err(CriticalSpeedError::TooManyElements {
                shaft: self.shaft.name.clone(),
                origin: self.shaft.origin.clone(),
                elements,
                dofs,
                max_elements: (MAX_FEM_DOFS.saturating_sub(self.layout.dof_count)
                    / (2 * spans.max(1))
                    + 1)
                .max(1),
            });
        }
        let values =
            fem::eigenvalues(self.layout, elements).ok_or_else(|| CriticalSpeedError::Eigen {
                shaft: self.shaft.name.clone(),
                origin: self.shaft.origin.clone(),
            })?;
        let elastic: Vec<f64> = values.into_iter().skip(self.rigid).collect();
        if let Some(&bad) = elastic.iter().find(|l| !(l.is_finite() && **l > 0.0)) {
            return Err(CriticalSpeedError::FemNotPositive {
                shaft: self.shaft.name.clone(),
                origin: self.shaft.origin.clone(),
                value: bad,
            });
        }
        let elastic = elastic.into_iter().map(f64::sqrt);
        Ok(match selection {
            Selection::Count(n) => elastic.take(n).collect(),
            Selection::MaxSpeed(w) => elastic.take_while(|&x| x <= w).collect(),
        })
    }
}
