//! The `[controller]` in the time loop (issue 6 item 6): the simulated closed loop against
//! the design's poles, the steady state of the pure damper, the state map on the UH-60A
//! elastic model against the linear model's energy, bad input.

use std::path::Path;

mod common;
use common::decay::decay;

use rotordrive::assembly::linear::{linearize, LinearParams};
use rotordrive::control::drive_train::design;
use rotordrive::simulate::controller_gains::design_model;
use rotordrive::simulate::{self, load_scenario_text, SimulateError};

/// Three inertias: engine (speed prescribed) - input shaft (damped) - gearbox (machine)
/// - mast - rotor. Modes with the engine held: 2.886 Hz (rotor against the mast) and 55 Hz.
const MODEL: &str = r#"
name = "three inertias"
[reference]
node = "rotor"
speed = 27.0
[[node]]
name = "engine"
inertia = 2.0
[[node]]
name = "gearbox"
inertia = 1.0
[[node]]
name = "rotor"
inertia = 50.0
[[shaft]]
name = "input"
between = ["engine", "gearbox"]
stiffness = 2.0e4
damping = 60.0
[[shaft]]
name = "mast"
between = ["gearbox", "rotor"]
stiffness = 1.0e5
damping = 5.0
"#;

fn scenario(body: &str) -> Result<(rotordrive::model::Model, simulate::Scenario), SimulateError> {
    let mut read = |p: &Path| -> std::io::Result<String> {
        if p.ends_with("m.toml") {
            Ok(MODEL.to_string())
        } else {
            std::fs::read_to_string(p)
        }
    };
    load_scenario_text("s.toml", &format!("model = \"m.toml\"\n{body}"), &mut read)
}

const PULSE: &str = r#"
[simulation]
duration = 4.0
step = 1.0e-3
substeps = 4
rho_inf = 1.0
[[speed]]
node = "engine"
profile = "constant"
value = 27.0
[[torque]]
node = "rotor"
value = 2000.0
start = 0.5
duration = 0.01
[initial]
speed = 27.0
[output]
nodes = ["rotor"]
shafts = ["mast"]
"#;

const CONTROLLER: &str = r#"
[controller]
name = "damper"
inputs = ["gearbox"]
speeds = [0.9, 1.1]
input_weight = 1.0e-3
"#;

#[test]
fn free_decay_has_the_designed_closed_loop_pole() {
    let (model, sc) = scenario(&format!("{PULSE}{CONTROLLER}")).unwrap();
    let result = simulate::prepare(&model, &sc)
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    // The design, by the library on the model with the prescribed engine clamped.
    let dm = design_model(&model, &sc, 1.0);
    let lin = linearize(
        &dm,
        &LinearParams {
            inputs: vec!["gearbox".into()],
            ..LinearParams::default()
        },
    )
    .unwrap();
    let spec = sc.controller.as_ref().unwrap().design_spec(vec![]);
    let d = design(&lin, &spec).unwrap();
    let t = result.column("time").unwrap();
    let y = result.column("mast.torque").unwrap();
    // From 0.3 s after the pulse: the 55 Hz mode (zeta 0.09 from the input damper) has
    // decayed by e^-9 there.
    let (sigma, omega) = decay(t, y, 0.8, f64::INFINITY);
    let (s_ref, w_ref) = (-d.closed_target.re, d.closed_target.im);
    let zeta = sigma / sigma.hypot(omega);
    let zeta_ref = s_ref / s_ref.hypot(w_ref);
    let zeta_open = -d.open_target.re / d.open_target.re.hypot(d.open_target.im);
    // The controller holds its command for 1 ms: a delay of h/2 on average, a phase lag
    // of omega h / 2 = 9e-3 rad at 2.9 Hz; to first order it shifts the frequency (below)
    // and the damping only to second order; the trapezoidal rule's period error
    // (omega h)^2 / 12 = 2e-6 at 0.25 ms is far below. 1 % on the damping ratio.
    assert!(
        (zeta / zeta_ref - 1.0).abs() < 1e-2,
        "zeta {zeta} against the design's {zeta_ref}"
    );
    // The hold's delay tau = h / 2 adds the stiffness c tau omega^2 (c = 2 zeta_c J omega
    // the controller's damping): d(omega)/omega = zeta_c omega tau. Twice that bound.
    let shift = 2.0 * zeta_ref * w_ref * 0.5e-3;
    assert!(
        (omega / w_ref - 1.0).abs() < shift,
        "omega {omega} against {w_ref} (allowed {shift})"
    );
    // And the closed loop damps measurably more than the open loop.
    assert!(zeta_ref > 5.0 * zeta_open && zeta_open > 0.0);
    let (_, open) = scenario(&format!("{PULSE}{CONTROLLER}enabled = false\n")).unwrap();
    let open = simulate::prepare(&model, &open)
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let (sigma_o, omega_o) = decay(t, open.column("mast.torque").unwrap(), 0.8, f64::INFINITY);
    let zeta_o = sigma_o / sigma_o.hypot(omega_o);
    // Open loop: the same fit against the open-loop pole (no sampling: 1e-3 on zeta).
    assert!(
        (zeta_o / zeta_open - 1.0).abs() < 1e-3,
        "open-loop zeta {zeta_o} against {zeta_open}"
    );
}

#[test]
fn disabled_controller_is_the_open_loop_bit_for_bit() {
    let (model, plain) = scenario(PULSE).unwrap();
    let (_, off) = scenario(&format!("{PULSE}{CONTROLLER}enabled = false\n")).unwrap();
    let a = simulate::prepare(&model, &plain)
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let b = simulate::prepare(&model, &off)
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    for name in &a.names {
        assert_eq!(a.column(name), b.column(name), "column {name}");
    }
    assert!(b
        .column("damper.gearbox.torque")
        .unwrap()
        .iter()
        .all(|&x| x == 0.0));
}

/// Under a constant load the pure damper's torque goes to zero: the steady twist is the
/// static equilibrium x_ss the controller regulates about.
fn steady_machine_torque(body: &str) -> (f64, f64) {
    let (model, sc) = scenario(body).unwrap();
    let r = simulate::prepare(&model, &sc)
        .unwrap()
        .run(&mut |_| {})
        .unwrap();
    let u = r.column("damper.gearbox.torque").unwrap();
    let peak = u.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    (u[u.len() - 1], peak)
}

#[test]
fn machine_torque_vanishes_in_steady_state() {
    // Engine held: the constraint balances a 2 kN m load on the rotor.
    let held = r#"
[simulation]
duration = 20.0
step = 1.0e-3
[[speed]]
node = "engine"
profile = "constant"
value = 27.0
[[torque]]
node = "rotor"
value = -2000.0
[initial]
speed = 27.0
[controller]
name = "damper"
inputs = ["gearbox"]
speeds = [1.0]
input_weight = 1.0e-4
"#;
    let (last, peak) = steady_machine_torque(held);
    // 1e-8 of the load: the transient (closed-loop decay rate > 2/s) is e^-40 of its
    // start after 20 s; what is left is rounding of the twist (~2e-2 rad x 1e5 N m/rad).
    assert!(peak > 1.0, "the load step must move the machine ({peak})");
    assert!(last.abs() < 1e-8 * 2000.0, "steady machine torque {last}");
    // Free drive train, balanced drive and load: the same with the inertia-relief x_ss.
    let free = r#"
[simulation]
duration = 20.0
step = 1.0e-3
[[torque]]
node = "rotor"
value = -2000.0
[[torque]]
node = "engine"
value = 2000.0
[initial]
speed = 27.0
[controller]
name = "damper"
inputs = ["gearbox"]
speeds = [1.0]
input_weight = 1.0e-4
"#;
    let (last, peak) = steady_machine_torque(free);
    assert!(peak > 1.0, "the load step must move the machine ({peak})");
    assert!(last.abs() < 1e-8 * 2000.0, "steady machine torque {last}");
}

/// The UH-60A elastic model with both engines held and a disturbance: the mapped state's
/// kinetic and strain energy in the linear model (80-element blades) equal the
/// simulation's own energy of the perturbation (Ritz blades, strains), and its blade tip
/// deflection the simulation's.
#[test]
fn state_map_on_the_uh60a_elastic_model() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios");
    let text = r#"
model = "../uh60a_elastic.toml"
[simulation]
duration = 1.0
step = 1.0e-3
substeps = 4
[[speed]]
node = "engine_1"
profile = "constant"
value = "20900 rpm"
[[speed]]
node = "engine_2"
profile = "constant"
value = "20900 rpm"
[[torque]]
node = "hub"
value = -30000.0
[[torque]]
node = "hub"
value = 20000.0
start = 0.05
duration = 0.02
[initial]
speed = 27.0
[controller]
inputs = ["main_gearbox"]
speeds = [1.0]
input_weight = 1.0e-5
start = 10.0
"#;
    let label = dir.join("map.toml");
    let (model, sc) = load_scenario_text(&label.to_string_lossy(), text, &mut |p| {
        std::fs::read_to_string(p)
    })
    .unwrap();
    let mut prepared = simulate::prepare(&model, &sc).unwrap();
    let (integ, initial, controller) = prepared.parts();
    let controller = controller.unwrap();
    let mut st = initial.clone();
    for _ in 0..1200 {
        st = integ.advance(st, 2.5e-4).unwrap();
    }
    let x = controller.mapped_state(integ, &st, 0).unwrap();
    // The simulation's energy of the perturbation: the state with the rigid spin removed.
    let mut pert = st.clone();
    let omega = 27.0;
    for node in 0..model.nodes.len() {
        if let Some((q, c, _)) = integ.system.coefficient(node, st.t) {
            pert.v[q] = st.v[q] - model.speed_ratio[node] * omega / c;
        }
    }
    for b in &integ.system.blades {
        for &q in &b.q {
            pert.v[q] = st.v[q];
        }
    }
    // Kinetic energy of the perturbation speeds, strain energy of the rows and of the
    // Ritz blades at the linearization's 27 rad/s.
    let mats = integ.system.matrices(st.t, &integ.active, &[omega]);
    let ns = integ.system.n;
    let kinetic: f64 = (0..ns)
        .flat_map(|i| (0..ns).map(move |j| (i, j)))
        .map(|(i, j)| 0.5 * pert.v[i] * mats.mass.get(i, j) * pert.v[j])
        .sum();
    let springs: f64 = integ
        .system
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| 0.5 * r.stiffness * st.s[k] * st.s[k])
        .sum();
    let blades: f64 = integ
        .system
        .blades
        .iter()
        .map(|b| {
            let m = b.rows.len();
            (0..m)
                .flat_map(|i| (0..m).map(move |j| (i, j)))
                .map(|(i, j)| {
                    0.5 * st.s[b.rows[i]] * b.reduced.stiffness(i, j, omega) * st.s[b.rows[j]]
                })
                .sum::<f64>()
        })
        .sum();
    let dm = design_model(&model, &sc, 1.0);
    let lin = linearize(
        &dm,
        &LinearParams {
            inputs: vec!["main_gearbox".into()],
            blade_elements: rotordrive::assembly::constrained::BLADE_ELEMENTS,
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
    let mut x_blade = x[..n].to_vec();
    for (i, s) in lin.states[..n].iter().enumerate() {
        if !s.starts_with("main rotor.blade") {
            x_blade[i] = 0.0;
        }
    }
    let kinetic_lin = 0.5 * quad(&lin.mass, &x[n..]);
    let blades_lin = 0.5 * quad(&lin.stiffness, &x_blade);
    // K has no blade-to-drive-train stiffness coupling: the rest is the shafts' energy.
    let springs_lin = 0.5 * quad(&lin.stiffness, &x[..n]) - blades_lin;
    assert!(
        kinetic > 1.0 && springs > 1.0 && blades > 1.0,
        "the disturbance must move everything"
    );
    // Kinetic and shaft energy: the same quadratic forms of the same state, rounding only
    // (energies ~1e2 J from terms of |K| ~ 1e9 x strains ~1e-3): 1e-9 relative.
    assert!(
        (kinetic_lin / kinetic - 1.0).abs() < 1e-9,
        "kinetic {kinetic_lin} against {kinetic}"
    );
    assert!(
        (springs_lin / springs - 1.0).abs() < 1e-9,
        "shafts {springs_lin} against {springs}"
    );
    // Blade strain energy: the simulation's K_el + Omega^2 K_cf (the Ritz projection of
    // K(0) and K(1) - K(0)) against the FEM assembled at 27 rad/s: measured 2.4e-5
    // relative apart (the simulation's blade stiffness is not exactly the FEM's at speed;
    // kinetic energy, which uses the same map Phi, agrees to 1e-13), so 1e-4.
    assert!(
        (blades_lin / blades - 1.0).abs() < 1e-4,
        "blades {blades_lin} against {blades}"
    );
    // Blade coordinates: the FE tip deflection of x equals the simulation's Ritz tip.
    let tip_sim: f64 = integ.system.blades[0]
        .reduced
        .tip
        .iter()
        .zip(&integ.system.blades[0].rows)
        .map(|(p, &row)| p * st.s[row])
        .sum();
    // The FE index of the tip deflection: where every basis vector takes its tip value.
    let reduced = &integ.system.blades[0].reduced;
    let tip_fe = (0..reduced.shapes[0].len())
        .find(|&i| {
            reduced
                .shapes
                .iter()
                .zip(&reduced.tip)
                .all(|(p, t)| p[i] == *t)
        })
        .unwrap();
    let name = format!("main rotor.blade{}", tip_fe + 1);
    let tip_lin = x[lin.states.iter().position(|s| *s == name).unwrap()];
    assert!(
        (tip_lin - tip_sim).abs() < 1e-10 * tip_sim.abs().max(1e-6),
        "tip {tip_lin} against {tip_sim}"
    );
}

fn error_of(body: &str) -> String {
    match scenario(body) {
        Err(e) => e.to_string(),
        Ok((model, sc)) => match simulate::prepare(&model, &sc) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("accepted: {body}"),
        },
    }
}

#[test]
fn bad_controllers_are_refused_with_their_line() {
    let base = PULSE;
    let cases: &[(&str, &str)] = &[
        ("inputs = [\"gearbx\"]", "unknown node `gearbx`"),
        (
            "inputs = [\"gearbox\"]\ninput_weight = -1.0",
            "positive definite",
        ),
        ("inputs = [\"gearbox\"]\nspeeds = [1.0, 0.9]", "ascending"),
        (
            "inputs = [\"gearbox\"]\nspeeds = [0.5, 0.9]",
            "the schedule covers",
        ),
        (
            "inputs = [\"gearbox\"]\ntime_constant = -1.0",
            "time_constant",
        ),
        ("inputs = [\"engine\"]", "prescribed"),
        ("inputs = [\"gearbox\"]\nefficiency = 1.2", "above 1"),
        (
            "inputs = [\"gearbox\"]\nsampel = 1e-3",
            "unknown key `sampel`",
        ),
        (
            "inputs = [\"gearbox\"]\nnotch_orders = [-4]",
            "positive rotor orders",
        ),
        (
            "inputs = [\"gearbox\"]\nnotch_orders = [200]",
            "half the controller's sampling rate",
        ),
    ];
    for (lines, expected) in cases {
        let msg = error_of(&format!("{base}[controller]\n{lines}\n"));
        assert!(msg.contains(expected), "{lines}: {msg}");
        assert!(
            msg.contains("s.toml:") || msg.contains("[controller] at s.toml"),
            "no file:line in {msg}"
        );
    }
    // A fixed node.
    let fixed_model = MODEL.replace(
        "name = \"gearbox\"\ninertia = 1.0",
        "name = \"gearbox\"\ninertia = 1.0\nfixed = true",
    );
    let mut read = |_: &Path| -> std::io::Result<String> { Ok(fixed_model.clone()) };
    let e = load_scenario_text(
        "s.toml",
        "model = \"m.toml\"\n[simulation]\nduration = 1.0\nstep = 1e-3\n[controller]\ninputs = [\"gearbox\"]\n",
        &mut read,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("is fixed") && e.contains("s.toml:6"), "{e}");
}

#[test]
fn cli_refuses_a_bad_controller_with_exit_code_2() {
    let dir = std::env::temp_dir().join(format!("rotordrive_closed_loop_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.toml"), MODEL).unwrap();
    std::fs::write(
        dir.join("s.toml"),
        format!("model = \"m.toml\"\n{PULSE}[controller]\ninputs = [\"gearbox\"]\nspeeds = [1.1, 1.0]\n"),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_rotordrive"))
        .args(["simulate", "--quiet"])
        .arg(dir.join("s.toml"))
        .arg("-o")
        .arg(dir.join("out.csv"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("ascending"));
    assert!(!dir.join("out.csv").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// The shipped study: at every scheduled speed the closed loop damps the targeted mode
/// (drive train / collective lag, engines held) measurably more than the open loop.
#[test]
fn study_schedule_damps_the_target_mode_at_every_speed() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models/scenarios/uh60a_closed_loop_speed_change.toml");
    let (model, sc) = simulate::load_scenario(&path).unwrap();
    let c = sc.controller.clone().unwrap();
    for &sigma in &c.speeds {
        let lin = linearize(
            &design_model(&model, &sc, sigma),
            &LinearParams {
                speed: sigma,
                inputs: vec!["main_gearbox".into()],
                blade_elements: rotordrive::assembly::constrained::BLADE_ELEMENTS,
                ..LinearParams::default()
            },
        )
        .unwrap();
        let spec = c.design_spec(vec![]);
        let d = design(&lin, &spec).unwrap();
        let zeta = |p: rotordrive::control::Eigenvalue| -p.re / p.re.hypot(p.im);
        // The model has no drive-train dampers: open loop 0 (to rounding); closed > 0.1.
        assert!(
            zeta(d.open_target).abs() < 1e-6,
            "{sigma}: {:?}",
            d.open_target
        );
        assert!(
            zeta(d.closed_target) > 0.1,
            "{sigma}: {:?}",
            d.closed_target
        );
    }
}

/// Amplitude of the n/rev content of `y` over `t >= from`: least squares on
/// c + a cos(n phi) + b sin(n phi), with phi the rotor angle (so a rotor speed that
/// breathes with the load does not smear the line).
fn order_amplitude(t: &[f64], phi: &[f64], y: &[f64], n: f64, from: f64) -> f64 {
    let mut ata = [[0.0; 3]; 3];
    let mut atb = [0.0; 3];
    for i in (0..t.len()).filter(|&i| t[i] >= from) {
        let row = [1.0, (n * phi[i]).cos(), (n * phi[i]).sin()];
        for r in 0..3 {
            atb[r] += row[r] * y[i];
            for c in 0..3 {
                ata[r][c] += row[r] * row[c];
            }
        }
    }
    // Gauss elimination of the 3 x 3 normal equations (well conditioned: many periods).
    for p in 0..3 {
        for r in p + 1..3 {
            let (pivot, f) = (ata[p], ata[r][p] / ata[p][p]);
            for (x, a) in ata[r].iter_mut().zip(pivot).skip(p) {
                *x -= f * a;
            }
            atb[r] -= f * atb[p];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|c| ata[r][c] * x[c]).sum();
        x[r] = (atb[r] - s) / ata[r][r];
    }
    x[1].hypot(x[2])
}

/// The command notch: with a 4/rev torque on the rotor, the static LQR gain answers the
/// forced 4/rev state and changes the 4/rev shaft torque; a notch at 4/rev on the command
/// gives back the open loop's 4/rev response, and the targeted mode keeps its damping.
#[test]
fn a_command_notch_leaves_the_rotor_order_to_the_open_loop() {
    // PULSE with the pulse replaced by a steady 4/rev torque, over 6 s.
    let harmonic = PULSE.replace("duration = 4.0", "duration = 6.0").replace(
        "value = 2000.0\nstart = 0.5\nduration = 0.01\n",
        "amplitude = 500.0\norder = 4\nof = \"rotor\"\n",
    );
    assert!(harmonic.contains("order = 4") && harmonic.contains("duration = 6.0"));
    let run = |body: &str| {
        let (model, sc) = scenario(body).unwrap();
        simulate::prepare(&model, &sc)
            .unwrap()
            .run(&mut |_| {})
            .unwrap()
    };
    let line = |body: &str| {
        let r = run(body);
        let (t, phi) = (r.column("time").unwrap(), r.column("rotor.angle").unwrap());
        let amp = |name: &str| order_amplitude(t, phi, r.column(name).unwrap(), 4.0, 3.0);
        (
            amp("mast.torque"),
            r.column("damper.gearbox.torque")
                .map(|_| amp("damper.gearbox.torque")),
        )
    };
    let (open, _) = line(&format!("{harmonic}{CONTROLLER}enabled = false\n"));
    let (plain, u_plain) = line(&format!("{harmonic}{CONTROLLER}"));
    let (notched, u_notched) = line(&format!(
        "{harmonic}{CONTROLLER}notch_orders = [4]\nnotch_quality = 5.0\n"
    ));
    // Precondition: without the notch the closed loop changes the 4/rev line (measured
    // 4.1x the open loop's 8.47 N m, the machine answering with 28.5 N m at 4/rev).
    assert!(
        plain > 2.0 * open,
        "open {open}, closed without notch {plain}"
    );
    // With the notch the machine's 4/rev is gone (measured 7.8e-4 of the un-notched; the
    // notch follows the measured rotor speed, which breathes by 0.3 % at 4/rev under this
    // load, so its zero sits slightly off the line: 1e-2 allows for that) and the shaft's
    // 4/rev is the open loop's (measured 0.25 % apart; 1 %).
    let (u_plain, u_notched) = (u_plain.unwrap(), u_notched.unwrap());
    assert!(
        u_notched < 1e-2 * u_plain,
        "machine 4/rev {u_notched} vs {u_plain}"
    );
    assert!(
        (notched / open - 1.0).abs() < 1e-2,
        "notched {notched} vs open {open}"
    );
    // The targeted mode (2.9 Hz) keeps its damping: the notch's phase there is
    // atan(f (f0 / Q) / (f0^2 - f^2)) = 2 deg at f0 = 17.2 Hz, Q = 5, which changes the
    // damping ratio by 1 - cos(2 deg) = 6e-4 to first order; the fitted zeta of the pulse
    // decay with and without the notch agree to 1 %, as the plain fit agrees with the design.
    let decay_zeta = |body: &str| {
        let r = run(body);
        let (s, w) = decay(
            r.column("time").unwrap(),
            r.column("mast.torque").unwrap(),
            0.8,
            f64::INFINITY,
        );
        s / s.hypot(w)
    };
    let z_plain = decay_zeta(&format!("{PULSE}{CONTROLLER}"));
    let z_notched = decay_zeta(&format!(
        "{PULSE}{CONTROLLER}notch_orders = [4]\nnotch_quality = 5.0\n"
    ));
    assert!(
        (z_notched / z_plain - 1.0).abs() < 1e-2,
        "zeta {z_notched} vs {z_plain}"
    );
}

/// The pulse scenario with the gearbox speed in the output and a battery on the DC link.
fn with_battery(battery: &str) -> String {
    let pulse = PULSE.replace("nodes = [\"rotor\"]", "nodes = [\"rotor\", \"gearbox\"]");
    format!("{pulse}{CONTROLLER}battery = {battery}\n")
}

fn run(body: &str) -> simulate::SimResult {
    let (model, sc) = scenario(body).unwrap();
    simulate::prepare(&model, &sc)
        .unwrap()
        .run(&mut |_| {})
        .unwrap()
}

/// Largest |w(t_k+1) / w(t_k) - 1| of the machine node over one output step: a command
/// limited at the sample's speed draws at most this much more power at the next sample.
fn speed_drift(r: &simulate::SimResult) -> f64 {
    let w = r.column("gearbox.speed").unwrap();
    w.windows(2)
        .map(|p| (p[1] / p[0] - 1.0).abs())
        .fold(0.0, f64::max)
}

#[test]
fn an_unlimited_battery_integrates_the_machines_electric_power() {
    // 1 kWh = 3.6e6 J (definition); half charged.
    let capacity = 3.6e6;
    let r = run(&with_battery(
        r#"{ capacity = "1 kWh", state_of_charge = 0.5 }"#,
    ));
    let plain = run(&format!(
        "{}{CONTROLLER}",
        PULSE.replace("nodes = [\"rotor\"]", "nodes = [\"rotor\", \"gearbox\"]")
    ));
    // The battery never limits here: every other column is the ideal link's, bit for bit.
    for (name, col) in plain.names.iter().zip(&plain.columns) {
        assert_eq!(r.column(name).unwrap(), col.as_slice(), "{name}");
    }
    // Energy drawn up to each sample from the output columns (right rectangles over the
    // 1 ms samples, the torque being held from the previous sample) against the state of
    // charge, which the code integrates over the 0.25 ms substeps at each substep's
    // starting speed. The two differ by at most the machine's relative speed change over
    // one output step per unit of energy moved (`speed_drift`); twice that is the bound.
    let t = r.column("time").unwrap();
    let p = r.column("damper.gearbox.electric_power").unwrap();
    let soc = r.column("damper.battery_soc").unwrap();
    let h = t[1] - t[0];
    let throughput: f64 = p[1..].iter().map(|x| x.abs() * h).sum();
    let tolerance = 2.0 * speed_drift(&r) * throughput;
    let (mut drawn, mut largest) = (0.0f64, 0.0f64);
    for k in 1..p.len() {
        drawn += p[k] * h;
        largest = largest.max(drawn.abs());
        let by_charge = (soc[0] - soc[k]) * capacity;
        assert!(
            (by_charge - drawn).abs() <= tolerance,
            "t = {}: charge {by_charge} J against the drawn {drawn} J (bound {tolerance} J)",
            t[k]
        );
    }
    // The check must see energy move both ways, well above its bound.
    assert!(
        largest > 20.0 * tolerance,
        "{largest} J against {tolerance} J"
    );
    assert!(soc.iter().all(|&s| (0.0..=1.0).contains(&s)));
}

#[test]
fn a_battery_power_limit_caps_the_net_electric_power() {
    let free = run(&with_battery(r#"{ capacity = "1 kWh" }"#));
    let peak = free
        .column("damper.gearbox.electric_power")
        .unwrap()
        .iter()
        .fold(0.0f64, |m, x| m.max(x.abs()));
    let limit = 0.3 * peak;
    let r = run(&with_battery(&format!(
        "{{ capacity = \"1 kWh\", max_power = \"{limit} W\" }}"
    )));
    let p = r.column("damper.gearbox.electric_power").unwrap();
    let allowed = limit * (1.0 + speed_drift(&r)) * (1.0 + 1e-12);
    for (k, x) in p.iter().enumerate() {
        assert!(x.abs() <= allowed, "sample {k}: {x} W above {allowed} W");
    }
    assert!(
        p.iter().any(|x| x.abs() > 0.99 * limit),
        "the limit must act"
    );
    assert!(
        r.warnings.iter().any(|w| w.contains("battery limited")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn an_empty_battery_lets_the_machine_only_generate() {
    let r = run(&with_battery(
        r#"{ capacity = "10 kJ", state_of_charge = 0.0 }"#,
    ));
    let t = r.column("time").unwrap();
    let p = r.column("damper.gearbox.electric_power").unwrap();
    let h = t[1] - t[0];
    // Empty at the start: the machines can only take out what they have put in, so the
    // energy drawn up to any time (right rectangles of the output columns, as in the
    // test above) stays at or below zero, within that test's 1 % quadrature bound.
    let throughput: f64 = p[1..].iter().map(|x| x.abs() * h).sum();
    let mut drawn = 0.0;
    let mut most = f64::MIN;
    for x in &p[1..] {
        drawn += x * h;
        most = most.max(drawn);
    }
    assert!(
        most <= 1e-2 * throughput,
        "drew {most} J more than it stored (throughput {throughput} J)"
    );
    assert!(
        p.iter().any(|&x| x < 0.0),
        "the machine must still damp by generating"
    );
    let soc = r.column("damper.battery_soc").unwrap();
    assert!(soc.iter().all(|&s| (0.0..=1.0).contains(&s)));
    assert!(soc[soc.len() - 1] > 0.0);
}

#[test]
fn bad_batteries_are_refused_with_their_line() {
    for (battery, needle) in [
        ("{ max_power = \"10 kW\" }", "capacity"),
        ("{ capacity = \"5 kW\" }", "energy"),
        ("{ capacity = \"5 kWh\", state_of_charge = 1.5 }", "above 1"),
        ("{ capacity = \"5 kWh\", volts = 600 }", "volts"),
        ("5.0", "must be a table"),
    ] {
        let msg = error_of(&format!("{PULSE}{CONTROLLER}battery = {battery}\n"));
        assert!(msg.contains(needle), "{battery}: {msg}");
        assert!(msg.contains("s.toml:"), "{battery}: no line in {msg}");
    }
}
