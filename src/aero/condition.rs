//! Operating condition, pitch controls, flapping and solver settings.

use super::error::AeroError;

/// Sea-level ISA air density, kg/m^3.
pub const SEA_LEVEL_DENSITY: f64 = 1.225;
/// Sea-level ISA speed of sound, m/s.
pub const SEA_LEVEL_SPEED_OF_SOUND: f64 = 340.294;

/// Air and rotor speed at one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightCondition {
    /// Air density rho, kg/m^3.
    pub density: f64,
    /// Speed of sound, m/s (for the section Mach numbers).
    pub speed_of_sound: f64,
    /// Rotor speed Omega, rad/s.
    pub omega: f64,
    /// Advance ratio mu = V / (Omega R) (edgewise component).
    pub advance_ratio: f64,
    /// Axial climb ratio lambda_c = V_c / (Omega R) (hover and climb).
    pub climb_ratio: f64,
}

impl FlightCondition {
    /// Sea-level standard air (rho = 1.225 kg/m^3, a = 340.29 m/s, ISA) at `omega`, in hover.
    pub fn sea_level(omega: f64) -> Self {
        FlightCondition {
            density: SEA_LEVEL_DENSITY,
            speed_of_sound: SEA_LEVEL_SPEED_OF_SOUND,
            omega,
            advance_ratio: 0.0,
            climb_ratio: 0.0,
        }
    }

    /// Check every value.
    pub fn validate(&self) -> Result<(), AeroError> {
        let bad = |what: &str, value: f64, fix: &str| {
            Err(AeroError::InvalidCondition {
                what: what.to_string(),
                value,
                fix: fix.to_string(),
            })
        };
        if !(self.density.is_finite() && self.density > 0.0) {
            return bad(
                "density",
                self.density,
                "give a positive air density in kg/m^3",
            );
        }
        if !(self.speed_of_sound.is_finite() && self.speed_of_sound > 0.0) {
            return bad(
                "speed of sound",
                self.speed_of_sound,
                "give a positive speed in m/s",
            );
        }
        if !(self.omega.is_finite() && self.omega > 0.0) {
            return bad(
                "rotor speed",
                self.omega,
                "give a positive rotor speed in rad/s",
            );
        }
        if !(self.advance_ratio.is_finite() && (0.0..=0.6).contains(&self.advance_ratio)) {
            return bad("advance ratio", self.advance_ratio, "give 0 <= mu <= 0.6");
        }
        if !(self.climb_ratio.is_finite() && self.climb_ratio.abs() <= 0.3) {
            return bad(
                "climb ratio",
                self.climb_ratio,
                "give |V_c/(Omega R)| <= 0.3 (no windmill brake state)",
            );
        }
        Ok(())
    }
}

/// Blade pitch: theta(x, psi) = theta_0 + theta_tw(x) + theta_1c cos psi + theta_1s sin psi.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Controls {
    /// Collective pitch theta_0 at the rotor centre (x = 0), rad.
    pub collective: f64,
    /// Lateral cyclic theta_1c, rad.
    pub lateral: f64,
    /// Longitudinal cyclic theta_1s, rad.
    pub longitudinal: f64,
}

/// Rigid flapping: beta(psi) = beta_0 + beta_1c cos psi + beta_1s sin psi (psi = 0 downstream).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flapping {
    /// Coning beta_0, rad.
    pub coning: f64,
    /// Longitudinal flapping beta_1c, rad (positive: disk tilted back).
    pub cosine: f64,
    /// Lateral flapping beta_1s, rad.
    pub sine: f64,
}

/// How the blade-element velocities and angles are formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kinematics {
    /// Resultant velocity and inflow angle exact: U^2 = U_T^2 + U_P^2, phi = atan2(U_P, U_T).
    Exact,
    /// Classical small-angle theory: U = U_T, phi = U_P/U_T, cos phi = 1, sin phi = phi
    /// (the form of the textbook closed forms).
    SmallAngle,
}

/// Discretisation and convergence settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Gauss points along the blade (spread over the segments between break points).
    pub radial_points: usize,
    /// Equally spaced azimuth steps per revolution.
    pub azimuth_points: usize,
    /// Blade-element kinematics.
    pub kinematics: Kinematics,
    /// Convergence: the largest scaled trim residual.
    pub tolerance: f64,
    /// Trim iteration limit.
    pub max_iterations: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            radial_points: 20,
            azimuth_points: 24,
            kinematics: Kinematics::Exact,
            tolerance: 1e-8,
            max_iterations: 40,
        }
    }
}
