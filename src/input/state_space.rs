//! A state-space system file (`rotordrive lqr SYSTEM.toml`): matrices given
//! row by row, read with source spans so that every problem, including the
//! ones the Riccati solver finds later, points at the line to change.
//!
//! ```toml
//! a = [[0.0, 1.0], [-2.0, -0.1]]     # n x n
//! b = [[0.0], [1.0]]                 # n x m
//! q = [[1.0, 0.0], [0.0, 1.0]]       # n x n, symmetric PSD
//! r = [[0.01]]                       # m x m, symmetric PD
//! c = [[1.0, 0.0]]                   # optional, p x n: outputs for the pre-gain
//! ```

use std::ops::Range;
use std::path::Path;

use toml::de::DeValue;
use toml::Spanned;

use super::fields::{number_of, parse_document, type_name, Fields, Sink};
use super::source::{Diagnostic, SourceFile};
use super::LoadError;
use crate::control::ControlError;

/// Keys of a system file.
const SYSTEM_KEYS: &[&str] = &[
    "a",
    "b",
    "q",
    "r",
    "c",
    "states",
    "inputs",
    "outputs",
    "name",
    "description",
    "source",
    "note",
];

/// One matrix as read, with the span of its value.
#[derive(Clone, Debug)]
pub struct SpannedMatrix {
    /// Rows (rectangular and finite once the file loaded).
    pub rows: Vec<Vec<f64>>,
    /// Byte span of the whole value.
    pub span: Range<usize>,
}

/// A validated-as-text state-space design problem. Shapes and definiteness
/// are checked by the solver; [`SystemFile::diagnose`] turns its error into a
/// diagnostic at the right line.
#[derive(Clone, Debug)]
pub struct SystemFile {
    /// The file, for messages.
    pub src: SourceFile,
    /// Optional `name`.
    pub name: Option<String>,
    /// `a`, `n x n`.
    pub a: SpannedMatrix,
    /// `b`, `n x m`.
    pub b: SpannedMatrix,
    /// `q`, `n x n`.
    pub q: SpannedMatrix,
    /// `r`, `m x m`.
    pub r: SpannedMatrix,
    /// Optional `c`, `p x n`.
    pub c: Option<SpannedMatrix>,
    /// Optional state names (`states = ["..."]`), one per row of `a`.
    pub states: Option<Vec<String>>,
    /// Optional input names, one per column of `b`.
    pub inputs: Option<Vec<String>>,
    /// Optional output names, one per row of `c`.
    pub outputs: Option<Vec<String>>,
}

impl SystemFile {
    /// A diagnostic for a solver error, placed on the matrix it concerns.
    pub fn diagnose(&self, err: &ControlError) -> Diagnostic {
        let (key, help) = match err {
            ControlError::Empty { matrix }
            | ControlError::Ragged { matrix, .. }
            | ControlError::DimensionMismatch { matrix, .. }
            | ControlError::NonFinite { matrix, .. }
            | ControlError::NotSymmetric { matrix, .. } => (*matrix, shape_help(matrix)),
            ControlError::QNotPositiveSemidefinite { .. } => (
                "Q",
                "make q symmetric positive semidefinite, e.g. a nonnegative diagonal",
            ),
            ControlError::RNotPositiveDefinite { .. } => (
                "R",
                "make r symmetric positive definite, e.g. a strictly positive diagonal",
            ),
            ControlError::NotStabilizable { .. } => (
                "B",
                "add an input column to b that drives this mode, or remove the mode from a",
            ),
            ControlError::WeightScaling { .. } => {
                ("R", "rescale r (or q) by the factor the message gives")
            }
            ControlError::NotDetectable { .. } => {
                ("Q", "put weight in q on the states of this mode")
            }
            ControlError::PreGainNotSquare { .. } | ControlError::SingularDcGain { .. } => (
                "C",
                "give c as many rows as b has columns, on outputs the inputs can hold",
            ),
            _ => ("A", "check the scaling and the units of a and b"),
        };
        let span = self.span_of(key);
        self.src.diagnostic(
            span,
            Some(format!("matrix `{}`", key.to_ascii_lowercase())),
            err.to_string(),
            help,
        )
    }

    fn span_of(&self, key: &str) -> Range<usize> {
        match key {
            "A" => self.a.span.clone(),
            "B" => self.b.span.clone(),
            "Q" => self.q.span.clone(),
            "R" => self.r.span.clone(),
            "C" => self
                .c
                .as_ref()
                .map_or_else(|| self.a.span.clone(), |c| c.span.clone()),
            _ => self.a.span.clone(),
        }
    }
}

fn shape_help(matrix: &str) -> &'static str {
    match matrix {
        "A" => "a is n x n: one row per state, one column per state",
        "B" => "b is n x m: one row per state of a, one column per input",
        "Q" => "q is n x n, symmetric: weights the states of a",
        "R" => "r is m x m, symmetric: weights the inputs (columns of b)",
        "C" => "c is p x n: one row per output, one column per state of a",
        _ => "give every row the same number of finite entries",
    }
}

/// Read a system file from disk.
///
/// # Errors
/// [`LoadError::Io`] if it cannot be read, [`LoadError::Invalid`] with every
/// problem (syntax, missing or malformed matrices, unknown keys).
pub fn load_system_file(path: impl AsRef<Path>) -> Result<SystemFile, LoadError> {
    let (label, text) = super::read_labelled(path.as_ref())?;
    load_system_str(&label, &text)
}

/// Read a system from text; `label` names the file in messages.
///
/// # Errors
/// As [`load_system_file`].
pub fn load_system_str(label: &str, text: &str) -> Result<SystemFile, LoadError> {
    let src = SourceFile::new(label, text);
    let doc = match parse_document(
        &src,
        "fix the TOML syntax here; matrices are written row by row: a = [[1.0, 0.0], [0.0, 1.0]]",
    ) {
        Ok(d) => d,
        Err(diagnostics) => return Err(LoadError::Invalid { diagnostics }),
    };
    let mut diags = Vec::new();
    let mut sink = Sink::without_parameters(&src, &mut diags);
    let mut f = Fields::new(&doc, 0..1, "system file");
    let name = f.string(&mut sink, "name").map(|(s, _)| s);
    for key in ["description", "source", "note"] {
        f.string(&mut sink, key);
    }
    let required = |f: &mut Fields<'_, '_>, sink: &mut Sink<'_>, key: &str, what: &str| {
        let m = f.raw(key).and_then(|v| read_matrix(sink, key, v));
        if !f.has(key) {
            f.missing(
                sink,
                key,
                format!("add {key} = [[...], ...], {what}, row by row"),
            );
        }
        m
    };
    let a = required(&mut f, &mut sink, "a", "the n x n system matrix");
    let b = required(&mut f, &mut sink, "b", "the n x m input matrix");
    let q = required(&mut f, &mut sink, "q", "the n x n state weight");
    let r = required(&mut f, &mut sink, "r", "the m x m input weight");
    let c = f.raw("c").and_then(|v| read_matrix(&mut sink, "c", v));
    let c_given = f.has("c");
    let states = f.strings(&mut sink, "states").map(names);
    let inputs = f.strings(&mut sink, "inputs").map(names);
    let outputs = f.strings(&mut sink, "outputs").map(names);
    f.finish(&mut sink, SYSTEM_KEYS);
    let label_rows = |sink: &mut Sink<'_>, list: &Option<Vec<String>>, key: &str, n: usize| {
        if let Some(l) = list {
            if l.len() != n {
                sink.error(
                    doc.get(key).map_or(0..1, |v| v.span()),
                    Some("system file"),
                    format!("`{key}` has {} names but the matrices have {n}", l.len()),
                    format!("give exactly {n} names in {key}, or leave it out"),
                );
            }
        }
    };
    if let (Some(a), Some(b)) = (&a, &b) {
        label_rows(&mut sink, &states, "states", a.rows.len());
        label_rows(&mut sink, &inputs, "inputs", b.rows[0].len());
    }
    if let Some(c) = &c {
        label_rows(&mut sink, &outputs, "outputs", c.rows.len());
    }
    match (a, b, q, r) {
        (Some(a), Some(b), Some(q), Some(r)) if diags.is_empty() && (c.is_some() || !c_given) => {
            Ok(SystemFile {
                src,
                name,
                a,
                b,
                q,
                r,
                c,
                states,
                inputs,
                outputs,
            })
        }
        _ => Err(LoadError::Invalid { diagnostics: diags }),
    }
}

fn names(list: Vec<(String, Range<usize>)>) -> Vec<String> {
    list.into_iter().map(|(s, _)| s).collect()
}

/// A rectangular, non-empty array of arrays of finite numbers.
fn read_matrix(sink: &mut Sink<'_>, key: &str, v: &Spanned<DeValue<'_>>) -> Option<SpannedMatrix> {
    let element = format!("matrix `{key}`");
    let example = format!("write {key} = [[1.0, 0.0], [0.0, 1.0]] (a list of rows)");
    let DeValue::Array(rows) = v.get_ref() else {
        sink.error(
            v.span(),
            Some(&element),
            format!("must be a list of rows, found {}", type_name(v.get_ref())),
            example,
        );
        return None;
    };
    if rows.is_empty() {
        sink.error(v.span(), Some(&element), "has no rows", example);
        return None;
    }
    let mut out = Vec::with_capacity(rows.len());
    let mut ok = true;
    for (i, row) in rows.iter().enumerate() {
        let DeValue::Array(items) = row.get_ref() else {
            sink.error(
                row.span(),
                Some(&element),
                format!(
                    "row {} must be a list of numbers, found {}",
                    i + 1,
                    type_name(row.get_ref())
                ),
                format!("{example}; even a 1 x 1 matrix is [[x]]"),
            );
            ok = false;
            continue;
        };
        let mut vals = Vec::with_capacity(items.len());
        for (j, item) in items.iter().enumerate() {
            match number_of(item.get_ref()) {
                Some(x) if x.is_finite() => vals.push(x),
                Some(x) => {
                    sink.error(
                        item.span(),
                        Some(&element),
                        format!("entry ({}, {}) is {x}", i + 1, j + 1),
                        "every entry must be a finite number",
                    );
                    ok = false;
                }
                None => {
                    sink.error(
                        item.span(),
                        Some(&element),
                        format!(
                            "entry ({}, {}) must be a number, found {}",
                            i + 1,
                            j + 1,
                            type_name(item.get_ref())
                        ),
                        "write plain numbers (SI units) in system matrices",
                    );
                    ok = false;
                }
            }
        }
        if items.is_empty() {
            sink.error(
                row.span(),
                Some(&element),
                format!("row {} is empty", i + 1),
                example.clone(),
            );
            ok = false;
        }
        if let Some(first) = out.first().map(Vec::len) {
            if ok && vals.len() != first {
                sink.error(
                    row.span(),
                    Some(&element),
                    format!(
                        "row {} has {} entries but row 1 has {first}",
                        i + 1,
                        vals.len()
                    ),
                    "give every row the same number of entries",
                );
                ok = false;
            }
        }
        out.push(vals);
    }
    ok.then_some(SpannedMatrix {
        rows: out,
        span: v.span(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_contract_example_and_locates_errors() {
        let text = "a = [[0.0, 1.0], [-2.0, -0.1]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nr = [[0.01]]\n";
        let s = load_system_str("sys.toml", text).unwrap();
        assert_eq!(s.a.rows, vec![vec![0.0, 1.0], vec![-2.0, -0.1]]);
        assert_eq!(s.r.rows, vec![vec![0.01]]);
        // A solver error on R lands on line 4, where r is written.
        let d = s.diagnose(&ControlError::RNotPositiveDefinite {
            min_eigenvalue: -1.0,
            max_eigenvalue: -1.0,
        });
        assert_eq!((d.line, d.column), (4, 5));
        // Ragged row, missing key and an unknown key are all reported at once.
        let bad = "a = [[0.0, 1.0], [-2.0]]\nb = [[0.0], [1.0]]\nq = [[1.0, 0.0], [0.0, 1.0]]\nrr = [[0.01]]\n";
        let Err(LoadError::Invalid { diagnostics }) = load_system_str("bad.toml", bad) else {
            panic!("bad file accepted");
        };
        let lines: Vec<usize> = diagnostics.iter().map(|d| d.line).collect();
        assert_eq!(lines, vec![1, 1, 4], "{diagnostics:?}");
        assert!(diagnostics[0]
            .message
            .contains("row 2 has 1 entries but row 1 has 2"));
        assert!(diagnostics[1].message.contains("`r` is missing"));
        assert!(diagnostics[2].help.contains("did you mean `r`?"));
    }
}
