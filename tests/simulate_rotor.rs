//! Elastic blades in the time domain (src/simulate/blades.rs) against independent
//! numbers: the coupled modes of `analysis::modes` (TMM of the full 80-element blade),
//! the held-hub lag frequencies of the transfer-matrix blade at two speeds, the
//! rigid-blade damping closed form, and energy conservation of the undamped system.

mod common;

use std::f64::consts::PI;
use std::path::Path;

use common::decay::decay;
use common::spectrum::peaks;

use rotordrive::analysis::{self, BladeMotion, Method, ModalParams, RotorSymmetry, Selection};
use rotordrive::elements::rotating_beam::{blade_frequencies, Bending};
use rotordrive::model::Model;
use rotordrive::simulate::{load_scenario_text, prepare, read::diagnostics, SimResult};

const MODELS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models");

/// Read a scenario written next to the shipped models; `edit` rewrites the model text
/// (e.g. to remove the lag damper) before it is parsed.
fn scenario(
    text: &str,
    edit: &dyn Fn(String) -> String,
) -> (Model, rotordrive::simulate::Scenario) {
    let label = format!("{MODELS}/scenarios/test.toml");
    load_scenario_text(&label, text, &mut |p: &Path| {
        let t = std::fs::read_to_string(p)?;
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        Ok(
            if name.starts_with("uh60a_elastic") || name.starts_with("bo105_elastic") {
                edit(t)
            } else {
                t
            },
        )
    })
    .unwrap()
}

fn run(model: &Model, s: &rotordrive::simulate::Scenario) -> SimResult {
    prepare(model, s).unwrap().run(&mut |_| {}).unwrap()
}

fn undamped(t: String) -> String {
    t.replace("damper = 672.0", "damper = 0.0")
}

/// The non-rigid, non-cyclic modes of `analysis::modes` (TMM) below `below_hz`.
fn collective_modes(model: &Model, below_hz: f64) -> Vec<analysis::Mode> {
    let params = ModalParams {
        selection: Selection::MaxFrequency(below_hz),
        ..ModalParams::default()
    };
    let r = analysis::modes(model, Method::Tmm, &params).unwrap();
    r.modes
        .into_iter()
        .filter(|m| !m.rigid && m.kind.symmetry != Some(RotorSymmetry::Cyclic))
        .collect()
}

/// Coupled rotor-drivetrain frequencies (Hz) of `analysis::modes`: every non-rigid mode
/// that is not a cyclic, flap or torsion blade mode.
fn coupled_frequencies(model: &Model, below_hz: f64) -> Vec<f64> {
    collective_modes(model, below_hz)
        .iter()
        .filter(|m| {
            !matches!(
                m.kind.blade_motion,
                Some(BladeMotion::Flap) | Some(BladeMotion::Torsion)
            )
        })
        .map(|m| m.frequency_hz)
        .collect()
}

/// Every collective and drive-train frequency (Hz) of `analysis::modes`, flap and
/// torsion included: on a pitched rotor collective flap loads the hub.
fn collective_frequencies(model: &Model, below_hz: f64) -> Vec<f64> {
    collective_modes(model, below_hz)
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

/// Which peaks [`pulse_peaks_match_modes`] checks, against which modes, and how many
/// it needs.
struct PeakCheck {
    /// Peaks above this fraction of the largest.
    relative: f64,
    /// The modal frequencies (Hz) below the limit that the peaks must sit at.
    modes: fn(&Model, f64) -> Vec<f64>,
    /// Fewest peaks that must be found.
    at_least: usize,
}

/// Lag-loaded peaks (1 % of the largest and above) at the coupled lag and drive-train
/// modes.
const LAG_PEAKS: PeakCheck = PeakCheck {
    relative: 1e-2,
    modes: coupled_frequencies,
    at_least: 3,
};

/// Study 4(a): the strongest mast-torque peaks after a blade-load pulse sit at coupled
/// frequencies of the modal analysis of the same model file.
fn pulse_peaks_match_modes(model_file: &str, speed: f64, step: f64, duration: f64, cut: f64) {
    pulse_peaks_match(model_file, (speed, step, duration, cut), &LAG_PEAKS);
}

/// [`pulse_peaks_match_modes`] with the peaks and modes of `check`; `run` is the hub
/// speed (rad/s), step and duration (s) and the highest frequency (Hz).
fn pulse_peaks_match(model_file: &str, run_at: (f64, f64, f64, f64), check: &PeakCheck) {
    let (speed, step, duration, cut) = run_at;
    let text = format!(
        r#"model = "../{model_file}"
        [simulation]
        duration = {duration}
        step = {step}
        [[blade_load]]
        rotor = "main rotor"
        value = 1000.0
        duration = 0.01
        [initial]
        speed = {speed}
        [output]
        nodes = []
        shafts = ["mast"]
        rotors = ["main rotor"]
        "#
    );
    let (model, s) = scenario(&text, &undamped);
    let r = run(&model, &s);
    let torque = r.column("mast.torque").unwrap();
    // Skip the pulse itself (10 ms): the free response only.
    let free = &torque[20..];
    let modes = (check.modes)(&model, cut);
    let found = peaks(free, step, cut);
    let largest = found[0].1;
    let df = 1.0 / (free.len() as f64 * step);
    let mut matched = 0;
    for &(f, a) in found.iter().filter(|p| p.1 > check.relative * largest) {
        let nearest = modes
            .iter()
            .copied()
            .min_by(|x, y| (x - f).abs().total_cmp(&(y - f).abs()))
            .unwrap();
        // Tolerance: a tenth of the bin for the peak estimate (see `peaks`), plus 2e-4
        // relative for the Ritz truncation (Galerkin frequencies lie above the full FEM;
        // the static correction leaves an error of order (f / f_lag5)^4) and the
        // integrator (automatic substeps hold the period error below 1e-5).
        let tol = 0.1 * df + 2e-4 * nearest;
        assert!(
            (f - nearest).abs() < tol,
            "{model_file}: peak at {f:.5} Hz (amplitude {a:.3e}) has no coupled mode within \
             {tol:.2e} Hz (nearest {nearest:.5} Hz; modes {modes:?})"
        );
        matched += 1;
    }
    assert!(
        matched >= check.at_least,
        "{model_file}: only {matched} peaks: {found:?}"
    );
}

#[test]
fn uh60a_pulse_peaks_sit_at_the_coupled_modes() {
    pulse_peaks_match_modes("uh60a_elastic.toml", 27.0, 1e-3, 20.0, 30.0);
}

#[test]
fn bo105_pulse_peaks_sit_at_the_coupled_modes() {
    // The Bo105 blade's lag 4 is too fast for 1 ms (resolution check): 0.25 ms.
    pulse_peaks_match_modes("bo105_elastic.toml", 44.4, 2.5e-4, 10.0, 60.0);
}

/// A pitched rotor (lag and flap coupled, `simulate::blades_coupled`): every peak down
/// to 1e-3 of the largest sits at a collective mode of the full pitched model, to the
/// same tolerance, flap included: collective flap 2 and 3 (12.15 and 22.44 Hz) load the
/// hub through the pitch and show at 4e-3 of RD_L1. Six peaks: RD_L1, RD_TR, F2,
/// RD_L2, RD_L3, F3.
#[test]
fn pitched_uh60a_pulse_peaks_sit_at_the_coupled_modes() {
    let check = PeakCheck {
        relative: 1e-3,
        modes: collective_frequencies,
        at_least: 6,
    };
    pulse_peaks_match(
        "uh60a_elastic_hover_pitch.toml",
        (27.0, 1e-3, 20.0, 30.0),
        &check,
    );
}

/// A mass-axis offset (torsion coupled with bending): the same.
#[test]
fn offset_uh60a_pulse_peaks_sit_at_the_coupled_modes() {
    pulse_peaks_match_modes("uh60a_elastic_offset.toml", 27.0, 1e-3, 20.0, 30.0);
}

/// Held hub (prescribed constant speed): lag-tip frequency after a pulse.
fn held_hub_lag_hz(speed: f64, edit: &dyn Fn(String) -> String) -> (Model, SimResult) {
    let text = format!(
        r#"model = "../uh60a_elastic.toml"
        [simulation]
        duration = 20.0
        step = 1.0e-3
        [[speed]]
        node = "hub"
        value = {speed}
        [[blade_load]]
        rotor = "main rotor"
        value = 1000.0
        duration = 0.01
        [initial]
        speed = {speed}
        [output]
        nodes = ["hub"]
        shafts = []
        rotors = ["main rotor"]
        "#
    );
    let (model, s) = scenario(&text, edit);
    let r = run(&model, &s);
    (model, r)
}

#[test]
fn held_hub_lag_frequency_follows_the_rotor_speed() {
    for speed in [0.8 * 27.0, 1.1 * 27.0] {
        let (model, r) = held_hub_lag_hz(speed, &undamped);
        let tip = r.column("main rotor.lag_tip").unwrap();
        let free = &tip[20..];
        let found = peaks(free, 1e-3, 5.0);
        // Independent: the transfer-matrix blade (no FEM, no Ritz basis) at this speed.
        let exact =
            blade_frequencies(&model.rotors[0].beams.lag, Bending::Lag, speed, 1)[0] / (2.0 * PI);
        let df = 1.0 / (free.len() as f64 * 1e-3);
        // A tenth of a bin (peak estimate) plus 1e-4 relative: the basis was built at
        // 27 rad/s, and the Rayleigh quotient of its lag-1 mode at another speed errs
        // by the square of the mode-shape change (measured shapes differ by < 1e-2).
        let tol = 0.1 * df + 1e-4 * exact;
        assert!(
            (found[0].0 - exact).abs() < tol,
            "{speed} rad/s: lag tip peak {} Hz, TMM lag 1 {exact} Hz",
            found[0].0
        );
        // The hub follows the law exactly.
        let w = r.column("hub.speed").unwrap();
        assert!(w.iter().all(|x| (x - speed).abs() < 1e-9 * speed));
    }
}

#[test]
fn lag_damper_decays_lag_one_as_the_rigid_blade_closed_form() {
    let speed = 27.0;
    let (model, r) = held_hub_lag_hz(speed, &|t| t);
    let rotor = &model.rotors[0];
    let hinge = rotor.lag_hinge.unwrap();
    let blade = &rotor.beams.lag;
    // Rigid blade about the lag hinge: I zeta'' + C zeta' + (K + Omega^2 e S) zeta = 0.
    let (s1, i2) = (blade.mass_moment(1, 0.0), blade.mass_moment(2, 0.0));
    let omega_n = ((hinge.spring + speed * speed * hinge.radius * s1) / i2).sqrt();
    let zeta = hinge.damper / (2.0 * i2 * omega_n);
    // How far the elastic lag 1 (TMM) is from the rigid rotation: its frequency differs
    // from the rigid formula by `rigidity` (relative); it must be a near-rigid mode.
    let tmm = blade_frequencies(blade, Bending::Lag, speed, 1)[0];
    let rigidity = (tmm / omega_n - 1.0).abs();
    assert!(rigidity < 1e-2, "lag 1 is not near-rigid: {rigidity}");
    // Decay: successive maxima of the tip deflection after the pulse.
    let tip = r.column("main rotor.lag_tip").unwrap();
    let maxima: Vec<(usize, f64)> = (100..tip.len() - 1)
        .filter(|&k| tip[k] > tip[k - 1] && tip[k] >= tip[k + 1] && tip[k] > 0.0)
        .map(|k| (k, tip[k]))
        .collect();
    let (first, last) = (maxima[1], maxima[maxima.len() - 2]);
    let rate = (first.1 / last.1).ln() / ((last.0 - first.0) as f64 * 1e-3);
    // Tolerance: the decay rate is C phi'(0)^2 / (2 m_modal) of the mode shape phi. The
    // frequency is a Rayleigh quotient, stationary in the shape: a shape error eps moves
    // it by about eps^2 / 2, so the measured `rigidity` means eps ~ sqrt(2 rigidity),
    // while the hinge slope phi'(0)^2 / m_modal moves to first order, by up to 2 eps.
    // Plus 0.5 % for sampled maxima ((omega dt)^2 / 8 = 8e-6) and the lag-2 content
    // riding on single maxima (< 1e-3 of the tip amplitude at 20 Hz). This checks that
    // the damper acts once per blade with the right lever, not the elastic correction.
    let tol = 2.0 * (2.0 * rigidity).sqrt() + 5e-3;
    assert!(
        (rate / (zeta * omega_n) - 1.0).abs() < tol,
        "decay rate {rate} 1/s, rigid-blade closed form {}",
        zeta * omega_n
    );
}

#[test]
fn undamped_free_vibration_about_rest_conserves_energy() {
    // The lag basis, and the coupled ones of the offset blade (torsion with flap; at
    // zero pitch its flap and torsion do not load the hub) and of the pitched blade
    // (eleven held-hub modes, seven of them flap).
    for file in [
        "uh60a_elastic.toml",
        "uh60a_elastic_offset.toml",
        "uh60a_elastic_hover_pitch.toml",
    ] {
        energy_is_conserved(file);
    }
}

/// The check of [`undamped_free_vibration_about_rest_conserves_energy`] on one model.
fn energy_is_conserved(file: &str) {
    // At rest the centrifugal stiffness Omega^2 K_cf (Omega the hub's vibration speed,
    // about 1e-5 rad/s here) changes the energy by a parametric term of relative size
    // Omega^2 / (K_el / K_cf) < 1e-12; rho_inf = 1 (trapezoidal) conserves the energy
    // of a linear undamped system with symmetric matrices exactly, so the energy after
    // the pulse must stay constant to that and rounding: 2e-12 relative of the total
    // (measured 1.7e-13 at most). With the reduced matrices' rounding asymmetry left
    // in (`blades::project_on`), the drift was 1.2e-11 (lag) and 1e-9 (pitched).
    let text = r#"model = "../MODEL"
        [simulation]
        duration = 4.0
        step = 1.0e-3
        rho_inf = 1.0
        [[blade_load]]
        rotor = "main rotor"
        value = 1.0
        duration = 0.01
        [output]
        nodes = ["hub"]
        shafts = []
        rotors = ["main rotor"]
        energy = true
        "#
    .replace("MODEL", file);
    let text = text.as_str();
    let (model, s) = scenario(text, &undamped);
    let r = run(&model, &s);
    let e = r.column("energy").unwrap();
    let e0 = e[20];
    assert!(e0 > 0.0);
    for (k, x) in e.iter().enumerate().skip(20) {
        assert!((x / e0 - 1.0).abs() < 2e-12, "{file} step {k}: {x} vs {e0}");
    }
    // The lag damper removes energy (not a conservation check: it must act).
    let (model, s) = scenario(text, &|t| t);
    let damped = run(&model, &s);
    let ed = damped.column("energy").unwrap();
    assert!(
        ed[ed.len() - 1] < 0.9 * ed[20],
        "{file}: {} -> {}",
        ed[20],
        ed[ed.len() - 1]
    );
}

fn error_of(text: &str) -> String {
    let label = format!("{MODELS}/scenarios/test.toml");
    let e =
        load_scenario_text(&label, text, &mut |p: &Path| std::fs::read_to_string(p)).unwrap_err();
    let d = diagnostics(&e);
    assert!(!d.is_empty(), "{e}");
    format!("{e} {d:?}")
}

#[test]
fn unknown_rotors_are_reported_with_their_line() {
    let base = r#"model = "../uh60a_elastic.toml"
        [simulation]
        duration = 1.0
        step = 1.0e-3
        "#;
    let e = error_of(&format!(
        "{base}[[blade_load]]\nrotor = \"main rotr\"\nvalue = 1.0\n"
    ));
    assert!(e.contains("main rotr") && e.contains("main rotor"), "{e}");
    let e = error_of(&format!("{base}[output]\nrotors = [\"tail\"]\n"));
    assert!(e.contains("`tail`") && e.contains("[output]"), "{e}");
    // A model without elastic blades has no rotor to load.
    let e = error_of(
        "model = \"../two_inertia.toml\"\n[simulation]\nduration = 1.0\nstep = 1e-3\n\
         [[blade_load]]\nrotor = \"main rotor\"\nvalue = 1.0\n",
    );
    assert!(e.contains("no [[rotor]]"), "{e}");
    // A blade load needs a law.
    let e = error_of(&format!("{base}[[blade_load]]\nrotor = \"main rotor\"\n"));
    assert!(e.contains("no torque given"), "{e}");
}

/// A `[controller]` on the pitched UH-60A (lag, flap and torsion coupled): the simulated
/// free decay of RD_L1 after a blade pulse has the closed-loop pole of the design, which
/// `control::drive_train::design` computes independently on the full FEM blade mesh
/// (20 elements, the simulation integrates an 11-mode Ritz basis of 80). The lag damper
/// is removed: the design model has no hinge damper (docs/control.md), and without it
/// the open loop rings undamped (checked).
#[test]
fn a_controller_on_coupled_blades_damps_rd_l1_as_designed() {
    use rotordrive::assembly::linear::{linearize, LinearParams};
    use rotordrive::control::drive_train::design;
    use rotordrive::signal::{butter, sosfiltfilt, Band};
    use rotordrive::simulate::controller_gains::design_model;
    let base = std::fs::read_to_string(format!(
        "{MODELS}/scenarios/uh60a_elastic_hover_pitch_pulse.toml"
    ))
    .unwrap()
    .replace("duration = 40.0", "duration = 10.0");
    let controller = "[controller]\nname = \"damper\"\ninputs = [\"main_gearbox\"]\n\
                      speeds = [0.9, 1.0, 1.1]\ninput_weight = 0.1\n";
    let fit = |text: &str| {
        let (model, s) = scenario(text, &undamped);
        let r = run(&model, &s);
        let t = r.column("time").unwrap();
        let y = r.column("mast.torque").unwrap();
        let fs = 1.0 / (t[1] - t[0]);
        // RD_TR (5.0 Hz) and the undamped flap modes (12 Hz up) out; RD_L1 at 2.29 Hz.
        // A wide band: a narrow one's own ringing biased the fit by 1 % (1.6-3.0 Hz).
        let sos = butter(4, Band::Bandpass(1.2, 3.5), fs).unwrap();
        let filtered = sosfiltfilt(&sos, y).unwrap();
        // From 1 s (the filter's and the pulse's transients have died away) to 1 s
        // before the end (the forward-backward filter's end transient).
        let (sigma, omega) = decay(t, &filtered, 1.0, 9.0);
        (model, s, sigma / sigma.hypot(omega), omega)
    };
    let (model, s, zeta, omega) = fit(&format!("{base}{controller}"));
    let dm = design_model(&model, &s, 1.0);
    let lin = linearize(
        &dm,
        &LinearParams {
            inputs: vec!["main_gearbox".into()],
            blade_elements: 20,
            ..LinearParams::default()
        },
    )
    .unwrap();
    let spec = s
        .controller
        .as_ref()
        .unwrap()
        .design_spec(vec![model.reference.node]);
    let d = design(&lin, &spec).unwrap();
    let p = d.closed_target;
    let zeta_ref = -p.re / p.re.hypot(p.im);
    // 1 % as in tests/closed_loop.rs (the 1 ms hold moves the damping to second order);
    // the Ritz model's RD_L1 is 7e-4 from the full mesh's (docs/simulate.md), and the
    // fit moved by 0.3 % between windows (1-5, 2-6, 3-9 s) in a scipy check.
    assert!(
        (zeta / zeta_ref - 1.0).abs() < 1e-2,
        "zeta {zeta} against the design's {zeta_ref}"
    );
    assert!(zeta_ref > 0.03, "the design damps RD_L1: zeta {zeta_ref}");
    // Frequency: the hold's delay and the Ritz model's 7e-4, and the fit's period over
    // 18 cycles sampled at 1 ms (3e-4).
    assert!(
        (omega / p.im - 1.0).abs() < 2e-3,
        "{omega} against {}",
        p.im
    );
    let (_, _, zeta_open, _) = fit(&format!("{base}{controller}enabled = false\n"));
    assert!(zeta_open.abs() < 1e-3, "open loop zeta {zeta_open}");
}
