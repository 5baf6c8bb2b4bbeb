//! Blades whose mass axis lies off the elastic axis (`mass_offset`): torsion
//! coupled with flap (and with lag and the hub when pitched), through the
//! model file and the CLI. The whole-system reference FEM of these couplings
//! is tests/rotor_reference.rs; here: the shipped UH-60A model against an
//! independent solution and the published fan plot, symmetry in the offset,
//! the rotor-drivetrain torsion mode, and bad input.

mod common;

use common::{model, rel, rotordrive, solve};
use rotordrive::analysis::{BladeMotion, Method, ModalResult, Mode, RotorSymmetry, Selection};

const OFFSET_MODEL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/models/uh60a_elastic_offset.toml"
);
const PLAIN_MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/uh60a_elastic.toml");

fn load(path: &str) -> rotordrive::model::Model {
    rotordrive::input::load_file(path).unwrap_or_else(|e| panic!("{e}"))
}

fn below(hz: f64) -> Selection {
    Selection::MaxFrequency(hz)
}

/// The modes of one motion and symmetry, Hz.
fn family(r: &ModalResult, motion: BladeMotion, symmetry: RotorSymmetry) -> Vec<f64> {
    r.modes
        .iter()
        .filter(|m| m.kind.blade_motion == Some(motion) && m.kind.symmetry == Some(symmetry))
        .map(|m| m.frequency_hz)
        .collect()
}

fn labelled<'a>(r: &'a ModalResult, label: &str) -> &'a Mode {
    r.modes
        .iter()
        .find(|m| m.kind.label == label)
        .unwrap_or_else(|| panic!("no mode {label}"))
}

/// The held-hub flap-torsion frequencies of the UH-60A blade with the Yeo
/// c.g. offsets (models/uh60a/blade_yeo_offset.csv), hinged in flap at
/// 0.381 m, torsion clamped there, 27 rad/s, zero pitch: an independent
/// FEM written from the energies (the `blade` function of
/// tests/reference/coupled_refs.py: cubic Hermite v, w, phi, 8-point Gauss,
/// exact tension; 2, 4 and 8 elements per station interval, Richardson),
/// its own error estimate below 3e-7 on these modes.
const UH60A_FLAP_TORSION_HZ: [f64; 6] = [
    4.447_621_2,
    12.195_417_5,
    20.849_835_7,
    22.331_652_0,
    34.173_492_7,
    49.194_483_9,
];

/// Bowen-Davies fan plot at 100 % speed (benchmarks.md B8, digitized; the
/// table in shared/reference/uh60a/fanplot_bowen_davies_table.csv): flap 3
/// and torsion 1, Hz.
const BOWEN_DAVIES_F3_T1: [f64; 2] = [20.1642, 22.3592];

#[test]
fn the_uh60a_offset_blade_meets_an_independent_fem_by_both_methods() {
    let m = load(OFFSET_MODEL);
    for method in [Method::Tmm, Method::Fem] {
        let r = solve(&m, method, below(52.0));
        // Every held-hub flap-torsion mode appears N = 4 times (one collective,
        // three cyclic): zero pitch leaves them off the hub.
        let mut held: Vec<f64> = r
            .modes
            .iter()
            .filter(|m| {
                m.kind.symmetry == Some(RotorSymmetry::Collective)
                    && matches!(
                        m.kind.blade_motion,
                        Some(BladeMotion::Flap | BladeMotion::Torsion)
                    )
            })
            .map(|m| m.frequency_hz)
            .collect();
        held.sort_by(f64::total_cmp);
        assert_eq!(
            held.len(),
            UH60A_FLAP_TORSION_HZ.len(),
            "{method:?}: {held:?}"
        );
        // TMM 1e-6: the reference's error estimate (3e-7) with margin. FEM
        // 1e-5: its 80 elements over the blade's 46 station intervals are
        // one or two per interval (measured 1.4e-6 on the flap-torsion pair,
        // 6.6e-6 on the fifth mode).
        let tolerance = match method {
            Method::Tmm => 1e-6,
            Method::Fem => 1e-5,
        };
        for (f, f_ref) in held.iter().zip(UH60A_FLAP_TORSION_HZ) {
            assert!(
                rel(*f, f_ref) < tolerance,
                "{method:?}: {f} Hz against {f_ref} Hz ({:.1e})",
                rel(*f, f_ref)
            );
        }
        for mode in r.modes.iter().filter(|m| {
            m.kind.blade_motion != Some(BladeMotion::Lag) && m.kind.blade_motion.is_some()
        }) {
            // Flap and torsion leave the drive train at rest without pitch.
            assert_eq!(mode.modal_inertia, 0.0, "{}", mode.kind.label);
        }
        // Four copies of each: 1 collective + 3 cyclic.
        let t1 = family(&r, BladeMotion::Torsion, RotorSymmetry::Cyclic);
        assert_eq!(t1.len(), 3, "{method:?}: cyclic torsion {t1:?}");
    }
}

/// At 1.0825 x the reference speed the held-hub lag 2 of the offset UH-60A
/// lies 1.9e-4 below torsion 1 (21.2205 and 21.2245 Hz). Zero pitch still
/// leaves every flap and torsion mode off the hub (the energies decouple
/// exactly), so collective T1 must be listed at its held-hub frequency with
/// the drive train at rest, by both methods, and no drive-train mode may
/// take its place. Before the shape FEM's inverse iteration was shifted
/// again until its Rayleigh quotient settled, the nearby lag left 2.3e-6 of
/// a hub load in the T1 vector: the TMM listed the mode as `RD_TR2` (modal
/// inertia 528 kg m^2), the FEM as `RD_T1` (modal inertia 1.4e58).
#[test]
fn torsion_next_to_a_lag_mode_stays_off_the_hub_without_pitch() {
    let mut m = load(OFFSET_MODEL);
    m.reference.speed *= 1.0825;
    for method in [Method::Tmm, Method::Fem] {
        let r = solve(&m, method, below(22.0));
        let cyclic = family(&r, BladeMotion::Torsion, RotorSymmetry::Cyclic);
        let collective = family(&r, BladeMotion::Torsion, RotorSymmetry::Collective);
        assert_eq!(cyclic.len(), 3, "{method:?}: {cyclic:?}");
        assert_eq!(collective.len(), 1, "{method:?}: {collective:?}");
        // The same held-hub mode, to the classification's 1e-9.
        assert!(
            rel(collective[0], cyclic[0]) < 1e-9,
            "{method:?}: {collective:?} against {cyclic:?}"
        );
        for mode in &r.modes {
            if matches!(
                mode.kind.blade_motion,
                Some(BladeMotion::Flap | BladeMotion::Torsion)
            ) {
                assert_eq!(mode.modal_inertia, 0.0, "{method:?}: {}", mode.kind.label);
            }
            if mode.kind.blade_motion.is_none() && !mode.rigid {
                assert!(
                    rel(mode.frequency_hz, cyclic[0]) > 1e-6,
                    "{method:?}: drive-train mode {} at the T1 frequency {}",
                    mode.kind.label,
                    mode.frequency_hz
                );
            }
        }
    }
}

/// Without pitch the offset couples flap with torsion only: every lag and
/// drive-train mode is that of the model without offset, and the offset
/// splits flap 3 and torsion 1 (0.07 Hz apart without it) towards the pair of
/// the published fan plot.
#[test]
fn the_offset_leaves_lag_alone_and_splits_flap_3_from_torsion_1_as_published() {
    let with = solve(&load(OFFSET_MODEL), Method::Tmm, below(25.0));
    let without = solve(&load(PLAIN_MODEL), Method::Tmm, below(25.0));
    let lagwise = |r: &ModalResult| -> Vec<f64> {
        r.modes
            .iter()
            .filter(|m| matches!(m.kind.blade_motion, Some(BladeMotion::Lag) | None))
            .map(|m| m.frequency_hz)
            .collect()
    };
    let (a, b) = (lagwise(&with), lagwise(&without));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        // The lag blade and the drive train are the same beams and nodes.
        assert!(rel(*x, *y) < 1e-9 || (*x == 0.0 && *y == 0.0), "{x} vs {y}");
    }
    let pair = |r: &ModalResult| -> [f64; 2] {
        let mut f: Vec<f64> = r
            .modes
            .iter()
            .filter(|m| m.kind.symmetry == Some(RotorSymmetry::Collective))
            .filter(|m| {
                matches!(
                    m.kind.blade_motion,
                    Some(BladeMotion::Flap | BladeMotion::Torsion)
                )
            })
            .map(|m| m.frequency_hz)
            .filter(|f| (19.0..24.0).contains(f))
            .collect();
        f.sort_by(f64::total_cmp);
        [f[0], f[1]]
    };
    let (coupled, plain) = (pair(&with), pair(&without));
    // The published pair is 2.2 Hz apart; without the offset ours is 0.07 Hz.
    assert!(plain[1] - plain[0] < 0.1, "{plain:?}");
    assert!(coupled[1] - coupled[0] > 1.4, "{coupled:?}");
    // Each of the two moves towards its published value; the upper one
    // (torsion 1 in the figure) lands within 0.2 % of it. The lower stays
    // 3.4 % above: the Yeo set's flap 3 is 7 % above the figure's without
    // any offset (docs/rotor.md).
    for k in 0..2 {
        let (c, p) = (coupled[k], plain[k]);
        let target = BOWEN_DAVIES_F3_T1[k];
        assert!(
            (c - target).abs() < (p - target).abs(),
            "{k}: {c} {p} {target}"
        );
    }
    assert!(rel(coupled[1], BOWEN_DAVIES_F3_T1[1]) < 2e-3, "{coupled:?}");
}

/// A held rotor with pitch, torsion and an offset given as `offset` at both
/// stations (m), on a drive train.
fn offset_rotor(pitch: f64, offset: [f64; 2]) -> String {
    format!(
        r#"
        [reference]
        node = "hub"
        speed = 35.0
        [[node]]
        name = "hub"
        inertia = 60.0
        [[node]]
        name = "gearbox"
        inertia = 400.0
        [[shaft]]
        name = "mast"
        between = ["hub", "gearbox"]
        stiffness = 1.5e6
        [[rotor]]
        name = "rotor"
        hub = "hub"
        blades = 3
        root = 0.5
        tip = 5.5
        pitch = {pitch}
        sections = [
          {{ r = 0.5, mass = 12.0, ei_lag = 6.0e5, ei_flap = 2.0e5, gj = 6.0e4, polar_inertia = 0.2, mass_offset = {e0} }},
          {{ r = 5.5, mass = 8.0, ei_lag = 2.4e5, ei_flap = 1.0e5, gj = 3.0e4, polar_inertia = 0.1, mass_offset = {e1} }},
        ]
        "#,
        e0 = offset[0],
        e1 = offset[1],
    )
}

fn spectrum(text: &str, method: Method) -> Vec<f64> {
    solve(&model(text), method, below(60.0))
        .modes
        .iter()
        .map(|m| m.frequency_hz)
        .collect()
}

/// Every offset term of the energies is linear in e and in phi, so phi ->
/// -phi maps the blade with e onto the blade with -e, pitched or not: the
/// spectrum is even in the offset (the sign convention of a data set cannot
/// change a frequency), while the offset itself moves it.
#[test]
fn the_spectrum_is_even_in_the_offset_at_any_pitch() {
    for method in [Method::Tmm, Method::Fem] {
        for pitch in [0.0, 0.2] {
            let plus = spectrum(&offset_rotor(pitch, [0.02, -0.03]), method);
            let minus = spectrum(&offset_rotor(pitch, [-0.02, 0.03]), method);
            let none = spectrum(&offset_rotor(pitch, [0.0, 0.0]), method);
            assert_eq!(plus.len(), minus.len());
            for (a, b) in plus.iter().zip(&minus) {
                // Rounding only.
                assert!(
                    (a - b).abs() <= 1e-9 * a.max(1.0),
                    "{method:?} {pitch}: {a} vs {b}"
                );
            }
            let moved = plus
                .iter()
                .zip(&none)
                .map(|(a, b)| rel(*a, *b))
                .fold(0.0, f64::max);
            assert!(moved > 1e-3, "{method:?} {pitch}: {moved}");
        }
    }
}

/// Seed 001 (section 5): collective torsion couples with the drive train
/// only through a lag-torsion coupling; without it RD_T1 and T1 coincide. Here
/// the coupling is pitch with an offset.
#[test]
fn pitch_with_an_offset_turns_collective_torsion_into_a_rotor_drivetrain_mode() {
    let unpitched = solve(
        &model(&offset_rotor(0.0, [-0.02, -0.02])),
        Method::Tmm,
        below(60.0),
    );
    let t1 = labelled(&unpitched, "T1");
    assert_eq!(t1.kind.symmetry, Some(RotorSymmetry::Collective));
    assert_eq!(t1.modal_inertia, 0.0);
    for method in [Method::Tmm, Method::Fem] {
        let pitched = solve(
            &model(&offset_rotor(0.2, [-0.02, -0.02])),
            method,
            below(60.0),
        );
        let rd = labelled(&pitched, "RD_T1");
        assert_eq!(rd.kind.blade_motion, Some(BladeMotion::Torsion));
        assert!(rd.modal_inertia > 0.0, "{method:?}: {}", rd.modal_inertia);
        let cyclic = family(&pitched, BladeMotion::Torsion, RotorSymmetry::Cyclic);
        // Its cyclic copies stay on the held-hub frequency: the collective one moves.
        assert!(cyclic.iter().all(|f| rel(*f, rd.frequency_hz) > 1e-6));
        assert_eq!(cyclic.len() % 2, 0, "{cyclic:?}");
    }
}

#[test]
fn a_mass_offset_needs_torsion_data_and_a_polar_inertia_above_m_e_squared() {
    let no_torsion = offset_rotor(0.0, [0.02, 0.02])
        .replace(", gj = 6.0e4, polar_inertia = 0.2", "")
        .replace(", gj = 3.0e4, polar_inertia = 0.1", "");
    let err = rotordrive::input::load_str("rotor.toml", &no_torsion)
        .unwrap_err()
        .to_string();
    assert!(err.contains("rotor.toml:23:"), "{err}");
    assert!(err.contains("the sections carry no torsion data"), "{err}");
    assert!(err.contains("give gj and polar_inertia"), "{err}");
    // m e^2 = 8 x 0.12^2 = 0.115 > 0.1 kg m at the tip station.
    let err = rotordrive::input::load_str("rotor.toml", &offset_rotor(0.0, [0.02, 0.12]))
        .unwrap_err()
        .to_string();
    assert!(err.contains("rotor.toml:24:"), "{err}");
    assert!(err.contains("is not above mass x mass_offset^2"), "{err}");
}

#[test]
fn a_mass_offset_sweep_starts_at_the_uncoupled_spectrum() {
    let dir = std::env::temp_dir().join("rotordrive_offset_sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("model.toml");
    std::fs::write(&file, offset_rotor(0.0, [0.0, 0.0])).unwrap();
    let (code, out, err) = rotordrive(&[
        "sweep",
        file.to_str().unwrap(),
        "--set",
        "rotor.rotor.mass_offset=0,-0.02,-0.04",
        "--max-frequency",
        "60",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let column = |k: usize| -> Vec<f64> {
        let mut c: Vec<f64> = v["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|l| l["frequency_hz"][k].as_f64())
            .collect();
        c.sort_by(f64::total_cmp);
        c.dedup_by(|a, b| rel(*a, *b) < 1e-9);
        c
    };
    // The sweep lists elastic modes only.
    let mut plain = spectrum(&offset_rotor(0.0, [0.0, 0.0]), Method::Tmm);
    plain.retain(|f| *f > 0.0);
    plain.dedup_by(|a, b| rel(*a, *b) < 1e-9);
    let first = column(0);
    assert_eq!(first.len(), plain.len());
    for (a, b) in first.iter().zip(&plain) {
        // The same solve, so to rounding.
        assert!(rel(*a, *b) < 1e-12, "{a} vs {b}");
    }
    // The line of the first torsion mode moves with the offset (the
    // flap-torsion coupling grows as e).
    let t1 = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["label"] == "T1")
        .unwrap();
    let f: Vec<f64> = t1["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(rel(f[2], f[0]) > 1e-4, "{f:?}");
    // Without torsion data the offset is refused with what to add.
    let plain_text = offset_rotor(0.0, [0.0, 0.0])
        .replace(", gj = 6.0e4, polar_inertia = 0.2", "")
        .replace(", gj = 3.0e4, polar_inertia = 0.1", "");
    std::fs::write(&file, plain_text).unwrap();
    let (code, _, err) = rotordrive(&[
        "sweep",
        file.to_str().unwrap(),
        "--set",
        "rotor.rotor.mass_offset=0,-0.02",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("give the sections gj and polar_inertia"),
        "{err}"
    );
}

/// The frequencies (Hz) of the line labelled `label` in a sweep's JSON.
fn line(v: &serde_json::Value, label: &str) -> Vec<Option<f64>> {
    v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["label"] == label)
        .unwrap_or_else(|| panic!("no line {label}: {v}"))["frequency_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64())
        .collect()
}

/// Seed 001 (section 5, Fig. 16 left): the mass-axis offset, 0 to 48 mm
/// behind the elastic axis, leaves RD_L1 and RD_L2 unchanged and moves F2 and
/// T1 (flap-torsion coupling), "an effect on the uncoupled modes, not on
/// rotor-drivetrain modes".
#[test]
fn bo105_offset_moves_f2_and_t1_and_leaves_the_rotor_drivetrain_modes() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/models/bo105_elastic_offset.toml"
    );
    let (code, out, err) = rotordrive(&[
        "sweep",
        path,
        "--set",
        "rotor.main rotor.mass_offset=0,-0.024,-0.048",
        "--max-frequency",
        "35",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for label in ["RD_L1", "RD_L2"] {
        let f = line(&v, label);
        // Zero pitch: lag is exactly decoupled from flap and torsion.
        assert!(rel(f[2].unwrap(), f[0].unwrap()) < 1e-9, "{label}: {f:?}");
    }
    let (f2, t1) = (line(&v, "F2"), line(&v, "T1"));
    // Measured: F2 -10.9 %, T1 +33.5 % at 48 mm; the seed gives no numbers,
    // so only the direction and a clear size are asserted.
    assert!(f2[2].unwrap() < 0.95 * f2[0].unwrap(), "{f2:?}");
    assert!(t1[2].unwrap() > 1.2 * t1[0].unwrap(), "{t1:?}");
    // The reference offset gives the identified T1 = 3.67/rev (model header).
    let per_rev = t1[1].unwrap() * 2.0 * std::f64::consts::PI / 44.4;
    assert!((per_rev - 3.67).abs() < 1e-4, "{per_rev}");
}
