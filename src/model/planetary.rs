//! A simple planetary gear set inside the torsional model: sun, carrier and
//! ring are model nodes; each of the two meshes is ideal (rigid) or
//! compliant (a linear spring along the line of action of every planet).
//!
//! Kinematics (docs/planetary.md): rolling without slip at both meshes gives
//! the Willis equation `z_s w_s + z_r w_r - (z_s + z_r) w_c = 0` (the same
//! for the angles measured from a common start) and the planet's absolute
//! spin `w_p = (w_c r_c - w_s r_s) / r_p`, with `r_c = (r_s + r_r) / 2` and
//! `r_p = (r_r - r_s) / 2`.
//!
//! Compliant meshes (docs/planetary.md): with the planets' absolute spin
//! angle `phi_p`, the mesh deflections are `d_sp = r_s th_s - r_c th_c + r_p phi_p`
//! and `d_rp = r_r th_r - r_c th_c - r_p phi_p`; both zero give back the Willis
//! row and the planet spin above. All planets move in phase (Lin & Parker's
//! rotational modes), so N planets act as one with `N k` per mesh.

use super::{NodeId, Origin};

/// A planetary gear set.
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
    /// Sun-planet mesh stiffness of one planet, N/m; `None`: ideal mesh.
    pub sun_mesh_stiffness: Option<f64>,
    /// Ring-planet mesh stiffness of one planet, N/m; `None`: ideal mesh.
    pub ring_mesh_stiffness: Option<f64>,
    /// Where the planetary was defined.
    pub origin: Origin,
}

/// A compliant mesh as a spring: strain energy `stiffness d^2 / 2` with the
/// deflection `d = sum c theta[dof]` (m).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshSpring {
    /// Physical DOFs and their coefficients in the deflection, m per rad.
    pub terms: Vec<(usize, f64)>,
    /// `N k` for N planets in phase, N/m.
    pub stiffness: f64,
}

/// The planet spin angle `phi_p` in the terms of the assembly: either its own
/// coordinate (both meshes compliant) or fixed by the ideal mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanetSpin {
    /// `phi_p` is the physical DOF with this index.
    Coordinate(usize),
    /// `phi_p` follows from sun, carrier and ring by the ideal mesh(es).
    Kinematic,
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

    /// Planet spin as a combination of carrier and sun speeds (ideal sun
    /// mesh, `d_sp = 0`): `w_p = a w_c + b w_s` with `a = r_c / r_p`, `b = -r_s / r_p`.
    pub fn planet_spin(&self) -> [(NodeId, f64); 2] {
        let rp = 0.5 * (self.z_ring - self.z_sun);
        let rc = 0.5 * (self.z_sun + self.z_ring);
        [(self.carrier, rc / rp), (self.sun, -self.z_sun / rp)]
    }

    /// Planet spin from the ring mesh alone (ideal ring mesh, `d_rp = 0`):
    /// `w_p = (r_r w_r - r_c w_c) / r_p`.
    pub fn planet_spin_from_ring(&self) -> [(NodeId, f64); 2] {
        let rp = 0.5 * (self.z_ring - self.z_sun);
        let rc = 0.5 * (self.z_sun + self.z_ring);
        [(self.ring, self.z_ring / rp), (self.carrier, -rc / rp)]
    }

    /// Both meshes ideal: the Willis row holds.
    pub fn is_ideal(&self) -> bool {
        self.sun_mesh_stiffness.is_none() && self.ring_mesh_stiffness.is_none()
    }

    /// Both meshes compliant: the planet spin is a coordinate of its own.
    pub fn needs_planet_coordinate(&self) -> bool {
        self.sun_mesh_stiffness.is_some() && self.ring_mesh_stiffness.is_some()
    }

    /// The planet spin `phi_p` as terms over physical DOFs: the coordinate
    /// itself, else the relation of an ideal mesh (the sun mesh when both are).
    pub fn planet_spin_terms(&self, spin: PlanetSpin) -> Vec<(usize, f64)> {
        match spin {
            PlanetSpin::Coordinate(dof) => vec![(dof, 1.0)],
            PlanetSpin::Kinematic if self.sun_mesh_stiffness.is_some() => {
                self.planet_spin_from_ring().to_vec()
            }
            PlanetSpin::Kinematic => self.planet_spin().to_vec(),
        }
    }

    /// Pitch radii `(r_s, r_r, r_c, r_p)` in metres, known when the carrier
    /// arm is (radii or a module given).
    pub fn radii(&self) -> Option<[f64; 4]> {
        let rc = self.carrier_radius?;
        // z are teeth or radii: proportional to the pitch radii at one module.
        let scale = rc / (0.5 * (self.z_sun + self.z_ring));
        let (rs, rr) = (scale * self.z_sun, scale * self.z_ring);
        Some([rs, rr, rc, 0.5 * (rr - rs)])
    }

    /// The compliant meshes as springs over physical DOFs, so the strain
    /// energy is `N k d^2 / 2`. `d_sp = r_s th_s - r_c th_c + r_p phi_p`,
    /// `d_rp = r_r th_r - r_c th_c - r_p phi_p`, with `phi_p` from
    /// [`Self::planet_spin_terms`]. Empty for an ideal planetary or when the
    /// radii are unknown (the reader refuses that).
    pub fn mesh_springs(&self, spin: PlanetSpin) -> Vec<MeshSpring> {
        let Some([rs, rr, rc, rp]) = self.radii() else {
            return Vec::new();
        };
        let n = self.planets as f64;
        let phi = self.planet_spin_terms(spin);
        let mut out = Vec::new();
        let meshes = [
            (self.sun_mesh_stiffness, self.sun, rs, rp),
            (self.ring_mesh_stiffness, self.ring, rr, -rp),
        ];
        for (k, member, r_member, r_planet) in meshes {
            let Some(k) = k else { continue };
            let mut terms = vec![(member, r_member), (self.carrier, -rc)];
            for &(dof, c) in &phi {
                add_term(&mut terms, dof, r_planet * c);
            }
            out.push(MeshSpring {
                terms,
                stiffness: n * k,
            });
        }
        out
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

/// Add `c` to the coefficient of `dof`, merging equal DOFs.
fn add_term(terms: &mut Vec<(usize, f64)>, dof: usize, c: f64) {
    match terms.iter_mut().find(|t| t.0 == dof) {
        Some(t) => t.1 += c,
        None => terms.push((dof, c)),
    }
}
