//! Blade description: spanwise stations with piecewise-linear mass and
//! bending stiffness, the root attachment, centrifugal tension and mass
//! moments.

use thiserror::Error;

/// One spanwise station; properties vary linearly to the next station.
///
/// Two consecutive stations at the same radius describe a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// Radius from the rotor axis, m.
    pub radius: f64,
    /// Mass per unit length, kg/m.
    pub mass: f64,
    /// Bending stiffness EI for the direction analysed (flap or lag), N m^2.
    pub stiffness: f64,
}

/// How the blade root (the first station) is attached to the hub.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Root {
    /// Hingeless: displacement and slope follow the hub.
    Clamped,
    /// Articulated: displacement follows the hub at the hinge (the first
    /// station, so the hinge offset is its radius); the slope is free,
    /// restrained by a spring between blade and hub.
    Hinged {
        /// Hinge spring, N m/rad (0 for a free hinge).
        spring: f64,
    },
}

/// Bending direction, which selects the governing equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bending {
    /// Out of plane: EI w'''' - (T w')' + m w_tt = 0.
    Flap,
    /// In plane: EI v'''' - (T v')' - m Omega^2 v + m v_tt = 0.
    Lag,
}

impl Bending {
    /// The "effective" frequency squared that multiplies m v in the field
    /// equation at frequency `omega`: omega^2 (flap) or omega^2 + Omega^2 (lag).
    pub fn effective_frequency_squared(self, omega_rot: f64, omega: f64) -> f64 {
        match self {
            Bending::Flap => omega * omega,
            Bending::Lag => omega * omega + omega_rot * omega_rot,
        }
    }
}

/// Invalid blade data.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum BladeError {
    /// Fewer than two stations.
    #[error("a blade needs at least two stations, got {count}")]
    TooFewStations {
        /// Stations given.
        count: usize,
    },
    /// A radius that is negative or not finite.
    #[error("station {index}: radius {radius} m must be finite and non-negative")]
    BadRadius {
        /// Station index.
        index: usize,
        /// Offending radius, m.
        radius: f64,
    },
    /// A radius below the previous station's.
    #[error("station {index}: radius {radius} m is below the previous station's {previous} m")]
    RadiusDecreasing {
        /// Station index.
        index: usize,
        /// Offending radius, m.
        radius: f64,
        /// Previous radius, m.
        previous: f64,
    },
    /// All stations at one radius.
    #[error("the blade has zero length (all stations at {radius} m)")]
    ZeroLength {
        /// The common radius, m.
        radius: f64,
    },
    /// A negative or non-finite mass per length.
    #[error("station {index}: mass per length {value} kg/m must be finite and non-negative")]
    BadMass {
        /// Station index.
        index: usize,
        /// Offending value, kg/m.
        value: f64,
    },
    /// A non-positive or non-finite bending stiffness.
    #[error("station {index}: bending stiffness {value} N m^2 must be finite and positive")]
    BadStiffness {
        /// Station index.
        index: usize,
        /// Offending value, N m^2.
        value: f64,
    },
    /// A negative or non-finite hinge spring.
    #[error("hinge spring {value} N m/rad must be finite and non-negative")]
    BadSpring {
        /// Offending value, N m/rad.
        value: f64,
    },
}

/// One station interval with linear properties, in blade coordinates
/// x = r - r0 from the root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// Start, m from the root.
    pub x0: f64,
    /// End, m from the root.
    pub x1: f64,
    /// Mass per length at start and end, kg/m.
    pub mass: [f64; 2],
    /// Bending stiffness at start and end, N m^2.
    pub stiffness: [f64; 2],
    /// integral from x1 to the tip of m (r0 + s) ds, kg m (tension per Omega^2 at x1).
    pub tension_end: f64,
}

impl Interval {
    /// Length, m.
    pub fn length(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Linear interpolation weight of x (0 at x0, 1 at x1).
    fn weight(&self, x: f64) -> f64 {
        let h = self.length();
        if h > 0.0 {
            (x - self.x0) / h
        } else {
            0.0
        }
    }

    /// Mass per length at x, kg/m.
    pub fn mass_at(&self, x: f64) -> f64 {
        let t = self.weight(x);
        self.mass[0] + t * (self.mass[1] - self.mass[0])
    }

    /// Bending stiffness at x, N m^2.
    pub fn stiffness_at(&self, x: f64) -> f64 {
        let t = self.weight(x);
        self.stiffness[0] + t * (self.stiffness[1] - self.stiffness[0])
    }

    /// integral from x to the tip of m (r0 + s) ds (tension per Omega^2), kg m.
    ///
    /// In local u = s - x0, m(r0 + s) = (m0 + beta u)(R0 + u) with R0 = r0 + x0,
    /// integrated in closed form (a cubic in x).
    pub fn tension_per_omega2(&self, root_radius: f64, x: f64) -> f64 {
        let h = self.length();
        let m0 = self.mass[0];
        let beta = if h > 0.0 {
            (self.mass[1] - self.mass[0]) / h
        } else {
            0.0
        };
        let r = root_radius + self.x0;
        let prim = |u: f64| m0 * r * u + 0.5 * (m0 + beta * r) * u * u + beta * u * u * u / 3.0;
        self.tension_end + prim(h) - prim(x - self.x0)
    }
}

/// A blade: stations from root to tip and the root attachment.
#[derive(Clone, Debug, PartialEq)]
pub struct Blade {
    root_radius: f64,
    intervals: Vec<Interval>,
    root: Root,
}

impl Blade {
    /// A blade from stations ordered root to tip; the first station is the
    /// blade root (or hinge), at hub radius r0 = its radius.
    pub fn new(stations: &[Station], root: Root) -> Result<Self, BladeError> {
        if stations.len() < 2 {
            return Err(BladeError::TooFewStations {
                count: stations.len(),
            });
        }
        for (index, s) in stations.iter().enumerate() {
            if !(s.radius.is_finite() && s.radius >= 0.0) {
                return Err(BladeError::BadRadius {
                    index,
                    radius: s.radius,
                });
            }
            if index > 0 && s.radius < stations[index - 1].radius {
                return Err(BladeError::RadiusDecreasing {
                    index,
                    radius: s.radius,
                    previous: stations[index - 1].radius,
                });
            }
            if !(s.mass.is_finite() && s.mass >= 0.0) {
                return Err(BladeError::BadMass {
                    index,
                    value: s.mass,
                });
            }
            if !(s.stiffness.is_finite() && s.stiffness > 0.0) {
                return Err(BladeError::BadStiffness {
                    index,
                    value: s.stiffness,
                });
            }
        }
        if let Root::Hinged { spring } = root {
            if !(spring.is_finite() && spring >= 0.0) {
                return Err(BladeError::BadSpring { value: spring });
            }
        }
        let r0 = stations[0].radius;
        if stations[stations.len() - 1].radius <= r0 {
            return Err(BladeError::ZeroLength { radius: r0 });
        }
        let mut intervals: Vec<Interval> = stations
            .windows(2)
            .filter(|w| w[1].radius > w[0].radius)
            .map(|w| Interval {
                x0: w[0].radius - r0,
                x1: w[1].radius - r0,
                mass: [w[0].mass, w[1].mass],
                stiffness: [w[0].stiffness, w[1].stiffness],
                tension_end: 0.0,
            })
            .collect();
        // Accumulate the tension integral from the tip inward.
        let mut outboard = 0.0;
        for iv in intervals.iter_mut().rev() {
            iv.tension_end = outboard;
            outboard = iv.tension_per_omega2(r0, iv.x0);
        }
        Ok(Blade {
            root_radius: r0,
            intervals,
            root,
        })
    }

    /// A uniform blade of `length` from hub radius `root_radius`.
    pub fn uniform(
        root_radius: f64,
        length: f64,
        mass: f64,
        stiffness: f64,
        root: Root,
    ) -> Result<Self, BladeError> {
        let st = |radius| Station {
            radius,
            mass,
            stiffness,
        };
        Blade::new(&[st(root_radius), st(root_radius + length)], root)
    }

    /// The same sections with another root attachment.
    pub fn with_root(&self, root: Root) -> Result<Self, BladeError> {
        if let Root::Hinged { spring } = root {
            if !(spring.is_finite() && spring >= 0.0) {
                return Err(BladeError::BadSpring { value: spring });
            }
        }
        Ok(Blade {
            root,
            ..self.clone()
        })
    }

    /// The same sections (x from the root) with the root at hub radius
    /// `root_radius`: the tension integrals are taken from that radius. A
    /// preconed blade's tension is that of its in-plane geometry, see
    /// `coupled::precone`.
    pub(crate) fn with_root_radius(&self, root_radius: f64) -> Self {
        let mut intervals = self.intervals.clone();
        let mut outboard = 0.0;
        for iv in intervals.iter_mut().rev() {
            iv.tension_end = outboard;
            outboard = iv.tension_per_omega2(root_radius, iv.x0);
        }
        Blade {
            root_radius,
            intervals,
            root: self.root,
        }
    }

    /// Hub radius r0 of the root (hinge offset e for an articulated blade), m.
    pub fn root_radius(&self) -> f64 {
        self.root_radius
    }

    /// Span L from root to tip, m.
    pub fn length(&self) -> f64 {
        self.intervals.last().map_or(0.0, |iv| iv.x1)
    }

    /// Root attachment.
    pub fn root(&self) -> Root {
        self.root
    }

    /// Station intervals of non-zero length, root to tip.
    pub fn intervals(&self) -> &[Interval] {
        &self.intervals
    }

    /// Index of the interval holding x (the inner one at a station).
    pub fn interval_index(&self, x: f64) -> usize {
        let i = self.intervals.partition_point(|iv| iv.x1 < x);
        i.min(self.intervals.len() - 1)
    }

    /// Centrifugal tension T(x) = Omega^2 integral_x^L m (r0 + s) ds, N.
    pub fn tension(&self, omega_rot: f64, x: f64) -> f64 {
        let iv = &self.intervals[self.interval_index(x)];
        omega_rot * omega_rot * iv.tension_per_omega2(self.root_radius, x)
    }

    /// integral_0^L m (x - a)^k dx: the k-th mass moment (k <= 2) about the
    /// point at x = `a` (a = 0: the root or hinge; a = -r0: the rotor axis).
    ///
    /// k = 0 is the mass (kg), k = 1 the static moment S (kg m), k = 2 the
    /// inertia I (kg m^2). Exact: 2-point Gauss per interval (degree 3).
    pub fn mass_moment(&self, k: u32, a: f64) -> f64 {
        let g = [0.5 - 0.5 / 3f64.sqrt(), 0.5 + 0.5 / 3f64.sqrt()];
        self.intervals
            .iter()
            .map(|iv| {
                g.iter()
                    .map(|&t| {
                        let x = iv.x0 + t * iv.length();
                        0.5 * iv.length() * iv.mass_at(x) * (x - a).powi(k as i32)
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// Polar moment of inertia of the rigid blade about the rotor axis,
    /// integral m (r0 + x)^2 dx, kg m^2.
    pub fn axis_inertia(&self) -> f64 {
        self.mass_moment(2, -self.root_radius)
    }

    /// The rotation parameter Omega L^2 sqrt(m_max / EI_min) at rotor speed
    /// `omega_rot` (rad/s): the ratio of the centrifugal stiffening to the
    /// bending stiffness that sets how finely a beam must be meshed (12 at
    /// the end of the published tables; 10 to 15 on helicopter blades).
    pub fn rotation_parameter(&self, omega_rot: f64) -> f64 {
        let (m, [ei_min, _]) = self.extremes();
        omega_rot.abs() * self.length().powi(2) * (m / ei_min).sqrt()
    }

    /// The largest mass per length and the smallest and largest EI over
    /// the stations (linear between them, so the extremes are at stations).
    fn extremes(&self) -> (f64, [f64; 2]) {
        self.intervals
            .iter()
            .fold((0.0f64, [f64::INFINITY, 0.0f64]), |(m, [lo, hi]), iv| {
                (
                    m.max(iv.mass[0]).max(iv.mass[1]),
                    [
                        lo.min(iv.stiffness[0]).min(iv.stiffness[1]),
                        hi.max(iv.stiffness[0]).max(iv.stiffness[1]),
                    ],
                )
            })
    }

    /// A characteristic frequency sqrt(EI_max / (m_max L^4)) (rad/s), which
    /// sets the scale for "small" in root searches.
    pub fn frequency_scale(&self) -> f64 {
        let (m, [_, ei]) = self.extremes();
        let l = self.length();
        (ei / (m.max(f64::MIN_POSITIVE) * l.powi(4))).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tension of a uniform blade: m Omega^2 [(L^2 - x^2)/2 + r0 (L - x)].
    #[test]
    fn uniform_tension_closed_form() {
        let b = Blade::uniform(0.3, 2.0, 1.5, 10.0, Root::Clamped).unwrap();
        for x in [0.0, 0.4, 1.3, 2.0] {
            let exact = 1.5 * 9.0 * ((4.0 - x * x) / 2.0 + 0.3 * (2.0 - x));
            assert!((b.tension(3.0, x) - exact).abs() < 1e-12 * exact.max(1.0));
        }
    }

    /// A step made of a repeated radius, tension continuous across it.
    #[test]
    fn steps_and_tension_continuity() {
        let s = |radius, mass| Station {
            radius,
            mass,
            stiffness: 1.0,
        };
        let b = Blade::new(
            &[s(0.5, 2.0), s(1.0, 2.0), s(1.0, 1.0), s(2.0, 3.0)],
            Root::Clamped,
        )
        .unwrap();
        assert_eq!(b.intervals().len(), 2);
        let lo = b.intervals()[0].tension_per_omega2(0.5, 0.5);
        let hi = b.intervals()[1].tension_per_omega2(0.5, 0.5);
        assert!((lo - hi).abs() < 1e-14);
        // integral_0^1 (1 + 2u)(1 + u) du over r = 1 + u
        assert!((hi - (1.0 + 1.5 + 2.0 / 3.0)).abs() < 1e-14);
        assert!((b.mass_moment(0, 0.0) - (1.0 + 2.0)).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_data() {
        let s = |radius, stiffness| Station {
            radius,
            mass: 1.0,
            stiffness,
        };
        assert!(matches!(
            Blade::new(&[s(0.0, 1.0)], Root::Clamped),
            Err(BladeError::TooFewStations { count: 1 })
        ));
        assert!(matches!(
            Blade::new(&[s(1.0, 1.0), s(0.5, 1.0)], Root::Clamped),
            Err(BladeError::RadiusDecreasing { index: 1, .. })
        ));
        assert!(matches!(
            Blade::new(&[s(0.0, 1.0), s(1.0, 0.0)], Root::Clamped),
            Err(BladeError::BadStiffness { index: 1, .. })
        ));
        assert!(matches!(
            Blade::new(&[s(0.0, 1.0), s(1.0, 1.0)], Root::Hinged { spring: -1.0 }),
            Err(BladeError::BadSpring { .. })
        ));
    }
}
