//! The T700-class engine against the seed-003 design point, physical
//! consistency of its operating line, balances at steady state, the governed
//! load step, the linear model and the bad-input contract.

use rotordrive::engine::control::FuelSchedule;
use rotordrive::engine::gas::Gas;
use rotordrive::engine::linear::linearize;
use rotordrive::engine::steady::{operating_line, operating_point, operating_point_at_power};
use rotordrive::engine::transient::{simulate, EventKind, Fueling, LoadStep, TransientParams};
use rotordrive::engine::{load_engine_file, Engine, EngineError, EngineInput, EngineState};

const T700: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/engines/t700.toml");

fn t700() -> Engine {
    Engine::new(load_engine_file(T700).unwrap_or_else(|e| panic!("{e}")))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn rpm(w: f64) -> f64 {
    w * 60.0 / (2.0 * std::f64::consts::PI)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn matched_design_point_reproduces_seed_003() {
    // Seed 003: 1343 kW power-turbine output at compressor pressure ratio 17.5,
    // gas generator 44 700 rpm, power turbine 20 900 rpm. The point is found by
    // Newton through the scaled maps, not copied from the sizing; the issue
    // asks for 1 %, and sizing and matching must agree far better (1e-6).
    let e = t700();
    let p = operating_point(&e, e.design.state.fuel_flow, e.design.power_turbine_speed).unwrap();
    assert!(rel(p.power, 1343e3) < 1e-6, "power {}", p.power);
    assert!(rel(p.evaluation.stations.pressure_ratio, 17.5) < 1e-6);
    assert!(rel(rpm(p.state.gas_generator_speed), 44_700.0) < 1e-6);
    assert!(rel(rpm(p.power_turbine_speed), 20_900.0) < 1e-6);
    assert!(rel(p.state.combustor_temperature, 1479.0) < 1e-6);
}

#[test]
fn design_cycle_agrees_with_the_public_t700_like_cycle() {
    // kroblet/LSTM_ModelReduction initialization.m (literature-and-data.md 2.1):
    // T3/T2 = 717.99/289.44 with eta_c = 0.821 at PR 17.5, and T45 = 1125.08 K
    // with T4 = 1479 K. Its inlet is 1.3 K warmer, its PT exit pressure and
    // efficiencies differ slightly and it does not state its gas model, so 1 %.
    let e = t700();
    let p = operating_point(&e, e.design.state.fuel_flow, e.design.power_turbine_speed).unwrap();
    let s = p.evaluation.stations;
    assert!(rel(s.t3 / 288.15, 717.99 / 289.44) < 0.01, "T3 {}", s.t3);
    assert!(rel(s.t45, 1125.08) < 0.01, "T45 {}", s.t45);
}

#[test]
fn the_design_state_is_an_equilibrium_of_the_dynamics() {
    let e = t700();
    let x = e.design.state;
    let input = EngineInput {
        fuel_command: x.fuel_flow,
        power_turbine_speed: e.design.power_turbine_speed,
        lit: true,
    };
    let ev = e.evaluate(&x, &input).unwrap();
    // Rates relative to each state per second: zero to the rounding of the
    // property polynomials and the interturbine pressure iteration (1e-13).
    let [dng, dp, dt, dwf] = ev.rates;
    assert!((dng / x.gas_generator_speed).abs() < 1e-9, "{dng}");
    assert!((dp / x.combustor_pressure).abs() < 1e-8, "{dp}");
    assert!((dt / x.combustor_temperature).abs() < 1e-8, "{dt}");
    assert_eq!(dwf, 0.0);
    assert!(
        rel(
            ev.power_turbine_torque * e.design.power_turbine_speed,
            1343e3
        ) < 1e-9
    );
}

#[test]
fn mass_and_energy_balances_close_on_the_operating_line() {
    let e = t700();
    let wf_d = e.design.state.fuel_flow;
    let flows: Vec<f64> = [0.45, 0.6, 0.8, 1.0, 1.1]
        .iter()
        .map(|f| f * wf_d)
        .collect();
    for p in operating_line(&e, &flows).unwrap() {
        let s = p.evaluation.stations;
        let wf = p.state.fuel_flow;
        // The solver's own balances ...
        assert!(
            p.mass_balance.abs() < 1e-9
                && p.energy_balance.abs() < 1e-9
                && p.spool_balance.abs() < 1e-9,
            "{p:?}"
        );
        // ... and recomputed here from the station temperatures with the gas
        // properties directly: W2 h_air(T3) + eta_b Wf LHV = (W2 + Wf) h(T4, f).
        let c = &e.data.combustor;
        let far = wf / s.air_flow;
        let energy_in = s.air_flow * Gas::AIR.enthalpy(s.t3) + c.efficiency * wf * c.heating_value;
        let energy_out =
            (s.air_flow + wf) * Gas::products(far).enthalpy(p.state.combustor_temperature);
        assert!(rel(energy_in, energy_out) < 1e-9);
        // Choked gas-generator turbine: W4 sqrt(T4)/P4 is the design value.
        let d = e.design.state;
        let capacity = |w: f64, t: f64, p: f64| w * t.sqrt() / p;
        let design_w4 = e.design.air_flow + d.fuel_flow;
        assert!(
            rel(
                capacity(
                    s.gas_flow,
                    p.state.combustor_temperature,
                    p.state.combustor_pressure
                ),
                capacity(design_w4, d.combustor_temperature, d.combustor_pressure)
            ) < 1e-12
        );
        assert!(rel(s.air_flow + wf, s.gas_flow) < 1e-9);
        // Shaft power = power-turbine gas power - friction (power accounting).
        assert!(
            rel(
                p.power,
                s.power_turbine_gross_power - s.power_turbine_friction_power
            ) < 1e-12
        );
    }
}

#[test]
fn operating_line_is_physically_consistent() {
    // With power: fuel flow, T4, T45, N_g, pressure ratio and air flow rise;
    // specific fuel consumption falls (a turboshaft's part-power SFC is
    // higher: Walsh & Fletcher, ch. 7, Chart 7.x; Saravanamuttoo, ch. 3).
    let e = t700();
    let wf_d = e.design.state.fuel_flow;
    let flows: Vec<f64> = (0..=6).map(|k| wf_d * (0.4 + 0.1 * k as f64)).collect();
    let line = operating_line(&e, &flows).unwrap();
    for w in line.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        assert!(b.power > a.power);
        assert!(b.state.combustor_temperature > a.state.combustor_temperature);
        assert!(b.evaluation.stations.t45 > a.evaluation.stations.t45);
        assert!(b.state.gas_generator_speed > a.state.gas_generator_speed);
        assert!(b.evaluation.stations.pressure_ratio > a.evaluation.stations.pressure_ratio);
        assert!(b.evaluation.stations.air_flow > a.evaluation.stations.air_flow);
        assert!(b.sfc < a.sfc, "SFC {} -> {}", a.sfc, b.sfc);
        assert!(a.evaluation.stations.compressor_off_map.is_none());
    }
}

#[test]
fn power_target_and_fuel_target_give_the_same_point() {
    let e = t700();
    let np = e.design.power_turbine_speed;
    let by_power = operating_point_at_power(&e, 0.7 * 1343e3, np).unwrap();
    let by_fuel = operating_point(&e, by_power.state.fuel_flow, np).unwrap();
    assert!(rel(by_power.power, 0.7 * 1343e3) < 1e-9);
    assert!(
        rel(
            by_fuel.state.gas_generator_speed,
            by_power.state.gas_generator_speed
        ) < 1e-9
    );
}

fn load_step(fueling: Fueling, duration: f64) -> rotordrive::engine::transient::TransientResult {
    let params = TransientParams {
        duration,
        dt: 1e-3,
        load: LoadStep {
            before: 0.5,
            after: 0.8,
            at: 0.5,
        },
        fueling,
        output_every: 10,
    };
    simulate(&t700(), &params).unwrap()
}

#[test]
fn governor_holds_the_power_turbine_through_a_load_step() {
    let e = t700();
    let r = load_step(Fueling::Governed { anticipation: true }, 10.0);
    assert!(r.stopped.is_none(), "{:?}", r.stopped);
    let resp = r.response;
    // Isochronous governor (seed 003: held at 20 900 rpm): back within 0.1 %.
    assert!(resp.final_speed_deviation.abs() < 1e-3, "{resp:?}");
    // The speed droops (load rises first) but stays within 5 % (the T700's
    // N_p governor keeps rotor speed within a few per cent in such steps).
    assert!(
        resp.peak_speed_deviation < 0.0 && resp.peak_speed_deviation > -0.05,
        "{resp:?}"
    );
    assert!(resp.recovery_time.is_some_and(|t| t < 5.0), "{resp:?}");
    // Fuel ends where the steady matching (a different method) puts 80 % power
    // at 20 900 rpm; 0.2 % covers the 0.1 % speed band (torque ~ N_p^2).
    let steady = operating_point_at_power(&e, 0.8 * 1343e3, e.design.power_turbine_speed).unwrap();
    assert!(
        rel(resp.fuel_final, steady.state.fuel_flow) < 2e-3,
        "{} vs {}",
        resp.fuel_final,
        steady.state.fuel_flow
    );
    assert!(resp.fuel_initial < resp.fuel_final && resp.fuel_peak >= resp.fuel_final);
    for s in &r.samples {
        assert!(
            s.power_turbine_speed.is_finite() && s.state.fuel_flow.is_finite() && s.t45.is_finite()
        );
    }
}

#[test]
fn load_anticipation_reduces_the_droop() {
    let with = load_step(Fueling::Governed { anticipation: true }, 3.0).response;
    let without = load_step(
        Fueling::Governed {
            anticipation: false,
        },
        3.0,
    )
    .response;
    assert!(
        with.peak_speed_deviation.abs() < without.peak_speed_deviation.abs(),
        "{with:?} vs {without:?}"
    );
}

#[test]
fn a_steady_start_stays_steady() {
    // The steady matching is an equilibrium of the RK4 transient.
    let params = TransientParams {
        duration: 1.0,
        dt: 1e-3,
        load: LoadStep {
            before: 0.6,
            after: 0.6,
            at: 0.0,
        },
        fueling: Fueling::Governed { anticipation: true },
        output_every: 100,
    };
    let r = simulate(&t700(), &params).unwrap();
    let (a, b) = (r.samples[0], *r.samples.last().unwrap());
    assert!(rel(b.state.gas_generator_speed, a.state.gas_generator_speed) < 1e-7);
    assert!(rel(b.power_turbine_speed, a.power_turbine_speed) < 1e-7);
    assert!(r.events.is_empty(), "{:?}", r.events);
}

#[test]
fn open_loop_fuel_step_settles_where_power_meets_the_load() {
    // Open loop the load (torque ~ N_p^2) sets the speed. At the end the
    // engine delivers, at the final N_p, the steady power of its fuel flow
    // (steady matching at that speed) and that equals the load power.
    let e = t700();
    let start = operating_point_at_power(&e, 0.5 * 1343e3, e.design.power_turbine_speed).unwrap();
    let wf = start.state.fuel_flow * 1.15;
    let params = TransientParams {
        duration: 20.0,
        dt: 1e-3,
        load: LoadStep {
            before: 0.5,
            after: 0.5,
            at: 0.0,
        },
        fueling: Fueling::Schedule(FuelSchedule::Step {
            before: start.state.fuel_flow,
            after: wf,
            at: 0.5,
        }),
        output_every: 100,
    };
    let r = simulate(&e, &params).unwrap();
    let last = *r.samples.last().unwrap();
    assert!(last.power_turbine_speed > e.design.power_turbine_speed);
    let steady = operating_point(&e, wf, last.power_turbine_speed).unwrap();
    // 20 s is ~15 shaft time constants: residual transient < 1e-4.
    assert!(
        rel(steady.power, last.load_power) < 1e-3,
        "{} vs {}",
        steady.power,
        last.load_power
    );
    assert!(rel(last.shaft_power, last.load_power) < 1e-3);
}

#[test]
fn fuel_below_the_lean_limit_is_a_flame_out_event_then_a_clean_stop() {
    let e = t700();
    let start = operating_point_at_power(&e, 0.5 * 1343e3, e.design.power_turbine_speed).unwrap();
    let params = TransientParams {
        duration: 3.0,
        dt: 1e-3,
        load: LoadStep {
            before: 0.5,
            after: 0.5,
            at: 0.0,
        },
        fueling: Fueling::Schedule(FuelSchedule::Step {
            before: start.state.fuel_flow,
            after: 0.002,
            at: 0.2,
        }),
        output_every: 10,
    };
    let r = simulate(&e, &params).unwrap();
    assert!(
        r.events.iter().any(|ev| ev.kind == EventKind::FlameOut),
        "{:?}",
        r.events
    );
    for s in &r.samples {
        assert!(
            s.state.gas_generator_speed.is_finite()
                && s.t45.is_finite()
                && s.shaft_power.is_finite()
        );
    }
    let last = r.samples.last().unwrap();
    assert!(last.state.gas_generator_speed < start.state.gas_generator_speed);
}

#[test]
fn linear_model_predicts_a_small_fuel_step() {
    // Second method: the nonlinear model integrated by RK4 after a 0.5 % fuel
    // step, against the linear model integrated the same way. The linear
    // error is second order in the step: 0.5 % of 0.5 % relative plus map
    // kinks, so 3 % of the response.
    let e = t700();
    let op = operating_point_at_power(&e, 0.8 * 1343e3, e.design.power_turbine_speed).unwrap();
    let lin = linearize(&e, &op).unwrap();
    assert!(
        lin.eigenvalues.iter().all(|(re, _)| *re < 0.0),
        "{:?}",
        lin.eigenvalues
    );
    let du = 0.005 * op.state.fuel_flow;
    let q = op.evaluation.power_turbine_torque;
    let inertia = e.data.spools.power_turbine_inertia + e.data.load_inertia;
    let s = op.state;
    let mut x = [
        s.gas_generator_speed,
        s.combustor_pressure,
        s.combustor_temperature,
        s.fuel_flow,
        op.power_turbine_speed,
    ];
    let x0 = x;
    let mut dx = [0.0; 5];
    let h = 1e-3;
    for _ in 0..500 {
        let mut f = |_t: f64, y: &[f64; 5]| -> Result<[f64; 5], EngineError> {
            let ev = e.evaluate(
                &EngineState::from_array([y[0], y[1], y[2], y[3]]),
                &EngineInput {
                    fuel_command: s.fuel_flow + du,
                    power_turbine_speed: y[4],
                    lit: true,
                },
            )?;
            let r = ev.rates;
            Ok([
                r[0],
                r[1],
                r[2],
                r[3],
                (ev.power_turbine_torque - q) / inertia,
            ])
        };
        x = rotordrive::engine::integrate::rk4_step(&mut f, 0.0, &x, h).unwrap();
        let mut g = |_t: f64, y: &[f64; 5]| -> Result<[f64; 5], ()> {
            let mut out = [0.0; 5];
            for (o, (a, b)) in out.iter_mut().zip(lin.a.iter().zip(&lin.b)) {
                *o = a.iter().zip(y).map(|(aij, yj)| aij * yj).sum::<f64>() + b[0] * du;
            }
            Ok(out)
        };
        dx = rotordrive::engine::integrate::rk4_step(&mut g, 0.0, &dx, h).unwrap();
    }
    for i in [0, 1, 4] {
        let nonlinear = x[i] - x0[i];
        assert!(
            (nonlinear - dx[i]).abs() < 0.03 * nonlinear.abs(),
            "state {i}: {nonlinear} vs {}",
            dx[i]
        );
    }
}
