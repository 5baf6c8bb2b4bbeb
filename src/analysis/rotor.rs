//! The full spectrum of a model with rotors, and what each mode is.
//!
//! Only the collective pattern of a rotor's N blades (all blades alike)
//! loads the shaft; the solvers couple it with the drive train (seed 001,
//! Table 3). Every other pattern cancels at the hub, so each blade mode
//! with the hub held is also a mode of the whole system:
//!
//! - lag: the N - 1 non-collective (cyclic) copies of every held-hub lag mode;
//! - flap and torsion: all N copies (one collective, N - 1 cyclic), since the
//!   torsional drive train does not take out-of-plane or pitch loads here;
//! - a pitched blade whose lag and flap are coupled (`rotor_coupled`):
//!   one bending family in place of lag and flap, N - 1 cyclic copies, each
//!   mode called lag or flap by its blades' kinetic energy; all its collective
//!   modes couple with the drive train. Torsion stays uncoupled.
//!
//! Each family is computed by the same method as the coupled modes: the
//! TMM uses the blade transfer matrices (exact to rounding), the FEM the
//! cubic beam elements. Torsion uses linear elements with Sturm bisection
//! and Richardson extrapolation in both.
//!
//! Classification of a coupled mode: its blades' share of the modal
//! inertia (their total motion). Above [`BLADE_SHARE`] the mode is collective
//! lag; it is labelled `RD_L<k>` when the blades carry more of it than any
//! drive-train node (`L<k>` when the hub is held), otherwise `RD_<node>` after
//! the node that does (`RD_E` for an `engine` tag, `RD_TR` for a tail rotor).

use super::modes::{
    AnalysisError, BladeMotion, Method, ModalResult, Mode, ModeKind, RotorSymmetry, Selection,
};
use super::rotor_coupled::{
    blade_parts, coupled_family, held_count, hub_stiffness, CollectiveMotion, Deflection,
    MotionSplit,
};
use super::sturm::Tridiagonal;
use super::tracking::tracking_shape;
use crate::assembly::constrained::BLADE_ELEMENTS;
use crate::elements::rotating_beam::{
    assemble_blade, blade_frequencies, clamped_modes_below, Bending, Blade,
};
use crate::elements::rotor::{torsion_matrices, TorsionBeam};
use crate::linalg::symmetric::{symmetric_definite_eigenvalues, Dense};
use crate::model::Model;

/// Blade share of the modal inertia above which a coupled mode counts as
/// collective lag (1 %: drive-train modes with the hub nearly at rest stay
/// drive-train modes, every mode that turns the rotor is collective).
pub const BLADE_SHARE: f64 = 0.01;

/// Relative departure of the blades' effective inertia from their rigid
/// inertia above which a collective mode is called a lag mode (`RD_L<k>`)
/// rather than after its dominant drive-train node: 5 %.
pub const DEFORMATION: f64 = 0.05;

/// Linear torsion elements of the coarse mesh; the fine one has twice as many.
pub(crate) const TORSION_ELEMENTS: usize = 200;

/// Add the blade families of every rotor to `result`, classify and label
/// every mode, and sort by frequency.
pub fn complete(
    model: &Model,
    method: Method,
    selection: Selection,
    result: &mut ModalResult,
) -> Result<(), AnalysisError> {
    complete_with(
        model,
        selection,
        result,
        &mut |rotor, motion, speed, limit, count| {
            held_hub_family(method, &model.rotors[rotor], motion, speed, limit, count)
        },
    )
}

/// Held-hub frequencies (rad/s) of one blade family of a rotor: every one
/// below `limit` (rad/s), or the first `count`. Arguments: rotor index,
/// motion, rotor speed (rad/s), limit, count.
pub(crate) type FamilySolver<'a> =
    dyn FnMut(usize, BladeMotion, f64, Option<f64>, usize) -> Result<Vec<f64>, AnalysisError> + 'a;

/// The blade families of a rotor by the standard per-speed solvers.
fn held_hub_family(
    method: Method,
    rotor: &crate::model::Rotor,
    motion: BladeMotion,
    speed: f64,
    limit: Option<f64>,
    count: usize,
) -> Result<Vec<f64>, AnalysisError> {
    match (motion, &rotor.beams.coupled) {
        (BladeMotion::Lag, Some(coupled)) => coupled_family(method, coupled, speed, limit, count),
        // Coupled flap is part of the family above.
        (BladeMotion::Flap, Some(_)) => Ok(Vec::new()),
        (BladeMotion::Lag, None) => {
            bending_family(method, &rotor.beams.lag, Bending::Lag, speed, limit, count)
        }
        (BladeMotion::Flap, None) => bending_family(
            method,
            &rotor.beams.flap,
            Bending::Flap,
            speed,
            limit,
            count,
        ),
        // Torsion coupled to bending by a mass-axis offset is part of the family above.
        (BladeMotion::Torsion, Some(c)) if c.torsion().is_some() => Ok(Vec::new()),
        (BladeMotion::Torsion, _) => Ok(match &rotor.beams.torsion {
            Some(beam) => torsion_family(beam, speed, limit, count),
            None => Vec::new(),
        }),
    }
}

/// [`complete`] with the blade families from `families` (the fast fan
/// plot supplies its reduced-model frequencies here).
pub(crate) fn complete_with(
    model: &Model,
    selection: Selection,
    result: &mut ModalResult,
    solve_family: &mut FamilySolver<'_>,
) -> Result<(), AnalysisError> {
    let limit = match selection {
        Selection::MaxFrequency(f) => Some(2.0 * std::f64::consts::PI * f),
        Selection::Count(_) => None,
    };
    let count = match selection {
        Selection::Count(n) => n,
        Selection::MaxFrequency(_) => 0,
    };
    // Built once per coupled rotor: its held-hub family, and the coupled FEM
    // that tells lag, flap and torsion apart (it needs the family).
    let mut coupled_families: Vec<Option<Vec<f64>>> = Vec::new();
    let mut splits: Vec<Option<MotionSplit>> = Vec::new();
    for (index, r) in model.rotors.iter().enumerate() {
        let speed = (model.speed_ratio[r.hub] * model.reference.speed).abs();
        let family = match &r.beams.coupled {
            Some(_) => Some(solve_family(index, BladeMotion::Lag, speed, limit, count)?),
            None => None,
        };
        splits.push(r.beams.coupled.as_ref().map(|c| {
            MotionSplit::new(c, speed).with_held_frequencies(family.as_deref().unwrap_or(&[]))
        }));
        coupled_families.push(family);
    }
    classify_coupled(model, &splits, &mut result.modes);
    if model.rotors.is_empty() {
        return Ok(());
    }
    let mut extra = Vec::new();
    for (index, rotor) in model.rotors.iter().enumerate() {
        let speed = (model.speed_ratio[rotor.hub] * model.reference.speed).abs();
        let n = rotor.blades;
        // A coupled blade's lag family holds its flap modes too, and its
        // torsion modes when a mass-axis offset couples them (see rotor_coupled).
        let split = splits[index].as_ref();
        let coupled = rotor.beams.coupled.as_ref();
        let flap_copies = if coupled.is_some() { 0 } else { n };
        let torsion_copies = if coupled.is_some_and(|c| c.torsion().is_some()) {
            0
        } else {
            n
        };
        let families = [
            (BladeMotion::Lag, n - 1, 0),
            (BladeMotion::Flap, flap_copies, 1),
            (BladeMotion::Torsion, torsion_copies, 1),
        ];
        for (family, copies, collective_copies) in families {
            if copies == 0 {
                continue;
            }
            let omegas = match (&coupled_families[index], family) {
                (Some(cached), BladeMotion::Lag) => cached.clone(),
                _ => solve_family(index, family, speed, limit, count)?,
            };
            // Held-hub modes numbered per motion: lag, flap, torsion.
            let mut index_of = [0usize; 3];
            for omega in omegas.iter() {
                if !omega.is_finite() {
                    return Err(AnalysisError::NonFinite {
                        what: "a blade natural frequency",
                    });
                }
                if *omega == 0.0 {
                    result.warnings.push(format!(
                        "rotor `{}`: the {} hinge has no spring and the rotor does not turn: its rigid blade motion is a mechanism and is not listed",
                        rotor.name,
                        family.name()
                    ));
                    // Counted, as the mode is: the next one keeps its number.
                    index_of[motion_index(family)] += 1;
                    continue;
                }
                let (motion, held_mode) = match (split, family) {
                    (Some(s), BladeMotion::Lag) => {
                        let (motion, x) = s.held(*omega);
                        (motion, Some(x))
                    }
                    _ => (family, None),
                };
                let k = &mut index_of[motion_index(motion)];
                *k += 1;
                let (letter, k) = (letter(motion), *k);
                for copy in 0..copies {
                    let symmetry = if copy < collective_copies {
                        RotorSymmetry::Collective
                    } else {
                        RotorSymmetry::Cyclic
                    };
                    let mut mode = blade_mode(
                        model,
                        *omega,
                        ModeKind {
                            rotor: Some(index),
                            blade_motion: Some(motion),
                            symmetry: Some(symmetry),
                            label: format!("{letter}{k}"),
                        },
                    );
                    if let Some(x) = &held_mode {
                        let blades = CollectiveMotion {
                            motion,
                            drive_train_at_rest: true,
                            deflection: Deflection::Held(x.clone()),
                        };
                        let motions = only_rotor(model.rotors.len(), index, &blades);
                        mode.tracking_shape = Some(mode_tracking(model, &splits, &motions, None));
                    }
                    extra.push(mode);
                }
            }
        }
    }
    result.modes.extend(extra);
    // Stable: coupled modes stay ahead of blade modes at equal frequency.
    result
        .modes
        .sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    if let Selection::Count(n) = selection {
        let rigid = result.modes.iter().filter(|m| m.rigid).count();
        result.modes.truncate(rigid + n);
    }
    Ok(())
}

/// Held-hub bending frequencies (rad/s) of one blade: every one below
/// `limit`, or the first `count`.
fn bending_family(
    method: Method,
    blade: &Blade,
    bending: Bending,
    speed: f64,
    limit: Option<f64>,
    count: usize,
) -> Result<Vec<f64>, AnalysisError> {
    match method {
        Method::Tmm => {
            let wanted = match limit {
                Some(w) => clamped_modes_below(blade, bending, speed, w),
                None => count,
            };
            Ok(blade_frequencies(blade, bending, speed, wanted))
        }
        Method::Fem => {
            let m = assemble_blade(blade, bending, speed, BLADE_ELEMENTS);
            let n = m.mass.len();
            let triplets = |a: &[Vec<f64>]| -> Vec<(usize, usize, f64)> {
                (0..n)
                    .flat_map(|i| (0..n).map(move |j| (i, j)))
                    .map(|(i, j)| (i, j, a[i][j]))
                    .collect()
            };
            let k = Dense::from_triplets(n, &triplets(&m.stiffness));
            let mm = Dense::from_triplets(n, &triplets(&m.mass));
            let values = symmetric_definite_eigenvalues(&k, &mm)
                .map_err(|_| AnalysisError::EigenSolver { dofs: n })?;
            let omegas = values.iter().map(|l| l.max(0.0).sqrt());
            Ok(match limit {
                Some(w) => omegas.filter(|&o| o < w).collect(),
                None => omegas.take(count).collect(),
            })
        }
    }
}

/// Torsion frequencies (rad/s): Sturm bisection on two meshes and
/// Richardson extrapolation (linear elements converge as h^2).
pub(crate) fn torsion_family(
    beam: &TorsionBeam,
    speed: f64,
    limit: Option<f64>,
    count: usize,
) -> Vec<f64> {
    let (coarse, fine) = (
        torsion_pencil(beam, speed, TORSION_ELEMENTS),
        torsion_pencil(beam, speed, 2 * TORSION_ELEMENTS),
    );
    torsion_frequencies(&coarse, &fine, limit, count)
}

/// The torsion pencil of `beam` at rotor speed `speed` on `elements` linear elements.
pub(crate) fn torsion_pencil(beam: &TorsionBeam, speed: f64, elements: usize) -> Tridiagonal {
    let (kd, ko, md, mo) = torsion_matrices(beam, speed, elements);
    Tridiagonal {
        k_diagonal: kd,
        k_off: ko,
        m_diagonal: md,
        m_off: mo,
    }
}

/// [`torsion_family`] from its two pencils: `coarse` on
/// [`TORSION_ELEMENTS`] elements, `fine` on twice as many.
pub(crate) fn torsion_frequencies(
    coarse: &Tridiagonal,
    fine: &Tridiagonal,
    limit: Option<f64>,
    count: usize,
) -> Vec<f64> {
    // FE eigenvalues lie above the exact ones: count on the fine mesh a
    // little above the limit, then filter the extrapolated values.
    let wanted = match limit {
        Some(w) => fine.count_below((1.01 * w).powi(2)),
        None => count,
    };
    // The coarse eigenvalues start the fine ones' brackets (the counts
    // still decide which eigenvalue each bracket holds).
    let a = coarse.lowest(wanted);
    let b = fine.lowest_near(wanted, &a);
    a.iter()
        .zip(b)
        .map(|(c, f)| ((4.0 * f - c) / 3.0).max(0.0).sqrt())
        .filter(|&o| limit.map_or(true, |w| o < w))
        .collect()
}

/// A mode in which only blades move (the rotor is named in `kind`).
fn blade_mode(model: &Model, omega: f64, kind: ModeKind) -> Mode {
    let n = model.nodes.len();
    Mode {
        frequency_hz: omega / (2.0 * std::f64::consts::PI),
        rigid: false,
        shape: vec![0.0; n],
        shape_own_speed: vec![0.0; n],
        shaft_torque: vec![[0.0, 0.0]; model.shafts.len()],
        gear_torque: model
            .gears
            .iter()
            .map(|g| g.mesh_stiffness.map(|_| 0.0))
            .collect(),
        modal_inertia: 0.0,
        planet_spin: vec![0.0; model.planetaries.len()],
        // The drive train is at rest: nothing of the modal inertia is referred to it.
        rotor_inertia: vec![0.0; model.rotors.len()],
        kind,
        tracking_shape: None,
    }
}

/// What the blades of each of `rotors` rotors do in a mode in which only
/// rotor `r`'s blades move, as `blades`.
fn only_rotor(rotors: usize, r: usize, blades: &CollectiveMotion) -> Vec<Option<CollectiveMotion>> {
    (0..rotors)
        .map(|i| (i == r).then(|| blades.clone()))
        .collect()
}

/// The tracking shape of a mode of a model with coupled rotors: its
/// drive-train shape (`None` where the drive train is at rest) and what
/// each coupled rotor's blades do (see [`super::rotor_coupled::blade_parts`]).
fn mode_tracking(
    model: &Model,
    splits: &[Option<MotionSplit>],
    motions: &[Option<CollectiveMotion>],
    mode: Option<&Mode>,
) -> Vec<f64> {
    let refs: Vec<Option<&CollectiveMotion>> = motions.iter().map(Option::as_ref).collect();
    let hub_angle = |r: usize| mode.map_or(0.0, |m| m.shape_own_speed[model.rotors[r].hub]);
    let (parts, drive) = blade_parts(model, splits, &refs, hub_angle);
    match mode.filter(|_| drive) {
        Some(m) => tracking_shape(model, &m.shape, &m.rotor_inertia, &parts),
        None => tracking_shape(
            model,
            &vec![0.0; model.nodes.len()],
            &vec![0.0; model.rotors.len()],
            &parts,
        ),
    }
}

/// Label the modes the solver coupled with the drive train.
fn classify_coupled(model: &Model, splits: &[Option<MotionSplit>], modes: &mut [Mode]) {
    // Collective modes numbered per rotor and motion (lag, flap, torsion).
    let mut index = vec![[0usize; 3]; model.rotors.len()];
    // What the blades of rotor r do in a collective mode at omega.
    let motion_of = |r: usize, omega: f64, held: bool| -> CollectiveMotion {
        match &splits[r] {
            Some(s) if held => {
                let (motion, x) = s.held(omega);
                CollectiveMotion {
                    motion,
                    drive_train_at_rest: false,
                    deflection: Deflection::Held(x),
                }
            }
            Some(s) => s.collective(omega),
            None => CollectiveMotion {
                motion: BladeMotion::Lag,
                drive_train_at_rest: false,
                deflection: Deflection::PerHubRotation(Vec::new()),
            },
        }
    };
    let coupled = splits.iter().any(Option::is_some);
    // The next number of a collective mode of rotor r with this motion.
    let mut number = |r: usize, motion: BladeMotion| -> usize {
        let k = &mut index[r][motion_index(motion)];
        *k += 1;
        *k
    };
    let mut drive_train_index = 0;
    let mut seen: Vec<String> = Vec::new();
    for mode in modes.iter_mut() {
        if mode.rigid {
            mode.kind.label = "rigid".to_string();
            continue;
        }
        if let Some(r) = held_hub_pole(model, mode) {
            // The TMM has no blade DOFs: at a held-hub blade frequency (a J0
            // pole) the tree is at rest and its inverse-iteration vector is
            // meaningless; the mode is the rotor's collective lag (or flap, pitched).
            let omega = 2.0 * std::f64::consts::PI * mode.frequency_hz;
            let blades = motion_of(r, omega, true);
            let k = number(r, blades.motion);
            drive_train_at_rest(mode, r, blades.motion, k);
            let motions = only_rotor(model.rotors.len(), r, &blades);
            mode.tracking_shape = Some(mode_tracking(model, splits, &motions, None));
            continue;
        }
        let omega = 2.0 * std::f64::consts::PI * mode.frequency_hz;
        // What each coupled rotor's blades do at this frequency. A held-hub
        // blade mode that does not load the hub (flap and torsion of an
        // unpitched blade with a mass-axis offset, flap at a quarter turn of
        // pitch) leaves the drive train at rest: the solver's drive-train
        // shape there is rounding (the TMM meets it as a pole), so it cannot
        // tell which rotor the mode belongs to; the blades can.
        let motions: Vec<Option<CollectiveMotion>> = (0..model.rotors.len())
            .map(|r| {
                let held = model.nodes[model.rotors[r].hub].fixed;
                splits[r].as_ref().map(|_| motion_of(r, omega, held))
            })
            .collect();
        if let Some((r, m)) = motions
            .iter()
            .enumerate()
            .find_map(|(r, m)| m.as_ref().filter(|m| m.drive_train_at_rest).map(|m| (r, m)))
        {
            let k = number(r, m.motion);
            drive_train_at_rest(mode, r, m.motion, k);
            let only = only_rotor(motions.len(), r, m);
            mode.tracking_shape = Some(mode_tracking(model, splits, &only, None));
            continue;
        }
        let total = mode.modal_inertia.abs().max(f64::MIN_POSITIVE);
        let best_rotor = mode
            .rotor_inertia
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, &v)| (i, v / total));
        let (node, _) = dominant_node(model, mode, total);
        mode.kind = match best_rotor {
            Some((r, share)) if share >= BLADE_SHARE => {
                let hub = model.rotors[r].hub;
                let held = model.nodes[hub].fixed;
                let blades = motions[r]
                    .clone()
                    .unwrap_or_else(|| motion_of(r, omega, held));
                // A flap- or torsion-dominated mode is a blade mode even when
                // its blades' in-plane inertia is nearly rigid (weak coupling).
                let flap = blades.motion == BladeMotion::Flap;
                let out_of_plane = blades.motion != BladeMotion::Lag;
                let deforms = || blades_deform(model, splits[r].as_ref(), mode, r);
                let (motion, label) = if held || out_of_plane || deforms() {
                    let motion = blades.motion;
                    let k = number(r, motion);
                    // RD_ marks collective lag and torsion on a free hub
                    // (seed 001: RD_L1, RD_T1); a coupled rotor's collective
                    // flap keeps its blade label.
                    let prefix = if held || flap { "" } else { "RD_" };
                    (motion, format!("{prefix}{}{k}", letter(motion)))
                } else {
                    let label = unique(&mut seen, format!("RD_{}", node_code(model, node)));
                    (BladeMotion::Lag, label)
                };
                ModeKind {
                    rotor: Some(r),
                    blade_motion: Some(motion),
                    symmetry: Some(RotorSymmetry::Collective),
                    label,
                }
            }
            _ if !model.rotors.is_empty() => ModeKind {
                label: unique(&mut seen, format!("RD_{}", node_code(model, node))),
                ..ModeKind::default()
            },
            _ => {
                drive_train_index += 1;
                ModeKind {
                    label: format!("DT{drive_train_index}"),
                    ..ModeKind::default()
                }
            }
        };
        if coupled {
            let shape = mode_tracking(model, splits, &motions, Some(&*mode));
            mode.tracking_shape = Some(shape);
        }
    }
}

/// Make `mode` the collective blade mode number `k` of rotor `r` with the
/// drive train at rest: its shape, torques and modal inertia are zero.
fn drive_train_at_rest(mode: &mut Mode, r: usize, motion: BladeMotion, k: usize) {
    mode.shape.iter_mut().for_each(|x| *x = 0.0);
    mode.shape_own_speed.iter_mut().for_each(|x| *x = 0.0);
    mode.shaft_torque.iter_mut().for_each(|t| *t = [0.0, 0.0]);
    mode.gear_torque.iter_mut().flatten().for_each(|t| *t = 0.0);
    mode.modal_inertia = 0.0;
    mode.kind = ModeKind {
        rotor: Some(r),
        blade_motion: Some(motion),
        symmetry: Some(RotorSymmetry::Collective),
        label: format!("{}{k}", letter(motion)),
    };
}

/// The held-hub rotor whose blade lag frequency this mode is, if the solver
/// carried no blade motion for it (TMM: the hub is clamped, so the blade
/// branch enters only through its poles).
fn held_hub_pole(model: &Model, mode: &Mode) -> Option<usize> {
    let omega = 2.0 * std::f64::consts::PI * mode.frequency_hz;
    model.rotors.iter().enumerate().position(|(r, rotor)| {
        model.nodes[rotor.hub].fixed && mode.rotor_inertia[r] == 0.0 && {
            let speed = (model.speed_ratio[rotor.hub] * model.reference.speed).abs();
            let count = |w: f64| held_count(rotor, speed, w);
            count(omega * (1.0 + 1e-7)) > count(omega * (1.0 - 1e-7))
        }
    })
}

/// Whether the blades of rotor `r` deform in the mode rather than turn
/// rigidly with the hub: their effective inertia at the mode's frequency,
/// D(omega) / (-omega^2) from the blade's hub dynamic stiffness, departs from
/// the rigid inertia int m r^2 by more than [`DEFORMATION`]. A preconed
/// blade's D(omega) is its shape FEM's, Coriolis terms included.
fn blades_deform(model: &Model, split: Option<&MotionSplit>, mode: &Mode, r: usize) -> bool {
    let rotor = &model.rotors[r];
    let speed = (model.speed_ratio[rotor.hub] * model.reference.speed).abs();
    let omega = 2.0 * std::f64::consts::PI * mode.frequency_hz;
    let w2 = omega * omega;
    let inboard = rotor.beams.inboard_inertia;
    let preconed = split.filter(|_| rotor.precone != 0.0);
    let (stiffness, axis_inertia) = match preconed {
        Some(s) => (
            s.preconed_hub_stiffness(omega).unwrap_or(f64::NAN),
            s.axis_inertia(),
        ),
        None => (
            hub_stiffness(rotor, speed, omega),
            rotor.beams.lag.axis_inertia(),
        ),
    };
    let rigid = axis_inertia + inboard;
    let effective = (stiffness - w2 * inboard) / -w2;
    let departure = (effective / rigid - 1.0).abs();
    departure > DEFORMATION || departure.is_nan()
}

/// Index of a blade motion in per-motion counters: lag, flap, torsion.
fn motion_index(motion: BladeMotion) -> usize {
    match motion {
        BladeMotion::Lag => 0,
        BladeMotion::Flap => 1,
        BladeMotion::Torsion => 2,
    }
}

/// The label letter of a blade motion.
fn letter(motion: BladeMotion) -> &'static str {
    match motion {
        BladeMotion::Lag => "L",
        BladeMotion::Flap => "F",
        BladeMotion::Torsion => "T",
    }
}

/// The node with the largest share of the modal inertia (reduced: J s^2 phi^2).
fn dominant_node(model: &Model, mode: &Mode, total: f64) -> (usize, f64) {
    model
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let s = model.speed_ratio[i];
            (i, n.inertia * s * s * mode.shape[i] * mode.shape[i] / total)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0))
}

/// Short code of a node for labels: E (engine tag), TR (tail rotor tag or a
/// name containing "tail"), else its name.
fn node_code(model: &Model, node: usize) -> String {
    let n = &model.nodes[node];
    let tagged = |words: &[&str]| {
        n.tags.iter().any(|t| {
            let t = t.to_lowercase().replace(['_', '-'], " ");
            words.iter().any(|w| t == *w)
        })
    };
    if tagged(&["engine"]) {
        "E".to_string()
    } else if tagged(&["tail rotor", "tail"]) || n.name.to_lowercase().contains("tail") {
        "TR".to_string()
    } else {
        n.name.clone()
    }
}

/// `label`, or `label2`, `label3` ... if already used.
fn unique(seen: &mut Vec<String>, label: String) -> String {
    let mut out = label.clone();
    let mut k = 1;
    while seen.contains(&out) {
        k += 1;
        out = format!("{label}{k}");
    }
    seen.push(out.clone());
    out
}
