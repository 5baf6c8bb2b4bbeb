//! How much the Bo105 blade's precone moves its lag modes: seed 001's rotor
//! has 2.5 deg of precone, `models/bo105_elastic.toml` has none. The blades
//! of the model on the drive train condensed by `rotordrive fit-drivetrain`
//! (J_DT, k_DT fitted to RD_L1 and RD_L2
//! of the full model), solved with and without precone by the library's
//! preconed FEM (docs/rotor.md, "Precone").
//!
//! Prints one row per mode: its label at zero precone, the frequency (/rev)
//! without and with precone and the change. Modes are paired by order (the
//! changes are far smaller than the spacing). At zero precone RD_L1 and
//! RD_L2 must be the fit's (a check of the FEM path against the TMM).
//!
//! Usage: cargo run --release --example bo105_precone [MODEL] [PRECONE_DEG]

use rotordrive::analysis::condense::fit_condensed;
use rotordrive::elements::rotating_beam::coupled::{
    precone_collective_frequencies, precone_held_frequencies, CoupledBlade, HubSupport,
};
use rotordrive::elements::rotating_beam::{blade_frequencies, Bending};
use rotordrive::input::load_file;
use std::process::ExitCode;

/// Elements per blade: the lowest modes are converged to 1e-8 (h^4).
const ELEMENTS: usize = 80;
/// Modes listed per family.
const COUNT: usize = 6;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bo105_precone: {e}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "models/bo105_elastic.toml".into());
    let degrees: f64 = args.next().map_or(Ok(2.5), |a| a.parse())?;
    let model = load_file(&path)?;
    let rotor = model.rotors.first().ok_or("the model has no rotor")?;
    if rotor.beams.coupled.is_some() || rotor.lag_hinge.is_some() || rotor.flap_hinge.is_some() {
        return Err("this study takes a hingeless blade without pitch or offset on a drive train (`rotordrive fit-drivetrain` must solve the model)".into());
    }
    let fit = fit_condensed(&model, 0)?;
    let (j_dt, k_dt) = fit.fitted;
    let speed = (model.speed_ratio[rotor.hub] * model.reference.speed).abs();
    let per_rev = |w: f64| w / speed;
    let hub_inertia =
        model.nodes[rotor.hub].inertia + rotor.blades as f64 * rotor.beams.inboard_inertia;
    let (lag, flap) = (&rotor.beams.lag, &rotor.beams.flap);
    let blade = rotor.beams.coned(0.0)?;
    let coned = rotor.beams.coned(degrees.to_radians())?;
    let support = HubSupport::Condensed {
        stiffness: k_dt,
        inertia: j_dt,
    };
    let collective = |b: &CoupledBlade| {
        precone_collective_frequencies(
            b,
            rotor.blades,
            hub_inertia,
            support,
            speed,
            ELEMENTS,
            COUNT,
        )
    };
    let held = |b: &CoupledBlade| precone_held_frequencies(b, speed, ELEMENTS, COUNT);

    // Labels at zero precone: lag and flap are uncoupled without pitch, and
    // collective flap does not load the hub (it is the held flap mode).
    let lag_held = blade_frequencies(lag, Bending::Lag, speed, COUNT);
    let flap_held = blade_frequencies(flap, Bending::Flap, speed, COUNT);
    let near = |w: f64, list: &[f64]| list.iter().position(|f| (w / f - 1.0).abs() < 1e-6);
    let held_label = |w: f64| match (near(w, &lag_held), near(w, &flap_held)) {
        (Some(i), _) => format!("L{}", i + 1),
        (None, Some(i)) => format!("F{}", i + 1),
        _ => "?".into(),
    };
    let mut rd = 0;
    let mut collective_label = |w: f64| match near(w, &flap_held) {
        Some(i) => format!("F{} (collective)", i + 1),
        None => {
            rd += 1;
            format!("RD_L{rd}")
        }
    };

    println!(
        "# {}: precone {degrees} deg, {} blades at {speed} rad/s, hub {hub_inertia} kg m^2 \
         without the elastic blades",
        model.name, rotor.blades
    );
    println!(
        "# condensed drive train (fitted): J_DT = {j_dt:.6} kg m^2, k_DT = {k_dt:.8e} N m/rad; \
         fit RD_L1, RD_L2 = {:.6}, {:.6} /rev",
        per_rev(fit.fitted_hz[0] * std::f64::consts::TAU),
        per_rev(fit.fitted_hz[1] * std::f64::consts::TAU)
    );
    println!("family\tmode\tno precone /rev\tprecone /rev\tchange %");
    for (family, plain, with) in [
        ("collective", collective(&blade)?, collective(&coned)?),
        ("cyclic", held(&blade)?, held(&coned)?),
    ] {
        for (w0, w1) in plain.iter().zip(&with) {
            let label = if family == "cyclic" {
                held_label(*w0)
            } else {
                collective_label(*w0)
            };
            println!(
                "{family}\t{label}\t{:.8}\t{:.8}\t{:+.3}",
                per_rev(*w0),
                per_rev(*w1),
                100.0 * (w1 / w0 - 1.0)
            );
        }
    }
    Ok(())
}
