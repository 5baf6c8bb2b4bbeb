//! One simple planetary gear set: sun, planets on a carrier, ring.
//!
//! With pitch radii `r_s`, `r_p`, `r_r = r_s + 2 r_p` and the carrier arm
//! `r_c = r_s + r_p`, rolling without slip at both meshes gives for the
//! planet centre speed `v = w_c r_c` and the planet's absolute spin `w_p`
//!
//! ```text
//! sun mesh:   v - w_p r_p = w_s r_s
//! ring mesh:  v + w_p r_p = w_r r_r
//! ```
//!
//! Their sum is the Willis equation `r_s w_s + r_r w_r - 2 r_c w_c = 0`, or
//! with tooth counts (radii proportional to teeth, same module)
//! `z_s w_s + z_r w_r - (z_s + z_r) w_c = 0`; their difference gives the
//! planet spin `w_p = (w_c r_c - w_s r_s) / r_p`. The lossless torques the
//! gear set takes from its three shafts are proportional to the Willis
//! coefficients, `T_s : T_r : T_c = z_s : z_r : -(z_s + z_r)` (virtual power).

use super::error::TransmissionError;

/// Inertias of the members, kg m^2 (each about its own axis).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanetaryInertia {
    /// Sun.
    pub sun: f64,
    /// Carrier (without planets).
    pub carrier: f64,
    /// Ring.
    pub ring: f64,
    /// One planet about its own axis.
    pub planet: f64,
    /// Mass of one planet, kg (orbits at the carrier arm).
    pub planet_mass: f64,
}

/// A planetary gear set with its three shafts named.
#[derive(Clone, Debug, PartialEq)]
pub struct Planetary {
    /// Element name.
    pub name: String,
    /// Shaft of the sun.
    pub sun: String,
    /// Shaft of the carrier.
    pub carrier: String,
    /// Shaft of the ring.
    pub ring: String,
    /// Sun pitch radius or tooth count (only ratios matter).
    pub z_sun: f64,
    /// Ring pitch radius or tooth count.
    pub z_ring: f64,
    /// Number of planets.
    pub planets: usize,
    /// Member inertias.
    pub inertia: PlanetaryInertia,
}

impl Planetary {
    /// From tooth counts; checks `z_r = z_s + 2 z_p` (same module at both
    /// meshes) and the equal-spacing assembly condition
    /// `(z_s + z_r) / planets` integer.
    ///
    /// # Errors
    /// [`TransmissionError::InconsistentTeeth`] naming the fix.
    pub fn from_teeth(
        name: &str,
        shafts: [&str; 3],
        teeth: [u32; 3],
        planets: usize,
        inertia: PlanetaryInertia,
    ) -> Result<Planetary, TransmissionError> {
        let [zs, zr, zp] = teeth;
        let bad = |detail: String| TransmissionError::InconsistentTeeth {
            name: name.to_string(),
            detail,
        };
        if zs == 0 || zp == 0 || zr == 0 {
            return Err(bad("every tooth count must be at least 1".into()));
        }
        if zr != zs + 2 * zp {
            return Err(bad(format!(
                "ring {zr} teeth but sun {zs} + 2 x planet {zp} = {}: with one module the ring needs z_ring = z_sun + 2 z_planet (e.g. ring = {})",
                zs + 2 * zp,
                zs + 2 * zp
            )));
        }
        if planets == 0 {
            return Err(bad("a planetary needs at least one planet".into()));
        }
        if (zs + zr) as usize % planets != 0 {
            return Err(bad(format!(
                "{planets} equally spaced planets need (z_sun + z_ring) = {} divisible by {planets}; change the tooth counts or the planet count",
                zs + zr
            )));
        }
        Planetary::from_radii(
            name,
            shafts,
            [f64::from(zs), f64::from(zr)],
            planets,
            inertia,
        )
    }

    /// From pitch radii (sun, ring); the planet radius is `(r_r - r_s)/2`.
    ///
    /// # Errors
    /// [`TransmissionError::InconsistentTeeth`] unless `0 < r_s < r_r`.
    pub fn from_radii(
        name: &str,
        shafts: [&str; 3],
        radii: [f64; 2],
        planets: usize,
        inertia: PlanetaryInertia,
    ) -> Result<Planetary, TransmissionError> {
        let [rs, rr] = radii;
        if !(rs > 0.0 && rr > rs && rr.is_finite()) {
            return Err(TransmissionError::InconsistentTeeth {
                name: name.to_string(),
                detail: format!(
                    "sun {rs} and ring {rr}: the ring must be larger than the sun (both positive)"
                ),
            });
        }
        let distinct = shafts[0] != shafts[1] && shafts[1] != shafts[2] && shafts[0] != shafts[2];
        if !distinct {
            return Err(TransmissionError::Parameter {
                element: format!("planetary `{name}`"),
                detail: "sun, carrier and ring must be three different shafts".into(),
            });
        }
        Ok(Planetary {
            name: name.to_string(),
            sun: shafts[0].to_string(),
            carrier: shafts[1].to_string(),
            ring: shafts[2].to_string(),
            z_sun: rs,
            z_ring: rr,
            planets,
            inertia,
        })
    }

    /// Stationary ratio `k = z_r / z_s` (carrier held: `w_s / w_r = -k`).
    pub fn k(&self) -> f64 {
        self.z_ring / self.z_sun
    }

    /// Willis coefficients on (sun, carrier, ring):
    /// `z_s w_s - (z_s + z_r) w_c + z_r w_r = 0`.
    pub fn willis(&self) -> [f64; 3] {
        [self.z_sun, -(self.z_sun + self.z_ring), self.z_ring]
    }

    /// Absolute planet spin speed from sun and carrier speeds,
    /// `w_p = (w_c r_c - w_s r_s) / r_p`.
    pub fn planet_speed(&self, sun: f64, carrier: f64) -> f64 {
        let rp = 0.5 * (self.z_ring - self.z_sun);
        let rc = self.z_sun + rp;
        (carrier * rc - sun * self.z_sun) / rp
    }
}
