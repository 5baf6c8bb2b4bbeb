//! Reading the aerodynamic description of a rotor: the `aero` sub-table of a
//! `[[rotor]]` entry (`[rotor.aero]`, `[[rotor.aero.airfoil]]`,
//! `[[rotor.aero.segment]]`), with its C81 airfoil files.
//!
//! Every bad value is reported with file:line; a C81 file's problems point
//! into that file. Airfoil files are read relative to the model file.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::fields::{number_of, parse_document, read_quantity, type_name, Fields, Sink};
use super::source::{Diagnostic, SourceFile};
use super::LoadError;
use crate::aero::{
    parse_c81, Airfoil, AirfoilSegment, AirfoilTable, Distribution, InflowModel, LinearAirfoil,
    RotorAero, TipLoss,
};
use crate::text::closest;
use crate::units::Quantity;

const AERO_KEYS: &[&str] = &[
    "blades",
    "radius",
    "root_cutout",
    "chord",
    "twist",
    "hinge_offset",
    "flap_inertia",
    "flap_moment",
    "flap_stiffness",
    "tip_loss",
    "inflow",
    "flat_plate_area",
    "airfoil",
    "segment",
    "source",
    "note",
];
const AIRFOIL_KEYS: &[&str] = &[
    "name",
    "table",
    "lift_slope",
    "zero_lift_angle",
    "drag",
    "moment",
    "source",
    "note",
];
const SEGMENT_KEYS: &[&str] = &["from", "to", "airfoil", "source", "note"];

/// Where the reader finds the model file's neighbours (C81 tables).
pub struct AeroFiles<'r> {
    /// Directory of the model file that holds the `aero` table.
    pub base: PathBuf,
    /// Reads a file (the loader's reader: disk, or a test's map).
    pub read_file: &'r mut dyn FnMut(&Path) -> std::io::Result<String>,
    /// Tables already read, by path, so that segments share one table.
    pub cache: BTreeMap<PathBuf, Arc<AirfoilTable>>,
}

/// Read the `aero` table `(table, span)` of rotor `element` into a [`RotorAero`].
/// Problems go to `sink` (and to `extra` for those inside C81 files); `None` if any.
pub fn read_rotor_aero(
    sink: &mut Sink<'_>,
    (table, span): (&DeTable<'_>, Range<usize>),
    element: &str,
    files: &mut AeroFiles<'_>,
    extra: &mut Vec<Diagnostic>,
) -> Option<RotorAero> {
    let before = sink.diags.len() + extra.len();
    let mut f = Fields::new(table, span.clone(), format!("{element} aero"));
    let el = f.element().to_string();
    let blades = read_count(sink, &mut f, "blades");
    let radius = f.positive(sink, "radius", Quantity::Length).map(|v| v.0);
    if radius.is_none() && !f.has("radius") {
        f.missing(sink, "radius", "add radius = <m>, e.g. radius = 8.18");
    }
    let r = radius.unwrap_or(1.0);
    let fraction = |sink: &mut Sink<'_>, f: &mut Fields<'_, '_>, key: &str, limit: f64| {
        let (v, s) = f.non_negative(sink, key, Quantity::Length)?;
        if v >= limit * r {
            sink.error(
                s,
                Some(&el),
                format!("`{key}` = {v} m is not below {limit} R = {} m", limit * r),
                format!("give {key} as a length in m, smaller than {limit} x radius"),
            );
            return None;
        }
        Some(v / r)
    };
    let root = fraction(sink, &mut f, "root_cutout", 0.9).unwrap_or(0.0);
    let hinge = fraction(sink, &mut f, "hinge_offset", 0.5).unwrap_or(0.0);
    if hinge > root + 1e-12 {
        sink.error(
            f.span_of("hinge_offset"),
            Some(&el),
            format!("the hinge offset ({:.3} R) lies outboard of the root cut-out ({:.3} R)", hinge, root),
            "the lifting blade starts outboard of the flap hinge: check hinge_offset and root_cutout",
        );
    }
    let chord = read_distribution(sink, &mut f, "chord", Quantity::Length, true);
    let twist = read_distribution(sink, &mut f, "twist", Quantity::Angle, false);
    let flap_inertia = f
        .positive(sink, "flap_inertia", Quantity::Inertia)
        .map(|v| v.0);
    let flap_moment = f
        .positive(sink, "flap_moment", Quantity::FirstMassMoment)
        .map(|v| v.0);
    for (key, v) in [("flap_inertia", flap_inertia), ("flap_moment", flap_moment)] {
        if v.is_none() && !f.has(key) {
            f.missing(
                sink,
                key,
                format!("add {key} (the blade's mass property about the flap hinge)"),
            );
        }
    }
    let flap_stiffness = f
        .non_negative(sink, "flap_stiffness", Quantity::TorsionalStiffness)
        .map_or(0.0, |v| v.0);
    let flat_plate_area = f
        .non_negative(sink, "flat_plate_area", Quantity::Area)
        .map_or(0.0, |v| v.0);
    let tip_loss = read_tip_loss(sink, &mut f, root);
    let inflow = read_inflow(sink, &mut f);
    let airfoils = read_airfoils(sink, &mut f, files, extra);
    let segments = read_segments(sink, &mut f, &airfoils, root);
    f.finish(sink, AERO_KEYS);
    if sink.diags.len() + extra.len() > before {
        return None;
    }
    let rotor = RotorAero {
        blade_count: blades?,
        radius: radius?,
        root_cutout: root,
        chord: chord?,
        twist: twist.unwrap_or_else(|| Distribution::constant(0.0)),
        hinge_offset: hinge,
        flap_inertia: flap_inertia?,
        flap_moment: flap_moment?,
        flap_stiffness,
        airfoils: airfoils.into_iter().map(|(n, a, _)| (n, a)).collect(),
        segments: segments?,
        tip_loss,
        inflow,
        flat_plate_area,
    };
    // Anything the targeted checks above missed.
    if let Err(e) = rotor.validate() {
        sink.error(span, Some(&el), e.to_string(), "correct the value named");
        return None;
    }
    Some(rotor)
}

fn read_count(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>, key: &str) -> Option<usize> {
    let el = f.element().to_string();
    let Some(v) = f.raw(key) else {
        f.missing(
            sink,
            key,
            format!("add {key} = <number of blades>, e.g. {key} = 4"),
        );
        return None;
    };
    match (v.get_ref(), number_of(v.get_ref())) {
        (DeValue::Integer(_), Some(n)) if (1.0..=64.0).contains(&n) => Some(n as usize),
        (other, _) => {
            sink.error(
                v.span(),
                Some(&el),
                format!(
                    "`{key}` must be a whole number from 1 to 64, found {}",
                    type_name(other)
                ),
                format!("write e.g. {key} = 4"),
            );
            None
        }
    }
}

/// A value or a list of `[r/R, value]` pairs.
fn read_distribution(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    key: &str,
    quantity: Quantity,
    required: bool,
) -> Option<Distribution> {
    let el = f.element().to_string();
    let Some(v) = f.raw(key) else {
        if required {
            f.missing(
                sink,
                key,
                format!("add {key} = <value> or {key} = [[r/R, value], ...]"),
            );
        }
        return None;
    };
    let DeValue::Array(items) = v.get_ref() else {
        let x = read_quantity(sink, v, &el, key, quantity)?;
        return Some(match quantity {
            // A single twist value is the linear twist from centre to tip.
            Quantity::Angle => Distribution::linear(x),
            _ => Distribution::constant(x),
        });
    };
    let mut points = Vec::new();
    for item in items.iter() {
        let pair = match item.get_ref() {
            DeValue::Array(p) if p.len() == 2 => p,
            _ => {
                sink.error(
                    item.span(),
                    Some(&el),
                    format!("each `{key}` entry must be a pair [r/R, value]"),
                    format!("write {key} = [[0.2, ...], [1.0, ...]]"),
                );
                return None;
            }
        };
        let x = read_quantity(sink, &pair[0], &el, key, Quantity::Dimensionless)?;
        let y = read_quantity(sink, &pair[1], &el, key, quantity)?;
        if !(0.0..=1.0).contains(&x) {
            sink.error(
                pair[0].span(),
                Some(&el),
                format!("`{key}` position r/R = {x} is outside 0..1"),
                "give r/R between 0 and 1",
            );
            return None;
        }
        if let Some(&(px, _)) = points.last() {
            if x <= px {
                sink.error(
                    pair[0].span(),
                    Some(&el),
                    format!("`{key}` positions are not ascending: r/R = {x} follows {px}"),
                    "list the positions from root to tip, each once",
                );
                return None;
            }
        }
        if quantity == Quantity::Length && !(y > 0.0 && y.is_finite()) {
            sink.error(
                pair[1].span(),
                Some(&el),
                format!("`{key}` = {y} m must be positive"),
                "give positive chords in m",
            );
            return None;
        }
        points.push((x, y));
    }
    if points.is_empty() {
        sink.error(
            v.span(),
            Some(&el),
            format!("`{key}` is empty"),
            "give at least one [r/R, value] pair".to_string(),
        );
        return None;
    }
    Some(Distribution { points })
}

fn read_tip_loss(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>, root: f64) -> TipLoss {
    let el = f.element().to_string();
    let Some(v) = f.raw("tip_loss") else {
        return TipLoss::Prandtl;
    };
    match v.get_ref() {
        DeValue::String(s) if s == "prandtl" => TipLoss::Prandtl,
        DeValue::String(s) if s == "none" => TipLoss::None,
        other => match number_of(other) {
            Some(b) if b > root && b <= 1.0 => TipLoss::Factor(b),
            _ => {
                sink.error(
                    v.span(),
                    Some(&el),
                    "`tip_loss` must be \"prandtl\", \"none\" or a factor B with root cut-out < B <= 1",
                    "write tip_loss = \"prandtl\" or e.g. tip_loss = 0.97",
                );
                TipLoss::Prandtl
            }
        },
    }
}

fn read_inflow(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>) -> InflowModel {
    let known = ["uniform", "drees", "pitt-peters"];
    match f.string(sink, "inflow") {
        None => InflowModel::Drees,
        Some((s, span)) => match s.as_str() {
            "uniform" => InflowModel::Uniform,
            "drees" => InflowModel::Drees,
            "pitt-peters" => InflowModel::PittPeters,
            other => {
                let hint = closest(other, &known)
                    .map(|k| format!("did you mean \"{k}\"? "))
                    .unwrap_or_default();
                sink.error(
                    span,
                    Some(f.element()),
                    format!("unknown inflow model \"{other}\""),
                    format!("{hint}known: uniform, drees, pitt-peters"),
                );
                InflowModel::Drees
            }
        },
    }
}

/// The array of sub-tables under `key` (`[[rotor.aero.airfoil]]`).
fn sub_tables<'t, 'i>(
    sink: &mut Sink<'_>,
    f: &mut Fields<'t, 'i>,
    key: &str,
) -> Vec<(&'t DeTable<'i>, Range<usize>)> {
    let el = f.element().to_string();
    let Some(v) = f.raw(key) else {
        return Vec::new();
    };
    let items: Vec<&Spanned<DeValue<'i>>> = match v.get_ref() {
        DeValue::Array(items) => items.iter().collect(),
        DeValue::Table(_) => vec![v],
        other => {
            sink.error(
                v.span(),
                Some(&el),
                format!(
                    "`{key}` must be a list of tables, found {}",
                    type_name(other)
                ),
                format!("write [[rotor.aero.{key}]] blocks"),
            );
            return Vec::new();
        }
    };
    items
        .into_iter()
        .filter_map(|item| match item.get_ref() {
            DeValue::Table(t) => Some((t, item.span())),
            other => {
                sink.error(
                    item.span(),
                    Some(&el),
                    format!("each `{key}` must be a table, found {}", type_name(other)),
                    format!("write [[rotor.aero.{key}]] blocks"),
                );
                None
            }
        })
        .collect()
}

type NamedAirfoil = (String, Airfoil, Range<usize>);

fn read_airfoils(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    files: &mut AeroFiles<'_>,
    extra: &mut Vec<Diagnostic>,
) -> Vec<NamedAirfoil> {
    let tables = sub_tables(sink, f, "airfoil");
    if tables.is_empty() {
        f.missing(
            sink,
            "airfoil",
            "add a [[rotor.aero.airfoil]] block with name and table = \"file.c81\"",
        );
    }
    let mut out: Vec<NamedAirfoil> = Vec::new();
    for (t, span) in tables {
        let mut af = Fields::new(t, span.clone(), "airfoil");
        let Some((name, name_span)) = af.string(sink, "name") else {
            af.missing(sink, "name", "add name = \"...\" (segments refer to it)");
            continue;
        };
        af.set_element(format!("airfoil `{name}`"));
        if out.iter().any(|o| o.0 == name) {
            sink.error(
                name_span.clone(),
                Some(af.element()),
                format!("airfoil `{name}` is defined twice"),
                "give each airfoil its own name",
            );
        }
        let airfoil = if af.has("table") {
            let Some((rel, tspan)) = af.string(sink, "table") else {
                continue;
            };
            read_table(sink, &af, &rel, tspan, files, extra).map(Airfoil::Table)
        } else if af.has("lift_slope") {
            read_linear(sink, &mut af).map(Airfoil::Linear)
        } else {
            af.missing(sink, "table", "give table = \"airfoils/naca0012.c81\" (relative to the model file) or an analytic lift_slope");
            None
        };
        af.raw("table");
        af.finish(sink, AIRFOIL_KEYS);
        if let Some(a) = airfoil {
            out.push((name, a, name_span));
        }
    }
    out
}

fn read_linear(sink: &mut Sink<'_>, af: &mut Fields<'_, '_>) -> Option<LinearAirfoil> {
    let el = af.element().to_string();
    let lift_slope = af.positive(sink, "lift_slope", Quantity::Dimensionless)?.0;
    let zero_lift_angle = af
        .quantity(sink, "zero_lift_angle", Quantity::Angle)
        .map_or(0.0, |v| v.0);
    let moment = af
        .quantity(sink, "moment", Quantity::Dimensionless)
        .map_or(0.0, |v| v.0);
    let mut drag = [0.0; 3];
    if let Some(v) = af.raw("drag") {
        match v.get_ref() {
            DeValue::Array(items) if (1..=3).contains(&items.len()) => {
                for (k, item) in items.iter().enumerate() {
                    drag[k] = read_quantity(sink, item, &el, "drag", Quantity::Dimensionless)?;
                }
            }
            _ => {
                sink.error(
                    v.span(),
                    Some(&el),
                    "`drag` must be [d0, d1, d2] (c_d = d0 + d1 alpha + d2 alpha^2, alpha in rad)",
                    "write e.g. drag = [0.008, 0.0, 0.4]",
                );
                return None;
            }
        }
    }
    Some(LinearAirfoil {
        lift_slope,
        zero_lift_angle,
        drag,
        moment,
    })
}

fn read_table(
    sink: &mut Sink<'_>,
    af: &Fields<'_, '_>,
    rel: &str,
    span: Range<usize>,
    files: &mut AeroFiles<'_>,
    extra: &mut Vec<Diagnostic>,
) -> Option<Arc<AirfoilTable>> {
    let path = files.base.join(rel);
    if let Some(t) = files.cache.get(&path) {
        return Some(t.clone());
    }
    let text = match (files.read_file)(&path) {
        Ok(t) => t,
        Err(e) => {
            sink.error(
                span,
                Some(af.element()),
                format!("cannot read airfoil table `{}`: {e}", path.display()),
                "give the C81 file's path relative to the model file",
            );
            return None;
        }
    };
    let label = path.display().to_string();
    match parse_c81(&label, &text) {
        Ok(t) => {
            let t = Arc::new(t);
            files.cache.insert(path, t.clone());
            Some(t)
        }
        Err(e) => {
            let src = SourceFile::new(label, text.clone());
            let offset: usize = text
                .lines()
                .take(e.line.saturating_sub(1))
                .map(|l| l.len() + 1)
                .sum();
            let end = offset
                + text
                    .lines()
                    .nth(e.line.saturating_sub(1))
                    .map_or(1, str::len)
                    .max(1);
            extra.push(src.diagnostic(
                offset..end,
                Some(format!("{} table", af.element())),
                e.message,
                e.help,
            ));
            sink.error(
                span,
                Some(af.element()),
                format!("airfoil table `{rel}` is malformed (see the error in that file)"),
                "fix the C81 file or point `table` to another",
            );
            None
        }
    }
}

fn read_segments(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    airfoils: &[NamedAirfoil],
    root: f64,
) -> Option<Vec<AirfoilSegment>> {
    let tables = sub_tables(sink, f, "segment");
    let names: Vec<&str> = airfoils.iter().map(|a| a.0.as_str()).collect();
    if tables.is_empty() {
        // One airfoil and no segments: it covers the whole blade.
        return match airfoils.len() {
            1 => Some(vec![AirfoilSegment {
                from: root,
                to: 1.0,
                airfoil: 0,
            }]),
            0 => None,
            _ => {
                f.missing(sink, "segment", "with several airfoils, add [[rotor.aero.segment]] blocks with from, to (r/R) and airfoil");
                None
            }
        };
    }
    let mut out = Vec::new();
    let mut ok = true;
    let mut expected_from = root;
    for (t, span) in tables {
        let mut sf = Fields::new(t, span.clone(), "segment");
        let from = sf.non_negative(sink, "from", Quantity::Dimensionless);
        let to = sf.positive(sink, "to", Quantity::Dimensionless);
        let name = sf.string(sink, "airfoil");
        sf.finish(sink, SEGMENT_KEYS);
        let (Some((from, fspan)), Some((to, tspan)), Some((name, nspan))) = (from, to, name) else {
            ok = false;
            continue;
        };
        let from = if (from - root).abs() < 1e-9 || from < root {
            root
        } else {
            from
        };
        if (from - expected_from).abs() > 1e-9 {
            sink.error(fspan, Some("segment"), format!("segment starts at r/R = {from}, but the previous one ends at {expected_from}"), "segments must tile the blade from the root cut-out to the tip without gaps or overlaps");
            ok = false;
        }
        if !(to > from && to <= 1.0 + 1e-12) {
            sink.error(
                tspan,
                Some("segment"),
                format!("segment end r/R = {to} must lie between its start {from} and 1"),
                "give from < to <= 1",
            );
            ok = false;
        }
        match names.iter().position(|n| *n == name) {
            Some(k) => out.push(AirfoilSegment {
                from,
                to: to.min(1.0),
                airfoil: k,
            }),
            None => {
                let hint = closest(&name, &names)
                    .map(|s| format!("did you mean `{s}`? "))
                    .unwrap_or_default();
                sink.error(
                    nspan,
                    Some("segment"),
                    format!("no airfoil is named `{name}`"),
                    format!("{hint}defined airfoils: {}", names.join(", ")),
                );
                ok = false;
            }
        }
        expected_from = to;
    }
    if ok && (expected_from - 1.0).abs() > 1e-9 {
        sink.error(
            f.span(),
            Some(f.element()),
            format!("the airfoil segments end at r/R = {expected_from}, not at the tip"),
            "extend the last segment to = 1.0",
        );
        ok = false;
    }
    ok.then_some(out)
}

/// One rotor's aerodynamics as read from a model file.
#[derive(Clone, Debug)]
pub struct NamedRotorAero {
    /// The rotor's `name` (or `rotor N`).
    pub name: String,
    /// Its aerodynamic description.
    pub aero: RotorAero,
}

/// The aerodynamic part of a model file.
#[derive(Clone, Debug)]
pub struct AeroModel {
    /// Model name (file stem if not given).
    pub name: String,
    /// Reference speed (100 %), rad/s.
    pub reference_speed: f64,
    /// Rotors with an `aero` table.
    pub rotors: Vec<NamedRotorAero>,
}

/// Read only the `[reference]` speed and the `[[rotor]]` entries' `aero` tables
/// of a model file (the rest of the file is not validated here).
pub fn load_aero_file(path: impl AsRef<Path>) -> Result<AeroModel, LoadError> {
    let (label, text) = super::read_labelled(path.as_ref())?;
    load_aero_text(&label, text, &mut |p| std::fs::read_to_string(p))
}

/// [`load_aero_file`] from text; `label` names the file and anchors the C81 paths.
pub fn load_aero_text(
    label: &str,
    text: String,
    read_file: &mut dyn FnMut(&Path) -> std::io::Result<String>,
) -> Result<AeroModel, LoadError> {
    let src = SourceFile::new(label, text.clone());
    let doc = match parse_document(&src, "fix the TOML syntax at this point") {
        Ok(d) => d,
        Err(diagnostics) => return Err(LoadError::Invalid { diagnostics }),
    };
    let mut diags = Vec::new();
    let mut extra = Vec::new();
    let mut sink = Sink::without_parameters(&src, &mut diags);
    let mut top = Fields::new(&doc, 0..1, "model file");
    let name = top
        .string(&mut sink, "name")
        .map(|v| v.0)
        .unwrap_or_else(|| {
            Path::new(label)
                .file_stem()
                .map_or_else(|| label.to_string(), |s| s.to_string_lossy().into_owned())
        });
    let mut reference_speed = None;
    match doc.get("reference").map(|v| (v.get_ref(), v.span())) {
        Some((DeValue::Table(t), span)) => {
            let mut rf = Fields::new(t, span, "[reference]");
            reference_speed = rf
                .positive(&mut sink, "speed", Quantity::AngularSpeed)
                .map(|v| v.0);
            if !rf.has("speed") {
                rf.missing(
                    &mut sink,
                    "speed",
                    "add speed = <rad/s or \"... rpm\"> (the 100 % rotor speed)",
                );
            }
        }
        _ => sink.error(
            0..1,
            None,
            "the model has no [reference] block",
            "add [reference] with node and speed (the 100 % rotor speed)",
        ),
    }
    let mut files = AeroFiles {
        base: Path::new(label)
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default(),
        read_file,
        cache: BTreeMap::new(),
    };
    let mut rotors = Vec::new();
    let entries: Vec<(&DeTable<'_>, Range<usize>)> =
        match doc.get("rotor").map(|v| (v.get_ref(), v.span())) {
            Some((DeValue::Array(items), _)) => items
                .iter()
                .filter_map(|i| match i.get_ref() {
                    DeValue::Table(t) => Some((t, i.span())),
                    _ => None,
                })
                .collect(),
            Some((_, span)) => {
                sink.error(
                    span,
                    None,
                    "`rotor` must be a list of [[rotor]] blocks",
                    "write [[rotor]] (double brackets) for each rotor",
                );
                Vec::new()
            }
            None => Vec::new(),
        };
    for (k, (t, _)) in entries.into_iter().enumerate() {
        let rname = match t.get("name").map(|v| v.get_ref()) {
            Some(DeValue::String(s)) => s.to_string(),
            _ => format!("rotor {}", k + 1),
        };
        let element = format!("rotor `{rname}`");
        match t.get("aero").map(|v| (v.get_ref(), v.span())) {
            Some((DeValue::Table(a), aspan)) => {
                if let Some(aero) =
                    read_rotor_aero(&mut sink, (a, aspan), &element, &mut files, &mut extra)
                {
                    rotors.push(NamedRotorAero { name: rname, aero });
                }
            }
            Some((_, aspan)) => sink.error(
                aspan,
                Some(&element),
                "`aero` must be a table",
                "write [rotor.aero] after the [[rotor]] it belongs to",
            ),
            None => {}
        }
    }
    if rotors.is_empty() && diags.is_empty() && extra.is_empty() {
        let mut sink = Sink::without_parameters(&src, &mut diags);
        sink.error(
            0..1,
            None,
            "the model has no rotor aerodynamics",
            "add a [[rotor]] with a [rotor.aero] table (see FORMAT.md, rotor aerodynamics)",
        );
    }
    diags.extend(extra);
    match (reference_speed, diags.is_empty()) {
        (Some(reference_speed), true) => Ok(AeroModel {
            name,
            reference_speed,
            rotors,
        }),
        _ => Err(LoadError::Invalid { diagnostics: diags }),
    }
}
