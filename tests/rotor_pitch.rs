//! Pitched and twisted blades through the model file: the structural pitch
//! (collective `pitch` plus section `twist`) in torsion and in lag-flap bending.

mod common;

use common::{model, rel, solve};
use rotordrive::analysis::{BladeMotion, Method, ModalResult, RotorSymmetry, Selection};

/// A held-hub rotor of `blades` blades with torsion data: two stations with
/// the given twist (rad), collective `pitch` (rad) and stiffnesses.
fn pitched_rotor(pitch: f64, twist: [f64; 2], ei: [f64; 2], blades: usize, speed: f64) -> String {
    format!(
        r#"
        [reference]
        node = "hub"
        speed = {speed}
        [[node]]
        name = "hub"
        inertia = 0.0
        fixed = true
        [[rotor]]
        name = "test rotor"
        hub = "hub"
        blades = {blades}
        root = 0.3
        tip = 5.3
        pitch = {pitch}
        sections = [
          {{ r = 0.3, mass = 10.0, ei_lag = {l0}, ei_flap = {f0}, gj = 4.0e4, polar_inertia = 0.5, twist = {t0} }},
          {{ r = 5.3, mass = 7.0, ei_lag = {l1}, ei_flap = {f1}, gj = 2.5e4, polar_inertia = 0.3, twist = {t1} }},
        ]
        "#,
        l0 = ei[0],
        f0 = ei[1],
        l1 = 0.6 * ei[0],
        f1 = 0.6 * ei[1],
        t0 = twist[0],
        t1 = twist[1],
    )
}

/// Frequencies (rad/s) of one blade motion and symmetry, each listed once.
fn family(r: &ModalResult, motion: BladeMotion, symmetry: RotorSymmetry) -> Vec<f64> {
    let mut out: Vec<f64> = r
        .modes
        .iter()
        .filter(|m| m.kind.blade_motion == Some(motion) && m.kind.symmetry == Some(symmetry))
        .map(|m| m.frequency_hz * 2.0 * std::f64::consts::PI)
        .collect();
    out.dedup_by(|a, b| rel(*a, *b) < 1e-9);
    out
}

fn torsion(text: &str) -> Vec<f64> {
    let r = solve(&model(text), Method::Fem, Selection::MaxFrequency(200.0));
    family(&r, BladeMotion::Torsion, RotorSymmetry::Collective)
}

/// The propeller moment Omega^2 cos(2 theta) I_prop takes the local pitch:
/// a twist that is the same at every station is the same as more collective
/// (to rounding of the sums, 1e-12), and a linear twist from 0 to -0.6 rad
/// lies strictly between the constant pitches 0 and -0.6: K is monotone in
/// cos(2 theta) (Rayleigh), and cos(2 theta) ranges over [cos 1.2, 1] along the
/// span. Ignoring the twist would give the upper bound itself.
#[test]
fn torsion_takes_the_local_structural_pitch() {
    let speed = 30.0;
    let ei = [6.0e5, 6.0e5];
    let shifted = torsion(&pitched_rotor(0.1, [0.2, 0.2], ei, 1, speed));
    let collective = torsion(&pitched_rotor(0.3, [0.0, 0.0], ei, 1, speed));
    assert!(!shifted.is_empty());
    for (a, b) in shifted.iter().zip(&collective) {
        assert!(rel(*a, *b) < 1e-12, "{a} vs {b}");
    }
    let twisted = torsion(&pitched_rotor(0.0, [0.0, -0.6], ei, 1, speed));
    let flat = torsion(&pitched_rotor(0.0, [0.0, 0.0], ei, 1, speed));
    let full = torsion(&pitched_rotor(-0.6, [0.0, 0.0], ei, 1, speed));
    for k in 0..3 {
        assert!(
            full[k] < twisted[k] && twisted[k] < flat[k],
            "mode {k}: {} < {} < {}",
            full[k],
            twisted[k],
            flat[k]
        );
        // Not at a bound: the twist moves the frequency by a visible fraction of the interval.
        let t = (twisted[k] - full[k]) / (flat[k] - full[k]);
        assert!(t > 0.05 && t < 0.95, "mode {k}: {t}");
    }
}

/// Equal lag and flap stiffness: turning the section's axes changes nothing, so
/// pitch and twist leave every bending frequency where it is (same solver, same
/// mesh: to rounding, 1e-12) and the blade is not treated as coupled.
#[test]
fn pitch_of_a_round_section_changes_no_bending_frequency() {
    let ei = [3.0e5, 3.0e5];
    let text = pitched_rotor(0.25, [0.1, -0.2], ei, 3, 25.0);
    let m = model(&text);
    assert!(m.rotors[0].beams.coupled.is_none());
    let flat = model(&pitched_rotor(0.0, [0.0, 0.0], ei, 3, 25.0));
    for method in [Method::Tmm, Method::Fem] {
        let a = solve(&m, method, Selection::MaxFrequency(60.0));
        let b = solve(&flat, method, Selection::MaxFrequency(60.0));
        for motion in [BladeMotion::Lag, BladeMotion::Flap] {
            let (fa, fb) = (
                family(&a, motion, RotorSymmetry::Cyclic),
                family(&b, motion, RotorSymmetry::Cyclic),
            );
            assert_eq!(fa.len(), fb.len());
            assert!(!fa.is_empty());
            for (x, y) in fa.iter().zip(&fb) {
                assert!(rel(*x, *y) < 1e-12, "{method:?} {motion:?}: {x} vs {y}");
            }
        }
    }
}

/// A rotor-level `twist` or `mass_offset` is refused at its line with the
/// per-section form; precone on this blade with torsion data is refused at
/// the rotor (tests/precone_model.rs has the pitched case).
#[test]
fn misplaced_twist_and_unmodelled_couplings_are_refused() {
    let base = pitched_rotor(0.0, [0.0, 0.0], [6.0e5, 2.0e5], 2, 20.0);
    let text = base.replace("pitch = 0", "pitch = 0\n        precone = \"2 deg\"");
    let err = rotordrive::input::load_str("rotor.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("precone on a blade with torsion data") && err.contains("rotor.toml:9:"),
        "{err}"
    );
    for (key, expect) in [
        ("twist = \"-8 deg\"", "`twist` belongs to the sections"),
        (
            "mass_offset = 0.01",
            "`mass_offset` belongs to the sections",
        ),
    ] {
        let text = base.replace("pitch = 0", &format!("pitch = 0\n        {key}"));
        let err = rotordrive::input::load_str("rotor.toml", &text)
            .unwrap_err()
            .to_string();
        assert!(err.contains(expect), "{key}: {err}");
        assert!(err.contains("rotor.toml:16:"), "{key}: {err}");
    }
    // A blade turned over is refused at the value, in degrees as typed.
    let text = base.replace("pitch = 0", "pitch = \"100 deg\"");
    let err = rotordrive::input::load_str("rotor.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("pitch 100.0 deg is beyond +-90 deg") && err.contains("rotor.toml:15:"),
        "{err}"
    );
    let text = base.replacen("twist = 0 ", "twist = \"-120 deg\" ", 1);
    let err = rotordrive::input::load_str("rotor.toml", &text)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("section 1: twist -120.0 deg is beyond +-90 deg"),
        "{err}"
    );
}

/// The tapered four-bladed rotor of `rotor_modes.rs` on a hub with a drive
/// train, pitched by `pitch` (rad) with a linear twist to `tip_twist`, and the
/// stiffnesses `ei` = [[EI_lag root, tip], [EI_flap root, tip]].
fn drive_train_rotor(pitch: f64, tip_twist: f64, ei: [[f64; 2]; 2], hinged: bool) -> String {
    let hinges = if hinged {
        "lag_hinge = { offset = 0.5, spring = 4.0e4 }\n        flap_hinge = { offset = 0.5, spring = 2.0e4 }"
    } else {
        ""
    };
    format!(
        r#"
        [reference]
        node = "hub"
        speed = 40.0
        [[node]]
        name = "hub"
        inertia = 50.0
        [[node]]
        name = "engine"
        inertia = 800.0
        tags = ["engine"]
        [[shaft]]
        between = ["hub", "engine"]
        stiffness = 3.0e6
        [[rotor]]
        name = "main rotor"
        hub = "hub"
        blades = 4
        root = 0.5
        tip = 5.5
        pitch = {pitch}
        {hinges}
        sections = [
          {{ r = 0.5, mass = 12.0, ei_lag = {l0}, ei_flap = {f0}, twist = 0.0 }},
          {{ r = 5.5, mass = 8.0,  ei_lag = {l1}, ei_flap = {f1}, twist = {tip_twist} }},
        ]
        "#,
        l0 = ei[0][0],
        l1 = ei[0][1],
        f0 = ei[1][0],
        f1 = ei[1][1],
    )
}

/// The stiffnesses of the pitched test rotor: lag 6e5 -> 2.4e5, flap 2e5 -> 1e5 N m^2.
const TAPERED: [[f64; 2]; 2] = [[6.0e5, 2.4e5], [2.0e5, 1.0e5]];

/// Up to 10/rev at 40 rad/s.
fn ten_per_rev() -> Selection {
    Selection::MaxFrequency(10.0 * 40.0 / (2.0 * std::f64::consts::PI))
}

/// The two independent solvers on a pitched, twisted, tapered rotor on a free
/// hub with a drive train, clamped and hinged: the TMM (collocation transfer of
/// the coupled 8-state field, Wittrick-Williams count at the hub) against the
/// coupled FEM (80 cubic elements, h^4: within 1e-8 of converged for the
/// lowest modes, 1e-6 up to 10/rev). Same modes, same classification, the
/// cyclic family in copies of N - 1 = 3, every coupled mode collective.
#[test]
fn tmm_and_fem_agree_on_a_pitched_twisted_rotor_with_a_drive_train() {
    for hinged in [false, true] {
        let m = model(&drive_train_rotor(0.25, -0.3, TAPERED, hinged));
        assert!(m.rotors[0].beams.coupled.is_some());
        let t = solve(&m, Method::Tmm, ten_per_rev());
        let f = solve(&m, Method::Fem, ten_per_rev());
        assert_eq!(t.modes.len(), f.modes.len(), "hinged {hinged}");
        for (a, b) in t.modes.iter().zip(&f.modes) {
            if a.rigid {
                continue;
            }
            assert!(
                rel(b.frequency_hz, a.frequency_hz) < 1e-6,
                "hinged {hinged}, {} {}: {} vs {}",
                a.kind.label,
                b.kind.label,
                a.frequency_hz,
                b.frequency_hz
            );
            assert_eq!(a.kind.blade_motion, b.kind.blade_motion, "{}", a.kind.label);
            assert_eq!(a.kind.symmetry, b.kind.symmetry, "{}", a.kind.label);
            assert_eq!(a.kind.label, b.kind.label);
            // Modal inertia (shape normalised on the drive train): for a
            // flap-dominated mode within 1.5e-5 of a held-hub frequency it
            // grows as 1/distance^2, so the FEM's frequency error (5e-8)
            // moves it by up to ~1 %; 2 % bounds that. The TMM's dynamic mass
            // straddled the pole there once and came out negative.
            if a.modal_inertia > 0.0 || b.modal_inertia > 0.0 {
                assert!(
                    rel(a.modal_inertia, b.modal_inertia) < 2e-2,
                    "hinged {hinged}, {}: {} vs {}",
                    a.kind.label,
                    a.modal_inertia,
                    b.modal_inertia
                );
            }
        }
        let cyclic: Vec<f64> = t
            .modes
            .iter()
            .filter(|m| m.kind.symmetry == Some(RotorSymmetry::Cyclic))
            .filter(|m| m.kind.blade_motion != Some(BladeMotion::Torsion))
            .map(|m| m.frequency_hz)
            .collect();
        assert!(cyclic.len() >= 6 && cyclic.len() % 3 == 0, "{cyclic:?}");
        let flaps = t
            .modes
            .iter()
            .filter(|m| m.kind.blade_motion == Some(BladeMotion::Flap))
            .count();
        assert!(flaps > 0, "no flap-dominated mode");
        for m in t.modes.iter().filter(|m| !m.rigid && m.modal_inertia > 0.0) {
            assert_eq!(
                m.kind.symmetry,
                Some(RotorSymmetry::Collective),
                "{}",
                m.kind.label
            );
        }
    }
}

/// Pitch 90 degrees turns the chord normal to the rotor plane: the in-plane
/// stiffness is EI_flap and the out-of-plane EI_lag. The coupled solvers on
/// that blade must give the uncoupled solvers' spectrum of the blade with the
/// two stiffnesses swapped, collective coupling with the drive train included
/// (an independent code path; the tolerances are stated in the test).
#[test]
fn a_quarter_turn_of_pitch_swaps_lag_and_flap_stiffness() {
    let half_pi = std::f64::consts::FRAC_PI_2;
    for method in [Method::Tmm, Method::Fem] {
        let turned = model(&drive_train_rotor(half_pi, 0.0, TAPERED, false));
        assert!(turned.rotors[0].beams.coupled.is_some());
        let swapped = model(&drive_train_rotor(
            0.0,
            0.0,
            [TAPERED[1], TAPERED[0]],
            false,
        ));
        let (a, b) = (
            solve(&turned, method, ten_per_rev()),
            solve(&swapped, method, ten_per_rev()),
        );
        assert_eq!(a.modes.len(), b.modes.len(), "{method:?}");
        // TMM: 1e-9 (root refinement). FEM: the scalar held-hub FEM solves
        // K x = lambda M x directly, whose lowest eigenvalue carries rounding
        // of order eps lambda_max / lambda_1 (1e-8 at 80 elements; measured
        // 9e-9 on L1), while the coupled one solves the inverted pencil.
        let tolerance = match method {
            Method::Tmm => 1e-9,
            Method::Fem => 5e-8,
        };
        // Equal frequencies of different families (a collective mode and its
        // cyclic copies) may come in either order: compare family by family.
        for motion in [BladeMotion::Lag, BladeMotion::Flap] {
            for symmetry in [RotorSymmetry::Collective, RotorSymmetry::Cyclic] {
                let pick = |r: &ModalResult| -> Vec<f64> {
                    r.modes
                        .iter()
                        .filter(|m| {
                            m.kind.blade_motion == Some(motion) && m.kind.symmetry == Some(symmetry)
                        })
                        .map(|m| m.frequency_hz)
                        .collect()
                };
                let (x, y) = (pick(&a), pick(&b));
                assert_eq!(x.len(), y.len(), "{method:?} {motion:?} {symmetry:?}");
                assert!(!x.is_empty(), "{method:?} {motion:?} {symmetry:?}");
                for (p, q) in x.iter().zip(&y) {
                    assert!(
                        rel(*p, *q) < tolerance,
                        "{method:?} {motion:?} {symmetry:?}: {p} vs {q}"
                    );
                }
            }
        }
    }
}

/// The coupling enters at second order in the pitch (the energy is even in
/// theta): a pitch of 1e-5 rad moves no frequency by more than ~1e-10 relative
/// from the unpitched rotor, while 0.25 rad moves some by more than 1e-3.
#[test]
fn the_coupling_vanishes_continuously_with_the_pitch() {
    let ei = TAPERED;
    let flat = solve(
        &model(&drive_train_rotor(0.0, 0.0, ei, false)),
        Method::Tmm,
        ten_per_rev(),
    );
    let tiny = solve(
        &model(&drive_train_rotor(1e-5, 0.0, ei, false)),
        Method::Tmm,
        ten_per_rev(),
    );
    let big = solve(
        &model(&drive_train_rotor(0.25, 0.0, ei, false)),
        Method::Tmm,
        ten_per_rev(),
    );
    assert_eq!(flat.modes.len(), tiny.modes.len());
    let mut moved: f64 = 0.0;
    for ((a, b), c) in flat.modes.iter().zip(&tiny.modes).zip(&big.modes) {
        if a.rigid {
            continue;
        }
        assert!(
            rel(a.frequency_hz, b.frequency_hz) < 1e-8,
            "{}: {} vs {}",
            a.kind.label,
            a.frequency_hz,
            b.frequency_hz
        );
        assert_eq!(a.kind.label, b.kind.label);
        moved = moved.max(rel(a.frequency_hz, c.frequency_hz));
    }
    assert!(moved > 1e-3, "{moved}");
}

/// `campbell` on a pitched rotor takes the reduced path with one held-hub
/// family of coupled blades, and says so; a fan of 3 speeds has every TMM root
/// solved exactly at every speed (runs under 10 speeds are not interpolated), so
/// its frequencies at the reference speed are those of `modes` (the same
/// frequency equations, each root refined by Brent to 4 ulps; 1e-12).
#[test]
fn campbell_of_a_pitched_rotor_takes_the_coupled_reduced_path() {
    let file = temp_model(
        "pitched.toml",
        &drive_train_rotor(0.25, -0.3, TAPERED, false),
    );
    let v = run_json(&[
        "campbell",
        &file,
        "--speed",
        "0.9:1.1:0.1",
        "--max-frequency",
        "30",
        "--format",
        "json",
    ]);
    assert_eq!(v["solver"]["kind"], "reduced", "{v}");
    let families: Vec<&str> = v["solver"]["families"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(families, ["coupled", "main rotor coupled blade"]);
    let speeds = v["speed_ratio"].as_array().unwrap();
    let k = speeds
        .iter()
        .position(|s| (s.as_f64().unwrap() - 1.0).abs() < 1e-12)
        .unwrap();
    assert_column_is_modes(&v, k, &drive_train_rotor(0.25, -0.3, TAPERED, false));
}

/// The shipped UH-60A-like rotor at its hover pitch (models/
/// uh60a_elastic_hover_pitch.toml): articulated blades whose rigid flap about
/// the hinge barely loads the hub. Every flap family k below the limit must show
/// both as N - 1 = 3 cyclic copies and as one collective `F<k>` (flap-dominated,
/// whatever its in-plane inertia), by both methods, and the lag-dominated
/// collective modes keep the seed's RD_L numbering.
#[test]
fn a_pitched_articulated_rotor_lists_each_flap_family_once_collective() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/uh60a_elastic_hover_pitch.toml"
    );
    let m = rotordrive::input::load_file(path).unwrap();
    assert!(m.rotors[0].beams.coupled.is_some());
    for method in [Method::Tmm, Method::Fem] {
        let r = solve(&m, method, Selection::MaxFrequency(25.0));
        let labels = |motion: BladeMotion, symmetry: RotorSymmetry| -> Vec<String> {
            let mut v: Vec<String> = r
                .modes
                .iter()
                .filter(|x| {
                    x.kind.blade_motion == Some(motion) && x.kind.symmetry == Some(symmetry)
                })
                .map(|x| x.kind.label.clone())
                .collect();
            v.dedup();
            v
        };
        let cyclic = labels(BladeMotion::Flap, RotorSymmetry::Cyclic);
        let collective = labels(BladeMotion::Flap, RotorSymmetry::Collective);
        assert_eq!(cyclic, ["F1", "F2", "F3"], "{method:?}");
        assert_eq!(collective, cyclic, "{method:?}");
        let lag = labels(BladeMotion::Lag, RotorSymmetry::Collective);
        assert_eq!(lag, ["RD_L1", "RD_L2", "RD_L3"], "{method:?}");
        for k in &cyclic {
            let copies = r
                .modes
                .iter()
                .filter(|x| &x.kind.label == k && x.kind.symmetry == Some(RotorSymmetry::Cyclic))
                .count();
            assert_eq!(copies, 3, "{method:?} {k}");
        }
    }
}

/// A section table's `twist [deg]` column is read in degrees and converted
/// once: the shipped UH-60A table's last station carries -18 deg x r/R with
/// r = R (its header), -0.3141593 rad to the 6 printed digits.
#[test]
fn a_twist_column_in_a_section_table_is_read_with_its_unit() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/uh60a_elastic_hover_pitch.toml"
    );
    let m = rotordrive::input::load_file(path).unwrap();
    let r = &m.rotors[0];
    let tip = r.sections.last().unwrap();
    assert!(
        (tip.twist - (-18.0f64).to_radians()).abs() < 1e-8,
        "{}",
        tip.twist
    );
    assert!(
        (r.pitch - 21.9f64.to_radians()).abs() < 1e-12,
        "{}",
        r.pitch
    );
    let root = &r.sections[0];
    assert!((root.twist - (-18.0 * 0.381 / 8.1787f64).to_radians()).abs() < 1e-8);
}

/// `sweep --set rotor.<name>.pitch=...` rebuilds the blade at each pitch: each
/// column is `modes` of the model written with that pitch (same solver, 1e-12),
/// and the flap lines run through both values (they follow their label).
#[test]
fn a_pitch_sweep_is_modes_at_each_pitch_and_its_lines_are_continuous() {
    let file = temp_model("flat.toml", &drive_train_rotor(0.0, -0.3, TAPERED, false));
    let v = run_json(&[
        "sweep",
        &file,
        "--set",
        "rotor.main rotor.pitch=0,0.25",
        "--max-frequency",
        "30",
        "--format",
        "json",
    ]);
    for (k, pitch) in [0.0, 0.25].iter().enumerate() {
        assert_column_is_modes(&v, k, &drive_train_rotor(*pitch, -0.3, TAPERED, false));
    }
    let lines = v["modes"].as_array().unwrap();
    // The flap lines follow their label: F1 (collective and cyclic) runs through
    // both pitches. (Near 24 Hz lag and flap veer and the dominant motion of one
    // mode changes between the two values: that line ends and another begins.)
    let f1: Vec<&serde_json::Value> = lines.iter().filter(|l| l["label"] == "F1").collect();
    assert_eq!(f1.len(), 2, "{f1:?}");
    for l in f1 {
        assert!(
            l["frequency_hz"]
                .as_array()
                .unwrap()
                .iter()
                .all(|f| f.is_f64()),
            "{l}"
        );
    }
}

/// `text` written to a fresh file `name` of this test process; its path.
fn temp_model(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordrive-pitch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, text).unwrap();
    file.to_string_lossy().into_owned()
}

/// The JSON of a `rotordrive` run that must succeed.
fn run_json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = common::rotordrive(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// Column `k` of a fan plot or sweep (every line's k-th frequency) is the
/// distinct elastic spectrum of `modes` on the model `text` below 30 Hz (same
/// solver on the same model: 1e-12).
fn assert_column_is_modes(v: &serde_json::Value, k: usize, text: &str) {
    let r = solve(&model(text), Method::Tmm, Selection::MaxFrequency(30.0));
    let mut want: Vec<f64> = r
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.frequency_hz)
        .collect();
    want.dedup_by(|a, b| rel(*a, *b) < 1e-12);
    let mut got: Vec<f64> = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|l| l["frequency_hz"][k].as_f64())
        .collect();
    got.sort_by(f64::total_cmp);
    assert_eq!(got.len(), want.len(), "column {k}: {got:?} vs {want:?}");
    for (a, b) in got.iter().zip(&want) {
        assert!(rel(*a, *b) < 1e-12, "column {k}: {a} vs {b}");
    }
}

/// The Bo105 of seed 001 (models/bo105_elastic.toml, untwisted uniform blade)
/// against collective pitch, as in its Fig. 16 (middle):
/// - a pitch of -10 deg and +10 deg give the same spectrum (theta -> -theta is
///   w -> -w; same solver, 1e-10);
/// - RD_L1 moves by less than 2 % between -10 and 20 deg (seed 001: "no
///   significant change of rotor-drivetrain Eigenfrequencies"; we find -0.4 %
///   at 10 deg and -1.4 % at 20 deg).
#[test]
fn bo105_pitch_leaves_rd_l1_nearly_unchanged_and_the_spectrum_is_even_in_pitch() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/bo105_elastic.toml");
    let v = run_json(&[
        "sweep",
        path,
        "--set",
        "rotor.main rotor.pitch=-0.17453292519943295,0,0.17453292519943295,0.3490658503988659",
        "--max-frequency",
        "40",
        "--format",
        "json",
    ]);
    let lines = v["modes"].as_array().unwrap();
    let column = |k: usize| -> Vec<f64> {
        let mut c: Vec<f64> = lines
            .iter()
            .filter_map(|l| l["frequency_hz"][k].as_f64())
            .collect();
        c.sort_by(f64::total_cmp);
        c
    };
    let (minus, plus) = (column(0), column(2));
    assert_eq!(minus.len(), plus.len());
    for (a, b) in minus.iter().zip(&plus) {
        assert!(rel(*a, *b) < 1e-10, "{a} vs {b}");
    }
    let rd_l1 = lines.iter().find(|l| l["label"] == "RD_L1").unwrap();
    let f: Vec<f64> = rd_l1["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for x in [f[0], f[2], f[3]] {
        assert!(rel(x, f[1]) < 2e-2, "RD_L1 {x} vs {} at 0 deg", f[1]);
        assert!(
            rel(x, f[1]) > 1e-4,
            "the pitch must move RD_L1 a little: {x} vs {}",
            f[1]
        );
    }
}
