//! Parameter sweeps: one model value varied over a list, modes followed by
//! shape (seed 001 Figs. 7, 8, 10, 11, 16, 17).
//!
//! A value is named by a path: `node.<name>.inertia`,
//! `shaft.<name>.stiffness`, `gear.<name>.mesh_stiffness`, `reference.speed`
//! (rad/s), `rotor.<name>.lag_hinge.spring`, `rotor.<name>.flap_hinge.spring`,
//! `rotor.<name>.pitch` (collective, rad: lag-flap coupling of the sections),
//! `rotor.<name>.precone` (rad: lag, flap and the hub coupled by Coriolis,
//! solved by the FEM),
//! `rotor.<name>.mass_offset` (m, the same chordwise mass-axis offset on every
//! section: torsion coupled with bending), or a scale factor on every section of a rotor: `rotor.<name>.ei_lag_scale`,
//! `ei_flap_scale`, `mass_scale`. The limits are part of the range: an
//! infinite inertia holds the node (`fixed`), an infinite stiffness makes the
//! connection rigid (an ideal 1:1 coupling, or an ideal mesh), a zero
//! stiffness cuts it (the part no longer connected to the reference node is
//! dropped; seed 001's "free-free" limit).

use rayon::prelude::*;

use super::modes::{AnalysisError, Method, ModalParams, Selection};
use super::tracking::{entries, track, Line};
use crate::elements::rotor::{Attachment, RotorBeams};
use crate::model::{Gear, Model, NodeId};

/// What a sweep varies.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// Inertia of a node.
    NodeInertia(NodeId),
    /// Stiffness of a shaft.
    ShaftStiffness(usize),
    /// Mesh stiffness of a gear.
    MeshStiffness(usize),
    /// The reference speed, rad/s.
    ReferenceSpeed,
    /// A rotor's lag (true) or flap (false) hinge spring.
    HingeSpring(usize, bool),
    /// Scale on a rotor's sections: which property.
    SectionScale(usize, SectionProperty),
    /// Collective pitch of a rotor, rad.
    Pitch(usize),
    /// Mass-axis offset of every section of a rotor, m.
    MassOffset(usize),
    /// Precone of a rotor, rad.
    Precone(usize),
}

/// A section property scaled as a whole.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SectionProperty {
    /// In-plane bending stiffness.
    EiLag,
    /// Out-of-plane bending stiffness.
    EiFlap,
    /// Mass per length.
    Mass,
}

/// Why a sweep cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// The path names nothing in the model.
    #[error("`{path}` does not name a value of the model: {help}")]
    UnknownPath {
        /// As given.
        path: String,
        /// What would work.
        help: String,
    },
    /// A value outside what the target accepts.
    #[error("{path} = {value:e} is not allowed: {help}")]
    BadValue {
        /// As given.
        path: String,
        /// The value.
        value: f64,
        /// What is allowed.
        help: String,
    },
    /// A solve failed at one value.
    #[error("at {path} = {value:e}: {source}")]
    Analysis {
        /// As given.
        path: String,
        /// The value.
        value: f64,
        /// The failure.
        source: AnalysisError,
    },
}

/// Result of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The path as given.
    pub path: String,
    /// The values, in order.
    pub values: Vec<f64>,
    /// Reference frequency (1/rev) at each value, Hz.
    pub reference_frequency_hz: Vec<f64>,
    /// Tracked modes.
    pub lines: Vec<Line>,
}

/// Resolve `path` on `model`.
pub fn parse_target(model: &Model, path: &str) -> Result<Target, SweepError> {
    let unknown = |help: String| SweepError::UnknownPath {
        path: path.to_string(),
        help,
    };
    if path == "reference.speed" {
        return Ok(Target::ReferenceSpeed);
    }
    let (kind, rest) = path.split_once('.').ok_or_else(|| {
        unknown("write kind.name.field, e.g. node.hub.inertia or shaft.mast.stiffness".into())
    })?;
    let split = |fields: &[&'static str]| -> Option<(String, &'static str)> {
        fields.iter().find_map(|f| {
            rest.strip_suffix(f)
                .and_then(|n| n.strip_suffix('.'))
                .map(|n| (n.to_string(), *f))
        })
    };
    match kind {
        "node" => {
            let (name, _) =
                split(&["inertia"]).ok_or_else(|| unknown("nodes have `inertia`".into()))?;
            model
                .node_id(&name)
                .map(Target::NodeInertia)
                .ok_or_else(|| unknown(format!("no node `{name}`")))
        }
        "shaft" => {
            let (name, _) =
                split(&["stiffness"]).ok_or_else(|| unknown("shafts have `stiffness`".into()))?;
            model
                .shafts
                .iter()
                .position(|s| s.name == name)
                .map(Target::ShaftStiffness)
                .ok_or_else(|| unknown(format!("no shaft `{name}`")))
        }
        "gear" => {
            let (name, _) = split(&["mesh_stiffness"])
                .ok_or_else(|| unknown("gears have `mesh_stiffness`".into()))?;
            model
                .gears
                .iter()
                .position(|g| g.name == name)
                .map(Target::MeshStiffness)
                .ok_or_else(|| unknown(format!("no gear `{name}`")))
        }
        "rotor" => {
            let fields = [
                "lag_hinge.spring",
                "flap_hinge.spring",
                "pitch",
                "precone",
                "mass_offset",
                "ei_lag_scale",
                "ei_flap_scale",
                "mass_scale",
            ];
            let (name, field) = split(&fields)
                .ok_or_else(|| unknown(format!("rotors have {}", fields.join(", "))))?;
            let r = model
                .rotors
                .iter()
                .position(|x| x.name == name)
                .ok_or_else(|| unknown(format!("no rotor `{name}`")))?;
            Ok(match field {
                "lag_hinge.spring" => Target::HingeSpring(r, true),
                "flap_hinge.spring" => Target::HingeSpring(r, false),
                "pitch" => Target::Pitch(r),
                "precone" => Target::Precone(r),
                "mass_offset" => Target::MassOffset(r),
                "ei_lag_scale" => Target::SectionScale(r, SectionProperty::EiLag),
                "ei_flap_scale" => Target::SectionScale(r, SectionProperty::EiFlap),
                _ => Target::SectionScale(r, SectionProperty::Mass),
            })
        }
        _ => Err(unknown(
            "the kinds are node, shaft, gear, rotor and reference.speed".into(),
        )),
    }
}

/// `model` with the target set to `value`.
pub fn apply(model: &Model, target: &Target, value: f64, path: &str) -> Result<Model, SweepError> {
    let bad = |help: &str| SweepError::BadValue {
        path: path.to_string(),
        value,
        help: help.to_string(),
    };
    // A pitch or precone may be negative (down), an offset aft; every other
    // value is a size.
    let signed = matches!(
        target,
        Target::Pitch(_) | Target::Precone(_) | Target::MassOffset(_)
    );
    if value.is_nan() || (value < 0.0 && !signed) {
        return Err(bad(
            "give a value >= 0 (inf is allowed for inertias and stiffnesses)",
        ));
    }
    let mut m = model.clone();
    match *target {
        Target::NodeInertia(i) => {
            if value.is_infinite() {
                m.nodes[i].fixed = true;
            } else {
                m.nodes[i].inertia = value;
            }
        }
        Target::ShaftStiffness(i) => {
            if value == 0.0 {
                m.shafts.remove(i);
                return Ok(reference_component(&m));
            }
            if value.is_infinite() {
                let s = m.shafts.remove(i);
                m.gears.push(Gear {
                    name: s.name,
                    first: s.first,
                    second: s.second,
                    ratio: 1.0,
                    mesh_stiffness: None,
                    damping: 0.0,
                    origin: s.origin,
                });
            } else {
                set_stiffness(&mut m.shafts[i].kind, value);
            }
        }
        Target::MeshStiffness(i) => {
            if value == 0.0 {
                m.gears.remove(i);
                return Ok(reference_component(&m));
            }
            m.gears[i].mesh_stiffness = value.is_finite().then_some(value);
        }
        Target::ReferenceSpeed => {
            if !(value > 0.0 && value.is_finite()) {
                return Err(bad("the reference speed is a positive finite rad/s"));
            }
            m.reference.speed = value;
        }
        Target::HingeSpring(r, lag) => {
            if value.is_infinite() {
                return Err(bad(
                    "a rigid hinge is a hingeless blade: remove the hinge instead",
                ));
            }
            let rotor = &mut m.rotors[r];
            let hinge = if lag {
                &mut rotor.lag_hinge
            } else {
                &mut rotor.flap_hinge
            };
            match hinge {
                Some(h) => h.spring = value,
                None => return Err(bad("this rotor has no such hinge")),
            }
            rebuild(&mut m, r, path, value)?;
        }
        Target::Pitch(r) => {
            if value.is_nan() || value.abs() > std::f64::consts::FRAC_PI_2 {
                return Err(bad("the collective pitch is in rad, within +-pi/2"));
            }
            m.rotors[r].pitch = value;
            rebuild(&mut m, r, path, value)?;
        }
        Target::Precone(r) => {
            if value.is_nan() || value.abs() >= std::f64::consts::FRAC_PI_2 {
                return Err(bad("the precone is in rad, within +-pi/2"));
            }
            m.rotors[r].precone = value;
            rebuild(&mut m, r, path, value)?;
        }
        Target::MassOffset(r) => {
            if !value.is_finite() {
                return Err(bad("the mass-axis offset is a finite length in m"));
            }
            let sections = &mut m.rotors[r].sections;
            if value != 0.0 && sections.iter().any(|s| s.polar_inertia.is_none()) {
                return Err(bad(
                    "a mass-axis offset couples torsion with bending: give the sections gj and polar_inertia",
                ));
            }
            for s in sections.iter_mut() {
                s.mass_offset = value;
            }
            rebuild(&mut m, r, path, value)?;
        }
        Target::SectionScale(r, property) => {
            if !(value > 0.0 && value.is_finite()) {
                return Err(bad("a scale factor is positive and finite"));
            }
            for s in &mut m.rotors[r].sections {
                match property {
                    SectionProperty::EiLag => s.ei_lag *= value,
                    SectionProperty::EiFlap => s.ei_flap *= value,
                    SectionProperty::Mass => s.mass *= value,
                }
            }
            rebuild(&mut m, r, path, value)?;
        }
    }
    Ok(m)
}

fn set_stiffness(kind: &mut crate::model::ShaftKind, value: f64) {
    match kind {
        crate::model::ShaftKind::Lumped { stiffness }
        | crate::model::ShaftKind::Continuous { stiffness, .. } => *stiffness = value,
    }
}

fn rebuild(m: &mut Model, r: usize, path: &str, value: f64) -> Result<(), SweepError> {
    let rotor = &m.rotors[r];
    let at = Attachment {
        root: rotor.root,
        lag_hinge: rotor.lag_hinge,
        flap_hinge: rotor.flap_hinge,
        pitch_link_stiffness: rotor.pitch_link_stiffness,
        pitch: rotor.pitch,
        precone: rotor.precone,
    };
    let beams = RotorBeams::new(&rotor.sections, at).map_err(|e| SweepError::BadValue {
        path: path.to_string(),
        value,
        help: e.to_string(),
    })?;
    m.rotors[r].beams = beams;
    Ok(())
}

/// Keep only what is still connected to the reference node after a cut.
fn reference_component(m: &Model) -> Model {
    let n = m.nodes.len();
    let mut adjacency = vec![Vec::new(); n];
    for s in &m.shafts {
        adjacency[s.first].push(s.second);
        adjacency[s.second].push(s.first);
    }
    for g in &m.gears {
        adjacency[g.first].push(g.second);
        adjacency[g.second].push(g.first);
    }
    let mut keep = vec![false; n];
    let mut stack = vec![m.reference.node];
    keep[m.reference.node] = true;
    while let Some(i) = stack.pop() {
        for &j in &adjacency[i] {
            if !keep[j] {
                keep[j] = true;
                stack.push(j);
            }
        }
    }
    let mut index = vec![usize::MAX; n];
    let mut out = m.clone();
    out.nodes.clear();
    out.speed_ratio.clear();
    for i in (0..n).filter(|&i| keep[i]) {
        index[i] = out.nodes.len();
        out.nodes.push(m.nodes[i].clone());
        out.speed_ratio.push(m.speed_ratio[i]);
    }
    out.reference.node = index[m.reference.node];
    out.shafts = m
        .shafts
        .iter()
        .filter(|s| keep[s.first])
        .cloned()
        .map(|mut s| {
            s.first = index[s.first];
            s.second = index[s.second];
            s
        })
        .collect();
    out.gears = m
        .gears
        .iter()
        .filter(|g| keep[g.first])
        .cloned()
        .map(|mut g| {
            g.first = index[g.first];
            g.second = index[g.second];
            g
        })
        .collect();
    out.rotors = m
        .rotors
        .iter()
        .filter(|r| keep[r.hub])
        .cloned()
        .map(|mut r| {
            r.hub = index[r.hub];
            r
        })
        .collect();
    out
}

/// Solve `model` at every value of `target` (in parallel) and follow the modes.
pub fn sweep(
    model: &Model,
    method: Method,
    path: &str,
    values: &[f64],
    selection: Selection,
) -> Result<Sweep, SweepError> {
    let target = parse_target(model, path)?;
    let params = ModalParams {
        selection,
        ..ModalParams::default()
    };
    let steps = values
        .par_iter()
        .map(|&v| {
            let m = apply(model, &target, v, path)?;
            let r = super::modes(&m, method, &params).map_err(|source| SweepError::Analysis {
                path: path.to_string(),
                value: v,
                source,
            })?;
            Ok((entries(&m, &r), m.reference_frequency_hz()))
        })
        .collect::<Result<Vec<_>, SweepError>>()?;
    let lines = track(&steps.iter().map(|s| s.0.clone()).collect::<Vec<_>>(), 0);
    Ok(Sweep {
        path: path.to_string(),
        values: values.to_vec(),
        reference_frequency_hz: steps.iter().map(|s| s.1).collect(),
        lines,
    })
}
