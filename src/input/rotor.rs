//! Reading `[[rotor]]` blocks: blade count, span, hinges, and the spanwise
//! sections, inline or from a CSV table.

use std::ops::Range;
use std::path::Path;

use toml::de::{DeTable, DeValue};

use super::blade_section::{section_from, SECTION_KEYS, SECTION_KEY_COUNT};
use super::fields::{read_quantity, type_name, Fields, Sink};
use super::raw::RawName;
use super::rotor_table::read_section_table;
use super::source::SourceFile;
use crate::elements::rotor::section_at;
use crate::model::{BladeSection, Hinge};
use crate::text::sig;
use crate::units::Quantity;

/// Largest factor by which EI or GJ may change between neighbouring
/// stations: the transfer steps shrink towards the pole of 1/EI beyond the
/// interval, and at 3e15 (1e20 next to 3.3e4, a mistyped exponent) the pole
/// came within a rounding of the station and the integration never ended.
const MAX_STATION_FACTOR: f64 = 1e9;

const ROTOR_KEYS: &[&str] = &[
    "name",
    "hub",
    "blades",
    "root",
    "tip",
    "sections",
    "lag_hinge",
    "flap_hinge",
    "pitch_link_stiffness",
    "pitch",
    "precone",
    "tags",
    "aero",
    "source",
    "note",
];
const HINGE_KEYS: &[&str] = &["offset", "spring", "damper", "source", "note"];
/// Largest collective pitch and section twist, rad (90 deg): beyond it the
/// section is turned over, which no blade is.
const MAX_ANGLE: f64 = std::f64::consts::FRAC_PI_2;

/// A `[[rotor]]` as read.
#[derive(Clone, Debug)]
pub struct RawRotor {
    /// Its name.
    pub name: RawName,
    /// Span of the block.
    pub at: RawName,
    /// Hub node.
    pub hub: RawName,
    /// Blade count.
    pub blades: usize,
    /// Root radius, m.
    pub root: f64,
    /// Tip radius, m.
    pub tip: f64,
    /// Sections cut to [root, tip].
    pub sections: Vec<BladeSection>,
    /// Lag hinge.
    pub lag_hinge: Option<Hinge>,
    /// Flap hinge.
    pub flap_hinge: Option<Hinge>,
    /// Pitch-link torsional spring, N m/rad.
    pub pitch_link_stiffness: Option<f64>,
    /// Collective pitch, rad.
    pub pitch: f64,
    /// Precone, rad.
    pub precone: f64,
    /// Tags.
    pub tags: Vec<String>,
}

/// Read a `[[rotor]]`; `read_file` loads a CSV section table relative to the model file.
pub fn read_rotor(
    sink: &mut Sink<'_>,
    (t, span): (&DeTable<'_>, Range<usize>),
    file: usize,
    prefix: &str,
    read_file: &mut dyn FnMut(&Path) -> std::io::Result<String>,
) -> Option<RawRotor> {
    let mut f = Fields::new(t, span.clone(), "[[rotor]]");
    let name = f.string(sink, "name");
    if let Some((n, _)) = &name {
        f.set_element(format!("rotor `{prefix}{n}`"));
    } else if !f.has("name") {
        f.missing(sink, "name", "add name = \"main rotor\"");
    }
    let hub = f.string(sink, "hub");
    if hub.is_none() && !f.has("hub") {
        f.missing(
            sink,
            "hub",
            "add hub = \"<node the blades are attached to>\"",
        );
    }
    let blades = read_blade_count(sink, &mut f);
    let root = f.non_negative(sink, "root", Quantity::Length);
    if root.is_none() && !f.has("root") {
        f.missing(
            sink,
            "root",
            "add root = <m from the rotor axis where the elastic blade begins>",
        );
    }
    let tip = f.positive(sink, "tip", Quantity::Length);
    if tip.is_none() && !f.has("tip") {
        f.missing(sink, "tip", "add tip = <rotor radius, m>");
    }
    let span_ok = match (&root, &tip) {
        (Some((r, rs)), Some((t, _))) if r >= t => {
            sink.error(
                rs.clone(),
                Some(f.element()),
                format!("root {r} m is not inside the tip radius {t} m"),
                "the blade runs from root to tip: give root < tip",
            );
            false
        }
        _ => true,
    };
    let lag_hinge = read_hinge(sink, &mut f, "lag_hinge");
    let flap_hinge = read_hinge(sink, &mut f, "flap_hinge");
    let pitch_link_stiffness = f
        .positive(sink, "pitch_link_stiffness", Quantity::TorsionalStiffness)
        .map(|x| x.0);
    let pitch = read_angle(
        sink,
        &mut f,
        "pitch",
        "give the collective pitch of the blade, positive nose up, e.g. pitch = \"8 deg\"",
    );
    let tags = f
        .strings(sink, "tags")
        .map(|v| v.into_iter().map(|(s, _)| s).collect())
        .unwrap_or_default();
    for key in ["source", "note"] {
        f.string(sink, key);
    }
    // The aerodynamic description belongs to the performance model; the
    // structural reader leaves it to that reader.
    f.raw("aero");
    if f.has("twist") {
        sink.error(
            f.span_of("twist"),
            Some(f.element()),
            "`twist` belongs to the sections: the built-in twist varies along the span",
            "give it per station, e.g. sections = [{ r = 0.5, ..., twist = \"0 deg\" }, { r = 5.5, ..., twist = \"-8 deg\" }] (linear between stations, added to `pitch`)",
        );
        f.raw("twist");
    }
    if f.has("mass_offset") {
        sink.error(
            f.span_of("mass_offset"),
            Some(f.element()),
            "`mass_offset` belongs to the sections: the mass axis varies along the span",
            "give it per station, e.g. sections = [{ r = 0.5, ..., mass_offset = \"-24 mm\" }, ...] (chordwise, positive towards the leading edge; needs gj and polar_inertia)",
        );
        f.raw("mass_offset");
    }
    let precone = read_angle(
        sink,
        &mut f,
        "precone",
        "give the angle of the blade axis above the rotor plane, e.g. precone = \"2.5 deg\"",
    );
    let sections = match f.raw("sections") {
        None => {
            f.missing(
                sink,
                "sections",
                "add sections = [{ r = ..., mass = ..., ei_lag = ..., ei_flap = ... }, ...] or sections = \"blade.csv\"",
            );
            None
        }
        Some(v) => match v.get_ref() {
            DeValue::Array(items) => read_inline_sections(sink, f.element(), items),
            DeValue::String(rel) => {
                let base = Path::new(&sink.src.path).parent().unwrap_or(Path::new(""));
                let target = base.join(rel.as_ref());
                match read_file(&target) {
                    Ok(text) => {
                        let csv = SourceFile::new(target.to_string_lossy().into_owned(), text);
                        read_section_table(sink, &csv, f.element())
                    }
                    Err(e) => {
                        sink.error(
                            v.span(),
                            Some(f.element()),
                            format!("cannot read section table `{}`: {e}", target.display()),
                            "give a CSV path relative to the model file",
                        );
                        None
                    }
                }
            }
            other => {
                sink.error(
                    v.span(),
                    Some(f.element()),
                    format!(
                        "`sections` must be a list of tables or a CSV file name, found {}",
                        type_name(other)
                    ),
                    "write sections = [{ r = 0.5, mass = 12.0, ei_lag = 6.0e5, ei_flap = 2.0e5 }, ...]",
                );
                None
            }
        },
    };
    let element = f.element().to_string();
    f.finish(sink, ROTOR_KEYS);
    let sections = sections?;
    let stations = check_stations(sink, &element, sections)?;
    let (root, root_span) = root?;
    let (tip, tip_span) = tip?;
    if !span_ok {
        return None;
    }
    let cut = cut_to_span(
        sink,
        &element,
        &stations,
        (root, root_span.clone()),
        (tip, tip_span),
    )?;
    let hinges_ok = [("lag_hinge", &lag_hinge), ("flap_hinge", &flap_hinge)]
        .into_iter()
        .all(|(key, h)| match h {
            Some((h, hs)) if h.radius < root || h.radius >= tip => {
                sink.error(
                    hs.clone(),
                    Some(&element),
                    format!(
                        "{key} offset {} m is outside the blade (root {root} m, tip {tip} m)",
                        h.radius
                    ),
                    "put the hinge between root and tip (root <= offset < tip)",
                );
                false
            }
            _ => true,
        });
    let _ = root_span;
    let (name, name_span) = name?;
    let (hub, hub_span) = hub?;
    if !hinges_ok {
        return None;
    }
    Some(RawRotor {
        name: RawName {
            text: format!("{prefix}{name}"),
            file,
            span: name_span,
        },
        at: RawName {
            text: String::new(),
            file,
            span,
        },
        hub: RawName {
            text: format!("{prefix}{hub}"),
            file,
            span: hub_span,
        },
        blades: blades?,
        root,
        tip,
        sections: cut,
        lag_hinge: lag_hinge.map(|h| h.0),
        flap_hinge: flap_hinge.map(|h| h.0),
        pitch_link_stiffness,
        pitch,
        precone,
        tags,
    })
}

/// The angle `key` (rad, default 0), refused beyond +-90 deg with `fix`.
fn read_angle(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>, key: &str, fix: &str) -> f64 {
    match f.quantity(sink, key, Quantity::Angle) {
        Some((a, span)) if a.abs() > MAX_ANGLE => {
            sink.error(
                span,
                Some(f.element()),
                format!("{key} {} deg is beyond +-90 deg", sig(a.to_degrees(), 4)),
                fix,
            );
            0.0
        }
        found => found.map_or(0.0, |x| x.0),
    }
}

fn read_blade_count(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>) -> Option<usize> {
    let Some(v) = f.raw("blades") else {
        f.missing(sink, "blades", "add blades = <number of blades, e.g. 4>");
        return None;
    };
    match v.get_ref() {
        DeValue::Integer(i) => match i.as_str().replace('_', "").parse::<i64>() {
            Ok(n) if (1..=64).contains(&n) => Some(n as usize),
            _ => {
                sink.error(
                    v.span(),
                    Some(f.element()),
                    format!("blades = {} is not a blade count", i.as_str()),
                    "give a whole number of blades between 1 and 64",
                );
                None
            }
        },
        other => {
            sink.error(
                v.span(),
                Some(f.element()),
                format!("`blades` must be an integer, found {}", type_name(other)),
                "write blades = 4",
            );
            None
        }
    }
}

fn read_hinge(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    key: &str,
) -> Option<(Hinge, Range<usize>)> {
    let v = f.raw(key)?;
    let element = format!("{} {key}", f.element());
    match v.get_ref() {
        DeValue::Table(t) => {
            let mut h = Fields::new(t, v.span(), element);
            let offset = h.non_negative(sink, "offset", Quantity::Length);
            if offset.is_none() && !h.has("offset") {
                h.missing(
                    sink,
                    "offset",
                    "add offset = <hinge radius from the rotor axis, m>",
                );
            }
            let spring = h
                .non_negative(sink, "spring", Quantity::TorsionalStiffness)
                .map_or(0.0, |x| x.0);
            let damper = h
                .non_negative(sink, "damper", Quantity::TorsionalDamping)
                .map_or(0.0, |x| x.0);
            for k in ["source", "note"] {
                h.string(sink, k);
            }
            h.finish(sink, HINGE_KEYS);
            offset.map(|(radius, span)| {
                (
                    Hinge {
                        radius,
                        spring,
                        damper,
                    },
                    span,
                )
            })
        }
        _ => {
            // A bare number is the offset of a free hinge.
            read_quantity(sink, v, &element, key, Quantity::Length).map(|radius| {
                (
                    Hinge {
                        radius,
                        spring: 0.0,
                        damper: 0.0,
                    },
                    v.span(),
                )
            })
        }
    }
}

fn read_inline_sections(
    sink: &mut Sink<'_>,
    element: &str,
    items: &[toml::Spanned<DeValue<'_>>],
) -> Option<Vec<(BladeSection, Range<usize>)>> {
    let mut out = Vec::new();
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        let DeValue::Table(t) = item.get_ref() else {
            sink.error(
                item.span(),
                Some(element),
                format!(
                    "section {} must be a table, found {}",
                    i + 1,
                    type_name(item.get_ref())
                ),
                "write { r = 0.5, mass = 12.0, ei_lag = 6.0e5, ei_flap = 2.0e5 }",
            );
            ok = false;
            continue;
        };
        let label = format!("{element} section {}", i + 1);
        let mut f = Fields::new(t, item.span(), label.clone());
        let mut values = [None; SECTION_KEY_COUNT];
        for (slot, (key, q)) in values.iter_mut().zip(SECTION_KEYS) {
            *slot = f.quantity(sink, key, *q).map(|x| x.0);
        }
        let known: Vec<&str> = SECTION_KEYS.iter().map(|(k, _)| *k).collect();
        for (key, _) in &SECTION_KEYS[..4] {
            if !f.has(key) {
                f.missing(
                    sink,
                    key,
                    format!("each section needs {}", known[..4].join(", ")),
                );
            }
        }
        f.finish(sink, &known);
        match section_from(&values) {
            Some(s) => out.push((s, item.span())),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

/// Increasing radii, positive stiffness, non-negative mass; torsion all or nothing.
fn check_stations(
    sink: &mut Sink<'_>,
    element: &str,
    sections: Vec<(BladeSection, Range<usize>)>,
) -> Option<Vec<BladeSection>> {
    let mut ok = true;
    if sections.len() < 2 {
        let span = sections.first().map_or(0..1, |s| s.1.clone());
        sink.error(
            span,
            Some(element),
            format!(
                "a blade needs at least two sections, found {}",
                sections.len()
            ),
            "give the properties at the root and at the tip at least (linear in between)",
        );
        return None;
    }
    for (i, (s, span)) in sections.iter().enumerate() {
        let bad = |sink: &mut Sink<'_>, what: String, help: &str| {
            sink.error(span.clone(), Some(element), what, help.to_string());
        };
        if i > 0 && (s.radius <= sections[i - 1].0.radius || s.radius.is_nan()) {
            bad(
                sink,
                format!(
                    "section {}: r = {} m does not increase (previous section at r = {} m)",
                    i + 1,
                    s.radius,
                    sections[i - 1].0.radius
                ),
                "list the sections by increasing radius; for a step in properties use two sections a short distance apart",
            );
            ok = false;
        }
        if !(s.mass >= 0.0 && s.mass.is_finite()) {
            bad(
                sink,
                format!(
                    "section {}: mass {} kg/m must be finite and >= 0",
                    i + 1,
                    s.mass
                ),
                "give the mass per length in kg/m",
            );
            ok = false;
        }
        if s.twist.abs() > MAX_ANGLE {
            bad(
                sink,
                format!(
                    "section {}: twist {} deg is beyond +-90 deg",
                    i + 1,
                    sig(s.twist.to_degrees(), 4)
                ),
                "give the built-in twist at this station relative to the collective pitch, e.g. twist = \"-8 deg\"",
            );
            ok = false;
        }
        for (key, v) in [("ei_lag", s.ei_lag), ("ei_flap", s.ei_flap)] {
            if !(v > 0.0 && v.is_finite()) {
                bad(
                    sink,
                    format!(
                        "section {}: {key} = {v} N m^2 must be finite and positive",
                        i + 1
                    ),
                    "bending stiffness EI is positive; use a large value for a rigid direction",
                );
                ok = false;
            }
        }
        if i > 0 {
            let before = &sections[i - 1].0;
            let pairs = [
                ("ei_lag", Some(before.ei_lag), Some(s.ei_lag)),
                ("ei_flap", Some(before.ei_flap), Some(s.ei_flap)),
                ("gj", before.gj, s.gj),
            ];
            for (key, a, b) in pairs {
                let (Some(a), Some(b)) = (a, b) else { continue };
                let factor = a.max(b) / a.min(b);
                if a > 0.0 && b > 0.0 && factor > MAX_STATION_FACTOR {
                    bad(
                        sink,
                        format!(
                            "section {}: {key} changes by a factor {factor:.1e} from the section before (r = {} m), more than the {MAX_STATION_FACTOR:e} the blade solvers take between neighbours",
                            i + 1,
                            before.radius
                        ),
                        "the stiffness is linear between stations, and its inverse then has a pole just outside the interval; check the exponent, give a rigid direction the same large value all along, or add stations between",
                    );
                    ok = false;
                }
            }
        }
        for (key, v) in [
            ("gj", s.gj),
            ("polar_inertia", s.polar_inertia),
            ("propeller_inertia", s.propeller_inertia),
        ] {
            if let Some(v) = v {
                let positive_required = key != "propeller_inertia";
                if !v.is_finite() || (positive_required && v <= 0.0) {
                    bad(
                        sink,
                        format!(
                            "section {}: {key} = {v} must be finite{}",
                            i + 1,
                            if positive_required {
                                " and positive"
                            } else {
                                ""
                            }
                        ),
                        "torsion needs gj > 0 (N m^2) and polar_inertia > 0 (kg m)",
                    );
                    ok = false;
                }
            }
        }
        if !s.mass_offset.is_finite() {
            bad(
                sink,
                format!("section {}: mass_offset must be finite", i + 1),
                "give the chordwise offset of the mass axis from the elastic axis, e.g. mass_offset = \"-24 mm\"",
            );
            ok = false;
        } else if s.mass_offset != 0.0 {
            match s.polar_inertia {
                None => {
                    bad(
                        sink,
                        format!(
                            "section {}: mass_offset couples torsion with bending, but the sections carry no torsion data",
                            i + 1
                        ),
                        "give gj and polar_inertia on every section (the polar inertia about the elastic axis), or remove mass_offset",
                    );
                    ok = false;
                }
                Some(ip) if ip > 0.0 && ip <= s.mass * s.mass_offset * s.mass_offset => {
                    bad(
                        sink,
                        format!(
                            "section {}: polar_inertia {} kg m is not above mass x mass_offset^2 = {} kg m",
                            i + 1,
                            sig(ip, 4),
                            sig(s.mass * s.mass_offset * s.mass_offset, 4)
                        ),
                        "polar_inertia is about the elastic axis and includes m e^2: check its axis and the offset's unit",
                    );
                    ok = false;
                }
                Some(_) => {}
            }
        }
        let torsion = [s.gj.is_some(), s.polar_inertia.is_some()];
        let first = [
            sections[0].0.gj.is_some(),
            sections[0].0.polar_inertia.is_some(),
        ];
        if torsion[0] != torsion[1] || torsion != first {
            bad(
                sink,
                format!("section {}: torsion data is incomplete", i + 1),
                "give gj and polar_inertia on every section, or on none (no torsion modes)",
            );
            ok = false;
        }
    }
    if ok && sections.iter().all(|s| s.0.mass == 0.0) {
        sink.error(
            sections[0].1.clone(),
            Some(element),
            "the blade has no mass",
            "give the mass per length of the sections in kg/m",
        );
        ok = false;
    }
    ok.then(|| sections.into_iter().map(|(section, _)| section).collect())
}

/// Sections restricted to [root, tip], interpolated at both ends. A span the
/// sections do not cover is reported at the `root` or `tip` key: the sections
/// may come from a CSV file, whose positions do not belong to this file.
fn cut_to_span(
    sink: &mut Sink<'_>,
    element: &str,
    stations: &[BladeSection],
    (root, root_span): (f64, Range<usize>),
    (tip, tip_span): (f64, Range<usize>),
) -> Option<Vec<BladeSection>> {
    let (first, last) = (&stations[0], &stations[stations.len() - 1]);
    // Allow rounding of printed radii (1 um).
    let slack = 1e-6 * tip.max(1.0);
    if first.radius > root + slack || last.radius < tip - slack {
        let span = if first.radius > root + slack {
            root_span
        } else {
            tip_span
        };
        sink.error(
            span,
            Some(element),
            format!(
                "the sections cover r = {} to {} m but the blade runs from root = {root} m to tip = {tip} m",
                first.radius, last.radius
            ),
            "give sections from the root to the tip (the first at r <= root, the last at r >= tip)",
        );
        return None;
    }
    let mut out = vec![section_at(stations, root)];
    out.extend(
        stations
            .iter()
            .filter(|s| s.radius > root + slack && s.radius < tip - slack)
            .copied(),
    );
    out.push(section_at(stations, tip));
    out[0].radius = root;
    let n = out.len();
    out[n - 1].radius = tip;
    Some(out)
}
