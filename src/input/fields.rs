//! Typed reading of one TOML table, collecting every problem instead of
//! stopping at the first.

use std::collections::BTreeMap;
use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use super::source::{Diagnostic, SourceFile};
use crate::text::closest;
use crate::units::{describe, parse_quantity, Quantity};

/// A named parameter as written: a number, or a string with a unit.
#[derive(Clone, Debug)]
pub enum ParameterValue {
    /// SI number.
    Number(f64),
    /// Unit string, converted when the parameter is used.
    Text(String),
}

/// Named parameters visible to a file, with where each was defined.
#[derive(Clone, Debug, Default)]
pub struct Parameters {
    /// name -> (value, "file:line:col" of its definition).
    pub values: BTreeMap<String, (ParameterValue, String)>,
}

/// Where diagnostics of one file go, and the parameters it can use.
pub struct Sink<'a> {
    /// The file being read.
    pub src: &'a SourceFile,
    /// Collected problems.
    pub diags: &'a mut Vec<Diagnostic>,
    /// Parameters that `"$name"` values refer to.
    pub params: &'a Parameters,
}

/// No parameters: the set of files that cannot define or use `"$name"` values.
static NO_PARAMETERS: Parameters = Parameters {
    values: BTreeMap::new(),
};

impl<'a> Sink<'a> {
    /// A sink for a file without parameters.
    pub fn without_parameters(src: &'a SourceFile, diags: &'a mut Vec<Diagnostic>) -> Self {
        Sink {
            src,
            diags,
            params: &NO_PARAMETERS,
        }
    }
}

impl Sink<'_> {
    /// Record a problem.
    pub fn error(
        &mut self,
        span: Range<usize>,
        element: Option<&str>,
        message: impl Into<String>,
        help: impl Into<String>,
    ) {
        let d = self
            .src
            .diagnostic(span, element.map(str::to_string), message, help);
        self.diags.push(d);
    }
}

/// Parse the text of `src` as TOML. Syntax errors come back as diagnostics
/// located in `src`, with `help` saying what the file should look like.
pub fn parse_document<'a>(src: &'a SourceFile, help: &str) -> Result<DeTable<'a>, Vec<Diagnostic>> {
    let (doc, errors) = DeTable::parse_recoverable(&src.text);
    if errors.is_empty() {
        return Ok(doc.into_inner());
    }
    Err(errors
        .iter()
        .map(|e| {
            src.diagnostic(
                e.span().unwrap_or(0..1),
                None,
                format!("TOML syntax: {}", e.message().trim()),
                help,
            )
        })
        .collect())
}

/// Readable name of a TOML value's type.
pub fn type_name(v: &DeValue<'_>) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a number",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// A TOML number as f64 (integers of any radix, floats with `_`, inf, nan).
pub fn number_of(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Integer(i) => {
            let digits: String = i.as_str().chars().filter(|&c| c != '_').collect();
            let (sign, body) = match digits.strip_prefix('-') {
                Some(b) => (-1.0, b.to_string()),
                None => (1.0, digits.trim_start_matches('+').to_string()),
            };
            let body = body
                .trim_start_matches("0x")
                .trim_start_matches("0o")
                .trim_start_matches("0b");
            i64::from_str_radix(body, i.radix())
                .ok()
                .map(|n| sign * n as f64)
        }
        DeValue::Float(x) => {
            let t: String = x.as_str().chars().filter(|&c| c != '_').collect();
            t.parse::<f64>().ok()
        }
        _ => None,
    }
}

/// Reader over one table (a `[[node]]`, a `[reference]` ...), tracking the
/// keys used so that unknown ones can be reported with a suggestion.
pub struct Fields<'t, 'i> {
    table: &'t DeTable<'i>,
    span: Range<usize>,
    element: String,
    used: Vec<String>,
}

impl<'t, 'i> Fields<'t, 'i> {
    /// Start reading `table`, which describes `element` (e.g. ``node `rotor` ``).
    pub fn new(table: &'t DeTable<'i>, span: Range<usize>, element: impl Into<String>) -> Self {
        Fields {
            table,
            span,
            element: element.into(),
            used: Vec::new(),
        }
    }

    /// Span of the whole table (its header).
    pub fn span(&self) -> Range<usize> {
        self.span.clone()
    }

    /// Name used for the element in messages.
    pub fn element(&self) -> &str {
        &self.element
    }

    /// Rename the element once its `name` is known.
    pub fn set_element(&mut self, element: impl Into<String>) {
        self.element = element.into();
    }

    /// Raw value of a key, marking it used.
    pub fn raw(&mut self, key: &str) -> Option<&'t Spanned<DeValue<'i>>> {
        self.used.push(key.to_string());
        self.table.get(key)
    }

    /// Whether a key is present (does not mark it used).
    pub fn has(&self, key: &str) -> bool {
        self.table.get(key).is_some()
    }

    /// Span of a key's value, or of the table if absent.
    pub fn span_of(&self, key: &str) -> Range<usize> {
        self.table
            .get(key)
            .map_or_else(|| self.span.clone(), |v| v.span())
    }

    /// A string value.
    pub fn string(&mut self, sink: &mut Sink<'_>, key: &str) -> Option<(String, Range<usize>)> {
        let v = self.raw(key)?;
        match v.get_ref() {
            DeValue::String(s) => Some((s.to_string(), v.span())),
            other => {
                sink.error(
                    v.span(),
                    Some(&self.element),
                    format!("`{key}` must be a string, found {}", type_name(other)),
                    format!("write it in quotes, e.g. {key} = \"...\""),
                );
                None
            }
        }
    }

    /// A boolean value.
    pub fn boolean(&mut self, sink: &mut Sink<'_>, key: &str) -> Option<bool> {
        let v = self.raw(key)?;
        match v.get_ref() {
            DeValue::Boolean(b) => Some(*b),
            other => {
                sink.error(
                    v.span(),
                    Some(&self.element),
                    format!("`{key}` must be true or false, found {}", type_name(other)),
                    format!("write {key} = true or {key} = false"),
                );
                None
            }
        }
    }

    /// A list of strings.
    pub fn strings(
        &mut self,
        sink: &mut Sink<'_>,
        key: &str,
    ) -> Option<Vec<(String, Range<usize>)>> {
        let v = self.raw(key)?;
        let element = self.element.clone();
        let bad = |sink: &mut Sink<'_>, span| {
            sink.error(
                span,
                Some(&element),
                format!("`{key}` must be a list of names"),
                format!("write {key} = [\"a\", \"b\"]"),
            );
        };
        let DeValue::Array(items) = v.get_ref() else {
            bad(sink, v.span());
            return None;
        };
        let mut out = Vec::new();
        for item in items.iter() {
            match item.get_ref() {
                DeValue::String(s) => out.push((s.to_string(), item.span())),
                _ => {
                    bad(sink, item.span());
                    return None;
                }
            }
        }
        Some(out)
    }

    /// A physical quantity: a number (SI), a unit string, or `"$parameter"`.
    pub fn quantity(
        &mut self,
        sink: &mut Sink<'_>,
        key: &str,
        quantity: Quantity,
    ) -> Option<(f64, Range<usize>)> {
        let v = self.raw(key)?;
        let element = self.element.clone();
        read_quantity(sink, v, &element, key, quantity).map(|x| (x, v.span()))
    }

    /// A quantity that must be finite, of either sign (a torque, a speed).
    pub fn finite(
        &mut self,
        sink: &mut Sink<'_>,
        key: &str,
        quantity: Quantity,
    ) -> Option<(f64, Range<usize>)> {
        let (x, span) = self.quantity(sink, key, quantity)?;
        check_finite(sink, &self.element, key, quantity, x, span.clone()).then_some((x, span))
    }

    /// A quantity that must be finite and > 0.
    pub fn positive(
        &mut self,
        sink: &mut Sink<'_>,
        key: &str,
        quantity: Quantity,
    ) -> Option<(f64, Range<usize>)> {
        let (x, span) = self.quantity(sink, key, quantity)?;
        check_sign(sink, &self.element, key, quantity, x, span.clone(), false).then_some((x, span))
    }

    /// A quantity that must be finite and >= 0.
    pub fn non_negative(
        &mut self,
        sink: &mut Sink<'_>,
        key: &str,
        quantity: Quantity,
    ) -> Option<(f64, Range<usize>)> {
        let (x, span) = self.quantity(sink, key, quantity)?;
        check_sign(sink, &self.element, key, quantity, x, span.clone(), true).then_some((x, span))
    }

    /// Report a required key that is missing.
    pub fn missing(&self, sink: &mut Sink<'_>, key: &str, help: impl Into<String>) {
        sink.error(
            self.span.clone(),
            Some(&self.element),
            format!("`{key}` is missing"),
            help,
        );
    }

    /// Report keys that were never read, suggesting the closest known one.
    pub fn finish(self, sink: &mut Sink<'_>, known: &[&str]) {
        for (key, _) in self.table.iter() {
            let k: &str = key.get_ref();
            if self.used.iter().any(|u| u == k) || known.contains(&k) {
                continue;
            }
            let suggestion = closest(k, known)
                .map(|s| format!("did you mean `{s}`? "))
                .unwrap_or_default();
            sink.error(
                key.span(),
                Some(&self.element),
                format!("unknown key `{k}`"),
                format!("{suggestion}known keys here: {}", known.join(", ")),
            );
        }
    }
}

/// Largest magnitude of a quantity in SI units the model file takes: far
/// beyond any physical value, and low enough that the products and sums the
/// solvers and reports form (a reduced inertia, a total of shares) stay in
/// the floating-point range.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// Read a quantity from a value (shared by tables and inline lists); a
/// finite value beyond [`MAX_MAGNITUDE`] is reported (non-finite ones are
/// left to the callers' checks, which name what the key takes).
pub fn read_quantity(
    sink: &mut Sink<'_>,
    v: &Spanned<DeValue<'_>>,
    element: &str,
    key: &str,
    quantity: Quantity,
) -> Option<f64> {
    let x = read_any_magnitude(sink, v, element, key, quantity)?;
    if x.is_finite() && x.abs() > MAX_MAGNITUDE {
        let (unit, in_unit) = match quantity.si_unit() {
            "" => (String::new(), String::new()),
            u => (format!(" {u}"), format!(" in {u}")),
        };
        sink.error(
            v.span(),
            Some(element),
            format!("`{key}` = {x:e}{unit} is beyond the magnitude {MAX_MAGNITUDE:e} the model file takes"),
            format!("give the {}{in_unit} (check the exponent)", describe(quantity)),
        );
        return None;
    }
    Some(x)
}

fn read_any_magnitude(
    sink: &mut Sink<'_>,
    v: &Spanned<DeValue<'_>>,
    element: &str,
    key: &str,
    quantity: Quantity,
) -> Option<f64> {
    let unit_hint = if quantity.si_unit().is_empty() {
        String::new()
    } else {
        format!(
            " in {}, or as a string such as \"1.0 {}\"",
            quantity.si_unit(),
            quantity.si_unit()
        )
    };
    match v.get_ref() {
        DeValue::Integer(_) | DeValue::Float(_) => match number_of(v.get_ref()) {
            Some(x) => Some(x),
            None => {
                sink.error(
                    v.span(),
                    Some(element),
                    format!("`{key}` is not a readable number"),
                    format!("write the {}{unit_hint}", describe(quantity)),
                );
                None
            }
        },
        DeValue::String(s) => {
            if let Some(name) = s.trim().strip_prefix('$') {
                return resolve_parameter(sink, v.span(), element, key, name, quantity);
            }
            match parse_quantity(s, quantity) {
                Ok(x) => Some(x),
                Err(e) => {
                    sink.error(
                        v.span(),
                        Some(element),
                        format!("`{key}` = \"{s}\": {e}"),
                        format!("write the {}{unit_hint}", describe(quantity)),
                    );
                    None
                }
            }
        }
        other => {
            sink.error(
                v.span(),
                Some(element),
                format!("`{key}` must be a number, found {}", type_name(other)),
                format!("write the {}{unit_hint}", describe(quantity)),
            );
            None
        }
    }
}

fn resolve_parameter(
    sink: &mut Sink<'_>,
    span: Range<usize>,
    element: &str,
    key: &str,
    name: &str,
    quantity: Quantity,
) -> Option<f64> {
    let Some((value, defined_at)) = sink.params.values.get(name).cloned() else {
        let known: Vec<&str> = sink.params.values.keys().map(String::as_str).collect();
        let hint = match closest(name, &known) {
            Some(s) => format!("did you mean `${s}`? "),
            None => String::new(),
        };
        sink.error(
            span,
            Some(element),
            format!("`{key}` refers to parameter `{name}`, which is not defined"),
            format!("{hint}define it under [parameters], e.g. {name} = 1.0"),
        );
        return None;
    };
    match value {
        ParameterValue::Number(x) => Some(x),
        ParameterValue::Text(t) => {
            match parse_quantity(&t, quantity) {
                Ok(x) => Some(x),
                Err(e) => {
                    sink.error(
                    span,
                    Some(element),
                    format!("`{key}` uses parameter `{name}` = \"{t}\" (defined at {defined_at}): {e}"),
                    format!("give `{name}` in units of {}", describe(quantity)),
                );
                    None
                }
            }
        }
    }
}

/// Finite and positive (or non-negative) check with a message that names the fix.
pub fn check_sign(
    sink: &mut Sink<'_>,
    element: &str,
    key: &str,
    quantity: Quantity,
    x: f64,
    span: Range<usize>,
    zero_allowed: bool,
) -> bool {
    if !check_finite(sink, element, key, quantity, x, span.clone()) {
        return false;
    }
    let unit = quantity.si_unit();
    if x < 0.0 || (x == 0.0 && !zero_allowed) {
        let bound = if zero_allowed {
            "zero or positive"
        } else {
            "positive"
        };
        sink.error(
            span,
            Some(element),
            format!("`{key}` must be {bound}, got {x} {unit}"),
            format!(
                "give the {} as a {bound} value in {unit}",
                describe(quantity)
            ),
        );
        return false;
    }
    true
}

/// Report `x` at `span` unless it is finite; whether it is.
pub fn check_finite(
    sink: &mut Sink<'_>,
    element: &str,
    key: &str,
    quantity: Quantity,
    x: f64,
    span: Range<usize>,
) -> bool {
    if x.is_finite() {
        return true;
    }
    sink.error(
        span,
        Some(element),
        format!("`{key}` must be a finite number, got {x}"),
        format!(
            "give a finite {} in {}",
            describe(quantity),
            quantity.si_unit()
        ),
    );
    false
}

/// The tables of an array-of-tables key (`[[node]]`), reporting misuse.
pub fn array_of_tables<'t, 'i>(
    sink: &mut Sink<'_>,
    doc: &'t DeTable<'i>,
    key: &str,
) -> Vec<(&'t DeTable<'i>, Range<usize>)> {
    let Some(v) = doc.get(key) else {
        return Vec::new();
    };
    match v.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .filter_map(|item| match item.get_ref() {
                DeValue::Table(t) => Some((t, item.span())),
                other => {
                    sink.error(
                        item.span(),
                        None,
                        format!(
                            "each `{key}` entry must be a table, found {}",
                            type_name(other)
                        ),
                        format!("write each one as a [[{key}]] block"),
                    );
                    None
                }
            })
            .collect(),
        _ => {
            sink.error(
                v.span(),
                None,
                format!("`{key}` must be a list of [[{key}]] blocks"),
                format!("write [[{key}]] (double brackets) for each {key}"),
            );
            Vec::new()
        }
    }
}
