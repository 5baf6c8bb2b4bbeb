//! Fast fan plot: every family of a rotor model is a pencil
//! K(x) = K0 + x^2 K2 in the rotor speed ratio x with a fixed mass M, so
//! one reduced (Rayleigh-Ritz) model per family serves every speed.
//!
//! Why the pencils are affine: node speed ratios are fixed, so the
//! drive-train matrices in physical coordinates (and referred to the
//! reference node) do not change with the reference speed; a blade's
//! stiffness is EI plus the centrifugal tension, Omega^2 int m r, and (lag)
//! -Omega^2 M, all proportional to Omega^2 = x^2 Omega_ref^2. This is
//! checked numerically on the assembled matrices (K at x = 1/2 against
//! K0 + K2 / 4); a model that fails the check, has continuous shafts (whose
//! FEM mesh would have to be refined per frequency) or massless generalized
//! coordinates (M singular) takes the per-speed path.
//!
//! Families: the coupled system (drive train and collective lag,
//! [`ConstrainedSystem`], [`BLADE_ELEMENTS`] cubic elements per blade) and
//! each rotor's held-hub lag and flap blade, or, where pitch or a
//! mass-axis offset couples them (`RotorBeams::coupled`), its one held-hub
//! coupled blade (lag, flap and any torsion; the pitch, the propeller
//! moment and the offset terms are fixed or proportional to Omega^2, so it
//! is affine too, and checked as the system is); uncoupled blade torsion is
//! solved per speed as in [`super::rotor`] (a tridiagonal Sturm bisection,
//! already cheap). Each reduced model is converged by `ritz::converge`
//! until every wanted Ritz value at every speed carries a relative bound
//! of at most [`TOLERANCE`]; otherwise the whole fan takes the per-speed
//! path.
//!
//! Each family follows every mode below 1.01 x the limit at the first,
//! middle and last speed plus one guard mode, which must stay above the
//! limit at every speed (else the per-speed path); a speed where a followed
//! mode lies within `AMBIGUOUS` of the limit is solved in full. With
//! `--method tmm` the followed frequencies are the TMM's (root numbers by
//! Wittrick-Williams count, [`super::fan_correction`]), with `--method fem`
//! the reduced FEM's.
//!
//! Modes are then built, classified and labelled by the same code as the
//! per-speed path (`fem::mode_at`, `rotor::complete_with`).

use rayon::prelude::*;

use super::fan_correction::{Correction, Equation};
use super::fem::{mode_at, rigid_mode};
use super::modes::{
    check_frequency_limit, AnalysisError, BladeMotion, Method, ModalResult, Selection, SolverInfo,
};
use super::ritz::{converge, AffinePencil, Converged, ReducedPencil};
use super::rotor::complete_with;
use super::torsion_fan::TorsionFan;
use super::tracking::{entries, Entry};
use crate::assembly::constrained::{ConstrainedSystem, BLADE_ELEMENTS};
use crate::elements::rotating_beam::coupled::fem::assemble_coupled_blade;
use crate::elements::rotating_beam::coupled::CoupledBlade;
use crate::elements::rotating_beam::{assemble_blade, Bending, Blade};
use crate::linalg::symmetric::{Dense, LinalgError};
use crate::model::{Model, ShaftKind};

/// Relative bound on every eigenvalue (omega^2) the reduced models are
/// converged to: 1e-9, i.e. 5e-10 on frequency, far below the FEM
/// discretization error against the TMM (see docs/campbell.md).
pub const TOLERANCE: f64 = 1e-9;

/// Basis vectors kept from an exact solve: every eigenvector up to this
/// factor times the highest wanted eigenvalue (sqrt 2.5 = 1.6 in frequency).
const MARGIN: f64 = 2.5;

/// Cubic elements per blade of the reduced models under `--method tmm`.
/// Their discretization error (about 1e-4 on the highest UH-60A modes
/// below 10/rev) is smooth in the speed and is removed with the rest of the
/// FEM-to-TMM difference by the interpolated correction
/// ([`super::fan_correction`]), so a coarse mesh serves; `--method fem`
/// uses [`BLADE_ELEMENTS`], the per-speed FEM's own mesh.
const TMM_BLADE_ELEMENTS: usize = 24;

/// Family name suffix of a rotor's coupled held-hub blade.
const COUPLED_BLADE: &str = "coupled blade";

/// Exact (dense) solves allowed per family before giving up.
const MAX_SOLVES: usize = 10;

/// Relative departure from affinity in x^2 above which a model is not
/// treated as a pencil K0 + x^2 K2 (rounding of the assembly is ~1e-16).
const AFFINE: f64 = 1e-11;

/// Relative distance of a mode from the frequency limit below which its
/// speed is solved in full (well above the reduced models' errors).
const AMBIGUOUS: f64 = 1e-6;

/// What the reduced model of one family did.
#[derive(Clone, Debug, PartialEq)]
pub struct FamilyReport {
    /// "coupled", or `"<rotor> lag"` / `"<rotor> flap"`.
    pub name: String,
    /// Order of the full FEM pencil.
    pub order: usize,
    /// Ritz basis dimension.
    pub dimension: usize,
    /// Exact dense solves used to build the basis.
    pub exact_solves: usize,
    /// Largest relative bound on a listed eigenvalue (omega^2), all speeds.
    pub worst_relative_bound: f64,
    /// `--method tmm`: largest error of the interpolated TMM correction at
    /// its check speeds, relative on frequency.
    pub tmm_check_error: Option<f64>,
}

/// How the fast fan plot was computed.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedFan {
    /// One report per reduced family.
    pub families: Vec<FamilyReport>,
}

/// One family's pencil and its TMM frequency equation.
struct Family {
    name: String,
    pencil: AffinePencil,
    equation: Equation,
    /// Leading pairs excluded from the bound (the rigid mode).
    skip: usize,
}

/// The entries of every speed with the report, or why the fast path does not apply.
pub type FastFan = Result<(Vec<Vec<Entry>>, ReducedFan), String>;

/// The modes of every speed by the reduced models, or (`Err` inside) why
/// the fast path does not apply to this model (see the module docs).
pub fn fast_steps(
    model: &Model,
    method: Method,
    speed_ratio: &[f64],
    selection: Selection,
) -> Result<FastFan, AnalysisError> {
    let Selection::MaxFrequency(f) = selection else {
        return Ok(Err(
            "modes are selected by count, not below a frequency".into()
        ));
    };
    check_frequency_limit(f)?;
    let continuous = model
        .shafts
        .iter()
        .any(|s| matches!(s.kind, ShaftKind::Continuous { .. }));
    if model.rotors.is_empty() || speed_ratio.is_empty() {
        return Ok(Err("the model has no rotor".into()));
    }
    if continuous {
        return Ok(Err("the model has continuous shafts".into()));
    }
    if !model.planetaries.is_empty() {
        return Ok(Err(
            "the model has planetary gear sets (its TMM check needs a tree)".into(),
        ));
    }
    if model.preconed_rotor().is_some() {
        return Ok(Err(
            "a rotor has precone (the reduced models have no Coriolis terms)".into(),
        ));
    }
    let limit = 2.0 * std::f64::consts::PI * f;
    let models: Vec<Model> = speed_ratio
        .iter()
        .map(|&x| {
            let mut m = model.clone();
            m.reference.speed *= x;
            m
        })
        .collect();
    let elements = match method {
        Method::Fem => BLADE_ELEMENTS,
        Method::Tmm => TMM_BLADE_ELEMENTS,
    };
    let Some(coupled) = coupled_pencil(model, elements) else {
        return Ok(Err(
            "the coupled FEM is not K0 + x^2 K2 with a fixed mass".into()
        ));
    };
    let rigid = model.rigid_body_modes();
    let hub_speed =
        |r: usize| (model.speed_ratio[model.rotors[r].hub] * model.reference.speed).abs();
    let family = |name: String, pencil, equation, skip| Family {
        name,
        pencil,
        equation,
        skip,
    };
    let mut families = vec![family(
        "coupled".to_string(),
        coupled.1,
        Equation::Coupled,
        rigid,
    )];
    for (r, rotor) in model.rotors.iter().enumerate() {
        if let Some(blade) = &rotor.beams.coupled {
            let Some(pencil) = coupled_blade_pencil(blade, hub_speed(r), elements) else {
                return Ok(Err(format!(
                    "rotor `{}`: the coupled blade FEM is not K0 + x^2 K2",
                    rotor.name
                )));
            };
            families.push(family(
                format!("{} {COUPLED_BLADE}", rotor.name),
                pencil,
                Equation::CoupledBlade { rotor: r },
                0,
            ));
            continue;
        }
        for (bending, name) in [(Bending::Lag, "lag"), (Bending::Flap, "flap")] {
            if bending == Bending::Lag && rotor.blades < 2 {
                continue;
            }
            let blade = match bending {
                Bending::Lag => &rotor.beams.lag,
                Bending::Flap => &rotor.beams.flap,
            };
            families.push(family(
                format!("{} {name}", rotor.name),
                blade_pencil(blade, bending, hub_speed(r), elements),
                Equation::Blade { rotor: r, bending },
                0,
            ));
        }
    }
    let system = coupled.0;
    let rigid_q = rigid_mode(model, &system);
    let solved: Vec<Result<(ReducedPencil, Converged, usize), String>> = families
        .par_iter()
        .map(|fam| {
            let fail = |e: LinalgError| format!("{}: {e}", fam.name);
            let mut reduced = ReducedPencil::new(&fam.pencil).map_err(fail)?;
            if fam.skip == 1 {
                reduced.enrich(&[reduced.to_standard(&rigid_q)]);
            }
            // Modes to follow: every one below 1.01 x the limit at the first,
            // middle and last speed, and one more as a guard.
            // Their exact eigenvalues seed the basis too (`known`).
            let mut wanted = 0;
            let mut known = Vec::new();
            for s in [0, speed_ratio.len() / 2, speed_ratio.len() - 1] {
                if known.iter().any(|(k, _)| *k == s) {
                    continue;
                }
                let values = reduced.exact(speed_ratio[s]).map_err(fail)?;
                let below = values
                    .iter()
                    .filter(|&&v| v < (1.01 * limit).powi(2))
                    .count();
                wanted = wanted.max(below + 1);
                known.push((s, values));
            }
            if wanted > reduced.order() {
                return Err(format!("{}: more modes wanted than the FEM has", fam.name));
            }
            let c = converge(
                &fam.pencil,
                &mut reduced,
                speed_ratio,
                &known,
                &vec![wanted; speed_ratio.len()],
                fam.skip,
                TOLERANCE,
                MARGIN,
                MAX_SOLVES,
            )
            .map_err(fail)?;
            if c.worst.is_nan() || c.worst > TOLERANCE {
                return Err(format!(
                    "{}: reduced model reached a relative bound of {:.1e} only (dimension {})",
                    fam.name,
                    c.worst,
                    reduced.dimension()
                ));
            }
            Ok((reduced, c, wanted))
        })
        .collect();
    let solved = match solved.into_iter().collect::<Result<Vec<_>, String>>() {
        Ok(s) => s,
        Err(why) => return Ok(Err(why)),
    };
    // --method tmm: the TMM roots, by the interpolated correction.
    let corrections: Vec<Option<Correction>> = match method {
        Method::Fem => families.iter().map(|_| None).collect(),
        Method::Tmm => {
            // Families in parallel, and the speeds of each (nested).
            let built: Result<Vec<Correction>, String> = families
                .par_iter()
                .zip(&solved)
                .map(|(fam, (_, c, wanted))| {
                    let ritz = |s: usize, p: usize| c.pairs[s][p].value.max(0.0).sqrt();
                    Correction::build(
                        &models,
                        speed_ratio,
                        fam.equation,
                        fam.skip,
                        wanted - fam.skip,
                        &ritz,
                    )
                    .ok_or_else(|| format!("{}: the TMM correction did not converge", fam.name))
                })
                .collect();
            match built {
                Ok(b) => b.into_iter().map(Some).collect(),
                Err(why) => return Ok(Err(why)),
            }
        }
    };
    let report = ReducedFan {
        families: families
            .iter()
            .zip(&solved)
            .zip(&corrections)
            .map(|((fam, (reduced, c, _)), corr)| FamilyReport {
                name: fam.name.clone(),
                order: reduced.order(),
                dimension: reduced.dimension(),
                exact_solves: c.exact_solves,
                worst_relative_bound: c.worst,
                tmm_check_error: corr.as_ref().map(|c| c.check_error),
            })
            .collect(),
    };
    // Frequencies (rad/s) of the elastic modes of family `k` followed at
    // speed `s`: TMM (corrected) or FEM (Ritz) values.
    let followed = |k: usize, s: usize| -> Vec<f64> {
        let (_, c, wanted) = &solved[k];
        (families[k].skip..*wanted)
            .map(|p| {
                let w = c.pairs[s][p].value.max(0.0).sqrt();
                match &corrections[k] {
                    Some(corr) => w * (1.0 + corr.at(speed_ratio, p, s)),
                    None => w,
                }
            })
            .collect()
    };
    let all: Vec<Vec<Vec<f64>>> = (0..speed_ratio.len())
        .map(|s| (0..families.len()).map(|k| followed(k, s)).collect())
        .collect();
    // The guard mode must stay above the limit everywhere, or a mode may
    // enter the selection unseen.
    for (k, fam) in families.iter().enumerate() {
        if all
            .iter()
            .any(|row| row[k].last().is_some_and(|&w| w < limit))
        {
            return Ok(Err(format!(
                "{}: more modes below the limit than followed",
                fam.name
            )));
        }
    }
    let listed = |k: usize, s: usize| -> Vec<f64> {
        all[s][k].iter().copied().filter(|&w| w < limit).collect()
    };
    // Torsion pencils of each rotor, assembled once for every speed.
    let torsion: Vec<Option<TorsionFan>> = model
        .rotors
        .iter()
        .enumerate()
        .map(|(r, rotor)| {
            rotor
                .beams
                .torsion
                .as_ref()
                .map(|beam| TorsionFan::new(beam, hub_speed(r)))
        })
        .collect();
    let steps = (0..speed_ratio.len())
        .into_par_iter()
        .map(|s| {
            let m = &models[s];
            // A mode within the error of the limit: whether the per-speed
            // solver lists it is not decided here; solve that speed in full.
            let ambiguous = all[s]
                .iter()
                .flatten()
                .any(|&w| (w / limit - 1.0).abs() < AMBIGUOUS);
            if ambiguous {
                let params = super::ModalParams {
                    selection,
                    ..super::ModalParams::default()
                };
                return super::modes(m, method, &params).map(|r| entries(m, &r));
            }
            let (reduced, c, _) = &solved[0];
            let mut modes = Vec::new();
            if rigid == 1 {
                modes.push(mode_at(m, &system, &rigid_mode(m, &system), true, 0.0));
            }
            for (k, &omega) in listed(0, s).iter().enumerate() {
                let q = reduced.vector(&c.pairs[s][rigid + k]);
                modes.push(mode_at(m, &system, &q, false, omega));
            }
            let mut result = ModalResult {
                method,
                modes,
                warnings: Vec::new(),
                info: SolverInfo {
                    dofs: system.n,
                    ..SolverInfo::default()
                },
            };
            complete_with(
                m,
                selection,
                &mut result,
                &mut |r, motion, speed, lim, count| {
                    let find = |suffix: &str| {
                        let name = format!("{} {suffix}", m.rotors[r].name);
                        families.iter().position(|fam| fam.name == name)
                    };
                    Ok(match motion {
                        // A coupled rotor's held-hub family is asked for as lag.
                        BladeMotion::Lag => find("lag")
                            .or_else(|| find(COUPLED_BLADE))
                            .map_or_else(Vec::new, |k| listed(k, s)),
                        BladeMotion::Flap => find("flap").map_or_else(Vec::new, |k| listed(k, s)),
                        BladeMotion::Torsion => torsion[r]
                            .as_ref()
                            .map_or_else(Vec::new, |t| t.family(speed, lim, count)),
                    })
                },
            )?;
            Ok(entries(m, &result))
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    Ok(Ok((steps, report)))
}

fn dense(n: usize, triplets: &[(usize, usize, f64)]) -> Dense {
    Dense::from_triplets(n, triplets)
}

/// The coupled FEM as K0 + x^2 K2, M (with the system assembled at the
/// reference speed), or `None` if the assembled matrices are not affine in
/// x^2 or the mass does not stay fixed.
fn coupled_pencil(
    model: &Model,
    blade_elements: usize,
) -> Option<(ConstrainedSystem, AffinePencil)> {
    let at = |x: f64| {
        let mut m = model.clone();
        m.reference.speed *= x;
        let elements = vec![0; m.shafts.len()];
        ConstrainedSystem::with_blade_elements(&m, &elements, blade_elements)
    };
    let (s0, s1, s_half) = (at(0.0), at(1.0), at(0.5));
    let n = s1.n;
    if s0.n != n || s_half.n != n {
        return None;
    }
    let k = |s: &ConstrainedSystem| dense(n, &s.stiffness_triplets());
    let m = |s: &ConstrainedSystem| dense(n, &s.mass_triplets());
    let pencil = affine_pencil([k(&s0), k(&s_half), k(&s1)], [m(&s0), m(&s1)])?;
    Some((s1, pencil))
}

/// K0 + x^2 K2 and M from the stiffness at x = 0, 1/2, 1 and the mass at
/// x = 0, 1, or `None` if K departs from affinity in x^2 or M changes by
/// more than [`AFFINE`] relative.
fn affine_pencil(k: [Dense; 3], m: [Dense; 2]) -> Option<AffinePencil> {
    let [k0, k_half, k1] = k;
    let [m0, m1] = m;
    let n = k0.n();
    let k2 = Dense::from_fn(n, |i, j| k1.get(i, j) - k0.get(i, j));
    let scale = k1.max_abs().max(f64::MIN_POSITIVE);
    let affine = Dense::from_fn(n, |i, j| {
        k_half.get(i, j) - k0.get(i, j) - 0.25 * k2.get(i, j)
    });
    let mass_change = Dense::from_fn(n, |i, j| m1.get(i, j) - m0.get(i, j));
    if affine.max_abs() > AFFINE * scale || mass_change.max_abs() > AFFINE * m1.max_abs() {
        return None;
    }
    Some(AffinePencil { k0, k2, m: m1 })
}

/// A rotor's coupled blade (lag, flap and any torsion) with the hub held,
/// as K0 + x^2 K2 (x = speed / `speed`), checked as the coupled system is.
fn coupled_blade_pencil(blade: &CoupledBlade, speed: f64, elements: usize) -> Option<AffinePencil> {
    let at = |x: f64| assemble_coupled_blade(blade, x * speed, elements);
    let (b0, b_half, b1) = (at(0.0), at(0.5), at(1.0));
    let n = b1.mass.len();
    let full = |a: &[Vec<f64>]| Dense::from_fn(n, |i, j| a[i][j]);
    affine_pencil(
        [
            full(&b0.stiffness),
            full(&b_half.stiffness),
            full(&b1.stiffness),
        ],
        [full(&b0.mass), full(&b1.mass)],
    )
}

/// One blade with its hub held, as K0 + x^2 K2 (x = speed / `speed`).
fn blade_pencil(blade: &Blade, bending: Bending, speed: f64, elements: usize) -> AffinePencil {
    let b0 = assemble_blade(blade, bending, 0.0, elements);
    let b1 = assemble_blade(blade, bending, speed, elements);
    let n = b1.mass.len();
    AffinePencil {
        k0: Dense::from_fn(n, |i, j| b0.stiffness[i][j]),
        k2: Dense::from_fn(n, |i, j| b1.stiffness[i][j] - b0.stiffness[i][j]),
        m: Dense::from_fn(n, |i, j| b1.mass[i][j]),
    }
}
