//! The condensed drive-train fit (seed 001 section 4.4, Table 4) on a
//! preconed rotor, which it solves by the FEM: its fitted J_DT and k_DT
//! reproduce the full model's RD_L1 and RD_L2 when the condensed rotor is
//! solved by the library's preconed rotor, and at a vanishing precone it is
//! the TMM's fit of the plain rotor.

mod common;

use common::{rel, rotordrive};
use rotordrive::analysis::condense::fit_condensed;
use rotordrive::analysis::sweep::{apply, parse_target};
use rotordrive::analysis::Method;
use rotordrive::elements::rotating_beam::coupled::{precone_collective_frequencies, HubSupport};
use rotordrive::input::load_file;
use std::f64::consts::TAU;

const PRECONED: &str = "models/bo105_precone.toml";

/// The fitted condensed drive train under the model's rotor, solved by the
/// library (`precone_collective_frequencies`: its own assembly of the
/// blades, the hub, k_DT and J_DT, Routh on the spin, Hermitian solve; the
/// fit used the model-file FEM): the full model's RD_L1 and RD_L2 are among
/// its collective frequencies. The fit stops at 1e-9 in ln f and the two
/// paths agree to 1e-9 (tests/precone_model.rs), hence 1e-8.
#[test]
fn the_fit_of_a_preconed_rotor_reproduces_its_targets() {
    let model = load_file(PRECONED).unwrap();
    let fit = fit_condensed(&model, 0).unwrap();
    assert_eq!(fit.method, Method::Fem);
    let rotor = &model.rotors[0];
    let blade = rotor.beams.coupled.as_ref().unwrap();
    let hub = model.nodes[rotor.hub].inertia + rotor.blades as f64 * rotor.beams.inboard_inertia;
    let (inertia, stiffness) = fit.fitted;
    let support = HubSupport::Condensed { stiffness, inertia };
    let speed = model.reference.speed;
    let omegas = precone_collective_frequencies(blade, 4, hub, support, speed, 80, 6).unwrap();
    for target in fit.target_hz {
        let nearest = omegas
            .iter()
            .map(|w| rel(w / TAU, target))
            .fold(f64::INFINITY, f64::min);
        eprintln!("target {target:.9} Hz: nearest collective frequency within {nearest:.1e}");
        assert!(nearest < 1e-8, "{target} Hz not among {omegas:?} rad/s");
    }
    // The fitted values are those of the rotor without precone to a few
    // tenths of a per cent (docs/rotor.md): the fit stays a drive-train
    // property.
    let plain = fit_condensed(&load_file("models/bo105_elastic.toml").unwrap(), 0).unwrap();
    assert!(rel(fit.fitted.0, plain.fitted.0) < 5e-3, "{:?}", fit.fitted);
    assert!(rel(fit.fitted.1, plain.fitted.1) < 5e-3, "{:?}", fit.fitted);
}

/// At 1e-4 deg the FEM's fit is the TMM's fit of the model without precone:
/// two methods, whose frequencies differ by 1.6e-8 on this blade (80
/// elements against exact transfer matrices); the FEM's blade error is
/// nearly the same in the full and the condensed model and cancels in the
/// fit (measured 2.8e-10 on J_DT), so 1e-8.
#[test]
fn a_vanishing_precone_fits_as_the_plain_rotor_by_the_tmm() {
    let model = load_file(PRECONED).unwrap();
    let path = "rotor.main rotor.precone";
    let target = parse_target(&model, path).unwrap();
    let tiny = apply(&model, &target, 1e-4_f64.to_radians(), path).unwrap();
    let fem = fit_condensed(&tiny, 0).unwrap();
    let plain = apply(&model, &target, 0.0, path).unwrap();
    let tmm = fit_condensed(&plain, 0).unwrap();
    assert_eq!((fem.method, tmm.method), (Method::Fem, Method::Tmm));
    let d = [
        rel(fem.fitted.0, tmm.fitted.0),
        rel(fem.fitted.1, tmm.fitted.1),
    ];
    eprintln!(
        "FEM fit at 1e-4 deg against the TMM fit at 0: J {:.1e}, k {:.1e}",
        d[0], d[1]
    );
    assert!(
        d[0] < 1e-8 && d[1] < 1e-8,
        "{:?} against {:?}",
        fem.fitted,
        tmm.fitted
    );
}

#[test]
fn the_command_line_fits_a_preconed_rotor_and_says_by_which_method() {
    let (code, out, err) = rotordrive(&["fit-drivetrain", PRECONED, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["method"], "fem");
    let (code, out, err) = rotordrive(&["fit-drivetrain", PRECONED]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("FEM: the rotor is preconed"), "{out}");
}
