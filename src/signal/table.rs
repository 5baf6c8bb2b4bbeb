//! Columns of a CSV time-history file (a header of names, then numbers), as written by
//! `rotordrive simulate` or by `numpy.savetxt(..., delimiter=",", header=..., comments="")`.

use super::csv_stream::push_row;
use std::collections::BTreeMap;

/// Why a CSV table could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The file has no header line.
    #[error("{file}: the file is empty; expected a header line such as `time,rotor.speed`")]
    Empty {
        /// File label.
        file: String,
    },
    /// A header name is empty or repeated.
    #[error("{file}:1: column {index} is named `{name}`, which is empty or repeated; give every column a unique name")]
    BadHeader {
        /// File label.
        file: String,
        /// 1-based column.
        index: usize,
        /// The name found.
        name: String,
    },
    /// A row has the wrong number of fields.
    #[error("{file}:{line}: {found} fields, but the header names {expected} columns")]
    RowLength {
        /// File label.
        file: String,
        /// 1-based line.
        line: usize,
        /// Fields found.
        found: usize,
        /// Columns in the header.
        expected: usize,
    },
    /// A field is not a finite number.
    #[error("{file}:{line}: column `{column}` holds `{text}`, not a finite number")]
    NotANumber {
        /// File label.
        file: String,
        /// 1-based line.
        line: usize,
        /// Column name.
        column: String,
        /// The field as written.
        text: String,
    },
    /// A column asked for is not in the file.
    #[error("{file}: no column `{name}`; {hint}columns are: {known}")]
    UnknownColumn {
        /// File label.
        file: String,
        /// The name asked for.
        name: String,
        /// A "did you mean" suggestion, or empty.
        hint: String,
        /// The header, comma-separated.
        known: String,
    },
}

/// A CSV file read into named numeric columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// File label used in messages.
    pub file: String,
    /// Column names in file order.
    pub names: Vec<String>,
    /// Values, one vector per column.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Parse CSV text. Lines that are empty or start with `#` are skipped; fields are
    /// trimmed and may be quoted with `"`.
    ///
    /// # Errors
    /// [`TableError`] naming the file and line of the first problem.
    pub fn parse(file: &str, text: &str) -> Result<Table, TableError> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let Some((_, header)) = lines.next() else {
            return Err(TableError::Empty { file: file.into() });
        };
        let names: Vec<String> = split(header).map(str::to_string).collect();
        let mut seen = BTreeMap::new();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || seen.insert(n.clone(), i).is_some() {
                return Err(TableError::BadHeader {
                    file: file.into(),
                    index: i + 1,
                    name: n.clone(),
                });
            }
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (index, line) in lines {
            let fields: Vec<&str> = split(line).collect();
            if fields.len() != names.len() {
                return Err(TableError::RowLength {
                    file: file.into(),
                    line: index + 1,
                    found: fields.len(),
                    expected: names.len(),
                });
            }
            for (c, f) in fields.iter().enumerate() {
                match f.parse::<f64>() {
                    Ok(v) if v.is_finite() => columns[c].push(v),
                    _ => {
                        return Err(TableError::NotANumber {
                            file: file.into(),
                            line: index + 1,
                            column: names[c].clone(),
                            text: (*f).to_string(),
                        })
                    }
                }
            }
        }
        Ok(Table {
            file: file.into(),
            names,
            columns,
        })
    }

    /// The column called `name`.
    ///
    /// # Errors
    /// [`TableError::UnknownColumn`] with the closest name and the list of columns.
    pub fn column(&self, name: &str) -> Result<&[f64], TableError> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => {
                let known: Vec<&str> = self.names.iter().map(String::as_str).collect();
                let hint = crate::text::closest(name, &known)
                    .map(|s| format!("did you mean `{s}`? "))
                    .unwrap_or_default();
                Err(TableError::UnknownColumn {
                    file: self.file.clone(),
                    name: name.into(),
                    hint,
                    known: known.join(", "),
                })
            }
        }
    }
}

/// CSV text of named columns of equal length, numbers in shortest round-trip form.
pub fn to_csv(names: &[&str], columns: &[&[f64]]) -> String {
    let rows = columns.first().map_or(0, |c| c.len());
    // About 20 bytes per number: one allocation for the whole table.
    let mut out = String::with_capacity(rows * (columns.len() * 20 + 1) + 64);
    out.push_str(&names.join(","));
    out.push('\n');
    for r in 0..rows {
        push_row(&mut out, columns.iter().map(|col| col[r]));
    }
    out
}

fn split(line: &str) -> impl Iterator<Item = &str> {
    line.split(',').map(|f| f.trim().trim_matches('"').trim())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_named_columns_and_points_at_bad_rows() {
        let t = Table::parse("s.csv", "# comment\ntime,x\n0,1.5\n0.1, -2e-3\n").unwrap();
        assert_eq!(t.column("time").unwrap(), &[0.0, 0.1]);
        assert_eq!(t.column("x").unwrap(), &[1.5, -2e-3]);
        let e = t.column("y").unwrap_err().to_string();
        assert!(e.contains("columns are: time, x"), "{e}");
        let e = Table::parse("s.csv", "time,x\n0,1\n0.1,abc\n").unwrap_err();
        assert!(e.to_string().starts_with("s.csv:3:"), "{e}");
        let e = Table::parse("s.csv", "time,x\n0,1,2\n").unwrap_err();
        assert!(matches!(e, TableError::RowLength { line: 2, .. }), "{e}");
        assert!(Table::parse("s.csv", "time,time\n").is_err());
        assert!(Table::parse("s.csv", "time,x\n0,nan\n").is_err());
    }

    #[test]
    fn written_numbers_read_back_exactly() {
        let x = [0.0, 1.0 / 3.0, -2.5e-9, 6.02e23, 1e-300, 123456.789];
        let text = to_csv(&["time", "x"], &[&x, &x]);
        let t = Table::parse("w.csv", &text).unwrap();
        assert_eq!(t.column("x").unwrap(), &x);
        assert!(!text.contains("00000000"), "{text}");
    }
}
