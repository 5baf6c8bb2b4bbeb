//! `[[aero_torque]]`: the trimmed rotor's aerodynamic torque Q(Omega, psi) as a load in
//! `rotordrive simulate`, against the isolated-rotor closed form
//! Q_shaft = Q(Omega, psi) + J dOmega/dt (seed 002 Figs. 8-9, seed 003 Fig. 16) and the
//! trim's own torque.

use std::path::{Path, PathBuf};

use rotordrive::aero::{
    shaft_torque_history, trim, CosineSpeedChange, ReferenceState, Settings, TorqueLoad,
};
use rotordrive::input::aero::load_aero_file;
use rotordrive::simulate::alpha::AlphaParams;
use rotordrive::simulate::{load_scenario_text, prepare, SimResult};

/// A rotor alone: one node of polar inertia J (assumption for the test), driven at a
/// prescribed speed.
const ROTOR: &str = r#"
[reference]
node = "rotor"
speed = 27.0
[[node]]
name = "rotor"
inertia = 9000.0
"#;
const J: f64 = 9000.0;
const MU: f64 = 0.1;
const LOADING: f64 = 0.07;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("models")
}

fn run(scenario: &str) -> Result<SimResult, String> {
    let label = models().join("scenario_under_test.toml");
    let (model, sc) = load_scenario_text(&label.to_string_lossy(), scenario, &mut |p: &Path| {
        if p.ends_with("rotor_alone.toml") {
            Ok(ROTOR.to_string())
        } else {
            std::fs::read_to_string(p)
        }
    })
    .map_err(|e| e.to_string())?;
    prepare(&model, &sc)
        .map_err(|e| e.to_string())?
        .run(&mut |_| {})
        .map_err(|e| e.to_string())
}

fn col<'a>(r: &'a SimResult, name: &str) -> &'a [f64] {
    r.column(name)
        .unwrap_or_else(|| panic!("no column {name}: {:?}", r.names))
}

fn uh60a_state() -> (rotordrive::aero::RotorAero, ReferenceState) {
    let aero = load_aero_file(models().join("uh60a_rotor.toml")).unwrap();
    let state = ReferenceState {
        omega_ref: aero.reference_speed,
        mu_ref: MU,
        blade_loading_ref: LOADING,
        density: 1.225,
        speed_of_sound: 340.294,
    };
    (aero.rotors[0].aero.clone(), state)
}

const SLOWDOWN: &str = r#"
    model = "rotor_alone.toml"
    [simulation]
    duration = 4.0
    step = 1.0e-3
    [[speed]]
    node = "rotor"
    profile = "half-cosine"
    from = 27.0
    to = 21.6
    start = 1.0
    duration = 2.0
    [[aero_torque]]
    rotor = "main rotor"
    aero = "uh60a_rotor.toml"
    node = "rotor"
    mu = 0.1
    blade_loading = 0.07
    speed_range = [0.75, 1.05]
    speed_step = 0.01
    [initial]
    speed = 27.0
    [output]
    nodes = ["rotor"]
    drive_torques = ["rotor"]
"#;

#[test]
fn isolated_rotor_drive_torque_is_aero_torque_plus_inertia_torque() {
    let r = run(SLOWDOWN).unwrap();
    let (rotor, state) = uh60a_state();
    let speeds: Vec<f64> = (0..=30).map(|k| 0.75 + 0.01 * k as f64).collect();
    let load = TorqueLoad::new(&rotor, &state, &speeds, &Settings::default()).unwrap();
    let change = CosineSpeedChange {
        from: 27.0,
        to: 21.6,
        start: 1.0,
        duration: 2.0,
    };
    let t = col(&r, "time");
    let drive = col(&r, "rotor.drive_torque");
    let speed = col(&r, "rotor.speed");
    let exact = shaft_torque_history(&load, J, &change, 1.0e-3, 4.0);
    assert_eq!(t.len(), exact.len());
    // The drive torque is the constraint force of the step ending at t, taken at the
    // method's intermediate time t - h + alpha_f h (docs/conventions.md).
    let h = 1.0e-3 / r.substeps as f64;
    let lag = (1.0 - AlphaParams::new(0.9).alpha_f) * h;
    let shaft = |tau: f64| {
        load.torque(change.speed(tau), change.azimuth(tau)) + J * change.acceleration(tau)
    };
    let scale = exact.iter().map(|e| e.2.abs()).fold(0.0, f64::max);
    let (mut worst, mut worst_smooth): (f64, f64) = (0.0, 0.0);
    for (i, e) in exact.iter().enumerate() {
        assert!((t[i] - e.0).abs() < 1e-12);
        // The prescribed speed is reproduced exactly (to the rounding of the profile).
        assert!((speed[i] - e.1).abs() < 1e-9 * e.1, "t = {}", t[i]);
        if i > 0 {
            let d = (drive[i] - shaft(t[i] - lag)).abs();
            worst = worst.max(d);
            // More than 60 steps after a jump of the jerk (t = 1 s and 3 s).
            let since = |t0: f64| t[i] - t0;
            if !(0.0..0.06).contains(&since(1.0)) && !(0.0..0.06).contains(&since(3.0)) {
                worst_smooth = worst_smooth.max(d);
            }
        }
    }
    // The drive torque of a rigid node at a prescribed speed is the applied torque plus
    // J dOmega/dt. The method's acceleration of a prescribed motion carries a transient
    // after each jump of the jerk (both ends of the half-cosine, jump 6.7 rad/s^3) that
    // alternates and decays by rho_inf = 0.9 per step: measured 0.079 N m (J x 8.8e-6
    // rad/s^2, 3e-6 of the torque) on the first step; allow 0.2 N m. Sixty steps later it
    // has decayed by 0.9^60 = 2e-3, and what is left is the acceleration's O(h^2) error
    // on the smooth motion, (alpha_m - alpha_f) h J d3Omega/dt3 <= 0.003 N m, and the
    // rounding of a 30 kN m solve (1e-11): allow 0.01 N m. The half-step time shift of
    // the 4/rev term alone would be 30 N m, a wrong sign or speed kilo-newton-metres.
    assert!(worst < 0.2, "largest difference {worst} N m of {scale}");
    assert!(
        worst_smooth < 0.01,
        "largest difference away from the jerk jumps {worst_smooth} N m"
    );
}

#[test]
fn steady_mean_drive_torque_equals_the_trimmed_rotor_torque() {
    let r = run(SLOWDOWN).unwrap();
    let (rotor, state) = uh60a_state();
    // The trim's own torque (azimuth-integrated loads, not the Fourier table).
    let trimmed = trim(
        &rotor,
        &state.condition(1.0),
        state.thrust(&rotor),
        &Settings::default(),
        None,
    )
    .unwrap()
    .torque;
    let drive = col(&r, "rotor.drive_torque");
    // One revolution at 27 rad/s before the change starts: 2 pi / 27 s = 232.7 steps;
    // the 4/rev and 8/rev terms average out over 0.2327 s to within a part in 233 of one
    // step's share of their amplitude; take 233 whole steps from 0.5 s.
    let n = 233;
    let mean = drive[500..500 + n].iter().sum::<f64>() / n as f64;
    // Rectangle rule over one period of a trigonometric polynomial of degree 8 with
    // 233 points is exact up to the 0.27-step mismatch of the window: at most
    // 0.27/233 of the 4/rev amplitude (< 1 kN m here) = 1.2 N m; 0.1 % of Q covers it.
    assert!(
        (mean - trimmed).abs() < 1e-3 * trimmed,
        "mean drive torque {mean} N m vs trimmed torque {trimmed} N m"
    );
}

#[test]
fn torque_rises_as_the_rotor_slows_at_constant_thrust() {
    // Seed 002 Figs. 8-9: at constant thrust the induced power barely changes with
    // speed, so Q = P / Omega rises as the rotor slows (here 100 % -> 80 %).
    let (rotor, state) = uh60a_state();
    let load = TorqueLoad::new(&rotor, &state, &[0.8, 1.0], &Settings::default()).unwrap();
    let q100 = load.mean_torque(27.0);
    let q80 = load.mean_torque(21.6);
    let p100 = q100 * 27.0;
    let p80 = q80 * 21.6;
    assert!(q80 > q100, "torque {q80} at 80 % vs {q100} at 100 %");
    // ... while the power falls (the optimum speed lies below 100 % at this loading).
    assert!(p80 < p100, "power {p80} at 80 % vs {p100} at 100 %");
}

#[test]
fn bad_aero_torque_entries_are_refused_with_the_fix() {
    let cases = [
        (
            SLOWDOWN.replace("rotor = \"main rotor\"", "rotor = \"main rotr\""),
            "did you mean `main rotor`",
        ),
        (
            SLOWDOWN.replace("speed_range = [0.75, 1.05]", "speed_range = [1.05, 0.75]"),
            "two increasing positive speed ratios",
        ),
        (
            SLOWDOWN.replace("blade_loading = 0.07", "blade_loading = 0.3"),
            "cannot be trimmed",
        ),
        (
            // 1e11 speeds in steps of 0.01 (it exhausted the memory).
            SLOWDOWN.replace("speed_range = [0.75, 1.05]", "speed_range = [0.75, 1e9]"),
            "more than the 1000 the torque table takes",
        ),
        (
            SLOWDOWN.replace("aero = \"uh60a_rotor.toml\"", "aero = \"nowhere.toml\""),
            "cannot read",
        ),
        (
            SLOWDOWN.replace("    node = \"rotor\"\n    mu", "    mu"),
            "add node =",
        ),
    ];
    for (text, want) in cases {
        let err = run(&text).expect_err(want);
        assert!(err.contains(want), "want `{want}` in:\n{err}");
        assert!(err.contains("aero_torque"), "element not named:\n{err}");
    }
}

#[test]
fn shipped_slowdown_scenario_holds_the_trimmed_torque_before_and_after() {
    let path = models().join("scenarios").join("uh60a_aero_slowdown.toml");
    let (model, sc) = rotordrive::simulate::load_scenario(&path).unwrap();
    let r = prepare(&model, &sc).unwrap().run(&mut |_| {}).unwrap();
    let (rotor, state) = uh60a_state();
    let load = TorqueLoad::new(&rotor, &state, &[0.8, 1.0], &Settings::default()).unwrap();
    let t = col(&r, "time");
    let drive = col(&r, "hub.drive_torque");
    let mean = |t0: f64, t1: f64| {
        let sel: Vec<f64> = t
            .iter()
            .zip(drive)
            .filter(|(t, _)| **t > t0 && **t <= t1)
            .map(|(_, q)| *q)
            .collect();
        sel.iter().sum::<f64>() / sel.len() as f64
    };
    // Steady spin at a prescribed speed: the hub delivers the blades' aerodynamic torque;
    // what is left of the lag motion excited by the 5 s ramp (damper time constant about
    // 1.5 s) is below 0.5 % of it by 8-10 s and by 18-20 s (measured 0.11 % and 0.25 %).
    for (t0, t1, omega) in [(8.0, 10.0, 27.0), (18.0, 20.0, 21.6)] {
        let q = load.mean_torque(omega);
        let m = mean(t0, t1);
        assert!((m - q).abs() < 5e-3 * q, "{t0}-{t1} s: {m} vs Q_0 = {q}");
    }
}

/// models/uh60a_elastic.toml with the `[rotor.aero]` block of models/uh60a_rotor.toml
/// written into its structural `[[rotor]]`, relative paths made absolute, in a temp file.
fn combined_model() -> PathBuf {
    let dir = models();
    let structural = std::fs::read_to_string(dir.join("uh60a_elastic.toml")).unwrap();
    let aero = std::fs::read_to_string(dir.join("uh60a_rotor.toml")).unwrap();
    let block = &aero[aero.find("[rotor.aero]").unwrap()..];
    let at = structural.find("[[include]]").unwrap();
    let text = format!("{}{block}\n{}", &structural[..at], &structural[at..])
        .replace("\"uh60a/", &format!("\"{}/uh60a/", dir.display()))
        .replace("\"airfoils/", &format!("\"{}/airfoils/", dir.display()));
    let out = std::env::temp_dir().join(format!("rotordrive-combined-{}.toml", std::process::id()));
    std::fs::write(&out, text).unwrap();
    out
}

#[test]
fn one_model_file_carries_the_structural_and_the_aerodynamic_rotor() {
    let path = combined_model();
    // The structural reader takes the same rotor as from the file without aerodynamics...
    let both = rotordrive::input::load_file(&path).unwrap();
    let alone = rotordrive::input::load_file(models().join("uh60a_elastic.toml")).unwrap();
    let mut same = both.rotors.clone();
    for (r, a) in same.iter_mut().zip(&alone.rotors) {
        r.origin = a.origin.clone(); // only where it was written differs
    }
    assert!(same == alone.rotors, "the structural rotors differ");
    // ... and the aerodynamic reader the same rotor as from the aerodynamics-only file.
    let aero = load_aero_file(&path).unwrap();
    let (reference, _) = uh60a_state();
    assert_eq!(aero.rotors.len(), 1);
    assert_eq!(aero.rotors[0].name, "main rotor");
    assert!(
        aero.rotors[0].aero == reference,
        "the aerodynamic rotors differ"
    );
    // A scenario on that model finds the aerodynamics without `aero =`, and puts the
    // torque on the elastic blades: the hub's steady drive torque is Q_0 (as in the
    // shipped scenario, 0.5 %).
    let scenario = format!(
        r#"
        model = "{}"
        [simulation]
        duration = 10.0
        step = 1.0e-3
        substeps = 4
        [[speed]]
        node = "hub"
        profile = "constant"
        value = 27.0
        [[aero_torque]]
        rotor = "main rotor"
        mu = 0.1
        blade_loading = 0.07
        speed_range = [0.95, 1.05]
        ramp = 5.0
        [initial]
        speed = 27.0
        [output]
        drive_torques = ["hub"]
        "#,
        path.display()
    );
    let (model, sc) = load_scenario_text("scenario.toml", &scenario, &mut |p: &Path| {
        std::fs::read_to_string(p)
    })
    .unwrap();
    let r = prepare(&model, &sc).unwrap().run(&mut |_| {}).unwrap();
    let (rotor, state) = uh60a_state();
    let q = TorqueLoad::new(&rotor, &state, &[1.0], &Settings::default())
        .unwrap()
        .mean_torque(27.0);
    let t = col(&r, "time");
    let drive = col(&r, "hub.drive_torque");
    let late: Vec<f64> = t
        .iter()
        .zip(drive)
        .filter(|(t, _)| **t > 8.0)
        .map(|(_, d)| *d)
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    assert!((mean - q).abs() < 5e-3 * q, "{mean} vs {q}");
}

#[test]
fn shipped_isolated_rotor_spectrum_shows_4_and_8_per_rev_moving_left() {
    use rotordrive::signal::{amplitude_spectrum, find_peaks, PeakOptions, Window};
    let path = models()
        .join("scenarios")
        .join("uh60a_isolated_rotor_slowdown.toml");
    let (model, sc) = rotordrive::simulate::load_scenario(&path).unwrap();
    let r = prepare(&model, &sc).unwrap().run(&mut |_| {}).unwrap();
    let (rotor, state) = uh60a_state();
    let load = TorqueLoad::new(&rotor, &state, &[0.8, 1.0], &Settings::default()).unwrap();
    let (t, drive) = (col(&r, "time"), col(&r, "rotor.drive_torque"));
    // Steady windows at 100 % (before the change at 10 s) and 80 % (after it ends at 12 s):
    // the drive torque there is Q(Omega, psi) alone (no acceleration), so its spectrum must
    // show the trim table's blade-passage harmonics at k N_b Omega / 2 pi.
    for (t0, t1, omega) in [(6.0, 10.0, 27.0), (14.0, 20.0, 21.6)] {
        let x: Vec<f64> = t
            .iter()
            .zip(drive)
            .filter(|(t, _)| **t >= t0 && **t < t1)
            .map(|(_, q)| *q)
            .collect();
        // The mean (27 kN m) is removed: its Hann leakage would bias the 0.5 N m 8/rev.
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let x: Vec<f64> = x.iter().map(|q| q - mean).collect();
        let spectrum = amplitude_spectrum(&x, 1e-3, Window::Hann).unwrap();
        let options = PeakOptions {
            threshold: 1e-4,
            ..PeakOptions::default()
        };
        let peaks = find_peaks(&spectrum, &options).unwrap();
        for k in 1..=2 {
            let f = (4 * k) as f64 * omega / (2.0 * std::f64::consts::PI);
            let want = load.harmonic_amplitude(omega, k);
            let got = peaks
                .iter()
                .min_by(|a, b| (a.frequency - f).abs().total_cmp(&(b.frequency - f).abs()))
                .unwrap();
            // The matched Hann estimator is exact for an isolated tone; what is left is the
            // leakage of the other harmonic and of the images (Hann sidelobes fall as 1/d^3,
            // d >= 69 bins here): measured 6e-8 Hz and 5e-6 relative. Bounds 1e-5 Hz and
            // 1e-4, far below the resolution (0.25 Hz) and the change they show (4/rev
            // falls by 3.4 Hz, its amplitude by 43 %, 8/rev rises 3.5-fold).
            assert!(
                (got.frequency - f).abs() < 1e-5,
                "{k}x4/rev at {omega}: {} Hz vs {f}",
                got.frequency
            );
            assert!(
                (got.amplitude - want).abs() < 1e-4 * want,
                "{k}x4/rev at {omega}: {} N m vs table {want}",
                got.amplitude
            );
        }
    }
}
