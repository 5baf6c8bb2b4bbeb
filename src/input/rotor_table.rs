//! Blade section tables in CSV: a header naming the columns (optionally
//! with a unit in brackets, `mass [lb/in]`), then one station per line.
//! `#` starts a comment; blank lines are skipped.

use std::ops::Range;

use super::blade_section::{section_from, SECTION_KEYS, SECTION_KEY_COUNT};
use super::fields::Sink;
use super::source::SourceFile;
use crate::model::BladeSection;
use crate::units::parse_quantity;

/// Read the stations of `csv`; diagnostics point into the CSV file.
pub fn read_section_table(
    sink: &mut Sink<'_>,
    csv: &SourceFile,
    element: &str,
) -> Option<Vec<(BladeSection, Range<usize>)>> {
    let mut out_sink = Sink {
        src: csv,
        diags: &mut *sink.diags,
        params: sink.params,
    };
    let sink = &mut out_sink;
    let mut lines = numbered_lines(&csv.text);
    let Some((header_span, header)) = lines.next() else {
        sink.error(
            0..1,
            Some(element),
            "the section table is empty",
            "start with a header such as: r, mass, ei_lag, ei_flap",
        );
        return None;
    };
    let known: Vec<&str> = SECTION_KEYS.iter().map(|(k, _)| *k).collect();
    // For each column: index into SECTION_KEYS and the unit text ("" = SI).
    let mut columns: Vec<(usize, String)> = Vec::new();
    let mut ok = true;
    for (cell_span, cell) in cells(header_span.start, header) {
        let (name, unit) = match cell.split_once('[') {
            Some((n, u)) => (n.trim(), u.trim_end_matches(']').trim().to_string()),
            None => (cell.trim(), String::new()),
        };
        match known.iter().position(|k| *k == name) {
            Some(i) if columns.iter().any(|c| c.0 == i) => {
                sink.error(
                    cell_span,
                    Some(element),
                    format!("column `{name}` appears twice"),
                    "keep one column per property",
                );
                ok = false;
            }
            Some(i) => columns.push((i, unit)),
            None => {
                sink.error(
                    cell_span,
                    Some(element),
                    format!("unknown column `{name}`"),
                    format!("known columns: {}", known.join(", ")),
                );
                ok = false;
            }
        }
    }
    for (i, key) in known.iter().enumerate().take(4) {
        if ok && !columns.iter().any(|c| c.0 == i) {
            sink.error(
                header_span.clone(),
                Some(element),
                format!("the header has no `{key}` column"),
                "the columns r, mass, ei_lag and ei_flap are required",
            );
            ok = false;
        }
    }
    if !ok {
        return None;
    }
    let mut out = Vec::new();
    for (line_span, line) in lines {
        let row: Vec<(Range<usize>, &str)> = cells(line_span.start, line).collect();
        if row.len() != columns.len() {
            sink.error(
                line_span.clone(),
                Some(element),
                format!(
                    "this row has {} values but the header has {} columns",
                    row.len(),
                    columns.len()
                ),
                "give one value per column, separated by commas",
            );
            ok = false;
            continue;
        }
        let mut values = [None; SECTION_KEY_COUNT];
        for ((cell_span, cell), (key, unit)) in row.into_iter().zip(&columns) {
            let quantity = SECTION_KEYS[*key].1;
            let text = format!("{} {unit}", cell.trim());
            match parse_quantity(&text, quantity) {
                Ok(x) if x.is_finite() => values[*key] = Some(x),
                Ok(_) => {
                    sink.error(
                        cell_span,
                        Some(element),
                        format!("`{}` is not a finite number", cell.trim()),
                        "give a finite value",
                    );
                    ok = false;
                }
                Err(e) => {
                    sink.error(
                        cell_span,
                        Some(element),
                        format!("column `{}`: {e}", known[*key]),
                        "write a plain number; put the unit in the header, e.g. `mass [kg/m]`",
                    );
                    ok = false;
                }
            }
        }
        if let Some(s) = section_from(&values) {
            out.push((s, line_span));
        }
    }
    ok.then_some(out)
}

/// Non-empty, non-comment lines with their byte spans.
fn numbered_lines(text: &str) -> impl Iterator<Item = (Range<usize>, &str)> {
    let mut offset = 0;
    text.split_inclusive('\n').filter_map(move |raw| {
        let start = offset;
        offset += raw.len();
        let content = raw.split('#').next().unwrap_or("").trim_end();
        (!content.trim().is_empty()).then_some((start..start + content.len(), content))
    })
}

/// Comma-separated cells with their byte spans.
fn cells(start: usize, line: &str) -> impl Iterator<Item = (Range<usize>, &str)> {
    let mut offset = start;
    line.split(',').map(move |cell| {
        let s = offset;
        offset += cell.len() + 1;
        (s..s + cell.len().max(1), cell)
    })
}
