//! Reading `[[node]]`, `[[shaft]]` and `[[gear]]` blocks.

use std::f64::consts::PI;
use std::ops::Range;

use toml::de::{DeTable, DeValue};

use super::fields::{check_sign, number_of, Fields, Sink};
use super::raw::{RawGear, RawName, RawNode, RawShaft};
use crate::elements::identification;
use crate::model::ShaftKind;
use crate::units::Quantity;

const NODE_KEYS: &[&str] = &[
    "name", "inertia", "fixed", "speed", "tags", "source", "note",
];
const SHAFT_KEYS: &[&str] = &[
    "name",
    "between",
    "stiffness",
    "inertia",
    "shear_modulus",
    "polar_moment",
    "outer_diameter",
    "inner_diameter",
    "length",
    "density",
    "segments",
    "damping",
    "source",
    "note",
];
const SEGMENT_KEYS: &[&str] = &[
    "length",
    "outer_diameter",
    "inner_diameter",
    "shear_modulus",
    "density",
    "load_path",
    "note",
];
const MESH_KEYS: &[&str] = &[
    "c_gamma",
    "pitch_diameter",
    "face_width",
    "helix_angle",
    "planets",
    "note",
];
const GEAR_KEYS: &[&str] = &[
    "name",
    "between",
    "ratio",
    "teeth",
    "mesh_stiffness",
    "mesh",
    "damping",
    "source",
    "note",
];

fn name_of(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    file: usize,
    prefix: &str,
) -> Option<RawName> {
    f.string(sink, "name").map(|(text, span)| RawName {
        text: format!("{prefix}{text}"),
        file,
        span,
    })
}

/// Read a `[[node]]`.
pub fn read_node(
    sink: &mut Sink<'_>,
    (t, span): (&DeTable<'_>, Range<usize>),
    file: usize,
    prefix: &str,
) -> Option<RawNode> {
    let mut f = Fields::new(t, span, "[[node]]");
    let name = name_of(sink, &mut f, file, prefix);
    if let Some(n) = &name {
        f.set_element(format!("node `{}`", n.text));
    } else if !f.has("name") {
        f.missing(
            sink,
            "name",
            "add name = \"...\"; every node needs a unique name",
        );
    }
    let inertia = f.non_negative(sink, "inertia", Quantity::Inertia);
    if inertia.is_none() && !f.has("inertia") {
        f.missing(
            sink,
            "inertia",
            "add inertia = <kg m^2 at the node's own speed>",
        );
    }
    let fixed = f.boolean(sink, "fixed").unwrap_or(false);
    let speed = f.quantity(sink, "speed", Quantity::AngularSpeed);
    let tags = f
        .strings(sink, "tags")
        .map(|v| v.into_iter().map(|(s, _)| s).collect())
        .unwrap_or_default();
    f.string(sink, "source");
    f.string(sink, "note");
    f.finish(sink, NODE_KEYS);
    // An element with a bad value still takes part in name and topology
    // checks (its problem is already reported), so one mistake does not
    // cascade into "unknown node" errors elsewhere.
    Some(RawNode {
        name: name?,
        inertia: inertia.map_or(0.0, |x| x.0),
        fixed,
        tags,
        speed,
    })
}

/// `between = ["a", "b"]`.
fn read_between(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
    file: usize,
    prefix: &str,
) -> Option<[RawName; 2]> {
    let Some(list) = f.strings(sink, "between") else {
        if !f.has("between") {
            f.missing(
                sink,
                "between",
                "add between = [\"<first node>\", \"<second node>\"]",
            );
        }
        return None;
    };
    if list.len() != 2 {
        sink.error(
            f.span_of("between"),
            Some(f.element()),
            format!(
                "`between` must name exactly two nodes, found {}",
                list.len()
            ),
            "write between = [\"<first node>\", \"<second node>\"]",
        );
        return None;
    }
    let mut it = list.into_iter().map(|(text, span)| RawName {
        text: format!("{prefix}{text}"),
        file,
        span,
    });
    Some([it.next()?, it.next()?])
}

fn label(kind: &str, name: &Option<RawName>, between: &Option<[RawName; 2]>) -> String {
    match (name, between) {
        (Some(n), _) => format!("{kind} `{}`", n.text),
        (None, Some([a, b])) => format!("{kind} `{}-{}`", a.text, b.text),
        (None, None) => format!("[[{kind}]]"),
    }
}

/// Read a `[[shaft]]`: lumped, continuous by stiffness and inertia, or by geometry.
pub fn read_shaft(
    sink: &mut Sink<'_>,
    (t, span): (&DeTable<'_>, Range<usize>),
    file: usize,
    prefix: &str,
) -> Option<RawShaft> {
    let mut f = Fields::new(t, span.clone(), "[[shaft]]");
    let name = name_of(sink, &mut f, file, prefix);
    let between = read_between(sink, &mut f, file, prefix);
    f.set_element(label("shaft", &name, &between));
    let damping = f
        .non_negative(sink, "damping", Quantity::TorsionalDamping)
        .map_or(0.0, |d| d.0);
    f.string(sink, "source");
    f.string(sink, "note");

    let geometry_keys = [
        "shear_modulus",
        "polar_moment",
        "outer_diameter",
        "inner_diameter",
        "density",
    ];
    let by_stiffness = f.has("stiffness");
    let by_geometry = geometry_keys.iter().any(|k| f.has(k));
    let mut end_inertia = [0.0, 0.0];
    let kind = if f.has("segments") {
        if by_stiffness || by_geometry {
            sink.error(
                f.span_of("segments"),
                Some(f.element()),
                "the shaft is given by `segments` and also by stiffness or geometry",
                "keep only the segment list, or remove it",
            );
            for k in ["stiffness", "inertia", "length"]
                .iter()
                .chain(geometry_keys.iter())
            {
                f.raw(k);
            }
            f.raw("segments");
            None
        } else {
            read_segments(sink, &mut f).map(|id| {
                end_inertia = [id.inertia_first, id.inertia_second];
                ShaftKind::Lumped {
                    stiffness: id.stiffness,
                }
            })
        }
    } else if by_stiffness && by_geometry {
        let geo: Vec<&str> = geometry_keys.iter().copied().filter(|k| f.has(k)).collect();
        sink.error(
            f.span_of("stiffness"),
            Some(f.element()),
            format!(
                "the shaft is defined both by `stiffness` and by geometry ({})",
                geo.join(", ")
            ),
            "keep either stiffness (and optionally inertia) or the geometry (shear_modulus, polar_moment or diameters, length, density), not both",
        );
        for k in ["stiffness", "inertia", "length"]
            .iter()
            .chain(geometry_keys.iter())
        {
            f.raw(k);
        }
        None
    } else if by_geometry {
        read_shaft_geometry(sink, &mut f)
    } else if by_stiffness {
        let k = f.positive(sink, "stiffness", Quantity::TorsionalStiffness);
        let inertia = f.positive(sink, "inertia", Quantity::Inertia);
        let length = f
            .positive(sink, "length", Quantity::Length)
            .map_or(0.0, |l| l.0);
        match (k, inertia, f.has("inertia")) {
            (Some((k, _)), Some((j, _)), _) => Some(ShaftKind::Continuous {
                stiffness: k,
                inertia: j,
                length,
            }),
            (Some((k, _)), None, false) => Some(ShaftKind::Lumped { stiffness: k }),
            _ => None,
        }
    } else {
        f.missing(
            sink,
            "stiffness",
            "give stiffness = <N m/rad>, or the geometry: shear_modulus, polar_moment (or outer_diameter), length, density",
        );
        None
    };
    f.finish(sink, SHAFT_KEYS);
    Some(RawShaft {
        name,
        at: RawName {
            text: String::new(),
            file,
            span,
        },
        between: between?,
        kind: kind.unwrap_or(ShaftKind::Lumped { stiffness: 1.0 }),
        end_inertia,
        damping,
    })
}

/// Continuous shaft from G, I_p (or diameters), L, rho: k = G I_p / L, J_s = rho I_p L.
fn read_shaft_geometry(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>) -> Option<ShaftKind> {
    let g = f.positive(sink, "shear_modulus", Quantity::Modulus);
    let rho = f.positive(sink, "density", Quantity::Density);
    let length = f.positive(sink, "length", Quantity::Length);
    let ip = if f.has("polar_moment") {
        if f.has("outer_diameter") || f.has("inner_diameter") {
            sink.error(
                f.span_of("polar_moment"),
                Some(f.element()),
                "both `polar_moment` and diameters are given",
                "give either polar_moment or outer_diameter (and inner_diameter), not both",
            );
            f.raw("outer_diameter");
            f.raw("inner_diameter");
            None
        } else {
            f.positive(sink, "polar_moment", Quantity::AreaMoment)
                .map(|x| x.0)
        }
    } else if f.has("outer_diameter") {
        let d_out = f.positive(sink, "outer_diameter", Quantity::Length);
        let d_in = f
            .non_negative(sink, "inner_diameter", Quantity::Length)
            .map_or(Some(0.0), |x| Some(x.0))
            .filter(|_| !f.has("inner_diameter") || d_out.is_some());
        match (d_out, d_in) {
            (Some((d_out, _)), Some(d_in)) if d_in < d_out => {
                Some(PI / 32.0 * (d_out.powi(4) - d_in.powi(4)))
            }
            (Some((d_out, _)), Some(d_in)) => {
                sink.error(
                    f.span_of("inner_diameter"),
                    Some(f.element()),
                    format!("inner_diameter {d_in} m is not smaller than outer_diameter {d_out} m"),
                    "make the bore smaller than the outer diameter",
                );
                None
            }
            _ => None,
        }
    } else {
        f.missing(
            sink,
            "polar_moment",
            "give polar_moment = <m^4> or outer_diameter (and inner_diameter) in m",
        );
        None
    };
    for (key, value) in [
        ("shear_modulus", g.is_some()),
        ("density", rho.is_some()),
        ("length", length.is_some()),
    ] {
        if !value && !f.has(key) {
            f.missing(sink, key, format!("a shaft given by geometry needs {key}"));
        }
    }
    let (g, rho, l, ip) = (g?.0, rho?.0, length?.0, ip?);
    Some(ShaftKind::Continuous {
        stiffness: g * ip / l,
        inertia: rho * ip * l,
        length: l,
    })
}

/// Read a `[[gear]]`.
pub fn read_gear(
    sink: &mut Sink<'_>,
    (t, span): (&DeTable<'_>, Range<usize>),
    file: usize,
    prefix: &str,
) -> Option<RawGear> {
    let mut f = Fields::new(t, span.clone(), "[[gear]]");
    let name = name_of(sink, &mut f, file, prefix);
    let between = read_between(sink, &mut f, file, prefix);
    f.set_element(label("gear", &name, &between));
    let ratio = read_ratio(sink, &mut f);
    let mesh_stiffness = if f.has("mesh") {
        if f.has("mesh_stiffness") {
            sink.error(
                f.span_of("mesh"),
                Some(f.element()),
                "both `mesh_stiffness` and tooth data `mesh` are given",
                "keep one of them",
            );
            f.raw("mesh");
            f.raw("mesh_stiffness");
            None
        } else {
            read_mesh(sink, &mut f).map(Some)
        }
    } else if f.has("mesh_stiffness") {
        f.positive(sink, "mesh_stiffness", Quantity::TorsionalStiffness)
            .map(|(k, _)| Some(k))
    } else {
        Some(None)
    };
    let damping = f
        .non_negative(sink, "damping", Quantity::TorsionalDamping)
        .map_or(0.0, |d| d.0);
    f.string(sink, "source");
    f.string(sink, "note");
    f.finish(sink, GEAR_KEYS);
    Some(RawGear {
        name,
        at: RawName {
            text: String::new(),
            file,
            span,
        },
        between: between?,
        ratio: ratio.unwrap_or(1.0),
        mesh_stiffness: mesh_stiffness.unwrap_or(None),
        damping,
    })
}

/// `ratio = 10.0`, `ratio = "19846:8487"` or `teeth = [z_first, z_second]`.
fn read_ratio(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>) -> Option<f64> {
    let element = f.element().to_string();
    let help = "write ratio = speed(first)/speed(second), e.g. ratio = 10.0 or ratio = \"19846:8487\", or teeth = [z_first, z_second]";
    let ratio = match (f.has("ratio"), f.has("teeth")) {
        (true, true) => {
            sink.error(
                f.span_of("teeth"),
                Some(&element),
                "both `ratio` and `teeth` are given",
                "keep one of them",
            );
            f.raw("ratio");
            f.raw("teeth");
            return None;
        }
        (false, false) => {
            f.missing(sink, "ratio", help);
            return None;
        }
        (true, false) => {
            let v = f.raw("ratio")?;
            match v.get_ref() {
                DeValue::String(s) if s.contains(':') => {
                    let parts: Vec<Option<f64>> =
                        s.split(':').map(|p| p.trim().parse::<f64>().ok()).collect();
                    match parts.as_slice() {
                        [Some(a), Some(b)] if *b != 0.0 => (a / b, v.span()),
                        _ => {
                            sink.error(
                                v.span(),
                                Some(&element),
                                format!("ratio \"{s}\" is not of the form \"a:b\" with numbers a, b and b not 0"),
                                help,
                            );
                            return None;
                        }
                    }
                }
                _ => {
                    let (x, span) = f.quantity(sink, "ratio", Quantity::Dimensionless)?;
                    (x, span)
                }
            }
        }
        (false, true) => {
            let v = f.raw("teeth")?;
            let counts: Option<Vec<f64>> = match v.get_ref() {
                DeValue::Array(a) => a.iter().map(|x| number_of(x.get_ref())).collect(),
                _ => None,
            };
            match counts.as_deref() {
                Some([z1, z2]) if *z1 > 0.0 && *z2 > 0.0 => (z2 / z1, v.span()),
                _ => {
                    sink.error(
                        v.span(),
                        Some(&element),
                        "`teeth` must be two positive tooth counts [z_first, z_second]",
                        "write teeth = [23, 91]; the ratio speed(first)/speed(second) is z_second/z_first",
                    );
                    return None;
                }
            }
        }
    };
    let (r, span) = ratio;
    if !r.is_finite() {
        check_sign(
            sink,
            &element,
            "ratio",
            Quantity::Dimensionless,
            r,
            span,
            false,
        );
        return None;
    }
    if r == 0.0 {
        sink.error(
            span,
            Some(&element),
            "gear ratio is zero",
            "a ratio is speed(first)/speed(second) and cannot be 0; use a nonzero value (negative reverses rotation)",
        );
        return None;
    }
    if !(1.0 / MAX_GEAR_RATIO..=MAX_GEAR_RATIO).contains(&r.abs()) {
        sink.error(
            span,
            Some(&element),
            format!("gear ratio {r:e} is beyond 1e-6..1e6 in magnitude"),
            "a ratio is speed(first)/speed(second) of one stage (tens at most); give each stage as its own [[gear]]",
        );
        return None;
    }
    Some(r)
}

/// Largest magnitude of one gear stage's ratio (and smallest of its inverse):
/// real stages stay below 100; beyond this the reduced inertias of a few
/// stages in series leave the floating-point range.
const MAX_GEAR_RATIO: f64 = 1e6;

/// Inline tables of an array key, reporting other items.
fn inline_tables<'t, 'i>(
    sink: &mut Sink<'_>,
    f: &mut Fields<'t, 'i>,
    key: &str,
    help: &str,
) -> Vec<(&'t DeTable<'i>, Range<usize>)> {
    let element = f.element().to_string();
    let Some(v) = f.raw(key) else {
        return Vec::new();
    };
    match v.get_ref() {
        DeValue::Array(items) if !items.is_empty() => items
            .iter()
            .filter_map(|item| match item.get_ref() {
                DeValue::Table(t) => Some((t, item.span())),
                _ => {
                    sink.error(
                        item.span(),
                        Some(&element),
                        format!("each entry of `{key}` must be a table"),
                        help,
                    );
                    None
                }
            })
            .collect(),
        _ => {
            sink.error(
                v.span(),
                Some(&element),
                format!("`{key}` must be a non-empty list of tables"),
                help,
            );
            Vec::new()
        }
    }
}

/// `segments = [{ length, outer_diameter, inner_diameter, shear_modulus, density, load_path }]`,
/// first node to second node, reduced to one stiffness and two end inertias (seed 001 eqs. 1-3).
fn read_segments(
    sink: &mut Sink<'_>,
    f: &mut Fields<'_, '_>,
) -> Option<identification::ShaftIdentification> {
    let help = "write segments = [{ length = 0.1, outer_diameter = 0.08, inner_diameter = 0.06, shear_modulus = 79.3e9, density = 7850.0, load_path = true }, ...]";
    let tables = inline_tables(sink, f, "segments", help);
    let element = f.element().to_string();
    let mut segments = Vec::new();
    let mut ok = !tables.is_empty();
    for (i, (t, span)) in tables.into_iter().enumerate() {
        let mut sf = Fields::new(t, span, format!("{element}, segment {}", i + 1));
        let length = sf.positive(sink, "length", Quantity::Length);
        let outer = sf.positive(sink, "outer_diameter", Quantity::Length);
        let inner = sf
            .non_negative(sink, "inner_diameter", Quantity::Length)
            .map(|x| x.0);
        let g = sf.positive(sink, "shear_modulus", Quantity::Modulus);
        let rho = sf.positive(sink, "density", Quantity::Density);
        let load_path = sf.boolean(sink, "load_path").unwrap_or(true);
        for key in ["length", "outer_diameter", "shear_modulus", "density"] {
            if !sf.has(key) {
                sf.missing(sink, key, help);
            }
        }
        sf.string(sink, "note");
        sf.finish(sink, SEGMENT_KEYS);
        match (length, outer, g, rho) {
            (Some(l), Some(d), Some(g), Some(rho)) => {
                segments.push(identification::HollowSegment {
                    length: l.0,
                    outer_radius: d.0 / 2.0,
                    inner_radius: inner.unwrap_or(0.0) / 2.0,
                    shear_modulus: g.0,
                    density: rho.0,
                    in_load_path: load_path,
                })
            }
            _ => ok = false,
        }
    }
    if !ok {
        return None;
    }
    match identification::identify_hollow_shaft(&segments) {
        Ok(id) => Some(id),
        Err(e) => {
            sink.error(f.span_of("segments"), Some(&element), e.to_string(), help);
            None
        }
    }
}

/// Tooth data of a gear stage -> mesh stiffness referred to the first wheel (DIN 3990 after seed 001 eqs. 4-6).
fn read_mesh(sink: &mut Sink<'_>, f: &mut Fields<'_, '_>) -> Option<f64> {
    let help = "write mesh = { c_gamma = 1.0e10, pitch_diameter = 0.12, face_width = [0.03, 0.03], helix_angle = \"20 deg\" } (add planets = 3 and three face widths [sun, planet, ring] for a planetary stage)";
    let element = f.element().to_string();
    let v = f.raw("mesh")?;
    let DeValue::Table(t) = v.get_ref() else {
        sink.error(
            v.span(),
            Some(&element),
            "`mesh` must be a table of tooth data",
            help,
        );
        return None;
    };
    let mut mf = Fields::new(t, v.span(), format!("{element}, mesh"));
    let c_gamma = mf.positive(sink, "c_gamma", Quantity::MeshStiffnessPerWidth);
    let d = mf.positive(sink, "pitch_diameter", Quantity::Length);
    let helix = mf
        .non_negative(sink, "helix_angle", Quantity::Angle)
        .map_or(0.0, |x| x.0);
    let planets = mf
        .quantity(sink, "planets", Quantity::Dimensionless)
        .map(|x| x.0);
    let widths: Option<Vec<f64>> = mf.raw("face_width").and_then(|w| match w.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .map(|x| {
                super::fields::read_quantity(sink, x, &element, "face_width", Quantity::Length)
            })
            .collect(),
        _ => super::fields::read_quantity(sink, w, &element, "face_width", Quantity::Length)
            .map(|x| vec![x]),
    });
    for key in ["c_gamma", "pitch_diameter", "face_width"] {
        if !mf.has(key) {
            mf.missing(sink, key, help);
        }
    }
    mf.string(sink, "note");
    let mesh_span = mf.span();
    mf.finish(sink, MESH_KEYS);
    let (c, d, widths) = (c_gamma?.0, d?.0, widths?);
    let result = match (planets, widths.as_slice()) {
        (None, [b]) => identification::spur_stage_stiffness(c, d, *b, *b, helix),
        (None, [b1, b2]) => identification::spur_stage_stiffness(c, d, *b1, *b2, helix),
        (Some(n), [bs, bp, br]) if n >= 1.0 && n.fract() == 0.0 => {
            identification::planetary_stage_stiffness(c, d, *bs, *bp, *br, helix, n as u32)
        }
        _ => {
            sink.error(
                mesh_span,
                Some(&element),
                "face_width must list 1 or 2 widths for a spur/bevel stage, or 3 widths [sun, planet, ring] with a whole number of planets for a planetary stage",
                help,
            );
            return None;
        }
    };
    match result {
        Ok(k) => Some(k),
        Err(e) => {
            sink.error(mesh_span, Some(&element), e.to_string(), help);
            None
        }
    }
}
