//! The two-spool aero-thermal model: design-point sizing of the maps and the
//! state derivatives of the gas generator and combustor for a given
//! power-turbine speed (seed 003, "Aero-Thermal Gas Turbine Model").
//!
//! Stations: 2 compressor inlet (ambient), 3 compressor exit, 4 combustor
//! exit = gas-generator turbine inlet, 45 power-turbine inlet, 5 power-turbine
//! exit. No bleed, no turbine cooling (as seed 003's design-point model).
//!
//! States ([`EngineState`]): gas-generator speed N_g, combustor pressure P4 and
//! temperature T4 (the combustor is one volume whose outlet values are its
//! contents, seed 003), metered fuel flow W_f (first-order actuator).
//! With m = P4 V/(R T4), mass and energy conservation in the combustor give
//!
//! ```text
//! dm/dt        = W2 + Wf - W4
//! m cv dT4/dt  = W2 h3 + eta_b Wf LHV - W4 h4 - u4 dm/dt
//! dP4/dt       = (R/V) (T4 dm/dt + m dT4/dt)
//! J_g N_g dN_g/dt = P_hpt - P_compressor - c_g N_g^2
//! ```
//!
//! (h, u sensible, from [`Gas`], referred to 288.15 K, where the fuel enters
//! and its heating value is defined; the composition of the combustor gas
//! follows the inflow ratio Wf/W2 instantly.) The compressor point follows
//! from N_g and P3 = P4/(1 - loss) on the map; the gas-generator turbine is a
//! choked nozzle, W4 = Phi4 P4/sqrt(T4); the pressure P45 between the turbines
//! is the one at which the power turbine swallows W4 (no volume there). The
//! power-turbine torque is Q = P_pt/N_p - c_p N_p; the power-turbine speed is
//! an input, so that whoever owns the shaft (the engine alone, or the drive
//! train through a freewheel) integrates it.

use std::cell::Cell;

use super::data::EngineData;
use super::error::EngineError;
use super::gas::{Gas, Inversion, GAS_CONSTANT, T_REF};
use super::interturbine::{self, Start};
use super::maps::{OffMap, TurbinePoint};
use crate::text::sig;

/// One trial of the interturbine solve: (residual, HP-turbine exit inversions,
/// h45, P45, power-turbine map point).
type Trial = (f64, [Inversion; 2], f64, f64, TurbinePoint);

/// Standard pressure of corrected flows, Pa.
const P_STD: f64 = 101_325.0;
/// Standard temperature of corrected flows and speeds, K.
const T_STD: f64 = 288.15;
/// Compressor beta beyond which a lookup is refused, not extrapolated.
const BETA_HARD: (f64, f64) = (-1.0, 2.0);

/// The engine's own states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineState {
    /// Gas-generator speed N_g, rad/s.
    pub gas_generator_speed: f64,
    /// Combustor (= gas-generator turbine inlet) total pressure P4, Pa.
    pub combustor_pressure: f64,
    /// Combustor (= gas-generator turbine inlet) total temperature T4, K.
    pub combustor_temperature: f64,
    /// Metered fuel flow W_f, kg/s.
    pub fuel_flow: f64,
}

impl EngineState {
    /// As `[N_g, P4, T4, W_f]`.
    pub fn to_array(&self) -> [f64; 4] {
        [
            self.gas_generator_speed,
            self.combustor_pressure,
            self.combustor_temperature,
            self.fuel_flow,
        ]
    }

    /// From `[N_g, P4, T4, W_f]`.
    pub fn from_array(x: [f64; 4]) -> Self {
        EngineState {
            gas_generator_speed: x[0],
            combustor_pressure: x[1],
            combustor_temperature: x[2],
            fuel_flow: x[3],
        }
    }
}

/// Inputs of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineInput {
    /// Fuel flow demanded of the metering valve, kg/s.
    pub fuel_command: f64,
    /// Power-turbine speed N_p, rad/s (> 0).
    pub power_turbine_speed: f64,
    /// Whether the flame burns (false after a flame-out: no heat release).
    pub lit: bool,
}

/// Gas-path values at one state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stations {
    /// Compressor air flow W2, kg/s.
    pub air_flow: f64,
    /// Compressor map speed (map units).
    pub compressor_map_speed: f64,
    /// Compressor beta.
    pub compressor_beta: f64,
    /// Compressor pressure ratio P3/P2.
    pub pressure_ratio: f64,
    /// Compressor isentropic efficiency.
    pub compressor_efficiency: f64,
    /// Compressor exit temperature, K.
    pub t3: f64,
    /// Compressor exit pressure, Pa.
    pub p3: f64,
    /// Fuel-air ratio in the combustor.
    pub fuel_air_ratio: f64,
    /// Gas flow through both turbines W4, kg/s.
    pub gas_flow: f64,
    /// Power-turbine inlet temperature T45, K.
    pub t45: f64,
    /// Power-turbine inlet pressure P45, Pa.
    pub p45: f64,
    /// Power-turbine exit temperature, K.
    pub t5: f64,
    /// Power-turbine pressure ratio P45/P5.
    pub power_turbine_pressure_ratio: f64,
    /// Compressor power, W.
    pub compressor_power: f64,
    /// Gas-generator turbine power, W.
    pub gas_generator_turbine_power: f64,
    /// Gas-generator friction power, W.
    pub gas_generator_friction_power: f64,
    /// Power-turbine gas power before friction, W.
    pub power_turbine_gross_power: f64,
    /// Power-turbine friction power, W.
    pub power_turbine_friction_power: f64,
    /// Heat released, W.
    pub heat_release: f64,
    /// Enthalpy flow into the combustor with the compressor air, W.
    pub combustor_enthalpy_in: f64,
    /// Enthalpy flow out of the combustor, W.
    pub combustor_enthalpy_out: f64,
    /// Set when the compressor point is extrapolated beyond the map.
    pub compressor_off_map: Option<OffMap>,
    /// Set when the power-turbine point is extrapolated beyond the map.
    pub power_turbine_off_map: Option<OffMap>,
}

/// Result of one evaluation: rates, torque on the power-turbine shaft and the gas path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// d/dt of `[N_g, P4, T4, W_f]`.
    pub rates: [f64; 4],
    /// Net power-turbine torque on its shaft (gas torque minus friction), N m.
    pub power_turbine_torque: f64,
    /// Gas-path values.
    pub stations: Stations,
}

/// The sized design point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DesignPoint {
    /// Engine state at design.
    pub state: EngineState,
    /// Design power-turbine speed, rad/s.
    pub power_turbine_speed: f64,
    /// Air flow W2, kg/s.
    pub air_flow: f64,
    /// Power-turbine inlet temperature, K.
    pub t45: f64,
    /// Power-turbine pressure ratio.
    pub power_turbine_pressure_ratio: f64,
    /// Shaft power after friction, W.
    pub power: f64,
}

/// A sized engine: data plus the map scalings fixed by the design point.
#[derive(Clone, Debug, PartialEq)]
pub struct Engine {
    /// The engine data as read.
    pub data: EngineData,
    /// The design point the maps were scaled to.
    pub design: DesignPoint,
    comp_flow_scale: f64,
    comp_pr_scale: f64,
    comp_eff_scale: f64,
    pt_flow_scale: f64,
    pt_pr_scale: f64,
    pt_eff_scale: f64,
    hpt_capacity: f64,
    /// Ambient air at the compressor inlet (constant: computed once).
    inlet: Inflow,
    /// Where the next evaluation starts its iterations.
    warm: Cell<WarmStart>,
    gg_friction: f64,
    pt_friction: f64,
    exhaust_pressure: f64,
    /// ln of `exhaust_pressure`.
    ln_exhaust_pressure: f64,
    /// ln(P4 / PR) = ln((1 - combustor loss) P2).
    ln_compressor_exit_per_p4: f64,
}

/// The roots of the last successful evaluation (the design point's at first),
/// the starting values of the next: consecutive calls of an integrator are
/// close, so Newton and the secant start next to their answers. They change
/// where the iterations start, not where they stop (to their tolerances:
/// 7e-12 K, 1e-13 of the turbine flow).
#[derive(Clone, Copy, Debug, PartialEq)]
struct WarmStart {
    /// ln(P45/P4): both turbines near choked keep it nearly constant.
    ln_interturbine_ratio: f64,
    /// d(flow mismatch)/d ln P45 at the last root (0: unknown).
    interturbine_slope: f64,
    /// Compressor isentropic and actual exit temperatures.
    compressor: [Inversion; 2],
    /// Gas-generator turbine isentropic exit temperature and T45.
    gas_generator_turbine: [Inversion; 2],
    /// Power-turbine isentropic exit temperature and T5.
    power_turbine: [Inversion; 2],
}

/// A gas state entering a compression or expansion.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Inflow {
    t: f64,
    h: f64,
    phi: f64,
}

impl Inflow {
    fn new(gas: &Gas, t: f64) -> Self {
        Inflow {
            t,
            h: gas.enthalpy(t),
            phi: gas.entropy_function(t),
        }
    }

    /// Constant-cp estimate of the isentropic exit after ln(p_out/p_in) =
    /// `ln_ratio`, for both exit temperatures: where Newton starts cold.
    fn cold_guess(&self, gas: &Gas, ln_ratio: f64) -> [Inversion; 2] {
        let ts = self.t * (GAS_CONSTANT * ln_ratio / gas.cp(self.t)).exp();
        [Inversion::guess(ts); 2]
    }
}

/// Turbine expansion by ln(p_out/p_in) = `ln_ratio` < 0 at an isentropic
/// efficiency: (the [isentropic exit, exit] temperature inversions, exit
/// enthalpy), Newton started from `from`.
fn expand(
    gas: &Gas,
    inflow: &Inflow,
    ln_ratio: f64,
    efficiency: f64,
    from: [Inversion; 2],
) -> ([Inversion; 2], f64) {
    let ts = gas.invert_entropy(inflow.phi + GAS_CONSTANT * ln_ratio, from[0]);
    let h_out = inflow.h - efficiency * (inflow.h - gas.enthalpy(ts.temperature));
    ([ts, gas.invert_enthalpy(h_out, from[1])], h_out)
}

/// Compression of air by ln(pressure ratio) at an isentropic efficiency: (the
/// [isentropic exit, exit] temperature inversions, enthalpy rise per kg),
/// Newton started from `from`.
fn compress(
    inflow: &Inflow,
    ln_ratio: f64,
    efficiency: f64,
    from: [Inversion; 2],
) -> ([Inversion; 2], f64) {
    let air = Gas::AIR;
    let ts = air.invert_entropy(inflow.phi + GAS_CONSTANT * ln_ratio, from[0]);
    let dh = (air.enthalpy(ts.temperature) - inflow.h) / efficiency;
    ([ts, air.invert_enthalpy(inflow.h + dh, from[1])], dh)
}

/// Fuel-air ratio that heats air from t3 to t4: (1+f) h_p(T4, f) = h_a(T3) + f eta LHV,
/// which is linear in f because h_p(T, f) (1+f) = (1+f) h_a(T) + f h_B(T).
pub fn fuel_air_ratio(t3: f64, t4: f64, efficiency: f64, heating_value: f64) -> f64 {
    let g = |f: f64| {
        (1.0 + f) * Gas::products(f).enthalpy(t4)
            - Gas::AIR.enthalpy(t3)
            - f * efficiency * heating_value
    };
    let g0 = g(0.0);
    -g0 / (g(1.0) - g0)
}

impl Engine {
    /// Size the engine to its design point: place the design on the maps and
    /// fix the turbine capacities, friction coefficients and air flow so that
    /// the published shaft power comes out at the published speeds and
    /// pressure ratio.
    pub fn new(data: EngineData) -> Result<Self, EngineError> {
        let d = &data.design;
        let unreachable = |m: String| Err(EngineError::DesignUnreachable(m));
        let t2 = data.ambient.temperature;
        let p2 = data.ambient.pressure;
        let t4 = d.turbine_inlet_temperature;
        if !(t4 < super::gas::T_MAX && t4 > 600.0) {
            return unreachable(format!("turbine inlet temperature {t4} K is outside the 600-2000 K range of the gas properties"));
        }
        let inlet = Inflow::new(&Gas::AIR, t2);
        let ln_pr = d.pressure_ratio.ln();
        let compressor_exit = inlet.cold_guess(&Gas::AIR, ln_pr);
        let (compressor_exit, dh_c) =
            compress(&inlet, ln_pr, data.compressor.efficiency, compressor_exit);
        let t3 = compressor_exit[1].temperature;
        if t3 >= t4 {
            return unreachable(format!(
                "compressor exit {t3:.1} K is not below the turbine inlet temperature {t4} K"
            ));
        }
        let c = &data.combustor;
        let far = fuel_air_ratio(t3, t4, c.efficiency, c.heating_value);
        if !(far > c.lean_limit && far < 0.05) {
            return unreachable(format!("design fuel-air ratio {far:.4} lies outside the lean limit {} .. 0.05 of the gas data", c.lean_limit));
        }
        let gas = Gas::products(far);
        let p3 = p2 * d.pressure_ratio;
        let p4 = p3 * (1.0 - c.pressure_loss);
        let h4 = gas.enthalpy(t4);
        // Gas-generator turbine drives the compressor and its friction.
        let dh_hpt = dh_c * (1.0 + data.spools.gas_generator_friction) / (1.0 + far);
        let h45 = h4 - dh_hpt;
        let t45 = gas.temperature_from_enthalpy(h45, t4 * 0.8);
        let h45s = h4 - dh_hpt / data.gas_generator_turbine_efficiency;
        let t45s = gas.temperature_from_enthalpy(h45s, t45);
        let p45 =
            p4 * ((gas.entropy_function(t45s) - gas.entropy_function(t4)) / GAS_CONSTANT).exp();
        let p5 = p2 * data.power_turbine.exhaust_pressure_ratio;
        let pr_pt = p45 / p5;
        if pr_pt <= 1.05 {
            return unreachable(format!("the gas generator leaves a power-turbine pressure ratio of {pr_pt:.3}; raise the pressure ratio or the turbine inlet temperature"));
        }
        let pt_inflow = Inflow {
            t: t45,
            h: h45,
            phi: gas.entropy_function(t45),
        };
        let ln_pr_pt = -pr_pt.ln();
        let pt_exit = pt_inflow.cold_guess(&gas, ln_pr_pt);
        let (pt_exit, h5) = expand(
            &gas,
            &pt_inflow,
            ln_pr_pt,
            data.power_turbine.efficiency,
            pt_exit,
        );
        let gross_per_air = (1.0 + far) * (h45 - h5);
        let shaft_per_air = gross_per_air * (1.0 - data.spools.power_turbine_friction);
        let w2 = d.power / shaft_per_air;
        let w4 = w2 * (1.0 + far);

        // Compressor map scaling at the design point.
        let cm = &data.compressor;
        let (s_lo, s_hi) = cm.map.speed_range();
        if !(cm.map_design_speed >= s_lo && cm.map_design_speed <= s_hi) {
            return unreachable(format!(
                "compressor map_design_speed {} is outside the map's speed lines {s_lo} .. {s_hi}",
                cm.map_design_speed
            ));
        }
        let cp = cm.map.at(cm.map_design_speed, cm.map_design_beta);
        let theta = t2 / T_STD;
        let delta = p2 / P_STD;
        let wc = w2 * theta.sqrt() / delta;
        let comp_flow_scale = wc / cp.flow;
        let comp_pr_scale = (d.pressure_ratio - 1.0) / (cp.pressure_ratio - 1.0);
        let comp_eff_scale = cm.efficiency / cp.efficiency;

        // Power-turbine map scaling.
        let pm = &data.power_turbine;
        let tp = pm.map.at(pm.map_design_speed, pm.map_design_pressure_ratio);
        if tp.off_map.is_some() {
            return unreachable(format!(
                "power-turbine map design point (speed {}, pressure ratio {}) is outside the map",
                pm.map_design_speed, pm.map_design_pressure_ratio
            ));
        }
        let pt_capacity = w4 * t45.sqrt() / p45;
        let pt_flow_scale = pt_capacity / tp.flow;
        let pt_pr_scale = (pr_pt - 1.0) / (pm.map_design_pressure_ratio - 1.0);
        let pt_eff_scale = pm.efficiency / tp.efficiency;

        let ng = d.gas_generator_speed;
        let np = d.power_turbine_speed;
        let gg_friction = data.spools.gas_generator_friction * w2 * dh_c / (ng * ng);
        let pt_friction = data.spools.power_turbine_friction * w2 * gross_per_air / (np * np);
        let design = DesignPoint {
            state: EngineState {
                gas_generator_speed: ng,
                combustor_pressure: p4,
                combustor_temperature: t4,
                fuel_flow: far * w2,
            },
            power_turbine_speed: np,
            air_flow: w2,
            t45,
            power_turbine_pressure_ratio: pr_pt,
            power: d.power,
        };
        Ok(Engine {
            design,
            comp_flow_scale,
            comp_pr_scale,
            comp_eff_scale,
            pt_flow_scale,
            pt_pr_scale,
            pt_eff_scale,
            hpt_capacity: w4 * t4.sqrt() / p4,
            inlet,
            warm: Cell::new(WarmStart {
                ln_interturbine_ratio: (p45 / p4).ln(),
                interturbine_slope: 0.0,
                compressor: compressor_exit,
                gas_generator_turbine: [Inversion::guess(t45s), Inversion::guess(t45)],
                power_turbine: pt_exit,
            }),
            gg_friction,
            pt_friction,
            exhaust_pressure: p5,
            ln_exhaust_pressure: p5.ln(),
            ln_compressor_exit_per_p4: ((1.0 - c.pressure_loss) * p2).ln(),
            data,
        })
    }

    /// Corrected gas-generator speed as a fraction of design.
    pub fn corrected_speed_fraction(&self, gas_generator_speed: f64) -> f64 {
        gas_generator_speed / self.design.state.gas_generator_speed
    }

    /// Rates, power-turbine torque and gas path at a state.
    pub fn evaluate(
        &self,
        x: &EngineState,
        input: &EngineInput,
    ) -> Result<Evaluation, EngineError> {
        let [ng, p4, t4, wf] = x.to_array();
        if !(ng > 0.0 && p4 > 0.0 && t4 > 0.0 && wf >= 0.0 && input.power_turbine_speed > 0.0)
            || !(ng.is_finite() && p4.is_finite() && t4.is_finite() && wf.is_finite())
        {
            return Err(EngineError::NonFinite(
                "engine state (speeds, pressure and temperature must stay positive)",
            ));
        }
        let data = &self.data;
        let t2 = data.ambient.temperature;
        let p2 = data.ambient.pressure;
        let loss = data.combustor.pressure_loss;

        // Compressor.
        let cm = &data.compressor;
        let speed = self.corrected_speed_fraction(ng) * cm.map_design_speed;
        let p3 = p4 / (1.0 - loss);
        let pr = p3 / p2;
        if pr <= 1.0 {
            return Err(EngineError::OffMap {
                component: "compressor",
                detail: format!(
                    "pressure ratio {} <= 1 at gas-generator speed {} %",
                    sig(pr, 5),
                    sig(100.0 * ng / self.design.state.gas_generator_speed, 4)
                ),
            });
        }
        let point = cm
            .map
            .at_pressure_ratio(speed, 1.0 + (pr - 1.0) / self.comp_pr_scale);
        let (s_lo, s_hi) = cm.map.speed_range();
        if point.beta < BETA_HARD.0
            || point.beta > BETA_HARD.1
            || speed < 0.5 * s_lo
            || speed > 1.3 * s_hi
        {
            return Err(EngineError::OffMap { component: "compressor", detail: format!("map speed {}, beta {} (pressure ratio {}) is too far beyond the map to extrapolate", sig(speed, 4), sig(point.beta, 4), sig(pr, 5)) });
        }
        let eta_c = (point.efficiency * self.comp_eff_scale).clamp(0.05, 1.0);
        let theta = t2 / T_STD;
        let delta = p2 / P_STD;
        let w2 = point.flow * self.comp_flow_scale * delta / theta.sqrt();
        let warm = self.warm.get();
        // ln PR = ln P4 - ln((1 - loss) P2): one logarithm for both uses of ln P4.
        let ln_p4 = p4.ln();
        let ln_pr = ln_p4 - self.ln_compressor_exit_per_p4;
        let (compressor_exit, dh_c) = compress(&self.inlet, ln_pr, eta_c, warm.compressor);
        let t3 = compressor_exit[1].temperature;
        let h3 = Gas::AIR.enthalpy(t3);
        let p_comp = w2 * dh_c;

        // Combustor and gas-generator turbine (choked nozzle).
        let far = wf / w2;
        let gas = Gas::products(far);
        let h4 = gas.enthalpy(t4);
        let w4 = self.hpt_capacity * p4 / t4.sqrt();
        let eta_hpt = data.gas_generator_turbine_efficiency;

        // Interturbine pressure: the power turbine swallows W4.
        let pm = &data.power_turbine;
        let np = input.power_turbine_speed;
        let np_frac = np / self.design.power_turbine_speed;
        let t45_design = self.design.t45;
        // Inlet of the HP-turbine expansion, the same for every trial P45 (tried as ln P45).
        let inflow4 = Inflow {
            t: t4,
            h: h4,
            phi: gas.entropy_function(t4),
        };
        let pt_point = |ln_p45: f64, from: [Inversion; 2]| {
            let (exit, h45) = expand(&gas, &inflow4, ln_p45 - ln_p4, eta_hpt, from);
            let t45 = exit[1].temperature;
            let p45 = ln_p45.exp();
            let pr_pt = p45 / self.exhaust_pressure;
            let map_speed = np_frac * (t45_design / t45).sqrt() * pm.map_design_speed;
            let tp = pm.map.at(map_speed, 1.0 + (pr_pt - 1.0) / self.pt_pr_scale);
            let flow = tp.flow * self.pt_flow_scale * p45 / t45.sqrt();
            (flow / w4 - 1.0, exit, h45, p45, tp)
        };
        // The solver's last evaluation is at the root it returns: keep it, not
        // recompute; each trial's Newton starts from the previous trial's temperatures.
        let last: Cell<Option<(f64, Trial)>> = Cell::new(None);
        let residual = |ln_p45: f64| {
            let guess = last.get().map_or(warm.gas_generator_turbine, |(_, p)| p.1);
            let point = pt_point(ln_p45, guess);
            last.set(Some((ln_p45, point)));
            point.0
        };
        let start = Start {
            ln_pressure: ln_p4 + warm.ln_interturbine_ratio,
            slope: warm.interturbine_slope,
        };
        let (ln_p45, slope) = interturbine::solve(residual, self.ln_exhaust_pressure + 1e-9, ln_p4, start, 1e-13).ok_or_else(|| EngineError::OffMap {
            component: "power turbine",
            detail: format!("no pressure between the turbines passes the gas flow {} kg/s (P4 {} Pa, T4 {} K, N_p {} %)", sig(w4, 4), sig(p4, 6), sig(t4, 5), sig(100.0 * np_frac, 4)),
        })?;
        let (_, hpt_exit, h45, p45, tp) = match last.get() {
            Some((x, point)) if x == ln_p45 => point,
            _ => pt_point(ln_p45, warm.gas_generator_turbine),
        };
        let t45 = hpt_exit[1].temperature;
        let pr_pt = p45 / self.exhaust_pressure;
        let eta_pt = (tp.efficiency * self.pt_eff_scale).clamp(0.05, 1.0);
        let inflow45 = Inflow {
            t: t45,
            h: h45,
            phi: gas.entropy_function(t45),
        };
        let ln_pr_pt = self.ln_exhaust_pressure - ln_p45;
        let (pt_exit, h5) = expand(&gas, &inflow45, ln_pr_pt, eta_pt, warm.power_turbine);
        let t5 = pt_exit[1].temperature;
        let p_hpt = w4 * (h4 - h45);
        let p_pt = w4 * (h45 - h5);

        // Rates.
        let p_fric_g = self.gg_friction * ng * ng;
        let p_fric_p = self.pt_friction * np * np;
        let j_g = data.spools.gas_generator_inertia;
        let dng = (p_hpt - p_comp - p_fric_g) / (j_g * ng);
        let volume = data.combustor.volume;
        let mass = p4 * volume / (GAS_CONSTANT * t4);
        let heat = if input.lit {
            wf * data.combustor.efficiency * data.combustor.heating_value
        } else {
            0.0
        };
        let dm = w2 + wf - w4;
        let cv = gas.cp(t4) - GAS_CONSTANT;
        let enthalpy_in = w2 * h3;
        let enthalpy_out = w4 * h4;
        // Sensible internal energy u = h - R (T - T_REF).
        let u4 = h4 - GAS_CONSTANT * (t4 - T_REF);
        let dt4 = (enthalpy_in + heat - enthalpy_out - u4 * dm) / (mass * cv);
        let dp4 = GAS_CONSTANT / volume * (t4 * dm + mass * dt4);
        let dwf = (input.fuel_command.max(0.0) - wf) / data.governor.actuator_time_constant;
        let torque = p_pt / np - self.pt_friction * np;
        let rates = [dng, dp4, dt4, dwf];
        if rates.iter().any(|r| !r.is_finite()) || !torque.is_finite() {
            return Err(EngineError::NonFinite("engine rate"));
        }
        self.warm.set(WarmStart {
            ln_interturbine_ratio: ln_p45 - ln_p4,
            interturbine_slope: slope,
            compressor: compressor_exit,
            gas_generator_turbine: hpt_exit,
            power_turbine: pt_exit,
        });
        Ok(Evaluation {
            rates,
            power_turbine_torque: torque,
            stations: Stations {
                air_flow: w2,
                compressor_map_speed: speed,
                compressor_beta: point.beta,
                pressure_ratio: pr,
                compressor_efficiency: eta_c,
                t3,
                p3,
                fuel_air_ratio: far,
                gas_flow: w4,
                t45,
                p45,
                t5,
                power_turbine_pressure_ratio: pr_pt,
                compressor_power: p_comp,
                gas_generator_turbine_power: p_hpt,
                gas_generator_friction_power: p_fric_g,
                power_turbine_gross_power: p_pt,
                power_turbine_friction_power: p_fric_p,
                heat_release: heat,
                combustor_enthalpy_in: enthalpy_in,
                combustor_enthalpy_out: enthalpy_out,
                compressor_off_map: point.off_map,
                power_turbine_off_map: tp.off_map,
            },
        })
    }
}
