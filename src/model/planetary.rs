//! A simple planetary gear set inside the torsional model: sun, carrier and
//! ring are model nodes, the planets are ideal (rigid) meshes.
//!
//! Kinematics (docs/planetary.md): rolling without slip at both meshes gives
//! the Willis equation `z_s w_s + z_r w_r - (z_s + z_r) w_c = 0` (the same
//! for the angles measured from a common start) and the planet's absolute
//! spin `w_p = (w_c r_c - w_s r_s) / r_p`, with `r_c = (r_s + r_r) / 2` and
//! `r_p = (r_r - r_s) / 2`.

use super::{NodeId, Origin};

/// A planetary gear set with ideal meshes.
#[derive(Clone, Debug, PartialEq)]
pub struct Planetary {
    /// Unique name.
    pub name: String,
    /// Node of the sun.
    pub sun: NodeId,
    /// Node of the carrier.
    pub carrier: NodeId,
    /// Node of the ring.
    pub ring: NodeId,
    /// Sun tooth count or pitch radius (only ratios enter the kinematics).
    pub z_sun: f64,
    /// Ring tooth count or pitch radius, in the same measure as `z_sun`.
    pub z_ring: f64,
    /// Number of planets.
    pub planets: usize,
    /// Polar inertia of one planet about its own axis, kg m^2.
    pub planet_inertia: f64,
    /// Mass of one planet, kg (it orbits at the carrier arm).
    pub planet_mass: f64,
    /// Carrier arm (distance of the planet centres from the axis), m;
    /// `None` when only tooth counts are known (then `planet_mass` is 0).
    pub carrier_radius: Option<f64>,
    /// Where the planetary was defined.
    pub origin: Origin,
}

impl Planetary {
    /// Willis coefficients on (sun, carrier, ring):
    /// `z_s theta_s - (z_s + z_r) theta_c + z_r theta_r = 0`.
    pub fn willis(&self) -> [(NodeId, f64); 3] {
        [
            (self.sun, self.z_sun),
            (self.carrier, -(self.z_sun + self.z_ring)),
            (self.ring, self.z_ring),
        ]
    }

    /// Planet spin as a combination of carrier and sun speeds:
    /// `w_p = a w_c + b w_s` with `a = r_c / r_p`, `b = -r_s / r_p`.
    pub fn planet_spin(&self) -> [(NodeId, f64); 2] {
        let rp = 0.5 * (self.z_ring - self.z_sun);
        let rc = 0.5 * (self.z_sun + self.z_ring);
        [(self.carrier, rc / rp), (self.sun, -self.z_sun / rp)]
    }

    /// Inertia the orbiting planets add to the carrier, `N m_p r_c^2`, kg m^2.
    pub fn orbit_inertia(&self) -> f64 {
        let rc = self.carrier_radius.unwrap_or(0.0);
        self.planets as f64 * self.planet_mass * rc * rc
    }

    /// The stationary ratio with the ring held, `w_s / w_c = 1 + z_r / z_s`.
    pub fn ring_fixed_ratio(&self) -> f64 {
        1.0 + self.z_ring / self.z_sun
    }
}
