//! A drive shaft in bending: segments, bearings, lumped masses and couplings
//! along one straight axis (interconnect and tail-rotor drive shafts on
//! hanger bearings, seed 000 Fig. 5). Positions are measured from the shaft's
//! first end, x = 0, in m.

use super::Origin;

/// A uniform length of shaft: Euler-Bernoulli beam with distributed mass.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamSegment {
    /// Length, m (> 0).
    pub length: f64,
    /// Bending stiffness E I, N m^2 (> 0).
    pub bending_stiffness: f64,
    /// Mass per unit length, kg/m (> 0).
    pub mass_per_length: f64,
    /// Where the segment was written.
    pub origin: Origin,
}

/// Stiffness of one direction of a support.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Restraint {
    /// No restraint in this direction.
    Free,
    /// A spring: N/m radially, N m/rad for tilt (> 0).
    Spring(f64),
    /// Held at zero (the limit of an infinitely stiff spring).
    Rigid,
}

/// A bearing (hanger bearing, gearbox support) at a point of the shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct Bearing {
    /// Position, m from the first end (0 ..= total length).
    pub position: f64,
    /// Radial (lateral) restraint.
    pub radial: Restraint,
    /// Tilt (slope) restraint; `Free` for a self-aligning or single-row ball bearing.
    pub tilt: Restraint,
    /// Where the bearing was written.
    pub origin: Origin,
}

/// A rigid body on the shaft (coupling flange, disk, gear): mass and
/// diametral moment of inertia about an axis through its centre,
/// perpendicular to the shaft.
#[derive(Clone, Debug, PartialEq)]
pub struct PointMass {
    /// Position, m from the first end.
    pub position: f64,
    /// Mass, kg (>= 0).
    pub mass: f64,
    /// Diametral (transverse) moment of inertia, kg m^2 (>= 0).
    pub diametral_inertia: f64,
    /// Where the mass was written.
    pub origin: Origin,
}

/// A flexible coupling: deflection, bending moment and shear pass through;
/// the slope may jump, resisted by an angular (misalignment) stiffness.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupling {
    /// Position, m from the first end (strictly inside the shaft).
    pub position: f64,
    /// Bending (angular) stiffness, N m/rad; 0 for a free hinge (Hooke joint, spline).
    pub angular_stiffness: f64,
    /// Where the coupling was written.
    pub origin: Origin,
}

/// A complete, validated drive shaft: segments end to end, everything else
/// at positions inside `[0, length]`, sorted by position.
#[derive(Clone, Debug, PartialEq)]
pub struct DriveShaft {
    /// Unique name.
    pub name: String,
    /// Segments in order from x = 0.
    pub segments: Vec<BeamSegment>,
    /// Bearings, sorted by position.
    pub bearings: Vec<Bearing>,
    /// Lumped masses, sorted by position.
    pub masses: Vec<PointMass>,
    /// Couplings, sorted by position.
    pub couplings: Vec<Coupling>,
    /// Operating speed, rad/s, if given (used for separation margins only).
    pub operating_speed: Option<f64>,
    /// Where the `[[drive_shaft]]` block starts.
    pub origin: Origin,
}

impl DriveShaft {
    /// Total length, m.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// Total mass of segments and lumped masses, kg.
    pub fn total_mass(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| s.length * s.mass_per_length)
            .sum::<f64>()
            + self.masses.iter().map(|m| m.mass).sum::<f64>()
    }
}
