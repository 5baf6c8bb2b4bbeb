//! Reader of C81 airfoil tables (the rotorcraft industry's fixed-column format).
//!
//! Layout (one file, three blocks: c_l, c_d, c_m):
//!
//! ```text
//! line 1      name (columns 1-30), then six I2 counts: NML NAL NMD NAD NMM NAM
//! per block   Mach numbers: 7 blank columns, then F7 fields, 9 per line, continued
//!             on further lines (7 blank columns again) when there are more than 9
//!             then one row per angle: alpha (F7, degrees), then one F7 value per
//!             Mach number, 9 per line, continued the same way
//! ```
//!
//! Fields are 7 columns wide; a line whose blank-separated words are exactly
//! the expected numbers is read word by word too (tables written with wider
//! columns). Angles must be strictly ascending, Mach numbers too.

use super::airfoil::{AirfoilTable, CoefficientTable};

/// A problem in a C81 file: where, what, and what to change.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message} ({help})")]
pub struct C81Error {
    /// File path as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// What is wrong, with the offending value.
    pub message: String,
    /// What to change.
    pub help: String,
}

const WIDTH: usize = 7;
const PER_LINE: usize = 9;

struct Lines<'a> {
    file: &'a str,
    lines: Vec<&'a str>,
    next: usize,
}

impl<'a> Lines<'a> {
    fn error(&self, line: usize, message: impl Into<String>, help: impl Into<String>) -> C81Error {
        C81Error {
            file: self.file.to_string(),
            line,
            message: message.into(),
            help: help.into(),
        }
    }

    /// The next line (1-based number and text), or an error naming what was expected.
    fn take(&mut self, what: &str) -> Result<(usize, &'a str), C81Error> {
        match self.lines.get(self.next).copied() {
            Some(l) => {
                self.next += 1;
                Ok((self.next, l.trim_end_matches('\r')))
            }
            None => Err(self.error(
                self.lines.len(),
                format!("the file ends where {what} was expected"),
                "check the counts on line 1 against the number of rows of each table",
            )),
        }
    }

    /// Read `count` numbers: `first` fields on the first line (10 from column 1
    /// for a row, 9 after 7 blank columns for Mach numbers), then 9 per
    /// continuation line after 7 blank columns.
    fn numbers(&mut self, count: usize, first: usize, what: &str) -> Result<Vec<f64>, C81Error> {
        let mut out = Vec::with_capacity(count);
        let mut on_line = first;
        let mut skip = if first == PER_LINE + 1 { 0 } else { WIDTH };
        while out.len() < count {
            let (no, text) = self.take(what)?;
            let want = on_line.min(count - out.len());
            let values = fields(text, skip, want).map_err(|(col, word)| {
                self.error(
                    no,
                    format!("{what}: `{word}` at column {col} is not a number"),
                    "C81 values are 7-column fields (F7); columns 1-7 of continuation lines are blank",
                )
            })?;
            if values.len() < want {
                return Err(self.error(
                    no,
                    format!("{what}: {} value(s) on this line, {want} expected", values.len()),
                    "each line holds 9 values (the first line of a row: the angle and 9 values); check the counts on line 1",
                ));
            }
            out.extend(values);
            on_line = PER_LINE;
            skip = WIDTH;
        }
        Ok(out)
    }
}

/// Parse `want` numbers from `text` after `skip` columns: blank-separated words
/// when there are exactly `want` of them, otherwise 7-column fields.
fn fields(text: &str, skip: usize, want: usize) -> Result<Vec<f64>, (usize, String)> {
    let body: String = text.chars().skip(skip).collect();
    let words: Vec<&str> = body.split_whitespace().collect();
    if words.len() == want {
        if let Ok(v) = words
            .iter()
            .map(|w| parse(w))
            .collect::<Result<Vec<_>, _>>()
        {
            return Ok(v);
        }
    }
    let chars: Vec<char> = body.chars().collect();
    let mut out = Vec::new();
    for k in 0..want {
        let start = k * WIDTH;
        if start >= chars.len() {
            break;
        }
        let field: String = chars[start..(start + WIDTH).min(chars.len())]
            .iter()
            .collect();
        let word = field.trim();
        if word.is_empty() {
            break;
        }
        out.push(parse(word).map_err(|()| (skip + start + 1, word.to_string()))?);
    }
    Ok(out)
}

fn parse(word: &str) -> Result<f64, ()> {
    // Fortran writes exponents as D as well as E.
    let w = word.replace(['D', 'd'], "E");
    match w.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(()),
    }
}

/// Read a C81 file's text; `file` names it in errors.
pub fn parse_c81(file: &str, text: &str) -> Result<AirfoilTable, C81Error> {
    let mut lines = Lines {
        file,
        lines: text.lines().collect(),
        next: 0,
    };
    let (no, header) = lines.take("the header line (name and six counts)")?;
    let name: String = header
        .chars()
        .take(30)
        .collect::<String>()
        .trim()
        .to_string();
    let counts_text: String = header.chars().skip(30).collect();
    let counts =
        header_counts(&counts_text).ok_or_else(|| {
            lines.error(
            no,
            format!("header counts `{}` are not six integers", counts_text.trim()),
            "line 1 is the name in columns 1-30 and six 2-column integers NML NAL NMD NAD NMM NAM",
        )
        })?;
    let mut blocks = Vec::with_capacity(3);
    for (b, label) in ["lift (CL)", "drag (CD)", "moment (CM)"].iter().enumerate() {
        let (nm, na) = (counts[2 * b], counts[2 * b + 1]);
        if nm == 0 || na < 2 {
            return Err(lines.error(
                no,
                format!("{label} table has {nm} Mach number(s) and {na} angle(s)"),
                "each table needs at least one Mach number and two angles of attack",
            ));
        }
        blocks.push(read_block(&mut lines, label, nm, na)?);
    }
    while let Some(l) = lines.lines.get(lines.next) {
        if !l.trim().is_empty() {
            return Err(lines.error(
                lines.next + 1,
                format!("unexpected text `{}` after the moment table", l.trim()),
                "the counts on line 1 say the file ends here: correct them or remove the text",
            ));
        }
        lines.next += 1;
    }
    let moment = blocks.pop().unwrap_or_else(|| unreachable!());
    let drag = blocks.pop().unwrap_or_else(|| unreachable!());
    let lift = blocks.pop().unwrap_or_else(|| unreachable!());
    Ok(AirfoilTable::new(name, lift, drag, moment))
}

fn header_counts(text: &str) -> Option<[usize; 6]> {
    let fixed: Option<Vec<usize>> = (0..6)
        .map(|k| {
            let f: String = text.chars().skip(2 * k).take(2).collect();
            f.trim().parse::<usize>().ok()
        })
        .collect();
    let words: Vec<usize> = text
        .split_whitespace()
        .map(|w| w.parse::<usize>().ok())
        .collect::<Option<Vec<_>>>()
        .unwrap_or_default();
    let v = if words.len() == 6 { Some(words) } else { fixed }?;
    v.try_into().ok()
}

fn read_block(
    lines: &mut Lines<'_>,
    label: &str,
    nm: usize,
    na: usize,
) -> Result<CoefficientTable, C81Error> {
    let mach_line = lines.next + 1;
    let mach = lines.numbers(nm, PER_LINE, &format!("{label} Mach numbers"))?;
    if let Some(k) = (1..nm).find(|&k| mach[k] <= mach[k - 1]) {
        return Err(lines.error(
            mach_line,
            format!(
                "{label} Mach numbers are not ascending: {} follows {}",
                mach[k],
                mach[k - 1]
            ),
            "list the Mach numbers in strictly increasing order",
        ));
    }
    let mut alpha = Vec::with_capacity(na);
    let mut values = Vec::with_capacity(na * nm);
    let mut previous: Option<(f64, usize)> = None;
    for _ in 0..na {
        let row_line = lines.next + 1;
        let row = lines.numbers(nm + 1, PER_LINE + 1, &format!("{label} row"))?;
        let a = row[0];
        if let Some((p, pl)) = previous {
            if a <= p {
                return Err(lines.error(
                    row_line,
                    format!("{label} angles of attack are not ascending: {a} deg follows {p} deg (line {pl})"),
                    "list the angles in strictly increasing order, each once",
                ));
            }
        }
        previous = Some((a, row_line));
        alpha.push(a.to_radians());
        values.extend_from_slice(&row[1..]);
    }
    Ok(CoefficientTable {
        mach,
        alpha,
        values,
    })
}
