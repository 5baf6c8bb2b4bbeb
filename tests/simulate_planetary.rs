//! Time-domain simulation of models with planetary gear sets (Willis rows as velocity
//! constraints) against independent references: the FEM modes of the same model, the
//! Willis relation itself, the rigid kinematics, a rigid compound split solved by hand,
//! and the energy balance.

mod common;

use std::f64::consts::PI;

use common::planetary::{FREE_PLANETARY, RING_FIXED_PLANETARY};
use common::spectrum::peaks;
use common::{elastic_hz, model, rel, solve};
use rotordrive::analysis::{Method, Selection};
use rotordrive::assembly::kinematic::speed_ratios;
use rotordrive::simulate::alpha::{oscillator_errors, AlphaParams};
use rotordrive::simulate::{load_scenario_text, prepare, SimResult, SimulateError};

/// A two-stage compound split (arrangement A of models/uh60a/drivetrain_compound_split.toml:
/// suns on the input, carriers on the output, rings on two machines through 12:1 gears)
/// between an engine and a rotor. Two speeds are free: the rotor's (reference) and the
/// engine's. The machines come before the rings, so that a ring turns at its gear's
/// ratio times the machine's coordinate (a ratio schedule changes the Willis row).
const COMPOUND_SPLIT: &str = r#"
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
name = "em2"
inertia = 0.08
[[node]]
name = "ring_a"
inertia = 0.3
[[node]]
name = "ring_b"
inertia = 0.25
[[node]]
name = "rotor"
inertia = 40.0
[[shaft]]
name = "input shaft"
between = ["engine", "input"]
stiffness = 2.0e4
[[shaft]]
name = "mast"
between = ["output", "rotor"]
stiffness = 6.0e4
[[gear]]
name = "gearbox 1"
between = ["em1", "ring_a"]
ratio = 12.0
[[gear]]
name = "gearbox 2"
between = ["em2", "ring_b"]
ratio = 12.0
[[planetary]]
name = "stage 1"
sun = "input"
carrier = "output"
ring = "ring_a"
teeth = { sun = 24, ring = 84, planet = 30 }
planets = 4
module = "3 mm"
planet_inertia = 0.004
planet_mass = 0.8
[[planetary]]
name = "stage 2"
sun = "input"
carrier = "output"
ring = "ring_b"
teeth = { sun = 30, ring = 60, planet = 15 }
planets = 3
module = "3 mm"
planet_inertia = 0.002
planet_mass = 0.5
"#;

fn run_on(model_text: &str, scenario: &str) -> SimResult {
    try_run(model_text, scenario).unwrap_or_else(|e| panic!("{e}"))
}

fn try_run(model_text: &str, scenario: &str) -> Result<SimResult, SimulateError> {
    let (m, sc) = load_scenario_text("dir/s.toml", scenario, &mut |_| Ok(model_text.into()))
        .unwrap_or_else(|e| panic!("{e}"));
    prepare(&m, &sc)?.run(&mut |_| {})
}

fn col<'a>(r: &'a SimResult, name: &str) -> &'a [f64] {
    r.column(name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", r.names))
}

/// Largest |z_s w_s - (z_s + z_r) w_c + z_r w_r| over the samples, relative to the
/// largest term.
fn willis_residual(r: &SimResult, [s, c, ring]: [&str; 3], zs: f64, zr: f64) -> f64 {
    let (ws, wc) = (col(r, &format!("{s}.speed")), col(r, &format!("{c}.speed")));
    let wr = col(r, &format!("{ring}.speed"));
    (0..ws.len())
        .map(|i| {
            let terms = [zs * ws[i], -(zs + zr) * wc[i], zr * wr[i]];
            let scale = terms.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            terms.iter().sum::<f64>().abs() / scale
        })
        .fold(0.0, f64::max)
}

/// The FEM frequencies (Hz) of `model_text` against the torque spectrum of a simulated
/// free vibration (pulse on `node`, undamped, rho_inf = 1) at `step` with `substeps`.
fn free_vibration_against_fem(model_text: &str, node: &str, torques: &[&str], step: f64) {
    let fem = elastic_hz(&solve(&model(model_text), Method::Fem, Selection::Count(8)));
    let duration = 4.0;
    let scenario = format!(
        r#"
        model = "m.toml"
        [simulation]
        duration = {duration}
        step = {step}
        substeps = 1
        rho_inf = 1.0
        [[torque]]
        node = "{node}"
        value = 50.0
        duration = {pulse}
        [output]
        shafts = [{names}]
        "#,
        pulse = 5.0 * step,
        names = torques
            .iter()
            .map(|t| format!("\"{t}\""))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let r = run_on(model_text, &scenario);
    assert_eq!(r.substeps, 1);
    // Highest mode with the constraints applied: the FEM's highest.
    let top = fem.iter().copied().fold(0.0, f64::max);
    assert!(
        rel(r.highest_mode_hz, top) < 1e-9,
        "{} vs {top}",
        r.highest_mode_hz
    );
    let p = AlphaParams::new(1.0);
    let df = 1.0 / duration;
    for &f in &fem {
        // The step is linear and keeps the motion on the constraints (C v = C v' = 0), so
        // each mode is integrated as an isolated oscillator: its discrete frequency is
        // f / (1 + e) with e the closed-form period error (alpha.rs). The peak of the Hann
        // DTFT finds an isolated tone to ~1e-6 of a bin; the neighbours' side lobes (more
        // than 5 bins away, Hann side lobes falling as 1/d^3) bias it by less than 0.02 bin.
        let (e, _) = oscillator_errors(&p, 2.0 * PI * f, step);
        let expected = f / (1.0 + e);
        let found = torques
            .iter()
            .flat_map(|t| peaks(col(&r, &format!("{t}.torque")), step, 2.0 * top))
            .map(|(x, _)| x)
            .min_by(|a, b| (a - expected).abs().total_cmp(&(b - expected).abs()))
            .unwrap();
        assert!(
            (found - expected).abs() < 0.02 * df,
            "FEM {f} Hz (discrete {expected}): simulated peak {found} Hz"
        );
        // Without the period correction the simulated frequency would be off by e f.
        assert!((found - f).abs() > 0.5 * (e * f).abs() || e.abs() * f < 0.02 * df);
    }
}

#[test]
fn ring_fixed_free_vibration_has_the_fem_frequencies() {
    // Two elastic modes (FEM: planet spin and orbit reflected to the carrier).
    free_vibration_against_fem(
        RING_FIXED_PLANETARY,
        "engine",
        &["engine-sun", "carrier-rotor"],
        2.0e-4,
    );
}

#[test]
fn free_ring_free_vibration_has_the_fem_frequencies() {
    // Three elastic modes, two rigid ones; sun, carrier and ring all move.
    free_vibration_against_fem(
        FREE_PLANETARY,
        "a",
        &["sun-a", "carrier-b", "ring-c"],
        2.0e-4,
    );
}

#[test]
fn willis_holds_at_every_sample_under_torques_and_a_ratio_schedule() {
    // A torque pulse, a steady load and a changing variator-gearbox ratio (the ring's
    // coefficient c(t) changes, so the step row uses c at the step's end).
    let r = run_on(
        COMPOUND_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 1.0
        step = 2.0e-4
        [initial]
        speed = 27.0
        [[torque]]
        node = "engine"
        value = 80.0
        duration = 0.05
        [[torque]]
        node = "rotor"
        value = -300.0
        [[ratio]]
        gear = "gearbox 1"
        profile = "half-cosine"
        from = 12.0
        to = 10.0
        start = 0.2
        duration = 0.5
        [[torque]]
        node = "input"
        value = 20.0
        start = 0.4
        [output]
        nodes = ["input", "output", "ring_a", "ring_b", "em1"]
        "#,
    );
    // 1e-10: the rows hold to the rounding of the saddle solve (~1e-13 of the speeds);
    // the margin covers the coefficient products of the output.
    let s1 = willis_residual(&r, ["input", "output", "ring_a"], 24.0, 84.0);
    let s2 = willis_residual(&r, ["input", "output", "ring_b"], 30.0, 60.0);
    assert!(s1 < 1e-10 && s2 < 1e-10, "stage 1 {s1:e}, stage 2 {s2:e}");
    // The run is not trivial: the split moved (the rotor slowed under its load).
    let out = col(&r, "output.speed");
    assert!((out[0] - out[out.len() - 1]).abs() > 0.1, "{out:?}");
}

#[test]
fn a_compound_split_started_steady_stays_at_the_kinematic_speeds() {
    // By hand (Willis, stage k: z_s w_in - (z_s + z_r) w_out + z_r w_ring = 0) with the
    // rotor (= output) at 27 rad/s and the engine (= input) at 420 rad/s.
    let (w_in, w_out) = (420.0, 27.0);
    let ra = (108.0 * w_out - 24.0 * w_in) / 84.0;
    let rb = (90.0 * w_out - 30.0 * w_in) / 60.0;
    let hand = [
        ("engine", w_in),
        ("input", w_in),
        ("output", w_out),
        ("em1", 12.0 * ra),
        ("em2", 12.0 * rb),
        ("ring_a", ra),
        ("ring_b", rb),
        ("rotor", w_out),
    ];
    let m = model(COMPOUND_SPLIT);
    // The model's `speed` on the engine (node 0) is the second given speed.
    let kinematic = speed_ratios(&m, &[(0, 420.0 / 27.0)]).unwrap();
    let r = run_on(
        COMPOUND_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.5
        step = 5.0e-4
        [initial]
        speed = 27.0
        [output]
        nodes = ["engine", "input", "output", "ring_a", "ring_b", "em1", "em2", "rotor"]
        shafts = ["input shaft", "mast"]
        "#,
    );
    for (i, (name, w)) in hand.iter().enumerate() {
        let speed = col(&r, &format!("{name}.speed"));
        // The kinematics module (another elimination) and the hand solution agree to
        // rounding of the tooth ratios (1e-12).
        assert!((kinematic[i] * 27.0 - w).abs() < 1e-12 * 420.0, "{name}");
        // Nothing acts: every sample at the steady speed to the rounding of the step
        // (1e-12 of the largest speed, the machines at ~1500 rad/s).
        for &x in speed {
            assert!((x - w).abs() < 1e-12 * 2000.0, "{name}: {x} vs {w}");
        }
    }
    for s in ["input shaft", "mast"] {
        assert!(col(&r, &format!("{s}.torque"))
            .iter()
            .all(|x| x.abs() < 1e-9));
    }
    // A prescribed machine speed takes the place of the engine's model speed: the input
    // follows from the rotor and em1 (stage 1), w_in = (108 w_out - 84 w_em1 / 12) / 24.
    let r = run_on(
        COMPOUND_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.2
        step = 5.0e-4
        [initial]
        speed = 27.0
        [[speed]]
        node = "em1"
        value = -900.0
        [output]
        nodes = ["engine", "em1", "rotor"]
        "#,
    );
    let w_in = (108.0 * 27.0 - 84.0 * -900.0 / 12.0) / 24.0;
    for (name, w) in [("engine", w_in), ("em1", -900.0), ("rotor", 27.0)] {
        for &x in col(&r, &format!("{name}.speed")) {
            assert!((x - w).abs() < 1e-12 * 2000.0, "{name}: {x} vs {w}");
        }
    }
}

/// The compound split with every connection rigid: input (engine and suns), output
/// (carriers and rotor), two rings each geared 12:1 to a machine (machines first, as in
/// COMPOUND_SPLIT).
const RIGID_SPLIT: &str = r#"
[reference]
node = "output"
speed = 27.0
[[node]]
name = "input"
inertia = 0.65
speed = 420.0
[[node]]
name = "output"
inertia = 40.2
[[node]]
name = "em1"
inertia = 0.08
[[node]]
name = "em2"
inertia = 0.08
[[node]]
name = "ring_a"
inertia = 0.3
[[node]]
name = "ring_b"
inertia = 0.25
[[gear]]
name = "gearbox 1"
between = ["em1", "ring_a"]
ratio = 12.0
[[gear]]
between = ["em2", "ring_b"]
ratio = 12.0
[[planetary]]
name = "stage 1"
sun = "input"
carrier = "output"
ring = "ring_a"
teeth = { sun = 24, ring = 84, planet = 30 }
planets = 4
module = "3 mm"
planet_inertia = 0.004
planet_mass = 0.8
[[planetary]]
name = "stage 2"
sun = "input"
carrier = "output"
ring = "ring_b"
teeth = { sun = 30, ring = 60, planet = 15 }
planets = 3
module = "3 mm"
planet_inertia = 0.002
planet_mass = 0.5
"#;

#[test]
fn a_torque_step_on_a_rigid_two_stage_split_gives_the_hand_accelerations() {
    // Generalized coordinates y = (w_in, w_out); every speed is a row r over y:
    // w_ring = ((z_s + z_r) w_out - z_s w_in) / z_r, w_em = 12 w_ring, planet spin
    // w_p = (r_c w_out - r_s w_in) / r_p with r_c / r_p = (z_s + z_r) / (z_r - z_s) and
    // r_s / r_p = 2 z_s / (z_r - z_s); orbit N m_p r_c^2 with r_c = module (z_s + z_r) / 4.
    // Kinetic energy y^T M y / 2 with M = sum J r r^T, generalized force Q = sum tau r.
    let ring_a = [-24.0 / 84.0, 108.0 / 84.0];
    let ring_b = [-30.0 / 60.0, 90.0 / 60.0];
    let scaled = |r: [f64; 2], k: f64| [k * r[0], k * r[1]];
    let spin_1 = [-48.0 / 60.0, 108.0 / 60.0];
    let spin_2 = [-60.0 / 30.0, 90.0 / 30.0];
    let (rc1, rc2) = (0.003 * 108.0 / 4.0, 0.003 * 90.0 / 4.0);
    let orbit = 4.0 * 0.8 * rc1 * rc1 + 3.0 * 0.5 * rc2 * rc2;
    let parts: [(f64, [f64; 2]); 8] = [
        (0.65, [1.0, 0.0]),
        (40.2 + orbit, [0.0, 1.0]),
        (0.3, ring_a),
        (0.25, ring_b),
        (0.08, scaled(ring_a, 12.0)),
        (0.08, scaled(ring_b, 12.0)),
        (4.0 * 0.004, spin_1),
        (3.0 * 0.002, spin_2),
    ];
    let mut m = [[0.0; 2]; 2];
    for (j, r) in parts {
        for a in 0..2 {
            for b in 0..2 {
                m[a][b] += j * r[a] * r[b];
            }
        }
    }
    // 100 N m on the input, -4 N m on machine 1.
    let em1 = scaled(ring_a, 12.0);
    let q = [100.0 - 4.0 * em1[0], -4.0 * em1[1]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let acc_in = (m[1][1] * q[0] - m[0][1] * q[1]) / det;
    let acc_out = (m[0][0] * q[1] - m[1][0] * q[0]) / det;
    let acc_em1 = em1[0] * acc_in + em1[1] * acc_out;
    let r = run_on(
        RIGID_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.5
        step = 1.0e-3
        [initial]
        speed = 27.0
        [[torque]]
        node = "input"
        value = 100.0
        [[torque]]
        node = "em1"
        value = -4.0
        [output]
        nodes = ["input", "output", "em1"]
        "#,
    );
    let t = col(&r, "time");
    for (name, acc) in [("input", acc_in), ("output", acc_out), ("em1", acc_em1)] {
        let w = col(&r, &format!("{name}.speed"));
        let last = t.len() - 1;
        let measured = (w[last] - w[0]) / t[last];
        // Constant accelerations are integrated exactly; 1e-9 covers the rounding of
        // 500 steps on speeds of ~1000 rad/s.
        assert!(
            (measured - acc).abs() < 1e-9 * acc.abs().max(1.0),
            "{name}: {measured} vs hand {acc}"
        );
    }
}

/// Kinetic plus strain energy of FREE_PLANETARY from the output by hand: nodes, planet
/// spin N J_p w_p^2 / 2 with w_p = (r_c w_c - r_s w_s) / r_p, orbit N m_p r_c^2 w_c^2 / 2,
/// shafts T^2 / (2 k).
fn free_planetary_energy(r: &SimResult, i: usize) -> f64 {
    let (rs, rc, rp) = (0.05, 0.1, 0.05);
    let inertias = [
        ("sun", 0.03),
        ("carrier", 0.4 + 3.0 * 1.2 * rc * rc),
        ("ring", 0.9),
        ("a", 0.2),
        ("b", 5.0),
        ("c", 1.1),
    ];
    let w = |n: &str| col(r, &format!("{n}.speed"))[i];
    let mut e: f64 = inertias.iter().map(|(n, j)| 0.5 * j * w(n) * w(n)).sum();
    let wp = (rc * w("carrier") - rs * w("sun")) / rp;
    e += 0.5 * 3.0 * 0.002 * wp * wp;
    for (s, k) in [("sun-a", 3.0e3), ("carrier-b", 8.0e4), ("ring-c", 2.5e4)] {
        let torque = col(r, &format!("{s}.torque"))[i];
        e += 0.5 * torque * torque / k;
    }
    e
}

#[test]
fn energy_is_conserved_without_sources_and_changes_by_the_work_done() {
    let scenario = |law: &str| {
        format!(
            r#"
            model = "m.toml"
            [simulation]
            duration = 1.0
            step = 2.0e-4
            substeps = 1
            rho_inf = 1.0
            [initial]
            speed = 100.0
            [[torque]]
            node = "a"
            {law}
            [output]
            nodes = ["sun", "carrier", "ring", "a", "b", "c"]
            shafts = ["sun-a", "carrier-b", "ring-c"]
            energy = true
            "#
        )
    };
    // A pulse, then free: the energy after it stays where the pulse left it.
    let r = run_on(FREE_PLANETARY, &scenario("value = 30.0\nduration = 0.01"));
    let e = col(&r, "energy");
    let after = (0.01 / 2.0e-4) as usize;
    let e0 = free_planetary_energy(&r, after);
    assert!(e[after] > e[0] * (1.0 + 1e-6), "the pulse did work");
    for (i, &code) in e.iter().enumerate().skip(after) {
        let hand = free_planetary_energy(&r, i);
        // The trapezoidal rule (rho_inf = 1) conserves the quadratic energy of a linear
        // system exactly; the Willis multipliers do no work (C v = 0 at both ends of a
        // step). 1e-11 relative: rounding of 5000 steps. The code's own energy agrees
        // with the hand sum (planet spin and orbit included) to rounding.
        assert!(rel(hand, e0) < 1e-11, "sample {i}: {hand} vs {e0}");
        assert!(
            rel(code, hand) < 1e-12,
            "sample {i}: code {code} vs hand {hand}"
        );
    }
    // A constant torque from t = 0.1 s: E(t) - E(0) = work of the torque, integrated
    // with the trapezoidal rule on the samples (exact for this method at one substep:
    // the step's power is tau (w_n + w_n+1) / 2).
    let r = run_on(FREE_PLANETARY, &scenario("value = 30.0\nstart = 0.1"));
    let (e, wa) = (col(&r, "energy"), col(&r, "a.speed"));
    let mut work = 0.0;
    for i in 1..e.len() {
        if col(&r, "time")[i] > 0.1 + 1e-9 {
            work += 30.0 * 0.5 * (wa[i - 1] + wa[i]) * 2.0e-4;
        }
        let hand = free_planetary_energy(&r, i) - free_planetary_energy(&r, 0);
        assert!(
            (hand - work).abs() < 1e-10 * e[0],
            "sample {i}: energy change {hand} vs work {work}"
        );
    }
    assert!(work > 1e-3 * e[0], "the torque did work: {work}");
}

fn setup_error(model_text: &str, scenario: &str) -> String {
    match try_run(model_text, scenario) {
        Err(e @ SimulateError::Setup { .. }) => e.to_string(),
        Err(e) => panic!("not a setup error: {e}"),
        Ok(_) => panic!("accepted"),
    }
}

#[test]
fn redundant_or_unsupported_planetary_input_is_refused_before_running() {
    // Carrier and ring prescribed fix the sun through the Willis row: a third [[speed]]
    // on the sun is redundant (it would make the saddle matrix singular).
    let msg = setup_error(
        FREE_PLANETARY,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.1
        step = 1.0e-3
        [initial]
        speed = 100.0
        [[speed]]
        node = "carrier"
        value = 100.0
        [[speed]]
        node = "ring"
        value = 50.0
        [[speed]]
        node = "sun"
        value = -50.0
        "#,
    );
    assert!(
        msg.contains("dir/s.toml:")
            && msg.contains("node `sun`")
            && msg.contains("planetary `free`")
            && msg.contains("redundant"),
        "{msg}"
    );
    // A compliant mesh is refused with what to do instead.
    let compliant = format!("{RING_FIXED_PLANETARY}sun_mesh_stiffness = 2.0e8\n");
    let msg = setup_error(
        &compliant,
        "model = \"m.toml\"\n[simulation]\nduration = 0.1\nstep = 1.0e-3\n",
    );
    assert!(
        msg.contains("planetary `main`")
            && msg.contains("compliant mesh")
            && msg.contains("modes --method fem"),
        "{msg}"
    );
    // Speeds at the start without the reference speed: the others cannot be found.
    let msg = setup_error(
        FREE_PLANETARY,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.1
        step = 1.0e-3
        [[speed]]
        node = "ring"
        value = 50.0
        "#,
    );
    assert!(
        msg.contains("node `ring`") && msg.contains("[initial] speed"),
        "{msg}"
    );
    // A [controller] when the prescribed speeds leave the steady spin free (here both the
    // rotor's and the engine's): the sensors cannot separate vibration from spin.
    let msg = setup_error(
        COMPOUND_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.1
        step = 1.0e-3
        [initial]
        speed = 27.0
        [controller]
        name = "variator"
        inputs = ["em1"]
        speeds = [1.0]
        max_torque = "300 N m"
        "#,
    );
    assert!(
        msg.contains("[controller]")
            && msg.contains("`stage 1`, dir/m.toml:")
            && msg.contains("free"),
        "{msg}"
    );
    // A [controller] with a [[ratio]] schedule: its spin uses fixed gear ratios.
    let msg = setup_error(
        RIGID_SPLIT,
        r#"
        model = "m.toml"
        [simulation]
        duration = 0.1
        step = 1.0e-3
        [initial]
        speed = 27.0
        [[speed]]
        node = "input"
        value = 420.0
        [[speed]]
        node = "em2"
        value = 100.0
        [[ratio]]
        gear = "gearbox 1"
        profile = "table"
        table = [[0.0, 12.0], [1.0, 10.0]]
        [controller]
        name = "variator"
        inputs = ["em1"]
        speeds = [0.5, 6.0]
        "#,
    );
    assert!(
        msg.contains("[[ratio]] schedule (gear `gearbox 1`)") && msg.contains("planetary"),
        "{msg}"
    );
}

#[test]
fn the_cli_refuses_a_redundant_speed_on_a_planetary_with_exit_code_2() {
    let dir = std::env::temp_dir().join(format!("simulate_planetary_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.toml"), FREE_PLANETARY).unwrap();
    let scenario = dir.join("s.toml");
    let text = r#"
        model = "m.toml"
        [simulation]
        duration = 0.1
        step = 1.0e-3
        [initial]
        speed = 100.0
        [[speed]]
        node = "carrier"
        value = 100.0
        [[speed]]
        node = "ring"
        value = 50.0
        [[speed]]
        node = "sun"
        value = -50.0
    "#;
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out.csv");
    let (code, _, stderr) = common::rotordrive(&[
        "simulate",
        scenario.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("s.toml:") && stderr.contains("node `sun`"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Kinetic energy of RIGID_SPLIT from its output speeds (as in the hand accelerations).
fn rigid_split_energy(r: &SimResult, i: usize) -> f64 {
    let w = |n: &str| col(r, &format!("{n}.speed"))[i];
    let (rc1, rc2) = (0.003 * 108.0 / 4.0, 0.003 * 90.0 / 4.0);
    let orbit = 4.0 * 0.8 * rc1 * rc1 + 3.0 * 0.5 * rc2 * rc2;
    let spin_1 = (108.0 * w("output") - 48.0 * w("input")) / 60.0;
    let spin_2 = (90.0 * w("output") - 60.0 * w("input")) / 30.0;
    let nodes = [
        ("input", 0.65),
        ("output", 40.2 + orbit),
        ("ring_a", 0.3),
        ("ring_b", 0.25),
        ("em1", 0.08),
        ("em2", 0.08),
    ];
    let mut e: f64 = nodes.iter().map(|(n, j)| 0.5 * j * w(n) * w(n)).sum();
    e += 0.5 * (4.0 * 0.004 * spin_1 * spin_1 + 3.0 * 0.002 * spin_2 * spin_2);
    e
}

#[test]
fn a_variator_gear_ratio_change_conserves_the_energy_of_the_rigid_split() {
    // The ratio of machine 1's gearbox changes linearly from t = 0 (so the start's rates
    // carry the c' terms of the Willis row); no torques. The ideal constraints do no
    // work: the energy is exact in the equations and conserved by the method to its
    // second-order error (as for a single gear, tests/simulate.rs).
    let run_at = |step: f64| {
        run_on(
            RIGID_SPLIT,
            &format!(
                r#"
                model = "m.toml"
                [simulation]
                duration = 1.0
                step = {step}
                [initial]
                speed = 27.0
                [[ratio]]
                gear = "gearbox 1"
                profile = "table"
                table = [[-1.0, 14.0], [1.0, 10.0]]
                [output]
                nodes = ["input", "output", "ring_a", "ring_b", "em1", "em2"]
                "#
            ),
        )
    };
    let energy_error = |r: &SimResult| {
        (0..r.columns[0].len())
            .map(|i| rel(rigid_split_energy(r, i), rigid_split_energy(r, 0)))
            .fold(0.0, f64::max)
    };
    let (a, b) = (run_at(2.0e-3), run_at(1.0e-3));
    let (e1, e2) = (energy_error(&a), energy_error(&b));
    // Second order: halving the step divides the error by 4 (+- 0.5).
    // 1e-8 bounds the second-order error of this smooth run (a reaction applied at the
    // step end instead of t + alpha_f h gave 6e-6, first order).
    assert!(e1 < 1e-8, "{e1}");
    assert!((e1 / e2 - 4.0).abs() < 0.5, "{e1} / {e2}");
    // The machine speed did change (em1 = ratio x ring_a).
    let em1 = col(&b, "em1.speed");
    assert!(rel(em1[em1.len() - 1], em1[0]) > 0.05);
}

#[test]
fn shipped_compound_split_speed_change_follows_the_variator_kinematics() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/scenarios/uh60a_compound_split_speed_change.toml"
    );
    let (m, sc) = rotordrive::simulate::load_scenario(path).unwrap_or_else(|e| panic!("{e}"));
    let r = prepare(&m, &sc)
        .unwrap_or_else(|e| panic!("{e}"))
        .run(&mut |_| {})
        .unwrap();
    let em1_reference = sc
        .speeds
        .iter()
        .find(|s| m.nodes[s.node].name == "em1_speed_control")
        .unwrap();
    // Rigid kinematics by hand: compound-split input w_in = 20 900 rpm / 3.63478 / (5750 /
    // 3982) (input module and main bevel), stage 1 Willis 24 w_in - 108 w_out + 84 w_ring = 0
    // with w_ring = em1 / 12, final stage (ring held) w_out = (1 + 228 / 62) Omega.
    let w_in = 20900.0 * PI / 30.0 / 3.63478260869565 / (5750.0 / 3982.0);
    let kinematic = |t: f64| {
        let w_ring = em1_reference.profile.value(t) / 12.0;
        (24.0 * w_in + 84.0 * w_ring) / 108.0 / (1.0 + 228.0 / 62.0)
    };
    let (t, hub) = (col(&r, "time"), col(&r, "hub.speed"));
    assert!(rel(kinematic(0.0), 27.0) < 1e-12 && rel(kinematic(13.0), 21.6) < 1e-12);
    for (&ti, &w) in t.iter().zip(hub) {
        // The rotor lags the kinematic speed by the rate of the elastic twist between the
        // prescribed references and the hub. The 37 kN m load puts ~250 N m on each
        // machine (its drive torque), a twist of 250 / 710.6 = 0.35 rad of the speed loop
        // at machine speed, 0.35 / 19 = 0.018 rad at the rotor (em1 / rotor = 518.8 / 27);
        // the undamped ringing this leaves moves at most at the lowest drive-train mode
        // (0.67 Hz, `modes`), so the speed error stays below 2 pi 0.67 x 0.018 = 0.08 rad/s.
        assert!(
            (w - kinematic(ti)).abs() < 0.08,
            "t = {ti}: {w} vs {}",
            kinematic(ti)
        );
    }
    // Ends at 80 % (hold, 10..16 s) and back at 100 % (20..26 s): the mean over the last
    // 4 s of each, where the ringing (period 1.5 s, amplitude below 0.08 rad/s) averages to
    // within 0.1 %.
    let mean = |from: f64, to: f64| {
        let w: Vec<f64> = t
            .iter()
            .zip(hub)
            .filter(|(&ti, _)| ti >= from && ti < to)
            .map(|(_, &w)| w)
            .collect();
        w.iter().sum::<f64>() / w.len() as f64
    };
    assert!(rel(mean(12.0, 16.0), 21.6) < 1e-3, "{}", mean(12.0, 16.0));
    assert!(rel(mean(22.0, 26.0), 27.0) < 1e-3, "{}", mean(22.0, 26.0));
    // The mast carries the rotor's drag: the mean torque in the holds is near 37 kN m.
    let torque = col(&r, "mast.torque");
    let mean_torque: f64 = torque[12000..16000].iter().sum::<f64>() / 4000.0;
    assert!(rel(mean_torque, 37000.0) < 0.1, "{mean_torque}");
    // The Willis relations hold on the simulated speeds.
    // Stage 1 with w_ring = em1 / 12: 24 w_in - 108 w_out + 7 w_em1 = 0 (1e-10 as above).
    let (wi, wo, we) = (
        col(&r, "cs_input.speed"),
        col(&r, "cs_output.speed"),
        col(&r, "em1.speed"),
    );
    for i in 0..wi.len() {
        let residual = 24.0 * wi[i] - 108.0 * wo[i] + 7.0 * we[i];
        assert!(
            residual.abs() < 1e-10 * 108.0 * wo[i],
            "sample {i}: {residual}"
        );
    }
}
