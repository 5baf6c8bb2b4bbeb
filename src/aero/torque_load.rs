//! The aerodynamic shaft torque of a trimmed rotor as a load for time-domain
//! simulation: `Q(Omega, psi)`, thrust and flight speed held by the trim at
//! every speed (seed 003 Fig. 16, seed 002 Figs. 8-9).
//!
//! The rotor torque is the sum over the N_b blades of one blade's periodic
//! torque, so only multiples of N_b/rev survive:
//! `Q(Omega, psi) = Q_0(Omega) + sum_k [a_k(Omega) cos(k N_b psi) + b_k(Omega) sin(k N_b psi)]`.
//! The coefficients are tabulated over speed (trimmed there) and interpolated
//! linearly in Omega. The load is quasi-steady: the trim is assumed to follow
//! the speed change (as seed 002's trim algorithm does).

use std::f64::consts::PI;

use super::condition::Settings;
use super::error::AeroError;
use super::grid::BladeGrid;
use super::loads::{blade_loads, RotorState};
use super::performance::ReferenceState;
use super::rotor::RotorAero;
use super::trim::trim;

/// Tabulated Q(Omega, psi).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueLoad {
    /// Blade count N_b.
    pub blade_count: usize,
    /// Rotor speeds of the table, rad/s, ascending.
    pub omega: Vec<f64>,
    /// Mean torque at each speed, N m.
    pub mean: Vec<f64>,
    /// `harmonics[i][k] = (a, b)` of the (k+1) N_b/rev harmonic at `omega[i]`, N m.
    pub harmonics: Vec<Vec<(f64, f64)>>,
}

impl TorqueLoad {
    /// Trim at each speed ratio of `speeds` (ascending) and resolve the torque over
    /// `settings.azimuth_points` azimuths per revolution (harmonics below half that).
    pub fn new(
        rotor: &RotorAero,
        state: &ReferenceState,
        speeds: &[f64],
        settings: &Settings,
    ) -> Result<Self, AeroError> {
        let thrust = state.thrust(rotor);
        let nb = rotor.blade_count;
        let npsi = settings.azimuth_points.max(2 * nb + 1);
        let nh = (npsi - 1) / 2 / nb;
        let mut out = TorqueLoad {
            blade_count: nb,
            omega: Vec::new(),
            mean: Vec::new(),
            harmonics: Vec::new(),
        };
        let mut prev: Option<RotorState> = None;
        for &s in speeds {
            let cond = state.condition(s);
            let t = trim(rotor, &cond, thrust, settings, prev.as_ref())?;
            prev = Some(t.state);
            let grid = BladeGrid::new(rotor, t.tip_loss_radius, settings.radial_points);
            let scale = cond.density
                * rotor.disk_area()
                * (cond.omega * rotor.radius).powi(2)
                * rotor.radius
                / PI;
            // One blade's torque around the revolution, N m.
            let blade: Vec<f64> = (0..npsi)
                .map(|k| {
                    let psi = 2.0 * PI * k as f64 / npsi as f64;
                    let b = blade_loads(
                        rotor,
                        &grid,
                        &cond,
                        &t.state,
                        settings.kinematics,
                        psi.sin(),
                        psi.cos(),
                    );
                    b.torque * scale
                })
                .collect();
            // Fourier coefficients of the rotor sum: N_b times the blade's at multiples of N_b.
            let harm = (1..=nh)
                .map(|k| {
                    let n = (k * nb) as f64;
                    let (mut a, mut b) = (0.0, 0.0);
                    for (j, q) in blade.iter().enumerate() {
                        let psi = 2.0 * PI * j as f64 / npsi as f64;
                        a += q * (n * psi).cos();
                        b += q * (n * psi).sin();
                    }
                    (
                        2.0 * nb as f64 * a / npsi as f64,
                        2.0 * nb as f64 * b / npsi as f64,
                    )
                })
                .collect();
            out.omega.push(cond.omega);
            out.mean
                .push(nb as f64 * blade.iter().sum::<f64>() / npsi as f64);
            out.harmonics.push(harm);
        }
        Ok(out)
    }

    /// Index and fraction for linear interpolation in speed (clamped to the table).
    fn bracket(&self, omega: f64) -> (usize, usize, f64) {
        let n = self.omega.len();
        if n == 1 || omega <= self.omega[0] {
            return (0, 0, 0.0);
        }
        if omega >= self.omega[n - 1] {
            return (n - 1, n - 1, 0.0);
        }
        let i = self.omega.partition_point(|&w| w <= omega) - 1;
        (
            i,
            i + 1,
            (omega - self.omega[i]) / (self.omega[i + 1] - self.omega[i]),
        )
    }

    /// Mean aerodynamic torque at speed `omega`, N m.
    pub fn mean_torque(&self, omega: f64) -> f64 {
        let (i, j, t) = self.bracket(omega);
        self.mean[i] + t * (self.mean[j] - self.mean[i])
    }

    /// Aerodynamic shaft torque at speed `omega` (rad/s) and rotor azimuth `psi` (rad), N m.
    pub fn torque(&self, omega: f64, psi: f64) -> f64 {
        let (i, j, t) = self.bracket(omega);
        let mut q = self.mean[i] + t * (self.mean[j] - self.mean[i]);
        for (k, (hi, hj)) in self.harmonics[i].iter().zip(&self.harmonics[j]).enumerate() {
            let n = ((k + 1) * self.blade_count) as f64;
            let a = hi.0 + t * (hj.0 - hi.0);
            let b = hi.1 + t * (hj.1 - hi.1);
            q += a * (n * psi).cos() + b * (n * psi).sin();
        }
        q
    }

    /// Amplitude of the k-th blade-passage harmonic (k N_b/rev, k >= 1) at `omega`, N m.
    pub fn harmonic_amplitude(&self, omega: f64, k: usize) -> f64 {
        let (i, j, t) = self.bracket(omega);
        let (Some(hi), Some(hj)) = (self.harmonics[i].get(k - 1), self.harmonics[j].get(k - 1))
        else {
            return 0.0;
        };
        let a = hi.0 + t * (hj.0 - hi.0);
        let b = hi.1 + t * (hj.1 - hi.1);
        a.hypot(b)
    }
}

/// Seed 003's speed change: Omega_1 until t_1, then
/// `Omega_1 + (Omega_2 - Omega_1) (1 - cos(pi (t - t_1)/T)) / 2` for T seconds, then Omega_2.
/// (The printed formula has `Omega_1 - Omega_2`, which would move away from Omega_2.)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CosineSpeedChange {
    /// Initial speed, rad/s.
    pub from: f64,
    /// Final speed, rad/s.
    pub to: f64,
    /// Start of the change, s.
    pub start: f64,
    /// Duration T, s.
    pub duration: f64,
}

impl CosineSpeedChange {
    /// Speed at time t, rad/s.
    pub fn speed(&self, t: f64) -> f64 {
        let tau = ((t - self.start) / self.duration).clamp(0.0, 1.0);
        self.from + (self.to - self.from) * 0.5 * (1.0 - (PI * tau).cos())
    }

    /// Acceleration at time t, rad/s^2.
    pub fn acceleration(&self, t: f64) -> f64 {
        let tau = (t - self.start) / self.duration;
        if !(0.0..=1.0).contains(&tau) {
            return 0.0;
        }
        (self.to - self.from) * 0.5 * PI / self.duration * (PI * tau).sin()
    }

    /// Rotor azimuth at time t (exact integral of the speed from psi(0) = 0), rad.
    pub fn azimuth(&self, t: f64) -> f64 {
        let t1 = self.start;
        if t <= t1 {
            return self.from * t;
        }
        let d = self.duration;
        let ramp = |s: f64| {
            self.from * s + (self.to - self.from) * 0.5 * (s - d / PI * (PI * s / d).sin())
        };
        if t <= t1 + d {
            self.from * t1 + ramp(t - t1)
        } else {
            self.from * t1 + ramp(d) + self.to * (t - t1 - d)
        }
    }
}

/// Shaft torque of a rotor of polar inertia `inertia` driven through a
/// prescribed speed change: `Q_shaft = Q_aero(Omega, psi) + J dOmega/dt`,
/// sampled every `dt` from 0 to `end`. Returns (t, Omega, Q_shaft).
pub fn shaft_torque_history(
    load: &TorqueLoad,
    inertia: f64,
    change: &CosineSpeedChange,
    dt: f64,
    end: f64,
) -> Vec<(f64, f64, f64)> {
    let n = (end / dt).round() as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 * dt;
            let w = change.speed(t);
            (
                t,
                w,
                load.torque(w, change.azimuth(t)) + inertia * change.acceleration(t),
            )
        })
        .collect()
}
