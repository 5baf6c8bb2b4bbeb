//! Blade-element loads of a rotor at given controls, flapping and inflow:
//! azimuth-resolved per blade, and their rotor averages.
//!
//! Non-dimensional velocities (by Omega R) at x = r/R, azimuth psi:
//! `U_T = x + mu sin psi`,
//! `U_P = lambda(x, psi) + (x - e) beta' + mu beta cos psi`,
//! pitch `theta = theta_0 + theta_tw(x) + theta_1c cos psi + theta_1s sin psi`,
//! inflow angle `phi = atan2(U_P, U_T)`, angle of attack `alpha = theta - phi`.
//! Per unit span (divided by rho (Omega R)^2 R^2): normal force
//! `f_z = U^2 c/(2R) (c_l cos phi - c_d sin phi)` and in-plane drag
//! `f_x = U^2 c/(2R) (c_l sin phi + c_d cos phi)`, so that
//! `C_T = N_b/pi mean_psi int f_z dx`, `C_Q = C_P = N_b/pi mean_psi int f_x x dx`,
//! and the flap moment about the hinge per blade is `int f_z (x - e) dx`.

use std::f64::consts::PI;

use super::condition::{Controls, Flapping, FlightCondition, Kinematics};
use super::grid::BladeGrid;
use super::rotor::RotorAero;

/// Induced inflow: mean lambda_0 and the linear gradients k_x, k_y.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InducedInflow {
    /// Mean induced inflow lambda_0 (positive down through the disk).
    pub mean: f64,
    /// Longitudinal gradient k_x.
    pub kx: f64,
    /// Lateral gradient k_y.
    pub ky: f64,
}

/// Everything that fixes the blade loads besides the rotor and the air.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorState {
    /// Blade pitch.
    pub controls: Controls,
    /// Flapping.
    pub flapping: Flapping,
    /// Induced inflow.
    pub inflow: InducedInflow,
    /// Forward tilt of the disk alpha (free-stream inflow mu tan alpha), rad.
    pub disk_tilt: f64,
}

impl RotorState {
    /// Total inflow at the centre: mu tan(alpha) + lambda_c + lambda_0.
    pub fn mean_inflow(&self, cond: &FlightCondition) -> f64 {
        cond.advance_ratio * self.disk_tilt.tan() + cond.climb_ratio + self.inflow.mean
    }
}

/// Non-dimensional loads of one blade at one azimuth.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BladeLoads {
    /// Normal force int f_z dx.
    pub normal: f64,
    /// Torque about the shaft int f_x x dx.
    pub torque: f64,
    /// Flap moment about the hinge int f_z (x - e) dx.
    pub flap: f64,
}

/// Rotor averages over one revolution.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RotorLoads {
    /// Thrust coefficient C_T = T / (rho pi R^2 (Omega R)^2).
    pub ct: f64,
    /// Torque (= power) coefficient C_Q = Q / (rho pi R^2 (Omega R)^2 R).
    pub cq: f64,
    /// Flap-moment harmonics per blade: mean, 2 mean(m cos psi), 2 mean(m sin psi).
    pub flap: [f64; 3],
}

/// Loads of one blade at azimuth `psi` (given its sine and cosine).
#[allow(clippy::too_many_arguments)]
pub fn blade_loads(
    rotor: &RotorAero,
    grid: &BladeGrid,
    cond: &FlightCondition,
    state: &RotorState,
    kinematics: Kinematics,
    sin_psi: f64,
    cos_psi: f64,
) -> BladeLoads {
    let mu = cond.advance_ratio;
    let tip_mach = cond.omega * rotor.radius / cond.speed_of_sound;
    let e = rotor.hinge_offset;
    let f = &state.flapping;
    let c = &state.controls;
    let beta = f.coning + f.cosine * cos_psi + f.sine * sin_psi;
    let beta_rate = -f.cosine * sin_psi + f.sine * cos_psi;
    let pitch = c.collective + c.lateral * cos_psi + c.longitudinal * sin_psi;
    let l0 = state.mean_inflow(cond);
    let li = state.inflow.mean;
    let grad = li * (state.inflow.kx * cos_psi + state.inflow.ky * sin_psi);
    let mut out = BladeLoads::default();
    for s in &grid.stations {
        let x = s.x;
        let ut = x + mu * sin_psi;
        let up = l0 + grad * x + (x - e) * beta_rate + mu * beta * cos_psi;
        let (u2, phi, cos_phi, sin_phi) = match kinematics {
            Kinematics::Exact => {
                let u2 = ut * ut + up * up;
                let u = u2.sqrt();
                let phi = up.atan2(ut);
                if u > 0.0 {
                    (u2, phi, ut / u, up / u)
                } else {
                    (0.0, 0.0, 1.0, 0.0)
                }
            }
            Kinematics::SmallAngle => {
                let phi = up / ut;
                (ut * ut, phi, 1.0, phi)
            }
        };
        let alpha = pitch + s.twist - phi;
        let (mut cl, cd) = rotor.airfoils[s.airfoil]
            .1
            .lift_drag(alpha, tip_mach * u2.sqrt());
        if !s.lifting {
            cl = 0.0;
        }
        let q = 0.5 * u2 * s.chord * s.weight;
        let fz = q * (cl * cos_phi - cd * sin_phi);
        let fx = q * (cl * sin_phi + cd * cos_phi);
        out.normal += fz;
        out.torque += fx * x;
        out.flap += fz * (x - e);
    }
    out
}

/// Azimuths psi_k = 2 pi k / n and their sines and cosines.
pub fn azimuths(n: usize) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|k| {
            let psi = 2.0 * PI * k as f64 / n as f64;
            (psi, psi.sin(), psi.cos())
        })
        .collect()
}

/// Rotor averages over `n_psi` equally spaced azimuths (exact for trigonometric
/// polynomials of degree below n_psi).
pub fn rotor_loads(
    rotor: &RotorAero,
    grid: &BladeGrid,
    cond: &FlightCondition,
    state: &RotorState,
    kinematics: Kinematics,
    psi: &[(f64, f64, f64)],
) -> RotorLoads {
    let mut out = RotorLoads::default();
    let n = psi.len() as f64;
    for &(_, s, c) in psi {
        let b = blade_loads(rotor, grid, cond, state, kinematics, s, c);
        out.ct += b.normal;
        out.cq += b.torque;
        out.flap[0] += b.flap;
        out.flap[1] += 2.0 * b.flap * c;
        out.flap[2] += 2.0 * b.flap * s;
    }
    let nb = rotor.blade_count as f64 / PI;
    out.ct *= nb / n;
    out.cq *= nb / n;
    for m in &mut out.flap {
        *m /= n;
    }
    out
}
