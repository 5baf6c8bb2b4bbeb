//! Following modes through a sequence of solutions (rotor speeds, parameter
//! values) by their shapes: the mass-weighted modal assurance criterion
//! (MAC) for modes the drive train takes part in, the label for blade-only
//! modes (their families never exchange shapes: flap, lag and torsion are
//! uncoupled in the blade model) and for flap- and torsion-dominated modes. A
//! pitched rotor's collective flap (and, with a mass-axis offset, torsion)
//! loads the hub, but so weakly that its drive-train shape is small beside
//! its blades' share, and every such mode would look alike to the MAC; its
//! label (numbered by frequency within its motion) follows it.
//! Where the blades' shapes are known (rotors whose pitch or mass-axis
//! offset couples lag, flap and torsion: the mode's tracking shape), the
//! MAC takes them with the drive train's, so that a line follows its mode
//! through a veering, where the dominant motion changes.

use super::modes::{BladeMotion, ModalResult, RotorSymmetry};
use crate::model::Model;

/// A distinct mode of one solution: repeated modes listed once.
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Label of the mode (see [`super::rotor`]).
    pub label: String,
    /// Blade motion, if any.
    pub blade_motion: Option<BladeMotion>,
    /// Blade pattern, if any.
    pub symmetry: Option<RotorSymmetry>,
    /// Rotor index, if blades move.
    pub rotor: Option<usize>,
    /// How many modes share this frequency and kind.
    pub multiplicity: usize,
    /// Mass-weighted shape: sqrt(J_red) phi per node, then sqrt(blade inertia) per rotor.
    weighted: Vec<f64>,
    /// The same with the blades' shapes in place of their inertia, where
    /// they are known (models with coupled rotors: the mode's tracking shape).
    with_blades: Option<Vec<f64>>,
}

/// A tracked mode across the sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Label (at the step closest to the nominal one where the line exists).
    pub label: String,
    /// Blade motion, if any.
    pub blade_motion: Option<BladeMotion>,
    /// Blade pattern, if any.
    pub symmetry: Option<RotorSymmetry>,
    /// Rotor index, if blades move.
    pub rotor: Option<usize>,
    /// Largest multiplicity along the line.
    pub multiplicity: usize,
    /// Frequency at each step, Hz (`None` where the mode is outside the selection).
    pub frequency_hz: Vec<Option<f64>>,
}

/// Distinct elastic modes of one result.
pub fn entries(model: &Model, result: &ModalResult) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for m in result.modes.iter().filter(|m| !m.rigid) {
        if let Some(last) = out.last_mut() {
            let same_kind = last.label == m.kind.label
                && last.blade_motion == m.kind.blade_motion
                && last.symmetry == m.kind.symmetry
                && last.rotor == m.kind.rotor;
            let close = (last.frequency_hz - m.frequency_hz).abs()
                <= 1e-9 * m.frequency_hz.abs().max(f64::MIN_POSITIVE);
            if same_kind && close {
                last.multiplicity += 1;
                continue;
            }
        }
        out.push(Entry {
            frequency_hz: m.frequency_hz,
            label: m.kind.label.clone(),
            blade_motion: m.kind.blade_motion,
            symmetry: m.kind.symmetry,
            rotor: m.kind.rotor,
            multiplicity: 1,
            weighted: tracking_shape(model, &m.shape, &m.rotor_inertia, &[]),
            with_blades: m.tracking_shape.clone(),
        });
    }
    out
}

/// The shape a mode is followed by: sqrt(J_red) phi per node, then for each
/// rotor its blades' part `blades[r]` where given (coupled rotors, see
/// `rotor_coupled::blade_parts`), else the square root of the blades'
/// share of the modal inertia.
pub(crate) fn tracking_shape(
    model: &Model,
    shape: &[f64],
    rotor_inertia: &[f64],
    blades: &[Option<Vec<f64>>],
) -> Vec<f64> {
    let mut v: Vec<f64> = model
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.inertia.max(0.0)).sqrt() * model.speed_ratio[i].abs() * shape[i])
        .collect();
    for (r, inertia) in rotor_inertia.iter().enumerate() {
        match blades.get(r) {
            Some(Some(part)) => v.extend(part),
            _ => v.push(inertia.max(0.0).sqrt()),
        }
    }
    v
}

/// How alike two modes of neighbouring steps are, in [0, 1].
fn similarity(a: &Entry, b: &Entry) -> f64 {
    if let (Some(x), Some(y)) = (&a.with_blades, &b.with_blades) {
        return shape_similarity(a, b, x, y);
    }
    if a.blade_motion != b.blade_motion || a.symmetry != b.symmetry || a.rotor != b.rotor {
        return 0.0;
    }
    let na: f64 = a.weighted.iter().map(|x| x * x).sum();
    let nb: f64 = b.weighted.iter().map(|x| x * x).sum();
    if matches!(
        a.blade_motion,
        Some(BladeMotion::Flap | BladeMotion::Torsion)
    ) {
        return if a.label == b.label { 1.0 } else { 0.0 };
    }
    if na == 0.0 || nb == 0.0 {
        // Blade-only modes: the family and order are the identity.
        return if na == nb && a.label == b.label {
            1.0
        } else {
            0.0
        };
    }
    mac(&a.weighted, &b.weighted)
}

/// [`similarity`] of two modes whose blades' shapes are known: the MAC of
/// their whole shapes, drive train and blades, whatever motion dominates
/// (where a pitched blade's lag and flap veer, the dominant motion changes
/// along one mode). Cyclic modes are followed among the cyclic modes of
/// their rotor; collective and drive-train modes among each other (one
/// coupled system).
fn shape_similarity(a: &Entry, b: &Entry, x: &[f64], y: &[f64]) -> f64 {
    let class = |e: &Entry| match e.symmetry {
        Some(RotorSymmetry::Cyclic) => Some(e.rotor),
        _ => None,
    };
    if class(a) != class(b) {
        return 0.0;
    }
    mac(x, y)
}

/// Modal assurance criterion of two weighted shapes (0 if either is zero).
fn mac(a: &[f64], b: &[f64]) -> f64 {
    let na: f64 = a.iter().map(|x| x * x).sum();
    let nb: f64 = b.iter().map(|x| x * x).sum();
    if na == 0.0 || nb == 0.0 {
        return 0.0;
    }
    let dot: f64 = a.iter().zip(b).map(|(x, y)| x * y).sum();
    dot * dot / (na * nb)
}

/// Follow the entries of each step into lines. `nominal` is the step whose
/// labels name the lines (the first step a line exists at otherwise).
pub fn track(steps: &[Vec<Entry>], nominal: usize) -> Vec<Line> {
    let n_steps = steps.len();
    let mut lines: Vec<(Line, Option<usize>)> = Vec::new(); // (line, entry index at previous step)
    let mut label_step: Vec<usize> = Vec::new();
    for (s, current) in steps.iter().enumerate() {
        let mut taken = vec![false; current.len()];
        let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::new();
        if s > 0 {
            let previous = &steps[s - 1];
            for (l, (_, prev)) in lines.iter().enumerate() {
                let Some(p) = prev else { continue };
                for (j, e) in current.iter().enumerate() {
                    let sim = similarity(&previous[*p], e);
                    if sim > 0.1 {
                        let df = (previous[*p].frequency_hz - e.frequency_hz).abs()
                            / e.frequency_hz.abs().max(f64::MIN_POSITIVE);
                        pairs.push((sim, df, l, j));
                    }
                }
            }
        }
        // Greedy: most similar first, then nearest in frequency.
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.total_cmp(&b.1)));
        let mut continued = vec![false; lines.len()];
        for (_, _, l, j) in pairs {
            if continued[l] || taken[j] {
                continue;
            }
            continued[l] = true;
            taken[j] = true;
            let e = &current[j];
            let line = &mut lines[l].0;
            line.frequency_hz[s] = Some(e.frequency_hz);
            line.multiplicity = line.multiplicity.max(e.multiplicity);
            if s.abs_diff(nominal) < label_step[l].abs_diff(nominal) {
                line.label = e.label.clone();
                line.blade_motion = e.blade_motion;
                line.symmetry = e.symmetry;
                line.rotor = e.rotor;
                label_step[l] = s;
            }
            lines[l].1 = Some(j);
        }
        for (l, c) in continued.iter().enumerate() {
            if !c {
                lines[l].1 = None;
            }
        }
        for (j, e) in current.iter().enumerate().filter(|(j, _)| !taken[*j]) {
            let mut frequency_hz = vec![None; n_steps];
            frequency_hz[s] = Some(e.frequency_hz);
            lines.push((
                Line {
                    label: e.label.clone(),
                    blade_motion: e.blade_motion,
                    symmetry: e.symmetry,
                    rotor: e.rotor,
                    multiplicity: e.multiplicity,
                    frequency_hz,
                },
                Some(j),
            ));
            label_step.push(s);
        }
    }
    let mut out: Vec<Line> = lines.into_iter().map(|(l, _)| l).collect();
    // Order by frequency at the naming step.
    out.sort_by(|a, b| {
        let key = |l: &Line| {
            l.frequency_hz
                .iter()
                .flatten()
                .next()
                .copied()
                .unwrap_or(0.0)
        };
        key(a).total_cmp(&key(b))
    });
    out
}
