//! The engine parts of a scenario file: `[engines]` (options), `[[engine_event]]`
//! (scheduled failures) and `[output] engines`, resolved against the model's
//! `[[engine]]` blocks.

use std::ops::Range;

use toml::de::{DeTable, DeValue};

use crate::input::fields::Fields;
use crate::text::closest;
use crate::units::Quantity;

use super::Reader;
use crate::simulate::scenario::{EngineAction, EngineEvent, EngineOptions, Settings};

impl Reader<'_, '_> {
    /// An engine of the model by name, with a suggestion when unknown.
    pub(super) fn engine_by_name(
        &mut self,
        name: &str,
        span: Range<usize>,
        element: &str,
    ) -> Option<usize> {
        if let Some(i) = self.model.engines.iter().position(|e| e.name == name) {
            return Some(i);
        }
        let known: Vec<&str> = self.model.engines.iter().map(|e| e.name.as_str()).collect();
        if known.is_empty() {
            self.error(
                span,
                element,
                format!(
                    "engine `{name}` named, but model `{}` has no [[engine]] blocks",
                    self.model.name
                ),
                "mount an engine in the model with [[engine]] node = \"...\" file = \"...\", \
                 or remove the engine entries from the scenario"
                    .into(),
            );
        } else {
            self.unknown(span, element, "engine", name, &known);
        }
        None
    }

    /// `[engines]`: `enabled`, `anticipation` and `load_sharing` (all true by default).
    pub(super) fn engine_options(&mut self, doc: &DeTable<'_>) -> EngineOptions {
        let mut out = EngineOptions::default();
        let Some((t, span)) = self.table(doc, "engines") else {
            return out;
        };
        let mut f = Fields::new(t, span, "[engines]");
        if let Some(b) = f.boolean(&mut self.sink, "enabled") {
            out.enabled = b;
        }
        if let Some(b) = f.boolean(&mut self.sink, "anticipation") {
            out.anticipation = b;
        }
        if let Some(b) = f.boolean(&mut self.sink, "load_sharing") {
            out.load_sharing = b;
        }
        f.finish(&mut self.sink, &["enabled", "anticipation", "load_sharing"]);
        out
    }

    /// One `[[engine_event]]`; its time must lie inside the run.
    pub(super) fn engine_event(
        &mut self,
        t: &DeTable<'_>,
        span: Range<usize>,
        settings: Option<&Settings>,
    ) -> Option<EngineEvent> {
        let mut f = Fields::new(t, span.clone(), "[[engine_event]]");
        let engine = match f.string(&mut self.sink, "engine") {
            Some((name, sp)) => {
                let e = self.engine_by_name(&name, sp, "[[engine_event]]");
                if e.is_some() {
                    f.set_element(format!("[[engine_event]] of engine `{name}`"));
                }
                e
            }
            None => {
                if !f.has("engine") {
                    f.missing(
                        &mut self.sink,
                        "engine",
                        "add engine = \"<name of an [[engine]] block of the model>\"",
                    );
                }
                None
            }
        };
        let element = f.element().to_string();
        let time = f.non_negative(&mut self.sink, "time", Quantity::Time);
        if !f.has("time") {
            f.missing(&mut self.sink, "time", "add time = <s> (when it happens)");
        }
        if let (Some((x, sp)), Some(s)) = (&time, settings) {
            if *x >= s.duration {
                self.error(
                    sp.clone(),
                    &element,
                    format!(
                        "the event time {x} s is not inside the run (duration {} s)",
                        s.duration
                    ),
                    format!(
                        "give a time below {} s, or lengthen [simulation] duration",
                        s.duration
                    ),
                );
            }
        }
        let action = match f.string(&mut self.sink, "action") {
            Some((a, _)) if a == "fail" => Some(EngineAction::Fail),
            Some((a, sp)) => {
                let hint = closest(&a, &["fail"])
                    .map(|s| format!("did you mean `{s}`? "))
                    .unwrap_or_default();
                self.error(
                    sp,
                    &element,
                    format!("unknown engine action `{a}`"),
                    format!("{hint}actions: fail (fuel cut and flame-out)"),
                );
                None
            }
            None => {
                if !f.has("action") {
                    f.missing(&mut self.sink, "action", "add action = \"fail\"");
                }
                None
            }
        };
        f.finish(&mut self.sink, &["engine", "time", "action"]);
        let time = time?.0;
        if settings.is_some_and(|s| time >= s.duration) {
            return None;
        }
        Some(EngineEvent {
            engine: engine?,
            time,
            action: action?,
            origin: self.origin(&span),
        })
    }

    /// `[output] engines = [...]`.
    pub(super) fn output_engines(&mut self, f: &mut Fields<'_, '_>) -> Vec<usize> {
        let mut out = Vec::new();
        for (name, sp) in self.names(f, "engines") {
            if let Some(i) = self.engine_by_name(&name, sp, "[output]") {
                out.push(i);
            }
        }
        out
    }

    /// `engines = false` with events or outputs that need them running.
    pub(super) fn check_engines_off(&mut self, doc: &DeTable<'_>, options: &EngineOptions) {
        if options.enabled {
            return;
        }
        if let Some(v) = doc.get("engine_event") {
            if matches!(v.get_ref(), DeValue::Array(a) if !a.is_empty()) {
                self.sink.error(
                    v.span(),
                    Some("[[engine_event]]"),
                    "engine events are given while [engines] enabled = false",
                    "remove enabled = false from [engines], or remove the [[engine_event]] blocks",
                );
            }
        }
    }
}
