//! Steady matching: the gas-generator speed, combustor pressure and
//! temperature at which the spool, mass and energy balances close for a
//! given fuel flow and power-turbine speed (Newton on the three balances),
//! and the steady operating line.

use super::error::EngineError;
use super::maps::OffMap;
use super::model::{Engine, EngineInput, EngineState, Evaluation};
use crate::linalg::{dense, matrix::Matrix};
use crate::signal::number::number_text;
use crate::text::sig;

/// Relative imbalance at which Newton stops (well below the 1e-9 the tests ask).
const TOLERANCE: f64 = 1e-12;

/// Largest fuel flow accepted, as a multiple of the design flow. A turboshaft's
/// steady line ends at its top speed line not far above the design flow (0.109
/// of 0.0897 kg/s for the T700 data, docs/engine.md); ten times the design flow
/// is no operating point of any engine, and the continuation from the design
/// point in 5 % steps would need more steps than it can count.
pub const MAX_FUEL_FLOW_RATIO: f64 = 10.0;

/// One steady operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OperatingPoint {
    /// The balanced state.
    pub state: EngineState,
    /// Power-turbine speed held, rad/s.
    pub power_turbine_speed: f64,
    /// Everything at that state.
    pub evaluation: Evaluation,
    /// Shaft power after friction, W.
    pub power: f64,
    /// Specific fuel consumption, kg/(kW h).
    pub sfc: f64,
    /// (W2 + Wf - W4) / W2.
    pub mass_balance: f64,
    /// (enthalpy in + heat - enthalpy out) / heat.
    pub energy_balance: f64,
    /// (P_hpt - P_compressor - friction) / P_compressor.
    pub spool_balance: f64,
}

/// The three scaled balances at (N_g, P4, T4) for fuel flow `wf`.
fn balances(
    engine: &Engine,
    z: [f64; 3],
    wf: f64,
    np: f64,
) -> Result<([f64; 3], Evaluation), EngineError> {
    let d = &engine.design.state;
    let x = EngineState {
        gas_generator_speed: z[0] * d.gas_generator_speed,
        combustor_pressure: z[1] * d.combustor_pressure,
        combustor_temperature: z[2] * d.combustor_temperature,
        fuel_flow: wf,
    };
    let input = EngineInput {
        fuel_command: wf,
        power_turbine_speed: np,
        lit: true,
    };
    let e = engine.evaluate(&x, &input)?;
    let s = &e.stations;
    let heat_scale = d.fuel_flow * engine.data.combustor.heating_value;
    let r = [
        (s.gas_generator_turbine_power - s.compressor_power - s.gas_generator_friction_power)
            / heat_scale,
        (s.air_flow + wf - s.gas_flow) / engine.design.air_flow,
        (s.combustor_enthalpy_in + s.heat_release - s.combustor_enthalpy_out) / heat_scale,
    ];
    Ok((r, e))
}

fn norm(r: &[f64; 3]) -> f64 {
    r.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Newton from `start` (scaled state), with backtracking.
fn newton(
    engine: &Engine,
    start: [f64; 3],
    wf: f64,
    np: f64,
) -> Result<([f64; 3], Evaluation), EngineError> {
    let mut z = start;
    let (mut r, mut e) = balances(engine, z, wf, np)?;
    for _ in 0..60 {
        if norm(&r) < TOLERANCE {
            return Ok((z, e));
        }
        let mut jac = Matrix::zeros(3, 3);
        for j in 0..3 {
            let h = 1e-7 * z[j].abs().max(1e-3);
            let mut zp = z;
            zp[j] += h;
            let (rp, _) = balances(engine, zp, wf, np)?;
            for i in 0..3 {
                jac[(i, j)] = (rp[i] - r[i]) / h;
            }
        }
        let rhs = Matrix::from_rows(&[vec![-r[0]], vec![-r[1]], vec![-r[2]]], 1);
        let step = dense::solve(&jac, &rhs).ok_or_else(|| {
            EngineError::NoSteadyState(format!(
                "singular balance Jacobian at N_g {:.3}, P4 {:.3}, T4 {:.3} of design",
                z[0], z[1], z[2]
            ))
        })?;
        let mut lambda = 1.0;
        loop {
            let trial = [
                z[0] + lambda * step[(0, 0)],
                z[1] + lambda * step[(1, 0)],
                z[2] + lambda * step[(2, 0)],
            ];
            match balances(engine, trial, wf, np) {
                Ok((rt, et)) if norm(&rt) < norm(&r) || lambda < 1e-3 => {
                    z = trial;
                    r = rt;
                    e = et;
                    break;
                }
                _ if lambda < 1e-3 => {
                    return Err(EngineError::NoSteadyState(format!(
                        "Newton stalled at fuel flow {} kg/s (imbalance {:.2e})",
                        sig(wf, 4),
                        norm(&r)
                    )))
                }
                _ => lambda *= 0.5,
            }
        }
    }
    if norm(&r) < 1e3 * TOLERANCE {
        return Ok((z, e));
    }
    Err(EngineError::NoSteadyState(format!(
        "no convergence at fuel flow {} kg/s (imbalance {:.2e})",
        sig(wf, 4),
        norm(&r)
    )))
}

fn point(engine: &Engine, z: [f64; 3], e: Evaluation, wf: f64, np: f64) -> OperatingPoint {
    let d = &engine.design.state;
    let s = &e.stations;
    let power = e.power_turbine_torque * np;
    OperatingPoint {
        state: EngineState {
            gas_generator_speed: z[0] * d.gas_generator_speed,
            combustor_pressure: z[1] * d.combustor_pressure,
            combustor_temperature: z[2] * d.combustor_temperature,
            fuel_flow: wf,
        },
        power_turbine_speed: np,
        evaluation: e,
        power,
        sfc: wf * 3600.0 / (power / 1000.0),
        mass_balance: (s.air_flow + wf - s.gas_flow) / s.air_flow,
        energy_balance: (s.combustor_enthalpy_in + s.heat_release - s.combustor_enthalpy_out)
            / s.heat_release,
        spool_balance: (s.gas_generator_turbine_power
            - s.compressor_power
            - s.gas_generator_friction_power)
            / s.compressor_power,
    }
}

/// Steady point at fuel flow `wf` (kg/s) with the power turbine held at `np` (rad/s),
/// reached by continuation from the design point in steps of at most 5 % of design fuel.
pub fn operating_point(engine: &Engine, wf: f64, np: f64) -> Result<OperatingPoint, EngineError> {
    if !(wf.is_finite() && wf > 0.0 && np.is_finite() && np > 0.0) {
        return Err(EngineError::InvalidArgument(format!(
            "fuel flow {} kg/s and power-turbine speed {} rad/s must be positive",
            number_text(wf),
            sig(np, 6)
        )));
    }
    let d = engine.design.state;
    let lean = engine.data.combustor.lean_limit;
    let wf_d = d.fuel_flow;
    if wf > MAX_FUEL_FLOW_RATIO * wf_d {
        return Err(EngineError::InvalidArgument(format!(
            "fuel flow {} kg/s is more than {MAX_FUEL_FLOW_RATIO} times the design flow {} kg/s, \
             beyond any steady point of the engine; give a fuel flow near the design flow",
            number_text(wf),
            sig(wf_d, 4)
        )));
    }
    let steps = ((wf - wf_d).abs() / (0.05 * wf_d)).ceil().max(1.0) as usize;
    let np_d = engine.design.power_turbine_speed;
    let mut z = [1.0, 1.0, 1.0];
    let mut last: Option<Evaluation> = None;
    for k in 1..=steps {
        let w = wf_d + (wf - wf_d) * k as f64 / steps as f64;
        let n = np_d + (np - np_d) * k as f64 / steps as f64;
        let (zk, e) = newton(engine, z, w, n).map_err(|err| {
            let reached = last.map_or(String::from("the design point"), |e| format!("{} kg/s", sig(e.stations.fuel_air_ratio * e.stations.air_flow, 4)));
            EngineError::NoSteadyState(format!("fuel flow {} kg/s: the match fails at {} kg/s, last converged at {reached} ({err}); give a fuel flow nearer the design flow {} kg/s", number_text(wf), sig(w, 4), sig(wf_d, 4)))
        })?;
        if e.stations.fuel_air_ratio < lean {
            return Err(EngineError::FlameOut {
                fuel_flow: wf,
                limit: lean * e.stations.air_flow,
                far_limit: lean,
            });
        }
        // A steady engine cannot run beyond surge or outside its speed lines.
        if let Some(off) = e.stations.compressor_off_map {
            let what = match off {
                OffMap::Surge => "beyond the surge line",
                OffMap::Choke => "beyond the choke line",
                _ => "outside the map's speed lines",
            };
            return Err(EngineError::OffMap {
                component: "compressor",
                detail: format!("steady points for fuel flow {} kg/s: from {} kg/s on the operating line lies {what} (beta {}, map speed {}); give a fuel flow between that and the design flow {} kg/s", number_text(wf), sig(w, 4), sig(e.stations.compressor_beta, 4), sig(e.stations.compressor_map_speed, 4), sig(wf_d, 4)),
            });
        }
        z = zk;
        last = Some(e);
    }
    let e = last.expect("at least one continuation step");
    Ok(point(engine, z, e, wf, np))
}

/// Steady point delivering shaft power `power` (W) at power-turbine speed `np`
/// (secant on the fuel flow).
pub fn operating_point_at_power(
    engine: &Engine,
    power: f64,
    np: f64,
) -> Result<OperatingPoint, EngineError> {
    if !(power.is_finite() && power > 0.0) {
        return Err(EngineError::InvalidArgument(format!(
            "power {} W must be positive",
            sig(power, 4)
        )));
    }
    let wf_d = engine.design.state.fuel_flow;
    let ratio = power / engine.design.power;
    let mut a = wf_d * (0.3 + 0.7 * ratio);
    let mut pa = operating_point(engine, a, np)?;
    let mut b = a * 1.02;
    let mut pb = operating_point(engine, b, np)?;
    for _ in 0..40 {
        if (pb.power - power).abs() < 1e-10 * power {
            return Ok(pb);
        }
        let c = b - (pb.power - power) * (b - a) / (pb.power - pa.power);
        let c = c.clamp(0.5 * b, 1.5 * b);
        a = b;
        pa = pb;
        b = c;
        pb = operating_point(engine, b, np)?;
    }
    Err(EngineError::NoSteadyState(format!(
        "no fuel flow gives {} kW at this power-turbine speed",
        sig(power / 1000.0, 5)
    )))
}

/// Steady points at each fuel flow, power turbine at its design speed.
pub fn operating_line(
    engine: &Engine,
    fuel_flows: &[f64],
) -> Result<Vec<OperatingPoint>, EngineError> {
    let np = engine.design.power_turbine_speed;
    fuel_flows
        .iter()
        .map(|&wf| operating_point(engine, wf, np))
        .collect()
}
