//! Blade-element momentum theory in hover and axial climb: the inflow of each
//! annulus from equating its momentum thrust with its blade-element thrust,
//!
//! `4 F x (lambda - lambda_c) |lambda| = sigma(x)/2 U^2 (c_l cos phi - c_d sin phi)`,
//!
//! `sigma(x) = N_b c(x) / (pi R)`, U_T = x, U_P = lambda, with Prandtl's tip
//! loss `F = 2/pi acos(exp(-N_b (1 - x) / (2 lambda)))` if chosen. (|lambda|
//! keeps the momentum side monotonic where a section lifts downwards.)

use std::f64::consts::PI;

use super::condition::{FlightCondition, Kinematics, Settings};
use super::error::AeroError;
use super::grid::BladeGrid;
use super::rotor::{RotorAero, TipLoss};

/// One annulus of the solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Annulus {
    /// x = r/R.
    pub x: f64,
    /// Total inflow lambda (lambda_c + induced).
    pub inflow: f64,
    /// Tip-loss factor F (1 without tip loss).
    pub tip_loss: f64,
    /// dC_T/dx.
    pub thrust: f64,
    /// dC_P/dx.
    pub power: f64,
}

/// Hover/climb solution at one collective.
#[derive(Clone, Debug, PartialEq)]
pub struct HoverSolution {
    /// Collective theta_0 (at x = 0), rad.
    pub collective: f64,
    /// Annuli at the quadrature stations.
    pub annuli: Vec<Annulus>,
    /// C_T.
    pub ct: f64,
    /// C_P (= C_Q).
    pub cp: f64,
    /// Induced part: the sum of lambda dC_T (includes the climb power lambda_c C_T).
    pub cp_induced: f64,
    /// Profile part: the drag torque.
    pub cp_profile: f64,
}

/// Solve the annuli at collective `theta0`.
pub fn hover(
    rotor: &RotorAero,
    cond: &FlightCondition,
    theta0: f64,
    settings: &Settings,
) -> Result<HoverSolution, AeroError> {
    rotor.validate()?;
    cond.validate()?;
    let tip_b = match rotor.tip_loss {
        TipLoss::Factor(b) => b,
        _ => 1.0,
    };
    let grid = BladeGrid::new(rotor, tip_b, settings.radial_points);
    let tip_mach = cond.omega * rotor.radius / cond.speed_of_sound;
    let lc = cond.climb_ratio;
    let nb = rotor.blade_count as f64;
    let mut sol = HoverSolution {
        collective: theta0,
        annuli: Vec::with_capacity(grid.stations.len()),
        ct: 0.0,
        cp: 0.0,
        cp_induced: 0.0,
        cp_profile: 0.0,
    };
    for s in &grid.stations {
        let x = s.x;
        let sigma = nb * s.chord / PI;
        let airfoil = &rotor.airfoils[s.airfoil].1;
        // Blade-element thrust and (lift, drag) torque parts per dx at inflow `l`.
        let element = |l: f64| {
            let (u2, phi, cphi, sphi) = match settings.kinematics {
                Kinematics::Exact => {
                    let u2 = x * x + l * l;
                    let u = u2.sqrt();
                    (u2, l.atan2(x), x / u, l / u)
                }
                Kinematics::SmallAngle => (x * x, l / x, 1.0, l / x),
            };
            let (mut cl, cd) = airfoil.lift_drag(theta0 + s.twist - phi, tip_mach * u2.sqrt());
            if !s.lifting {
                cl = 0.0;
            }
            let q = 0.5 * sigma * u2;
            (
                q * (cl * cphi - cd * sphi),
                q * cl * sphi * x,
                q * cd * cphi * x,
            )
        };
        let tip = |l: f64| match rotor.tip_loss {
            TipLoss::Prandtl if l > 0.0 => {
                let f = nb * (1.0 - x) / (2.0 * l);
                2.0 / PI * (-f).exp().clamp(0.0, 1.0).acos()
            }
            _ => 1.0,
        };
        let g = |l: f64| 4.0 * tip(l) * x * (l - lc) * l.abs() - element(l).0;
        let l = root(g, lc - 0.5, lc + 0.5).ok_or_else(|| AeroError::NonFinite {
            what: format!("hover inflow at r/R = {x:.3}"),
        })?;
        let (dt, dpi, dp0) = element(l);
        sol.ct += s.weight * dt;
        sol.cp_induced += s.weight * dpi;
        sol.cp_profile += s.weight * dp0;
        sol.annuli.push(Annulus {
            x,
            inflow: l,
            tip_loss: tip(l),
            thrust: dt,
            power: dpi + dp0,
        });
    }
    sol.cp = sol.cp_induced + sol.cp_profile;
    if !(sol.ct.is_finite() && sol.cp.is_finite()) {
        return Err(AeroError::NonFinite {
            what: "hover thrust or power".into(),
        });
    }
    Ok(sol)
}

/// A root of `g` in [a, b] by bisection with Illinois-regula-falsi steps;
/// `None` if g has no sign change there or is not finite.
fn root(g: impl Fn(f64) -> f64, a: f64, b: f64) -> Option<f64> {
    let (mut a, mut b) = (a, b);
    let (mut ga, mut gb) = (g(a), g(b));
    if !(ga.is_finite() && gb.is_finite()) || ga * gb > 0.0 {
        return None;
    }
    let mut side = 0;
    for _ in 0..200 {
        let c = if (b - a).abs() < 1e-15 {
            return Some(0.5 * (a + b));
        } else {
            b - gb * (b - a) / (gb - ga)
        };
        let c = if c > a.min(b) && c < a.max(b) {
            c
        } else {
            0.5 * (a + b)
        };
        let gc = g(c);
        if gc == 0.0 || (b - a).abs() < 1e-14 {
            return Some(c);
        }
        if gc * gb < 0.0 {
            a = b;
            ga = gb;
            side = 0;
        } else if side == 1 {
            ga *= 0.5;
        } else {
            side = 1;
        }
        b = c;
        gb = gc;
        if !gb.is_finite() {
            return None;
        }
    }
    Some(b)
}

/// Collective for a thrust target in hover/climb (secant on C_T(theta_0) with
/// bisection safeguard between -10 and 35 deg at 0.75R).
pub fn trim_hover(
    rotor: &RotorAero,
    cond: &FlightCondition,
    thrust: f64,
    settings: &Settings,
) -> Result<HoverSolution, AeroError> {
    let tip_speed = cond.omega * rotor.radius;
    let ct = thrust / (cond.density * rotor.disk_area() * tip_speed * tip_speed);
    let tw = rotor.twist.at(0.75);
    let f = |t: f64| hover(rotor, cond, t - tw, settings).map(|s| s.ct - ct);
    let (mut lo, mut hi) = (-10f64.to_radians(), 35f64.to_radians());
    let (mut flo, fhi) = (f(lo)?, f(hi)?);
    if flo > 0.0 || fhi < 0.0 {
        let sigma = rotor.solidity();
        let mut best = f64::NEG_INFINITY;
        for k in 0..=45 {
            best = best.max(f((-10.0 + k as f64).to_radians())? + ct);
        }
        return Err(AeroError::Untrimmable {
            target: ct / sigma,
            reachable: best / sigma,
            omega: cond.omega,
        });
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let fm = f(mid)?;
        if fm.abs() < 1e-12 * ct.max(1e-6) || hi - lo < 1e-13 {
            return hover(rotor, cond, mid - tw, settings);
        }
        if (fm < 0.0) == (flo < 0.0) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    hover(rotor, cond, 0.5 * (lo + hi) - tw, settings)
}
