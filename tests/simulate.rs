//! Time-domain simulation against closed forms: step torque on two inertias, energy of
//! free vibration against the method's spectral radius, the prescribed half-cosine,
//! freewheel engagement time and momentum.

use std::f64::consts::PI;

use rotordrive::simulate::alpha::{principal_root, AlphaParams};
use rotordrive::simulate::{load_scenario_text, prepare, SimResult};
use rustfft::num_complex::Complex64;

/// J1 = 1, J2 = 4 kg m^2 on k = 2e4 N m/rad (models/two_inertia.toml, shaft renamed).
const MODEL: &str = r#"
[reference]
node = "rotor"
speed = 27.0
[[node]]
name = "engine"
inertia = 1.0
[[node]]
name = "rotor"
inertia = 4.0
[[shaft]]
name = "mast"
between = ["engine", "rotor"]
stiffness = 2.0e4
"#;
const J1: f64 = 1.0;
const J2: f64 = 4.0;
const K: f64 = 2.0e4;

fn run(scenario: &str) -> SimResult {
    let (model, sc) = load_scenario_text("dir/s.toml", scenario, &mut |_| Ok(MODEL.to_string()))
        .unwrap_or_else(|e| panic!("{e}"));
    prepare(&model, &sc)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_| {})
        .unwrap()
}

fn col<'a>(r: &'a SimResult, name: &str) -> &'a [f64] {
    r.column(name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", r.names))
}

#[test]
fn step_torque_twist_and_shaft_torque_follow_the_closed_form() {
    let r = run(r#"
        model = "m.toml"
        [simulation]
        duration = 2.0
        step = 1.0e-3
        [[torque]]
        node = "engine"
        value = 100.0
    "#);
    let omega = (K * (J1 + J2) / (J1 * J2)).sqrt();
    let t = col(&r, "time");
    let torque = col(&r, "mast.torque");
    let (ae, ar) = (col(&r, "engine.angle"), col(&r, "rotor.angle"));
    let (we, wr) = (col(&r, "engine.speed"), col(&r, "rotor.speed"));
    assert_eq!(t.len(), 2001);
    for i in 0..t.len() {
        // Shaft torque T J2/(J1+J2) (1 - cos omega t). Automatic substeps hold the period
        // error below 1e-5, i.e. a phase error below omega t 1e-5 = 3.2e-3 rad at 2 s:
        // at most 80 x 3.2e-3 = 0.25 N m; 0.4 N m leaves room for the amplitude decay.
        let exact = 100.0 * J2 / (J1 + J2) * (1.0 - (omega * t[i]).cos());
        assert!(
            (torque[i] - exact).abs() < 0.4,
            "t = {}: {} vs {exact}",
            t[i],
            torque[i]
        );
        // The twist of the angles is the shaft strain (same linear scheme): torque / k, up
        // to the rounding of angles that grow to 40 rad (1e-12 relative of the angle).
        assert!(((ae[i] - ar[i]) * K - torque[i]).abs() < 1e-12 * K * (1.0 + ae[i].abs()));
        // Rigid-body motion: momentum J1 we + J2 wr = T t is integrated exactly.
        assert!((J1 * we[i] + J2 * wr[i] - 100.0 * t[i]).abs() < 1e-9);
    }
}

/// Energy of the elastic mode, the rigid-body part removed.
fn elastic_energy(r: &SimResult, i: usize) -> f64 {
    let (we, wr) = (col(r, "engine.speed")[i], col(r, "rotor.speed")[i]);
    let tw = col(r, "mast.torque")[i] / K;
    let mean = (J1 * we + J2 * wr) / (J1 + J2);
    0.5 * J1 * we * we + 0.5 * J2 * wr * wr + 0.5 * K * tw * tw - 0.5 * (J1 + J2) * mean * mean
}

#[test]
fn free_vibration_conserves_energy_at_rho_one_and_decays_as_the_spectral_radius() {
    let scenario = |rho: f64| {
        format!(
            r#"
        model = "m.toml"
        [simulation]
        duration = 1.4
        step = 3.5e-3
        substeps = 1
        rho_inf = {rho}
        [initial]
        nodes = {{ engine = 10.0 }}
    "#
        )
    };
    // rho_inf = 1 is the trapezoidal rule, which conserves quadratic invariants of a
    // linear system exactly: energy constant to rounding (1e-12 relative).
    let r = run(&scenario(1.0));
    let e0 = elastic_energy(&r, 0);
    assert!((e0 - 0.5 * 10.0 * 10.0 * (1.0 - J1 / (J1 + J2))).abs() < 1e-12);
    for i in 0..r.columns[0].len() {
        assert!((elastic_energy(&r, i) / e0 - 1.0).abs() < 1e-12, "step {i}");
    }
    // rho_inf = 0.3: the mode amplitude shrinks by |mu(i omega h)| per step, mu the
    // principal root of the method's amplification (closed form, alpha.rs). Energy goes
    // with the square; within a period it ripples by about the period error (omega h =
    // 0.55: ~3 %), so the ratio is compared at 400 steps to 5 %, the decay being ~10x.
    let rho = 0.3;
    let r = run(&scenario(rho));
    let omega = (K * (J1 + J2) / (J1 * J2)).sqrt();
    let mu = principal_root(&AlphaParams::new(rho), Complex64::new(0.0, omega * 3.5e-3)).norm();
    let n = 400;
    let expected = mu.powi(2 * n as i32);
    assert!(expected < 0.2, "decay {expected} too small to test");
    let got = elastic_energy(&r, n) / elastic_energy(&r, 0);
    assert!((got / expected - 1.0).abs() < 0.05, "{got} vs {expected}");
}

#[test]
fn prescribed_half_cosine_is_reproduced_exactly_at_the_constrained_node() {
    let r = run(r#"
        model = "m.toml"
        [simulation]
        duration = 5.0
        step = 1.0e-3
        [[speed]]
        node = "rotor"
        profile = "half-cosine"
        from = 27.0
        to = "206.26 rpm"
        start = 1.0
        duration = 3.0
        [initial]
        speed = 27.0
        [output]
        nodes = ["engine", "rotor"]
        shafts = ["mast"]
        drive_torques = ["rotor"]
    "#);
    let to = 206.26 * 2.0 * PI / 60.0;
    let t = col(&r, "time");
    let (w, a) = (col(&r, "rotor.speed"), col(&r, "rotor.angle"));
    for i in 0..t.len() {
        let ti = t[i];
        let x = ((ti - 1.0) / 3.0).clamp(0.0, 1.0);
        let exact = 27.0 + (to - 27.0) * (1.0 - (PI * x).cos()) / 2.0;
        assert!((w[i] - exact).abs() < 1e-12 * 27.0, "t = {ti}");
        // Angle: the exact integral of the law.
        let ex = if ti < 1.0 {
            27.0 * ti
        } else if ti < 4.0 {
            27.0 * ti + (to - 27.0) / 2.0 * ((ti - 1.0) - 3.0 / PI * (PI * (ti - 1.0) / 3.0).sin())
        } else {
            27.0 * ti + (to - 27.0) * (ti - 2.5)
        };
        assert!((a[i] - ex).abs() < 1e-10 * (1.0 + ex.abs()), "t = {ti}");
    }
    // The engine, free behind the shaft, is slowed by it: quasi-statically the shaft
    // torque is J1 x the rotor deceleration (peak (27 - to) pi / 6 at t = 2.5 s), positive
    // because the engine leads; 5 % covers the 22.5 Hz ripple the transition leaves.
    let mid = 2500;
    let decel = (27.0 - to) * PI / 6.0;
    let torque = col(&r, "mast.torque");
    assert!(
        (torque[mid] - J1 * decel).abs() < 0.05 * J1 * decel,
        "{}",
        torque[mid]
    );
    // The drive torque holds the whole train: -(J1 + J2) decel at mid-transition.
    let drive = col(&r, "rotor.drive_torque");
    assert!(
        (drive[mid] + (J1 + J2) * decel).abs() < 0.05 * (J1 + J2) * decel,
        "{}",
        drive[mid]
    );
}

#[test]
fn freewheel_engages_when_the_engine_catches_up_and_releases_when_the_rotor_overruns() {
    // Engine from rest under 100 N m, rotor coasting at 27 rad/s: the clutch is open until
    // the engine speed 100 t / J1 reaches 27, at t* = 0.27 s (inside a 0.7 ms step).
    let r = run(r#"
        model = "m.toml"
        [simulation]
        duration = 1.5
        step = 0.7e-3
        [[torque]]
        node = "engine"
        value = 100.0
        duration = 0.5
        [[freewheel]]
        shaft = "mast"
        [initial]
        nodes = { engine = 0.0, rotor = 27.0 }
    "#);
    assert!(!r.events.is_empty());
    let first = &r.events[0];
    assert!(first.engaged);
    assert!(
        (first.time - 0.27).abs() < 1e-9,
        "engaged at {}",
        first.time
    );
    let t = col(&r, "time");
    let (we, wr) = (col(&r, "engine.speed"), col(&r, "rotor.speed"));
    let torque = col(&r, "mast.torque");
    for i in 0..t.len() {
        if t[i] < 0.27 {
            // Open: rotor coasts, engine accelerates freely (exact for a linear ramp).
            assert!((wr[i] - 27.0).abs() < 1e-12 && (we[i] - 100.0 * t[i]).abs() < 1e-9);
        }
        // The clutch never pulls: torque >= 0 (to rounding).
        assert!(torque[i] > -1e-6, "t = {}: {}", t[i], torque[i]);
        // Momentum: J1 we + J2 wr = 4 x 27 + 100 min(t, 0.5).
        let p = J2 * 27.0 + 100.0 * t[i].min(0.5);
        assert!((J1 * we[i] + J2 * wr[i] - p).abs() < 1e-8, "t = {}", t[i]);
    }
    // After the pulse the shaft unwinds and the rotor overruns: the clutch releases, and
    // both then coast with the engine slower than the rotor.
    let release = r.events.iter().find(|e| !e.engaged).expect("a release");
    assert!(release.time > 0.5);
    let last = t.len() - 1;
    assert!(we[last] <= wr[last] + 1e-9);
    assert!((we[last] - we[last - 100]).abs() < 1e-9 && (wr[last] - wr[last - 100]).abs() < 1e-9);
}

#[test]
fn a_time_varying_ratio_conserves_energy_of_the_rigid_train() {
    // Two disks joined by an ideal gear whose ratio halves (half-cosine over 1 s), no
    // torques: the kinetic energy is not conserved by a CVT in general, but the angular
    // momentum balance is: J_in w_in r + J_out w_out... for an ideal gear the power
    // balance holds and the constraint does no work, so energy is conserved exactly.
    let model = r#"
[reference]
node = "out"
speed = 10.0
[[node]]
name = "in"
inertia = 2.0
[[node]]
name = "out"
inertia = 5.0
[[gear]]
name = "cvt"
between = ["in", "out"]
ratio = 3.0
"#;
    let scenario = r#"
        model = "m.toml"
        [simulation]
        duration = 2.0
        step = 1.0e-3
        [[ratio]]
        gear = "cvt"
        profile = "half-cosine"
        from = 3.0
        to = 1.5
        start = 0.5
        duration = 1.0
        [initial]
        speed = 10.0
    "#;
    let run_at = |step: f64| {
        let text = scenario.replace("step = 1.0e-3", &format!("step = {step}"));
        let (m, sc) =
            load_scenario_text("d/s.toml", &text, &mut |_| Ok(model.to_string())).unwrap();
        prepare(&m, &sc).unwrap().run(&mut |_| {}).unwrap()
    };
    let energy_error = |r: &SimResult| {
        let (wi, wo) = (col(r, "in.speed"), col(r, "out.speed"));
        let e = |i: usize| 0.5 * 2.0 * wi[i] * wi[i] + 0.5 * 5.0 * wo[i] * wo[i];
        (0..wi.len())
            .map(|i| (e(i) / e(0) - 1.0).abs())
            .fold(0.0, f64::max)
    };
    let r = run_at(1.0e-3);
    let (wi, wo) = (col(&r, "in.speed"), col(&r, "out.speed"));
    let e0 = 0.5 * 2.0 * wi[0] * wi[0] + 0.5 * 5.0 * wo[0] * wo[0];
    assert!((e0 - 0.5 * 2.0 * 900.0 - 0.5 * 5.0 * 100.0).abs() < 1e-9);
    // Energy: exact in the equations, conserved by the method to its second-order error:
    // 1e-5 at 1 ms, and a quarter of it at half the step (ratio 4 +- 0.5).
    let (e1, e2) = (energy_error(&r), energy_error(&run_at(0.5e-3)));
    assert!(e1 < 2e-5, "{e1}");
    assert!((e1 / e2 - 4.0).abs() < 0.5, "{e1} / {e2}");
    // Closed form at the end: energy E0 = (J_in r^2 + J_out) w_out^2 / 2 with r = 1.5.
    let w_end = (2.0 * e0 / (2.0 * 1.5 * 1.5 + 5.0)).sqrt();
    let last = wo.len() - 1;
    assert!(
        (wo[last] - w_end).abs() < 1e-4 * w_end,
        "{} vs {w_end}",
        wo[last]
    );
    assert!((wi[last] - 1.5 * wo[last]).abs() < 1e-9 * wi[last]);
}

#[test]
fn a_prescribed_speed_behind_a_scheduled_gear_balances_energy_at_second_order() {
    // "in" turns at a prescribed 30 rad/s behind a gear whose ratio falls linearly 3 -> 2
    // over 1 s; "out" comes first, so it is the coordinate and "in"'s coefficient (the
    // ratio) follows the schedule.
    // The drive torque's work must equal the energy change. Closed form: the train is
    // rigid, E(t) = J_in w_in^2 / 2 + J_out (w_in / r(t))^2 / 2.
    let model = r#"
[reference]
node = "out"
speed = 10.0
[[node]]
name = "out"
inertia = 5.0
[[node]]
name = "in"
inertia = 2.0
[[gear]]
name = "cvt"
between = ["in", "out"]
ratio = 3.0
"#;
    let run_at = |step: f64| {
        let text = format!(
            r#"
            model = "m.toml"
            [simulation]
            duration = 1.0
            step = {step}
            rho_inf = 1.0
            [[ratio]]
            gear = "cvt"
            profile = "table"
            table = [[0.0, 3.0], [1.0, 2.0]]
            [[speed]]
            node = "in"
            profile = "constant"
            value = 30.0
            [initial]
            speed = 10.0
            [output]
            nodes = ["in", "out"]
            drive_torques = ["in"]
            "#
        );
        let (m, sc) =
            load_scenario_text("d/s.toml", &text, &mut |_| Ok(model.to_string())).unwrap();
        prepare(&m, &sc).unwrap().run(&mut |_| {}).unwrap()
    };
    let energy = |w_out: f64| 0.5 * 2.0 * 900.0 + 0.5 * 5.0 * w_out * w_out;
    // |work - (E(1) - E(0))| / (E(1) - E(0)), the work summed step by step with the
    // step's reaction (acting at t + alpha_f h) times the mean speed of the step.
    let balance_error = |r: &SimResult, step: f64| {
        let (tau, w) = (col(r, "in.drive_torque"), col(r, "in.speed"));
        let work: f64 = (1..tau.len())
            .map(|i| tau[i] * 0.5 * (w[i - 1] + w[i]) * step)
            .sum();
        let gain = energy(15.0) - energy(10.0);
        ((work - gain) / gain).abs()
    };
    let (a, b) = (run_at(2.0e-3), run_at(1.0e-3));
    let wo = col(&a, "out.speed");
    // The prescribed speed is held exactly and "out" follows the schedule (to rounding).
    assert!(
        (wo[wo.len() - 1] - 15.0).abs() < 1e-9,
        "{}",
        wo[wo.len() - 1]
    );
    let (e1, e2) = (balance_error(&a, 2.0e-3), balance_error(&b, 1.0e-3));
    // rho_inf = 1: the reaction at the step's midpoint times the mean speed is the
    // step's work to second order (1.8e-7 at 2 ms; a 5x margin). The error quarters when
    // the step halves (4 +- 0.5). A reaction taken at the step's end is a first-order
    // error (4.2e-4 at 2 ms, halving with the step).
    assert!(e1 < 1e-6, "{e1}");
    assert!((e1 / e2 - 4.0).abs() < 0.5, "{e1} / {e2}");
}
