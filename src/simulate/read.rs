//! The scenario file (TOML): read with source spans, units converted, names resolved
//! against the model it points at; every problem is reported with file, line, element
//! and fix, as for model files.

use std::ops::Range;
use std::path::Path;

use toml::de::{DeTable, DeValue};

use crate::input::fields::{
    array_of_tables, number_of, parse_document, read_quantity, type_name, Fields, Sink,
};
use crate::input::{Diagnostic, Parameters, SourceFile};
use crate::model::{Model, NodeId, Origin};
use crate::text::closest;
use crate::units::Quantity;

use super::profile::Profile;
use super::scenario::{
    BladeLoad, Freewheel, Initial, OutputSpec, PrescribedSpeed, RatioSchedule, Scenario, Settings,
    TorqueLaw, TorqueSource, DEFAULT_RHO_INF,
};
use super::SimulateError;

#[path = "read_aero.rs"]
mod read_aero;
#[path = "read_controller.rs"]
mod read_controller;
#[path = "read_engines.rs"]
mod read_engines;

const TOP_KEYS: &[&str] = &[
    "model",
    "name",
    "description",
    "note",
    "source",
    "simulation",
    "torque",
    "speed",
    "ratio",
    "freewheel",
    "blade_load",
    "aero_torque",
    "initial",
    "output",
    "engines",
    "engine_event",
    "controller",
];

/// Most samples a run may ask for (memory guard: 50 columns of 1e8 samples is 40 GB).
pub const MAX_SAMPLES: f64 = 1.0e8;

/// Read a scenario file and the model it names (relative to the scenario's folder).
///
/// # Errors
/// [`SimulateError::Io`], [`SimulateError::Model`] for a bad model file,
/// [`SimulateError::Invalid`] with every problem of the scenario file.
pub fn load_scenario(path: impl AsRef<Path>) -> Result<(Model, Scenario), SimulateError> {
    let path = path.as_ref();
    let label = path.to_string_lossy().into_owned();
    let text = std::fs::read_to_string(path).map_err(|source| SimulateError::Io {
        path: label.clone(),
        source,
    })?;
    load_scenario_text(&label, &text, &mut |p| std::fs::read_to_string(p))
}

/// Read a scenario from text; `label` names it in messages and anchors the model path,
/// which (and the model's includes) is read through `read_file`.
///
/// # Errors
/// As [`load_scenario`].
pub fn load_scenario_text(
    label: &str,
    text: &str,
    read_file: &mut dyn FnMut(&Path) -> std::io::Result<String>,
) -> Result<(Model, Scenario), SimulateError> {
    let src = SourceFile::new(label, text);
    let doc = match parse_document(
        &src,
        "fix the TOML syntax at this point (strings in quotes, one key = value per line)",
    ) {
        Ok(d) => d,
        Err(diagnostics) => return Err(SimulateError::Invalid { diagnostics }),
    };
    let mut diags = Vec::new();
    let mut sink = Sink::without_parameters(&src, &mut diags);
    let mut top = Fields::new(&doc, 0..0, "scenario");
    let Some((model_rel, model_span)) = top.string(&mut sink, "model") else {
        if !top.has("model") {
            top.missing(
                &mut sink,
                "model",
                "add model = \"<model file>.toml\" (relative to this scenario file) at the top",
            );
        }
        return Err(SimulateError::Invalid { diagnostics: diags });
    };
    let base = Path::new(label).parent().unwrap_or(Path::new(""));
    let model_path = base.join(&model_rel);
    let model_text = match read_file(&model_path) {
        Ok(t) => t,
        Err(e) => {
            sink.error(
                model_span,
                None,
                format!("cannot read model file `{}`: {e}", model_path.display()),
                "give the model's path relative to this scenario file",
            );
            return Err(SimulateError::Invalid { diagnostics: diags });
        }
    };
    let model = crate::input::load_text(
        &model_path.to_string_lossy(),
        model_text,
        &Parameters::default(),
        read_file,
    )?;
    for key in ["name", "description", "note", "source"] {
        top.string(&mut sink, key);
    }
    let mut r = Reader {
        sink,
        model: &model,
    };
    let settings = r.settings(&doc);
    let have_settings = settings.is_some();
    let mut scenario = Scenario::new(settings.unwrap_or_else(|| Settings::new(1.0, 1.0)));
    for (t, span) in r.tables(&doc, "torque") {
        if let Some(x) = r.torque(t, span) {
            scenario.torques.push(x);
        }
    }
    for (t, span) in r.tables(&doc, "speed") {
        if let Some(x) = r.speed(t, span) {
            scenario.speeds.push(x);
        }
    }
    for (t, span) in r.tables(&doc, "ratio") {
        if let Some(x) = r.ratio(t, span) {
            scenario.ratios.push(x);
        }
    }
    for (t, span) in r.tables(&doc, "freewheel") {
        if let Some(x) = r.freewheel(t, span) {
            scenario.freewheels.push(x);
        }
    }
    scenario.engines = r.engine_options(&doc);
    r.check_engines_off(&doc, &scenario.engines);
    for (t, span) in r.tables(&doc, "engine_event") {
        let settings = have_settings.then_some(&scenario.settings);
        if let Some(x) = r.engine_event(t, span, settings) {
            scenario.engine_events.push(x);
        }
    }
    for (t, span) in r.tables(&doc, "blade_load") {
        if let Some(x) = r.blade_load(t, span) {
            scenario.blade_loads.push(x);
        }
    }
    for (t, span) in r.tables(&doc, "aero_torque") {
        match r.aero_torque(t, span, base, &model_path, read_file) {
            Some(read_aero::AeroTarget::Node(x)) => scenario.torques.push(x),
            Some(read_aero::AeroTarget::Blades(x)) => scenario.blade_loads.push(x),
            None => {}
        }
    }
    scenario.initial = r.initial(&doc);
    scenario.output = r.output(&doc);
    scenario.controller = r.controller(&doc, &scenario);
    for key in &TOP_KEYS[5..] {
        top.raw(key);
    }
    top.finish(&mut r.sink, TOP_KEYS);
    if !diags.is_empty() {
        return Err(SimulateError::Invalid { diagnostics: diags });
    }
    Ok((model, scenario))
}

struct Reader<'s, 'm> {
    sink: Sink<'s>,
    model: &'m Model,
}

impl Reader<'_, '_> {
    fn origin(&self, span: &Range<usize>) -> Origin {
        let (line, column) = self.sink.src.line_column(span.start);
        Origin {
            file: self.sink.src.path.clone(),
            line,
            column,
        }
    }

    fn error(&mut self, span: Range<usize>, element: &str, message: String, help: String) {
        self.sink.error(span, Some(element), message, help);
    }

    fn table<'t, 'i>(
        &mut self,
        doc: &'t DeTable<'i>,
        key: &str,
    ) -> Option<(&'t DeTable<'i>, Range<usize>)> {
        let v = doc.get(key)?;
        match v.get_ref() {
            DeValue::Table(t) => Some((t, v.span())),
            other => {
                self.sink.error(
                    v.span(),
                    None,
                    format!("`{key}` must be a table, found {}", type_name(other)),
                    format!("write [{key}] followed by key = value lines"),
                );
                None
            }
        }
    }

    fn tables<'t, 'i>(
        &mut self,
        doc: &'t DeTable<'i>,
        key: &str,
    ) -> Vec<(&'t DeTable<'i>, Range<usize>)> {
        array_of_tables(&mut self.sink, doc, key)
    }

    /// A name of the model's nodes, with a suggestion when unknown.
    fn node(&mut self, f: &mut Fields<'_, '_>, key: &str) -> Option<NodeId> {
        let element = f.element().to_string();
        let Some((name, span)) = f.string(&mut self.sink, key) else {
            if !f.has(key) {
                f.missing(&mut self.sink, key, format!("add {key} = \"<node name>\""));
            }
            return None;
        };
        self.resolve_node(&name, span, &element)
    }

    fn resolve_node(&mut self, name: &str, span: Range<usize>, element: &str) -> Option<NodeId> {
        if let Some(id) = self.model.node_id(name) {
            return Some(id);
        }
        let known: Vec<&str> = self.model.nodes.iter().map(|n| n.name.as_str()).collect();
        self.unknown(span, element, "node", name, &known);
        None
    }

    fn unknown(
        &mut self,
        span: Range<usize>,
        element: &str,
        kind: &str,
        name: &str,
        known: &[&str],
    ) {
        let hint = closest(name, known)
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        self.error(
            span,
            element,
            format!("unknown {kind} `{name}` (model `{}`)", self.model.name),
            format!("{hint}{kind}s of the model: {}", known.join(", ")),
        );
    }

    fn settings(&mut self, doc: &DeTable<'_>) -> Option<Settings> {
        let Some((t, span)) = self.table(doc, "simulation") else {
            if doc.get("simulation").is_none() {
                self.sink.error(
                    0..1,
                    None,
                    "the scenario has no [simulation] block",
                    "add [simulation] with duration = <s> and step = <s>",
                );
            }
            return None;
        };
        let mut f = Fields::new(t, span.clone(), "[simulation]");
        let duration = f.positive(&mut self.sink, "duration", Quantity::Time);
        let step = f.positive(&mut self.sink, "step", Quantity::Time);
        if !f.has("duration") {
            f.missing(
                &mut self.sink,
                "duration",
                "add duration = <simulated time in s>",
            );
        }
        if !f.has("step") {
            f.missing(
                &mut self.sink,
                "step",
                "add step = <fixed time step in s>, e.g. 1.0e-3",
            );
        }
        let mut s = Settings::new(duration?.0, step.clone()?.0);
        s.origin = self.origin(&step.as_ref()?.1);
        if s.step > s.duration {
            self.error(
                step?.1,
                "[simulation]",
                format!(
                    "`step` {} s is longer than `duration` {} s",
                    s.step, s.duration
                ),
                "give a step shorter than the duration".into(),
            );
            return None;
        }
        if s.duration / s.step > MAX_SAMPLES {
            self.error(
                span.clone(),
                "[simulation]",
                format!(
                    "duration / step = {:.3e} samples is more than {MAX_SAMPLES:e}",
                    s.duration / s.step
                ),
                "shorten the duration or lengthen the step".into(),
            );
            return None;
        }
        if let Some(v) = f.raw("substeps") {
            match number_of(v.get_ref()) {
                Some(x) if (1.0..=10_000.0).contains(&x) && x.fract() == 0.0 => {
                    s.substeps = Some(x as usize)
                }
                _ => self.error(
                    v.span(),
                    "[simulation]",
                    "`substeps` must be a whole number from 1 to 10000".into(),
                    "write e.g. substeps = 4 (integration steps per output step)".into(),
                ),
            }
        }
        s.rho_inf = DEFAULT_RHO_INF;
        if let Some((x, sp)) = f.non_negative(&mut self.sink, "rho_inf", Quantity::Dimensionless) {
            if x > 1.0 {
                self.error(
                    sp,
                    "[simulation]",
                    format!("`rho_inf` = {x} lies outside 0..=1"),
                    "give the spectral radius at infinity between 0 (most damping) and 1 (none)"
                        .into(),
                );
            }
            s.rho_inf = x;
        }
        s.retain_below = f
            .positive(&mut self.sink, "retain_below", Quantity::Frequency)
            .map(|x| x.0);
        f.finish(
            &mut self.sink,
            &["duration", "step", "substeps", "rho_inf", "retain_below"],
        );
        Some(s)
    }

    /// Optional `start` (>= 0) and `duration` (> 0) of a source.
    fn window(&mut self, f: &mut Fields<'_, '_>) -> (f64, Option<f64>) {
        let start = f
            .non_negative(&mut self.sink, "start", Quantity::Time)
            .map_or(0.0, |x| x.0);
        let duration = f
            .positive(&mut self.sink, "duration", Quantity::Time)
            .map(|x| x.0);
        (start, duration)
    }

    fn torque(&mut self, t: &DeTable<'_>, span: Range<usize>) -> Option<TorqueSource> {
        let mut f = Fields::new(t, span.clone(), "[[torque]]");
        let node = self.node(&mut f, "node");
        if let Some(n) = node {
            f.set_element(format!("[[torque]] on node `{}`", self.model.nodes[n].name));
        }
        let (law, start, duration) = self.torque_law(&mut f, &span);
        f.finish(&mut self.sink, &with_law_keys(&["node"]));
        Some(TorqueSource {
            node: node?,
            law: law?,
            start,
            duration,
            origin: self.origin(&span),
        })
    }

    /// `[[blade_load]]`: a lag moment per blade on a rotor with elastic blades.
    fn blade_load(&mut self, t: &DeTable<'_>, span: Range<usize>) -> Option<BladeLoad> {
        let mut f = Fields::new(t, span.clone(), "[[blade_load]]");
        let rotor = match f.string(&mut self.sink, "rotor") {
            Some((name, sp)) => self.rotor_by_name(&name, sp, "[[blade_load]]"),
            None => {
                if !f.has("rotor") {
                    f.missing(
                        &mut self.sink,
                        "rotor",
                        "add rotor = \"<name of a [[rotor]] with elastic blades>\"",
                    );
                }
                None
            }
        };
        if let Some(r) = rotor {
            f.set_element(format!(
                "[[blade_load]] on rotor `{}`",
                self.model.rotors[r].name
            ));
        }
        let (law, start, duration) = self.torque_law(&mut f, &span);
        f.finish(&mut self.sink, &with_law_keys(&["rotor"]));
        let rotor = rotor?;
        Some(BladeLoad {
            rotor,
            source: TorqueSource {
                node: self.model.rotors[rotor].hub,
                law: law?,
                start,
                duration,
                origin: self.origin(&span),
            },
        })
    }

    fn rotor_by_name(&mut self, name: &str, span: Range<usize>, element: &str) -> Option<usize> {
        match self.model.rotors.iter().position(|r| r.name == name) {
            Some(i) => Some(i),
            None if self.model.rotors.is_empty() => {
                let message = format!(
                    "unknown rotor `{name}`: model `{}` has no [[rotor]] with elastic blades",
                    self.model.name
                );
                self.error(
                    span,
                    element,
                    message,
                    "use a model with a [[rotor]] block (e.g. models/uh60a_elastic.toml), or remove this entry".into(),
                );
                None
            }
            None => {
                let known: Vec<&str> = self.model.rotors.iter().map(|r| r.name.as_str()).collect();
                self.unknown(span, element, "rotor", name, &known);
                None
            }
        }
    }

    /// The value forms shared by `[[torque]]` and `[[blade_load]]`, with the window.
    fn torque_law(
        &mut self,
        f: &mut Fields<'_, '_>,
        span: &Range<usize>,
    ) -> (Option<TorqueLaw>, f64, Option<f64>) {
        let element = f.element().to_string();
        let kinds: Vec<&str> = ["value", "table", "amplitude"]
            .into_iter()
            .filter(|k| f.has(k))
            .collect();
        let (start, duration) = self.window(f);
        let law = match kinds.as_slice() {
            ["value"] => f
                .finite(&mut self.sink, "value", Quantity::Torque)
                .map(|x| TorqueLaw::Constant(x.0)),
            ["table"] => self
                .points(f, "table", Quantity::Torque)
                .map(|p| TorqueLaw::Table(Profile::Table(p))),
            ["amplitude"] => self.harmonic(f),
            _ => {
                self.error(
                    span.clone(),
                    &element,
                    if kinds.is_empty() {
                        "no torque given".into()
                    } else {
                        format!("give one of `value`, `table`, `amplitude`, not {}", kinds.join(" and "))
                    },
                    "write value = <N m> (constant; with start/duration a step or pulse), \
                     table = [[t, N m], ...], or amplitude = <N m> with order = <n> and of = \"<node>\" \
                     (n/rev) or frequency = <Hz>"
                        .into(),
                );
                None
            }
        };
        (law, start, duration)
    }

    fn harmonic(&mut self, f: &mut Fields<'_, '_>) -> Option<TorqueLaw> {
        let amplitude = f.finite(&mut self.sink, "amplitude", Quantity::Torque)?.0;
        let phase = f
            .finite(&mut self.sink, "phase", Quantity::Angle)
            .map_or(0.0, |x| x.0);
        match (f.has("order"), f.has("frequency")) {
            (true, false) => {
                let order = f
                    .positive(&mut self.sink, "order", Quantity::Dimensionless)?
                    .0;
                if !f.has("of") {
                    f.missing(
                        &mut self.sink,
                        "of",
                        "add of = \"<node whose revolutions count>\", e.g. the rotor hub",
                    );
                    return None;
                }
                let of = self.node(f, "of")?;
                Some(TorqueLaw::Harmonic {
                    amplitude,
                    order,
                    of,
                    phase,
                })
            }
            (false, true) => {
                let frequency = f
                    .positive(&mut self.sink, "frequency", Quantity::Frequency)?
                    .0;
                Some(TorqueLaw::Sine {
                    amplitude,
                    frequency,
                    phase,
                })
            }
            _ => {
                let element = f.element().to_string();
                self.error(
                    f.span(),
                    &element,
                    "a harmonic torque needs either `order` (with `of`) or `frequency`".into(),
                    "write order = 4 and of = \"hub\" for 4/rev of the hub, or frequency = \"10 Hz\"".into(),
                );
                None
            }
        }
    }

    /// `[[t, value], ...]` with increasing times.
    fn points(
        &mut self,
        f: &mut Fields<'_, '_>,
        key: &str,
        q: Quantity,
    ) -> Option<Vec<(f64, f64)>> {
        let element = f.element().to_string();
        let v = f.raw(key)?;
        let help = format!("write {key} = [[0.0, a], [1.0, b], ...] with times in s, increasing");
        let DeValue::Array(items) = v.get_ref() else {
            self.error(
                v.span(),
                &element,
                format!("`{key}` must be a list of [time, value] pairs"),
                help,
            );
            return None;
        };
        let mut out: Vec<(f64, f64)> = Vec::new();
        for item in items.iter() {
            let pair = match item.get_ref() {
                DeValue::Array(p) if p.len() == 2 => p,
                _ => {
                    self.error(
                        item.span(),
                        &element,
                        format!("each `{key}` entry must be [time, value]"),
                        help,
                    );
                    return None;
                }
            };
            let t = read_quantity(&mut self.sink, &pair[0], &element, key, Quantity::Time)?;
            let x = read_quantity(&mut self.sink, &pair[1], &element, key, q)?;
            if !(t.is_finite() && x.is_finite()) || out.last().is_some_and(|p| t <= p.0) {
                self.error(
                    item.span(),
                    &element,
                    format!("`{key}` point ({t}, {x}) is not finite or its time does not increase"),
                    help,
                );
                return None;
            }
            out.push((t, x));
        }
        if out.is_empty() {
            self.error(v.span(), &element, format!("`{key}` is empty"), help);
            return None;
        }
        Some(out)
    }

    /// A profile: `profile = "half-cosine" | "constant" | "table"` with its keys.
    fn profile(&mut self, f: &mut Fields<'_, '_>, q: Quantity) -> Option<Profile> {
        let element = f.element().to_string();
        let kind = match f.string(&mut self.sink, "profile") {
            Some((k, sp)) => Some((k, sp)),
            None if f.has("table") => Some(("table".to_string(), f.span())),
            None if f.has("value") => Some(("constant".to_string(), f.span())),
            None => None,
        };
        let Some((kind, span)) = kind else {
            f.missing(&mut self.sink, "profile", "add profile = \"half-cosine\" (with from, to, start, duration), \"constant\" (value) or \"table\"");
            return None;
        };
        match kind.as_str() {
            "half-cosine" | "half_cosine" => {
                let from = f.finite(&mut self.sink, "from", q);
                let to = f.finite(&mut self.sink, "to", q);
                let start = f.non_negative(&mut self.sink, "start", Quantity::Time);
                let duration = f.positive(&mut self.sink, "duration", Quantity::Time);
                for key in ["from", "to", "start", "duration"] {
                    if !f.has(key) {
                        f.missing(&mut self.sink, key, format!("a half-cosine profile needs from, to, start and duration; add {key}"));
                    }
                }
                let back = f.non_negative(&mut self.sink, "back_at", Quantity::Time);
                let (from, to, start, duration) = (from?.0, to?.0, start?.0, duration?.0);
                if let Some((b, sp)) = &back {
                    if *b < start + duration {
                        self.error(
                            sp.clone(),
                            &element,
                            format!(
                                "`back_at` {b} s starts before the first transition ends ({} s)",
                                start + duration
                            ),
                            "give back_at >= start + duration".into(),
                        );
                        return None;
                    }
                }
                Some(Profile::HalfCosine {
                    from,
                    to,
                    start,
                    duration,
                    back_at: back.map(|b| b.0),
                })
            }
            "constant" => {
                if !f.has("value") {
                    f.missing(&mut self.sink, "value", "a constant profile needs value");
                }
                f.finite(&mut self.sink, "value", q)
                    .map(|x| Profile::Constant(x.0))
            }
            "table" => {
                if !f.has("table") {
                    f.missing(
                        &mut self.sink,
                        "table",
                        "a table profile needs table = [[t, value], ...]",
                    );
                }
                self.points(f, "table", q).map(Profile::Table)
            }
            other => {
                let hint = closest(other, &["half-cosine", "constant", "table"])
                    .map(|s| format!("did you mean `{s}`? "))
                    .unwrap_or_default();
                self.error(
                    span,
                    &element,
                    format!("unknown profile `{other}`"),
                    format!("{hint}profiles: half-cosine, constant, table"),
                );
                None
            }
        }
    }

    fn speed(&mut self, t: &DeTable<'_>, span: Range<usize>) -> Option<PrescribedSpeed> {
        let mut f = Fields::new(t, span.clone(), "[[speed]]");
        let node = self.node(&mut f, "node");
        if let Some(n) = node {
            f.set_element(format!("[[speed]] of node `{}`", self.model.nodes[n].name));
        }
        let profile = self.profile(&mut f, Quantity::AngularSpeed);
        f.finish(
            &mut self.sink,
            &[
                "node", "profile", "from", "to", "start", "duration", "back_at", "value", "table",
            ],
        );
        Some(PrescribedSpeed {
            node: node?,
            profile: profile?,
            origin: self.origin(&span),
        })
    }

    fn ratio(&mut self, t: &DeTable<'_>, span: Range<usize>) -> Option<RatioSchedule> {
        let mut f = Fields::new(t, span.clone(), "[[ratio]]");
        let gear = match f.string(&mut self.sink, "gear") {
            Some((name, sp)) => match self.model.gears.iter().position(|g| g.name == name) {
                Some(g) => Some(g),
                None => {
                    let known: Vec<&str> =
                        self.model.gears.iter().map(|g| g.name.as_str()).collect();
                    self.unknown(sp, "[[ratio]]", "gear", &name, &known);
                    None
                }
            },
            None => {
                if !f.has("gear") {
                    f.missing(&mut self.sink, "gear", "add gear = \"<gear name>\"");
                }
                None
            }
        };
        let profile = self.profile(&mut f, Quantity::Dimensionless);
        f.finish(
            &mut self.sink,
            &[
                "gear", "profile", "from", "to", "start", "duration", "back_at", "value", "table",
            ],
        );
        Some(RatioSchedule {
            gear: gear?,
            profile: profile?,
            origin: self.origin(&span),
        })
    }

    fn shaft_by_name(&mut self, name: &str, span: Range<usize>, element: &str) -> Option<usize> {
        match self.model.shafts.iter().position(|s| s.name == name) {
            Some(i) => Some(i),
            None => {
                let known: Vec<&str> = self.model.shafts.iter().map(|s| s.name.as_str()).collect();
                self.unknown(span, element, "shaft", name, &known);
                None
            }
        }
    }

    fn freewheel(&mut self, t: &DeTable<'_>, span: Range<usize>) -> Option<Freewheel> {
        let mut f = Fields::new(t, span.clone(), "[[freewheel]]");
        let shaft = match f.string(&mut self.sink, "shaft") {
            Some((name, sp)) => self.shaft_by_name(&name, sp, "[[freewheel]]"),
            None => {
                if !f.has("shaft") {
                    f.missing(
                        &mut self.sink,
                        "shaft",
                        "add shaft = \"<shaft whose first node drives>\"",
                    );
                }
                None
            }
        };
        f.finish(&mut self.sink, &["shaft"]);
        Some(Freewheel {
            shaft: shaft?,
            origin: self.origin(&span),
        })
    }

    fn initial(&mut self, doc: &DeTable<'_>) -> Initial {
        let mut out = Initial::default();
        let Some((t, span)) = self.table(doc, "initial") else {
            return out;
        };
        let mut f = Fields::new(t, span, "[initial]");
        out.speed = f
            .finite(&mut self.sink, "speed", Quantity::AngularSpeed)
            .map(|x| x.0);
        if let Some(v) = f.raw("nodes") {
            match v.get_ref() {
                DeValue::Table(nodes) => {
                    for (key, value) in nodes.iter() {
                        let name: &str = key.get_ref();
                        let id = self.resolve_node(name, key.span(), "[initial] nodes");
                        let w = read_quantity(
                            &mut self.sink,
                            value,
                            "[initial] nodes",
                            name,
                            Quantity::AngularSpeed,
                        );
                        if let (Some(id), Some(w)) = (id, w) {
                            out.node_speeds.push((id, w));
                        }
                    }
                }
                other => self.error(
                    v.span(),
                    "[initial]",
                    format!("`nodes` must be a table, found {}", type_name(other)),
                    "write nodes = { engine = 0.0, rotor = \"27 rad/s\" }".into(),
                ),
            }
        }
        f.finish(&mut self.sink, &["speed", "nodes"]);
        out
    }

    fn names(&mut self, f: &mut Fields<'_, '_>, key: &str) -> Vec<(String, Range<usize>)> {
        f.strings(&mut self.sink, key).unwrap_or_default()
    }

    fn output(&mut self, doc: &DeTable<'_>) -> OutputSpec {
        let Some((t, span)) = self.table(doc, "output") else {
            // Default: every node and every shaft.
            return OutputSpec {
                nodes: (0..self.model.nodes.len()).collect(),
                shafts: (0..self.model.shafts.len()).collect(),
                engines: (0..self.model.engines.len()).collect(),
                ..OutputSpec::default()
            };
        };
        let mut f = Fields::new(t, span, "[output]");
        let mut out = OutputSpec::default();
        for (name, sp) in self.names(&mut f, "nodes") {
            if let Some(id) = self.resolve_node(&name, sp, "[output]") {
                out.nodes.push(id);
            }
        }
        for (name, sp) in self.names(&mut f, "shafts") {
            if let Some(i) = self.shaft_by_name(&name, sp, "[output]") {
                out.shafts.push(i);
            }
        }
        for (name, sp) in self.names(&mut f, "gears") {
            match self.model.gears.iter().position(|g| g.name == name) {
                Some(g) if self.model.gears[g].mesh_stiffness.is_some() => out.gears.push(g),
                Some(_) => self.error(
                    sp,
                    "[output]",
                    format!("gear `{name}` is ideal (no mesh stiffness), so it has no elastic torque to write"),
                    "give the gear a mesh_stiffness in the model, or list the shafts next to it".into(),
                ),
                None => {
                    let known: Vec<&str> = self.model.gears.iter().map(|g| g.name.as_str()).collect();
                    self.unknown(sp, "[output]", "gear", &name, &known);
                }
            }
        }
        for (name, sp) in self.names(&mut f, "drive_torques") {
            if let Some(id) = self.resolve_node(&name, sp, "[output]") {
                out.drive_torques.push(id);
            }
        }
        out.engines = self.output_engines(&mut f);
        for (name, sp) in self.names(&mut f, "rotors") {
            if let Some(r) = self.rotor_by_name(&name, sp, "[output]") {
                out.rotors.push(r);
            }
        }
        out.energy = f.boolean(&mut self.sink, "energy").unwrap_or(false);
        f.finish(
            &mut self.sink,
            &[
                "nodes",
                "shafts",
                "gears",
                "drive_torques",
                "engines",
                "rotors",
                "energy",
            ],
        );
        out
    }
}

/// The keys of a torque law and window after `own`.
fn with_law_keys(own: &[&'static str]) -> Vec<&'static str> {
    let mut keys = own.to_vec();
    keys.extend([
        "value",
        "table",
        "amplitude",
        "order",
        "of",
        "frequency",
        "phase",
        "start",
        "duration",
    ]);
    keys
}

/// Diagnostics of a scenario error, when it has them (for tests and tools).
pub fn diagnostics(e: &SimulateError) -> &[Diagnostic] {
    match e {
        SimulateError::Invalid { diagnostics } => diagnostics,
        _ => &[],
    }
}
