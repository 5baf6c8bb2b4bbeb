//! The preconed rotor of the library on a shipped model: at zero precone it
//! is the TMM's rotor, at the Bo105's 2.5 deg it meets an independent FEM of
//! the whole rotor and moves the lag modes by less than a per cent
//! (docs/rotor.md, "Precone").

mod common;

use common::rotor::RotorOnDriveTrain;
use proptest::prelude::*;
use rotordrive::analysis::condense::fit_condensed;
use rotordrive::analysis::{Method, Selection};
use rotordrive::elements::rotating_beam::coupled::{
    precone_collective_frequencies, precone_held_frequencies, CoupledBlade, HubSupport,
};
use rotordrive::input::load_file;
use rotordrive::model::Model;
use std::f64::consts::TAU;

/// The Bo105 blades of `models/bo105_elastic.toml` at precone `beta` (rad),
/// the model's hub inertia and speed, and the model.
fn bo105_blades(beta: f64) -> (CoupledBlade, f64, f64, Model) {
    let model = load_file("models/bo105_elastic.toml").unwrap();
    let rotor = &model.rotors[0];
    let blade = rotor.beams.coned(beta).unwrap();
    let hub = model.nodes[rotor.hub].inertia + rotor.blades as f64 * rotor.beams.inboard_inertia;
    let speed = model.reference.speed;
    (blade, hub, speed, model)
}

/// The Bo105 blades on the condensed drive train fitted to the full model:
/// the collective frequencies (rad/s) at precone `beta` (rad) from 80
/// elements per blade, and the fit's RD_L1, RD_L2 (Hz).
fn bo105_collective(beta: f64) -> (Vec<f64>, [f64; 2]) {
    let (blade, hub, speed, model) = bo105_blades(beta);
    let fit = fit_condensed(&model, 0).unwrap();
    let (inertia, stiffness) = fit.fitted;
    let support = HubSupport::Condensed { stiffness, inertia };
    let omegas = precone_collective_frequencies(&blade, 4, hub, support, speed, 80, 4).unwrap();
    (omegas, fit.fitted_hz)
}

/// Without precone, RD_L1 and RD_L2 of the FEM on the condensed drive train
/// (Routh elimination of the spin, Hermitian solve) are the condensed
/// model's from the TMM that the fit solved (collective modes 1 and 4;
/// 2 and 3 are collective flap, which does not load the hub). Two methods
/// (transfer matrices against 80 cubic elements, whose h^4 error on these
/// modes is of order 1e-9), measured 3.6e-9 and 2.9e-9, hence 1e-7; precone
/// moves them by 3e-3 (below).
#[test]
fn zero_precone_on_the_condensed_drive_train_is_the_tmm_fit() {
    let (omegas, fitted_hz) = bo105_collective(0.0);
    for (got, hz) in [omegas[0], omegas[3]].iter().zip(fitted_hz) {
        let want = hz * TAU;
        assert!((got / want - 1.0).abs() < 1e-7, "{got} against {want}");
    }
}

/// The Bo105's 2.5 deg precone lowers RD_L1 and raises RD_L2 by a few
/// tenths of a per cent (the Coriolis coupling with the collective flap
/// modes next to them: F1 above RD_L1, F2 just below RD_L2 push them
/// apart): measured -0.31 % and +0.54 %. The bounds say the sign and that
/// the effect is below 1 %, the claim docs/rotor.md makes about the missing
/// precone of `bo105_elastic.toml`.
#[test]
fn bo105_precone_moves_the_lag_modes_by_tenths_of_a_per_cent() {
    let (plain, _) = bo105_collective(0.0);
    let (coned, _) = bo105_collective(2.5_f64.to_radians());
    let change = |i: usize| coned[i] / plain[i] - 1.0;
    assert!((-1e-2..-1e-3).contains(&change(0)), "RD_L1 {}", change(0));
    assert!((1e-3..1e-2).contains(&change(3)), "RD_L2 {}", change(3));
}

/// The whole preconed Bo105 rotor against `tests/reference/precone_refs.py`
/// (its own FEM from the energies, all four blades, the hub and J_DT in one
/// system, scipy's general eigen-solver on the first-order form, Richardson
/// over 16, 32 and 64 elements; its own error 2e-8, and it splits each
/// cyclic triple by up to 1.3e-8): the collective frequencies once and the
/// held-hub ones three times. 80 elements here are within 1e-9 of converged
/// (h^4), so the reference's own error sets the bound: 1e-7 (measured
/// 1.6e-8); precone moves these frequencies by 1e-3 and more.
#[test]
fn the_bo105_rotor_meets_the_independent_reference() {
    let (k_dt, j_dt) = (4.57385022e5, 201.345040); // as in precone_refs.py
    let reference = [
        29.0957861286,
        29.0957861445,
        29.0957861652,
        41.3228052065,
        49.8641537431,
        49.8776273264,
        49.8776274902,
        49.8776276521,
        137.9231104325,
        138.6824029081,
        138.6824029809,
        138.6824030018,
    ];
    let (blade, hub, speed, _) = bo105_blades(2.5_f64.to_radians());
    let support = HubSupport::Condensed {
        stiffness: k_dt,
        inertia: j_dt,
    };
    let collective = precone_collective_frequencies(&blade, 4, hub, support, speed, 80, 4).unwrap();
    let held = precone_held_frequencies(&blade, speed, 80, 4).unwrap();
    let mut got: Vec<f64> = collective
        .iter()
        .chain(&held)
        .chain(&held)
        .chain(&held)
        .copied()
        .collect();
    got.sort_by(f64::total_cmp);
    for (g, e) in got.iter().zip(reference) {
        assert!((g / e - 1.0).abs() < 1e-7, "{got:?} against {reference:?}");
    }
}

/// A random tapered rotor (2 to 5 blades, hub on a condensed drive train).
fn random_rotor(p: &RotorParams) -> RotorOnDriveTrain {
    RotorOnDriveTrain {
        speed: p.speed,
        hub: p.hub,
        k_dt: p.k_dt,
        j_dt: p.j_dt,
        blades: p.blades,
        span: [p.root, p.root + p.length],
        mass: [p.mass, p.mass * p.taper[0]],
        ei_lag: [p.ei_lag, p.ei_lag * p.taper[1]],
        ei_flap: [p.ei_flap, p.ei_flap * p.taper[2]],
    }
}

/// `model` (the rotor `p`, its blade `blade`) solved by `method` below
/// 4/rev against the library's rotor on 80 elements (Routh elimination of
/// the spin, Hermitian solve of the first-order form): collective once and
/// held-hub N - 1 times, the same count and every frequency within
/// `tolerance` (relative).
fn meets_the_library(
    p: &RotorParams,
    model: &Model,
    blade: &CoupledBlade,
    method: Method,
    tolerance: f64,
) -> Result<(), TestCaseError> {
    let limit_hz = 4.0 * p.speed / TAU;
    let result = common::solve(model, method, Selection::MaxFrequency(limit_hz));
    let got = common::elastic_hz(&result);
    let support = HubSupport::Condensed {
        stiffness: p.k_dt,
        inertia: p.j_dt,
    };
    let collective =
        precone_collective_frequencies(blade, p.blades, p.hub, support, p.speed, 80, 12).unwrap();
    let held = precone_held_frequencies(blade, p.speed, 80, 12).unwrap();
    let mut expect: Vec<f64> = collective.clone();
    for _ in 1..p.blades {
        expect.extend(&held);
    }
    let mut expect: Vec<f64> = expect.iter().map(|w| w / TAU).collect();
    expect.sort_by(f64::total_cmp);
    // A mode within rounding of the limit may fall on either side.
    prop_assume!(expect.iter().all(|f| (f / limit_hz - 1.0).abs() > 1e-6));
    let expect: Vec<f64> = expect.into_iter().filter(|f| *f < limit_hz).collect();
    // Twelve modes per family reach past the limit.
    prop_assert!(collective[11].min(held[11]) / TAU > limit_hz);
    prop_assert_eq!(got.len(), expect.len(), "{:?} against {:?}", got, expect);
    for (g, e) in got.iter().zip(&expect) {
        prop_assert!(
            (g / e - 1.0).abs() < tolerance,
            "{:?} against {:?}",
            got,
            expect
        );
    }
    Ok(())
}

#[derive(Clone, Debug)]
struct RotorParams {
    speed: f64,
    root: f64,
    length: f64,
    mass: f64,
    ei_lag: f64,
    ei_flap: f64,
    taper: [f64; 3],
    blades: usize,
    hub: f64,
    k_dt: f64,
    j_dt: f64,
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn rotor_strategy() -> impl Strategy<Value = RotorParams> {
    (
        (20.0..60.0, 0.0..1.0, 3.0..7.0, 5.0..15.0),
        (log_uniform(1e5, 1e6), log_uniform(3e4, 3e5)),
        (0.3..1.0, 0.3..1.0, 0.3..1.0),
        (2usize..6, log_uniform(5.0, 500.0)),
        (log_uniform(1e5, 1e7), log_uniform(20.0, 2000.0)),
    )
        .prop_map(
            |((speed, root, length, mass), (ei_lag, ei_flap), taper, (blades, hub), (k, j))| {
                RotorParams {
                    speed,
                    root,
                    length,
                    mass,
                    ei_lag,
                    ei_flap,
                    taper: [taper.0, taper.1, taper.2],
                    blades,
                    hub,
                    k_dt: k,
                    j_dt: j,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// `rotordrive modes` (TMM: the blades as a branch of the tree, exact
    /// transfer matrices, Wittrick-Williams counting) on random tapered
    /// rotors on condensed drive trains against the library's zero-precone
    /// rotor (cubic FEM, Routh elimination of the spin, Hermitian solve of
    /// the first-order form): the whole spectrum below 4/rev, collective
    /// once and held-hub N - 1 times (collective flap, which does not load
    /// the hub, is the held flap mode): 8 to 16 modes per case. The FEM's
    /// 80 elements are the difference (h^4): measured up to 2.6e-7 on the
    /// highest modes, 2e-8 on the low ones, hence 1e-6 on every mode and the
    /// same count.
    #[test]
    fn modes_of_random_rotors_are_the_libraries_rotor(p in rotor_strategy()) {
        let model = common::model(&random_rotor(&p).toml());
        let blade = model.rotors[0].beams.coned(0.0).unwrap();
        meets_the_library(&p, &model, &blade, Method::Tmm, 1e-6)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// `rotordrive modes --method fem` on random preconed rotors (0.5 to 8
    /// deg) on condensed drive trains, whose frequencies come from Sturm
    /// counts on the real-form dynamic stiffness
    /// (`analysis/gyroscopic_count.rs`), against the library's rotor on the
    /// same 80-element mesh solved by the Hermitian eigenproblem of the
    /// Routh-reduced first-order form: every mode below 4/rev, collective
    /// once and held-hub N - 1 times, and the same count. Two solvers of one
    /// discretization differ by rounding only: 1.3e-9 on the Bo105's first
    /// held mode (docs/rotor.md, "Precone"); over 150 random cases 4.2e-9
    /// but one at 1.05e-8. The reference loses more where the hub is light: on the case
    /// in `rotor_precone.proptest-regressions` (hub 5 kg m^2, blades from
    /// the axis) its collective frequency of 8.853 Hz moves by 8e-9 from 40
    /// to 80 elements and by 1.2e-8 from 80 to 160 (not monotone: rounding
    /// of its Routh reduction, M_yy - c c^T / mu with a small mu), while the
    /// count and the mode shape's Rayleigh quotient agree to 2e-10 and sit
    /// 1.2e-8 from it; hence 5e-8.
    #[test]
    fn preconed_random_rotors_count_as_the_hermitian_solve(
        p in rotor_strategy(),
        degrees in 0.5..8.0_f64,
    ) {
        let model = common::model(&random_rotor(&p).toml_with_precone(degrees));
        let blade = model.rotors[0].beams.coupled.as_ref().expect("the coned blade");
        meets_the_library(&p, &model, blade, Method::Fem, 5e-8)?;
    }
}
