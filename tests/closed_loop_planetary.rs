//! The `[controller]` on a model with a planetary gear set: the simulated closed-loop
//! free decay against the design's pole, the disabled controller against no controller,
//! and the state map against the linear model's energies (the design's coordinates are
//! node angles picked by the elimination; a ring's angle is a combination of them).

mod common;
use common::decay::decay;

use rotordrive::assembly::linear::{linearize, LinearParams};
use rotordrive::control::drive_train::design;
use rotordrive::simulate::controller_gains::design_model;
use rotordrive::simulate::{self, load_scenario_text, SimResult};

/// One stage of the compound split of tests/simulate_planetary.rs: the engine (speed
/// prescribed) on the sun, the rotor on the carrier, a machine geared 12:1 to the ring and
/// tied by its speed loop (a damped spring) to a massless reference whose speed is
/// prescribed. With both speeds held no rigid spin is left: the design model is clamped.
const MODEL: &str = r#"
[reference]
node = "rotor"
speed = 27.0
[[node]]
name = "engine"
inertia = 0.6
speed = 420.0
[[node]]
name = "input"
inertia = 0.05
[[node]]
name = "output"
inertia = 0.2
[[node]]
name = "em1"
inertia = 0.08
[[node]]
name = "em1_ref"
inertia = 0.0
[[node]]
name = "ring"
inertia = 0.3
[[node]]
name = "rotor"
inertia = 40.0
[[shaft]]
name = "input shaft"
between = ["engine", "input"]
stiffness = 2.0e4
damping = 2.0
[[shaft]]
name = "mast"
between = ["output", "rotor"]
stiffness = 6.0e4
[[shaft]]
name = "speed loop"
between = ["em1", "em1_ref"]
stiffness = 710.6
damping = 2.0
[[gear]]
name = "gearbox"
between = ["em1", "ring"]
ratio = 12.0
[[planetary]]
name = "stage"
sun = "input"
carrier = "output"
ring = "ring"
teeth = { sun = 24, ring = 84, planet = 30 }
planets = 4
module = "3 mm"
planet_inertia = 0.004
planet_mass = 0.8
"#;

/// Steady speeds, rad/s: the engine at 420, the rotor at 27, and by the Willis relation
/// 24 w_s - 108 w_c + 84 w_r = 0 the ring at (108 x 27 - 24 x 420) / 84, the machine at
/// 12 times that.
const W_ENGINE: f64 = 420.0;
const W_ROTOR: f64 = 27.0;
const W_RING: f64 = (108.0 * W_ROTOR - 24.0 * W_ENGINE) / 84.0;

/// A 10 ms pulse on the rotor at 0.5 s; both speeds held.
fn pulse(extra: &str) -> String {
    format!(
        r#"
model = "m.toml"
[simulation]
duration = 3.0
step = 1.0e-3
rho_inf = 1.0
[[speed]]
node = "engine"
profile = "constant"
value = {W_ENGINE}
[[speed]]
node = "em1_ref"
profile = "constant"
value = {em}
[[torque]]
node = "rotor"
value = 2000.0
start = 0.5
duration = 0.01
[initial]
speed = {W_ROTOR}
[output]
nodes = ["rotor", "em1", "ring"]
shafts = ["mast"]
{extra}
"#,
        em = 12.0 * W_RING
    )
}

const CONTROLLER: &str = r#"
[controller]
name = "damper"
inputs = ["em1"]
speeds = [0.9, 1.1]
input_weight = 0.1
"#;

fn prepared(text: &str) -> (rotordrive::model::Model, simulate::Scenario) {
    load_scenario_text("s.toml", text, &mut |_| Ok(MODEL.to_string())).unwrap()
}

fn run(text: &str) -> SimResult {
    let (model, sc) = prepared(text);
    simulate::prepare(&model, &sc)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_| {})
        .unwrap()
}

fn zeta(sigma: f64, omega: f64) -> f64 {
    sigma / sigma.hypot(omega)
}

#[test]
fn free_decay_through_the_planetary_has_the_designed_closed_loop_pole() {
    let text = pulse(CONTROLLER);
    let result = run(&text);
    // The design by the library on the model with both prescribed nodes clamped.
    let (model, sc) = prepared(&text);
    let lin = linearize(
        &design_model(&model, &sc, 1.0),
        &LinearParams {
            inputs: vec!["em1".into()],
            ..LinearParams::default()
        },
    )
    .unwrap();
    let spec = sc.controller.as_ref().unwrap().design_spec(vec![]);
    let d = design(&lin, &spec).unwrap();
    let zeta_ref = zeta(-d.closed_target.re, d.closed_target.im);
    let zeta_open = zeta(-d.open_target.re, d.open_target.im);
    let t = result.column("time").unwrap();
    // From 0.5 s after the pulse, the target being the 5 Hz rotor-on-mast mode: the
    // lightly damped 14 Hz mode (engine on the input shaft) still pulls the fitted
    // frequency by 1e-3 from 0.1 s after it, by 1e-4 from 0.5 s.
    let (sigma, omega) = decay(t, result.column("mast.torque").unwrap(), 1.0, f64::INFINITY);
    // The 1 ms zero-order hold lags the command by h/2: at 5 Hz a phase of 1.6e-2 rad,
    // which shifts the frequency to first order and the damping to second; 1 % on zeta.
    assert!(
        (zeta(sigma, omega) / zeta_ref - 1.0).abs() < 1e-2,
        "zeta {} against the design's {zeta_ref}",
        zeta(sigma, omega)
    );
    // The hold's delay adds the stiffness c tau omega^2: d(omega)/omega = zeta_c omega
    // tau with tau = h / 2; twice that bound.
    let shift = 2.0 * zeta_ref * d.closed_target.im * 0.5e-3;
    assert!(
        (omega / d.closed_target.im - 1.0).abs() < shift,
        "omega {omega} against {} (allowed {shift})",
        d.closed_target.im
    );
    // The closed loop damps the mode measurably more than the open loop (0.0125 from
    // the speed loop's damper through the planetary).
    assert!(zeta_ref > 3.0 * zeta_open && zeta_open > 0.0);
    let open = run(&pulse(&format!("{CONTROLLER}enabled = false\n")));
    let (sigma_o, omega_o) = decay(t, open.column("mast.torque").unwrap(), 1.0, f64::INFINITY);
    // No sampling in the open loop: the fit against the open-loop pole to 1e-3.
    assert!(
        (zeta(sigma_o, omega_o) / zeta_open - 1.0).abs() < 1e-3,
        "open-loop zeta {} against {zeta_open}",
        zeta(sigma_o, omega_o)
    );
}

#[test]
fn a_disabled_controller_on_a_planetary_model_is_the_open_loop_bit_for_bit() {
    let a = run(&pulse(""));
    let b = run(&pulse(&format!("{CONTROLLER}enabled = false\n")));
    for name in &a.names {
        assert_eq!(a.column(name), b.column(name), "column {name}");
    }
    assert!(b
        .column("damper.em1.torque")
        .unwrap()
        .iter()
        .all(|&x| x == 0.0));
}

#[test]
fn the_state_map_through_the_planetary_gives_the_linear_models_energies() {
    // The controller starts after the run: the state is the open loop's after the pulse.
    let text = pulse(&format!("{CONTROLLER}start = 10.0\n"));
    let (model, sc) = prepared(&text);
    let mut prepared = simulate::prepare(&model, &sc).unwrap();
    let (integ, initial, controller) = prepared.parts();
    let controller = controller.unwrap();
    let mut st = initial.clone();
    for _ in 0..560 {
        st = integ.advance(st, 1.0e-3).unwrap();
    }
    let x = controller.mapped_state(integ, &st, 0).unwrap();
    // The perturbation: each node's speed less its steady kinematic speed (by hand above).
    let steady = |name: &str| match name {
        "engine" | "input" => W_ENGINE,
        "output" | "rotor" => W_ROTOR,
        "ring" => W_RING,
        _ => 12.0 * W_RING,
    };
    let mut pert = st.v.clone();
    for (node, spec) in model.nodes.iter().enumerate() {
        if let Some((q, c, _)) = integ.system.coefficient(node, st.t) {
            pert[q] = st.v[q] - steady(&spec.name) / c;
        }
    }
    // The simulation's kinetic energy (planet spin and orbit included in its mass) and
    // its rows' strain energy.
    let mats = integ.system.matrices(st.t, &integ.active, &[]);
    let ns = integ.system.n;
    let kinetic: f64 = (0..ns)
        .flat_map(|i| (0..ns).map(move |j| (i, j)))
        .map(|(i, j)| 0.5 * pert[i] * mats.mass.get(i, j) * pert[j])
        .sum();
    let springs: f64 = integ
        .system
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| 0.5 * r.stiffness * st.s[k] * st.s[k])
        .sum();
    let lin = linearize(
        &design_model(&model, &sc, 1.0),
        &LinearParams {
            inputs: vec!["em1".into()],
            ..LinearParams::default()
        },
    )
    .unwrap();
    let n = lin.dofs();
    let quad = |m: &[Vec<f64>], v: &[f64]| -> f64 {
        m.iter()
            .zip(v)
            .map(|(row, vi)| vi * row.iter().zip(v).map(|(a, b)| a * b).sum::<f64>())
            .sum::<f64>()
    };
    let kinetic_lin = 0.5 * quad(&lin.mass, &x[n..]);
    let springs_lin = 0.5 * quad(&lin.stiffness, &x[..n]);
    assert!(
        kinetic > 1e-3 && springs > 1e-3,
        "the pulse must move the train"
    );
    // The same quadratic forms of the same state (the ring's speed and twist enter through
    // the Willis combination): rounding only, energies ~1 J from speeds ~1e3 rad/s less
    // their steady values: 1e-8 relative.
    assert!(
        (kinetic_lin / kinetic - 1.0).abs() < 1e-8,
        "kinetic {kinetic_lin} against {kinetic}"
    );
    assert!(
        (springs_lin / springs - 1.0).abs() < 1e-8,
        "springs {springs_lin} against {springs}"
    );
}

/// RMS over `from..to` s of `y` less its centred moving average over `window` samples
/// (the oscillation about the slow trend of the speed change).
fn oscillation_rms(t: &[f64], y: &[f64], window: usize, from: f64, to: f64) -> f64 {
    let half = window / 2;
    let picked: Vec<f64> = (half..y.len() - half)
        .filter(|&i| t[i] >= from && t[i] < to)
        .map(|i| y[i] - y[i - half..i + half].iter().sum::<f64>() / (2 * half) as f64)
        .collect();
    (picked.iter().map(|x| x * x).sum::<f64>() / picked.len() as f64).sqrt()
}

#[test]
fn the_compound_split_study_damps_the_drive_train_mode_at_every_scheduled_speed() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/scenarios/uh60a_compound_split_closed_loop.toml");
    let (model, sc) = simulate::load_scenario(&path).unwrap();
    let c = sc.controller.clone().unwrap();
    let zeta_of = |p: rotordrive::control::Eigenvalue| -p.re / p.re.hypot(p.im);
    for &sigma in &c.speeds {
        let lin = linearize(
            &design_model(&model, &sc, sigma),
            &LinearParams {
                speed: sigma,
                inputs: vec!["em1".into(), "em2".into()],
                blade_elements: rotordrive::assembly::constrained::BLADE_ELEMENTS,
                ..LinearParams::default()
            },
        )
        .unwrap();
        let spec = c.design_spec(vec![]);
        let d = design(&lin, &spec).unwrap();
        // No drive-train damper in the model: open loop 0 to rounding; closed 0.062.
        assert!(
            zeta_of(d.open_target).abs() < 1e-6,
            "{sigma}: {:?}",
            d.open_target
        );
        assert!(
            zeta_of(d.closed_target) > 0.05,
            "{sigma}: {:?}",
            d.closed_target
        );
    }
    // In time: the mast-torque oscillation about its trend (moving average over 0.9 s,
    // one period of the 1.11 Hz mode) at 80 % (10-16 s) and back at 100 % (22-25.5 s).
    // Measured: 342 against 3132 N m and 416 against 3402; asserted below a quarter.
    let text = std::fs::read_to_string(&path).unwrap();
    let open_text = text.replace(
        "equal_torques = true\n",
        "equal_torques = true\nenabled = false\n",
    );
    assert_ne!(text, open_text);
    let run_text = |body: &str| {
        let (m, s) = load_scenario_text(&path.to_string_lossy(), body, &mut |p| {
            std::fs::read_to_string(p)
        })
        .unwrap();
        simulate::prepare(&m, &s).unwrap().run(&mut |_| {}).unwrap()
    };
    let (closed, open) = (run_text(&text), run_text(&open_text));
    let t = closed.column("time").unwrap();
    let window = (0.9 / (t[1] - t[0])).round() as usize;
    for (from, to) in [(10.0, 16.0), (22.0, 25.5)] {
        let rms =
            |r: &SimResult| oscillation_rms(t, r.column("mast.torque").unwrap(), window, from, to);
        let (c_rms, o_rms) = (rms(&closed), rms(&open));
        assert!(o_rms > 1000.0, "the open loop rings: {o_rms}");
        assert!(
            c_rms < 0.25 * o_rms,
            "{from}-{to} s: {c_rms} against {o_rms}"
        );
    }
}
