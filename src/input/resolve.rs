//! Raw elements -> validated [`Model`]: names resolved, the graph checked to
//! be one tree (or, with planetaries, connected: see [`super::loops`]),
//! every node's own speed derived from the gear ratios.

use std::collections::HashMap;

use super::document::RawModel;
use super::raw::RawName;
use crate::elements::rotor::{Attachment, RotorBeams, RotorBeamsError};
use crate::model::{Gear, Model, Node, NodeId, Planetary, Reference, Rotor, Shaft};
use crate::text::closest;

/// One connection of the graph, for the topology checks.
struct Edge {
    at: RawName,
    label: String,
    ends: [NodeId; 2],
    /// speed(first)/speed(second).
    ratio: f64,
}

/// Resolve names and check the topology; problems go into `raw.diags`.
pub fn resolve(raw: &mut RawModel) -> Option<Model> {
    let nodes = resolve_nodes(raw);
    let index: HashMap<String, NodeId> = nodes
        .iter()
        .enumerate()
        .map(|(i, n)| (n.name.clone(), i))
        .collect();
    let names: Vec<&str> = nodes.iter().map(|n| n.name.as_str()).collect();
    let names: Vec<String> = names.iter().map(|s| s.to_string()).collect();

    let mut element_names: HashMap<String, RawName> = HashMap::new();
    let mut edges = Vec::new();
    let mut shafts = Vec::new();
    let mut gears = Vec::new();
    let mut nodes = nodes;

    let raw_shafts = raw.shafts.clone();
    for s in &raw_shafts {
        let label = element_label(raw, "shaft", &s.name, &s.between, &mut element_names);
        let Some(ends) = lookup_ends(raw, &s.between, &index, &names, &label) else {
            continue;
        };
        for (end, extra) in ends.iter().zip(s.end_inertia) {
            nodes[*end].inertia += extra;
        }
        edges.push(Edge {
            at: s.between[0].clone(),
            label: format!("shaft `{label}`"),
            ends,
            ratio: 1.0,
        });
        shafts.push(Shaft {
            name: label,
            first: ends[0],
            second: ends[1],
            kind: s.kind,
            damping: s.damping,
            origin: raw.origin(&s.at),
        });
    }
    let raw_gears = raw.gears.clone();
    for g in &raw_gears {
        let label = element_label(raw, "gear", &g.name, &g.between, &mut element_names);
        let Some(ends) = lookup_ends(raw, &g.between, &index, &names, &label) else {
            continue;
        };
        edges.push(Edge {
            at: g.between[0].clone(),
            label: format!("gear `{label}`"),
            ends,
            ratio: g.ratio,
        });
        gears.push(Gear {
            name: label,
            first: ends[0],
            second: ends[1],
            ratio: g.ratio,
            mesh_stiffness: g.mesh_stiffness,
            damping: g.damping,
            origin: raw.origin(&g.at),
        });
    }

    let rotors = resolve_rotors(raw, &index, &names);

    let reference = raw
        .reference
        .clone()
        .and_then(|r| match index.get(&r.node.text) {
            Some(&node) => Some(Reference {
                node,
                speed: r.speed,
            }),
            None => {
                let hint = suggest(&r.node.text, &names);
                raw.error(
                    &r.node,
                    Some("[reference]".to_string()),
                    format!("reference node `{}` is not defined", r.node.text),
                    format!("{hint}name one of the [[node]] blocks"),
                );
                None
            }
        });
    if nodes.is_empty() && raw.diags.is_empty() {
        let at = RawName {
            text: String::new(),
            file: 0,
            span: 0..1,
        };
        raw.error(
            &at,
            None,
            "the model has no [[node]]",
            "add at least one [[node]] with name and inertia",
        );
    }

    let mut engines = Vec::new();
    for e in raw.engines.clone() {
        match index.get(&e.node.text) {
            Some(&node) => engines.push(crate::model::EngineMount {
                name: e.name.clone().unwrap_or_else(|| e.node.text.clone()),
                node,
                file: e.file.clone(),
                speed_reference_offset: e.speed_reference_offset,
            }),
            None => {
                let hint = suggest(&e.node.text, &names);
                raw.error(
                    &e.node,
                    Some("[[engine]]".to_string()),
                    format!("unknown node `{}`", e.node.text),
                    format!("{hint}name the [[node]] the power turbine drives"),
                );
            }
        }
    }

    let planetaries = resolve_planetaries(raw, &index, &names, &mut element_names);
    // With an unresolved end, connectivity cannot be judged: skip those errors.
    let complete = edges.len() == raw_shafts.len() + raw_gears.len()
        && planetaries.len() == raw.planetary_blocks;
    let speed_ratio = if raw.planetary_blocks == 0 {
        check_tree(
            raw,
            &nodes,
            &edges,
            reference.as_ref().map(|r| r.node),
            complete,
        )
    } else {
        check_connected(
            raw,
            &nodes,
            &edges,
            &planetaries,
            reference.as_ref(),
            complete,
        );
        Some(Vec::new())
    };
    if !raw.diags.is_empty() {
        return None;
    }
    let name = raw.name.clone().unwrap_or_else(|| {
        std::path::Path::new(&raw.files[0].path)
            .file_stem()
            .map_or_else(|| "model".to_string(), |s| s.to_string_lossy().into_owned())
    });
    Some(Model {
        name,
        reference: reference?,
        nodes,
        shafts,
        gears,
        rotors,
        speed_ratio: speed_ratio?,
        engines,
        planetaries,
    })
    .and_then(|model| super::loops::finish(raw, model))
}

/// Members resolved to nodes, names unique among elements.
fn resolve_planetaries(
    raw: &mut RawModel,
    index: &HashMap<String, NodeId>,
    names: &[String],
    element_names: &mut HashMap<String, RawName>,
) -> Vec<Planetary> {
    let mut out = Vec::new();
    for p in raw.planetaries.clone() {
        let label = format!("planetary `{}`", p.name.text);
        if let Some(prev) = element_names.get(&p.name.text).cloned() {
            let where_ = raw.origin(&prev);
            raw.error(
                &p.name,
                Some(label),
                format!(
                    "element name `{}` is used twice (first at {where_})",
                    p.name.text
                ),
                "give every shaft, gear and planetary a unique name",
            );
            continue;
        }
        element_names.insert(p.name.text.clone(), p.name.clone());
        let mut ids = [0; 3];
        let mut ok = true;
        for (slot, m) in ids.iter_mut().zip(&p.members) {
            match index.get(&m.text) {
                Some(&i) => *slot = i,
                None => {
                    let hint = suggest(&m.text, names);
                    raw.error(
                        m,
                        Some(label.clone()),
                        format!("unknown node `{}`", m.text),
                        format!("{hint}define a [[node]] with this name or fix the spelling"),
                    );
                    ok = false;
                }
            }
        }
        if ok {
            out.push(Planetary {
                name: p.name.text.clone(),
                sun: ids[0],
                carrier: ids[1],
                ring: ids[2],
                z_sun: p.z_sun,
                z_ring: p.z_ring,
                planets: p.planets,
                planet_inertia: p.planet_inertia,
                planet_mass: p.planet_mass,
                carrier_radius: p.carrier_radius,
                sun_mesh_stiffness: p.mesh_stiffness[0],
                ring_mesh_stiffness: p.mesh_stiffness[1],
                origin: raw.origin(&p.name),
            });
        }
    }
    out
}

/// With planetaries loops are allowed; every node must still be connected
/// to the reference node (through shafts, gears or planetary members).
fn check_connected(
    raw: &mut RawModel,
    nodes: &[Node],
    edges: &[Edge],
    planetaries: &[Planetary],
    reference: Option<&Reference>,
    complete: bool,
) {
    let (Some(reference), true) = (reference, complete) else {
        return;
    };
    let mut parent: Vec<usize> = (0..nodes.len()).collect();
    let pairs = edges.iter().map(|e| e.ends).chain(
        planetaries
            .iter()
            .flat_map(|p| [[p.sun, p.carrier], [p.carrier, p.ring]]),
    );
    for [a, b] in pairs {
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        parent[ra] = rb;
    }
    let root = find(&mut parent, reference.node);
    for (i, node) in nodes.iter().enumerate() {
        if find(&mut parent, i) != root {
            let at = raw
                .nodes
                .iter()
                .find(|r| r.name.text == node.name)
                .map(|r| r.name.clone())
                .expect("every resolved node was read");
            raw.error(
                &at,
                Some(format!("node `{}`", node.name)),
                format!(
                    "is not connected to the reference node `{}`",
                    nodes[reference.node].name
                ),
                "connect it with a [[shaft]], [[gear]] or [[planetary]], or remove it",
            );
        }
    }
}

/// Hub names resolved, rotor names unique, at most one rotor per hub.
fn resolve_rotors(
    raw: &mut RawModel,
    index: &HashMap<String, NodeId>,
    names: &[String],
) -> Vec<Rotor> {
    let mut rotors: Vec<Rotor> = Vec::new();
    let raw_rotors = raw.rotors.clone();
    for r in &raw_rotors {
        let element = format!("rotor `{}`", r.name.text);
        if let Some(prev) = rotors.iter().find(|p| p.name == r.name.text) {
            let msg = format!(
                "rotor name `{}` is used twice (first at {})",
                r.name.text, prev.origin
            );
            raw.error(
                &r.name,
                Some(element),
                msg,
                "give every rotor a unique name",
            );
            continue;
        }
        let Some(&hub) = index.get(&r.hub.text) else {
            let hint = suggest(&r.hub.text, names);
            raw.error(
                &r.hub,
                Some(element),
                format!("hub `{}` is not a node of the model", r.hub.text),
                format!("{hint}name the [[node]] the blades are attached to"),
            );
            continue;
        };
        if let Some(prev) = rotors.iter().find(|p| p.hub == hub) {
            let msg = format!(
                "node `{}` already carries rotor `{}`",
                r.hub.text, prev.name
            );
            raw.error(
                &r.hub,
                Some(element),
                msg,
                "attach each rotor to its own hub node",
            );
            continue;
        }
        let attachment = Attachment {
            root: r.root,
            lag_hinge: r.lag_hinge,
            flap_hinge: r.flap_hinge,
            pitch_link_stiffness: r.pitch_link_stiffness,
            pitch: r.pitch,
            precone: r.precone,
        };
        let beams = match RotorBeams::new(&r.sections, attachment) {
            Ok(b) => b,
            Err(e) => {
                let fix = match e {
                    RotorBeamsError::PreconeWithCoupling | RotorBeamsError::PreconeWithTorsion => {
                        "remove `precone`, or the keys the message names"
                    }
                    _ => "check the sections and hinge offsets",
                };
                raw.error(
                    &r.at,
                    Some(element),
                    format!("the blade cannot be built: {e}"),
                    fix,
                );
                continue;
            }
        };
        rotors.push(Rotor {
            name: r.name.text.clone(),
            hub,
            blades: r.blades,
            root: r.root,
            tip: r.tip,
            sections: r.sections.clone(),
            lag_hinge: r.lag_hinge,
            flap_hinge: r.flap_hinge,
            pitch_link_stiffness: r.pitch_link_stiffness,
            pitch: r.pitch,
            precone: r.precone,
            beams,
            tags: r.tags.clone(),
            origin: raw.origin(&r.at),
        });
    }
    rotors
}

fn suggest(word: &str, names: &[String]) -> String {
    let known: Vec<&str> = names.iter().map(String::as_str).collect();
    closest(word, &known).map_or_else(String::new, |s| format!("did you mean `{s}`? "))
}

fn resolve_nodes(raw: &mut RawModel) -> Vec<Node> {
    let mut nodes: Vec<Node> = Vec::new();
    let mut first_at: HashMap<String, String> = HashMap::new();
    let raw_nodes = raw.nodes.clone();
    for n in &raw_nodes {
        let origin = raw.origin(&n.name);
        if let Some(prev) = first_at.get(&n.name.text) {
            let msg = format!(
                "node name `{}` is used twice (first at {prev})",
                n.name.text
            );
            raw.error(
                &n.name,
                Some(format!("node `{}`", n.name.text)),
                msg,
                "give every node a unique name",
            );
            continue;
        }
        first_at.insert(n.name.text.clone(), origin.to_string());
        nodes.push(Node {
            name: n.name.text.clone(),
            inertia: n.inertia,
            fixed: n.fixed,
            tags: n.tags.clone(),
            origin,
        });
    }
    nodes
}

fn element_label(
    raw: &mut RawModel,
    kind: &str,
    name: &Option<RawName>,
    between: &[RawName; 2],
    seen: &mut HashMap<String, RawName>,
) -> String {
    let label = match name {
        Some(n) => n.text.clone(),
        None => format!("{}-{}", between[0].text, between[1].text),
    };
    if let Some(prev) = seen.get(&label).cloned() {
        if let Some(n) = name {
            let where_ = raw.origin(&prev);
            raw.error(
                n,
                Some(format!("{kind} `{label}`")),
                format!("element name `{label}` is used twice (first at {where_})"),
                "give every shaft and gear a unique name",
            );
        }
        // Unnamed duplicates of the same pair are reported as a loop by the tree check.
        return format!("{label}#{}", seen.len());
    }
    seen.insert(
        label.clone(),
        name.clone().unwrap_or_else(|| between[0].clone()),
    );
    label
}

fn lookup_ends(
    raw: &mut RawModel,
    between: &[RawName; 2],
    index: &HashMap<String, NodeId>,
    names: &[String],
    label: &str,
) -> Option<[NodeId; 2]> {
    let mut ends = [0; 2];
    let mut ok = true;
    for (slot, end) in ends.iter_mut().zip(between) {
        match index.get(&end.text) {
            Some(&i) => *slot = i,
            None => {
                let hint = suggest(&end.text, names);
                raw.error(
                    end,
                    Some(format!("`{label}`")),
                    format!("unknown node `{}`", end.text),
                    format!("{hint}define a [[node]] with this name or fix the spelling"),
                );
                ok = false;
            }
        }
    }
    if ok && ends[0] == ends[1] {
        raw.error(
            &between[1],
            Some(format!("`{label}`")),
            format!("connects node `{}` to itself", between[0].text),
            "name two different nodes in `between`",
        );
        ok = false;
    }
    ok.then_some(ends)
}

/// Union-find root with path halving.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// Check one connected tree; return the speed ratio of every node.
fn check_tree(
    raw: &mut RawModel,
    nodes: &[Node],
    edges: &[Edge],
    reference: Option<NodeId>,
    complete: bool,
) -> Option<Vec<f64>> {
    let n = nodes.len();
    let mut parent: Vec<usize> = (0..n).collect();
    let mut adjacency: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for e in edges {
        let [a, b] = e.ends;
        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
        if ra == rb {
            raw.error(
                &e.at,
                Some(e.label.clone()),
                format!(
                    "closes a loop: `{}` and `{}` are already connected through other elements",
                    nodes[a].name, nodes[b].name
                ),
                "without a [[planetary]] the drive train must be a tree; remove this connection or one on the other path (two elements in parallel can be merged into one)",
            );
            continue;
        }
        parent[ra] = rb;
        // speed(b) = speed(a) / ratio.
        adjacency[a].push((b, 1.0 / e.ratio));
        adjacency[b].push((a, e.ratio));
    }
    let reference = reference?;
    let mut ratio = vec![f64::NAN; n];
    ratio[reference] = 1.0;
    let mut stack = vec![reference];
    while let Some(i) = stack.pop() {
        for &(j, factor) in &adjacency[i] {
            if ratio[j].is_nan() {
                ratio[j] = ratio[i] * factor;
                stack.push(j);
            }
        }
    }
    for (i, node) in nodes.iter().enumerate() {
        if ratio[i].is_nan() {
            if !complete {
                continue;
            }
            let at = raw
                .nodes
                .iter()
                .find(|r| r.name.text == node.name)
                .map(|r| r.name.clone())
                .unwrap_or(RawName {
                    text: node.name.clone(),
                    file: 0,
                    span: 0..1,
                });
            raw.error(
                &at,
                Some(format!("node `{}`", node.name)),
                format!(
                    "is not connected to the reference node `{}`",
                    nodes[reference].name
                ),
                "connect it with a [[shaft]] or [[gear]], or remove it",
            );
        } else if !ratio[i].is_finite() || ratio[i] == 0.0 {
            let at = RawName {
                text: node.name.clone(),
                file: 0,
                span: 0..1,
            };
            raw.error(
                &at,
                Some(format!("node `{}`", node.name)),
                "its speed ratio to the reference overflows",
                "check the gear ratios on the path to the reference node",
            );
        }
    }
    Some(ratio)
}
