//! CSV rows formatted on a second thread while a simulation produces them.
//!
//! Formatting the numbers of a long time history (shortest round-trip text) costs
//! about a tenth of a coupled engine run (BENCHMARKS.md, "Coupled two-engine run at 100x");
//! done as the rows arrive, on another core, it no longer adds to the run's wall
//! time. The text is byte for byte what [`super::to_csv`] writes for the same
//! columns: both lay out a row with [`push_row`]. Rows travel in batches through a
//! bounded channel, so the producer never waits unless the formatter falls behind
//! by `BATCHES_IN_FLIGHT` batches. With one core available (e.g. under `taskset`)
//! the thread would only add context switches, so the rows are formatted as they
//! come on the calling thread. The text is reserved once for the expected rows
//! (growing a megabyte string by doubling copied it and touched its pages twice).
//! It exists only in memory until [`CsvStream::finish`]: the caller writes it
//! (atomically) once the run succeeded.

use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

use super::number::push_number;

/// Rows per batch sent to the formatter: large enough that the channel costs
/// nothing per row, small enough that the formatter starts early.
const ROWS_PER_BATCH: usize = 256;
/// Batches queued before the producer waits for the formatter.
const BATCHES_IN_FLIGHT: usize = 64;
/// Longest text of one number and its separator: shortest round-trip f64 text is at
/// most 24 characters (`-2.2250738585072014e-308`).
const BYTES_PER_NUMBER: usize = 25;

/// Append one CSV row (comma-separated shortest round-trip numbers, then a newline).
pub fn push_row(out: &mut String, values: impl IntoIterator<Item = f64>) {
    for (c, x) in values.into_iter().enumerate() {
        if c > 0 {
            out.push(',');
        }
        push_number(out, x);
    }
    out.push('\n');
}

/// Where the rows are formatted: a second thread, or this one when no thread
/// could be started.
enum Formatter {
    Thread {
        sender: SyncSender<Vec<f64>>,
        handle: JoinHandle<String>,
    },
    Here(String),
}

/// The body of a CSV file (all rows after the header), formatted as the rows come.
pub struct CsvStream {
    width: usize,
    batch: Vec<f64>,
    formatter: Formatter,
    /// The formatter thread went away with rows it had been given.
    lost: bool,
}

impl CsvStream {
    /// A stream of rows of `width` numbers each; `rows` is the expected number of
    /// rows (a size hint: more or fewer are fine).
    pub fn new(width: usize, rows: usize) -> Self {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        Self::for_cores(width, rows, cores)
    }

    /// [`Self::new`] for a machine with `cores` available cores.
    fn for_cores(width: usize, rows: usize, cores: usize) -> Self {
        let capacity = rows.saturating_mul(width).saturating_mul(BYTES_PER_NUMBER);
        let formatter = if cores < 2 {
            Formatter::Here(text_with_capacity(capacity))
        } else {
            spawn_formatter(width, capacity)
        };
        CsvStream {
            width,
            batch: Vec::with_capacity(ROWS_PER_BATCH * width),
            formatter,
            lost: false,
        }
    }

    /// Append one row; `row.len()` must be the stream's width.
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.width, "CSV row of the wrong width");
        self.batch.extend_from_slice(row);
        if self.batch.len() >= ROWS_PER_BATCH * self.width {
            self.send();
        }
    }

    /// The CSV text: the header of `names`, then every row pushed, in order;
    /// `None` if the formatter thread failed and rows were lost (the caller
    /// then writes the table another way, e.g. [`super::to_csv`]).
    pub fn finish(mut self, names: &[&str]) -> Option<String> {
        self.send();
        let body = match self.formatter {
            Formatter::Thread { sender, handle } => {
                drop(sender);
                handle.join().ok()?
            }
            Formatter::Here(body) => body,
        };
        if self.lost {
            return None;
        }
        // In place: the body's reserve leaves room for the header in all but
        // pathological cases (and `insert_str` grows the text if not).
        let mut text = body;
        let mut header = names.join(",");
        header.push('\n');
        text.insert_str(0, &header);
        Some(text)
    }

    /// Hand the current batch to the formatter.
    fn send(&mut self) {
        if self.batch.is_empty() {
            return;
        }
        let batch = std::mem::replace(
            &mut self.batch,
            Vec::with_capacity(ROWS_PER_BATCH * self.width),
        );
        match &mut self.formatter {
            Formatter::Thread { sender, .. } => {
                if sender.send(batch).is_err() {
                    // The formatter is gone with the rows it had: the text is
                    // incomplete, which `finish` reports.
                    self.lost = true;
                    self.formatter = Formatter::Here(String::new());
                }
            }
            Formatter::Here(out) => {
                for row in batch.chunks(self.width.max(1)) {
                    push_row(out, row.iter().copied());
                }
            }
        }
    }
}

/// An empty string with room for `capacity` bytes if the allocator grants it (the
/// reserve is only a hint: a refused one leaves the string to grow as it fills).
fn text_with_capacity(capacity: usize) -> String {
    let mut text = String::new();
    let _ = text.try_reserve_exact(capacity);
    text
}

/// The formatter thread with its channel, or formatting here if no thread starts.
fn spawn_formatter(width: usize, capacity: usize) -> Formatter {
    let (sender, receiver) = sync_channel::<Vec<f64>>(BATCHES_IN_FLIGHT);
    let spawned = std::thread::Builder::new()
        .name("csv".into())
        .spawn(move || {
            let mut out = text_with_capacity(capacity);
            for batch in receiver {
                for row in batch.chunks(width.max(1)) {
                    push_row(&mut out, row.iter().copied());
                }
            }
            out
        });
    match spawned {
        Ok(handle) => Formatter::Thread { sender, handle },
        Err(_) => Formatter::Here(text_with_capacity(capacity)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::signal::to_csv;

    #[test]
    fn streamed_text_is_the_text_of_to_csv() {
        // Second method: the whole-table writer. Awkward numbers (tiny, huge,
        // negative zero, thirds) and a row count that is not a multiple of the batch.
        let rows = 3 * ROWS_PER_BATCH + 17;
        let a: Vec<f64> = (0..rows).map(|i| i as f64 * 1e-3).collect();
        let b: Vec<f64> = (0..rows).map(|i| (i as f64 / 3.0).sin() * 1e-7).collect();
        let c: Vec<f64> = (0..rows)
            .map(|i| {
                if i % 5 == 0 {
                    -0.0
                } else {
                    6.02e23 / (i as f64)
                }
            })
            .collect();
        let names = ["time", "x", "y"];
        let expected = to_csv(&names, &[&a, &b, &c]);
        // One core (formatted here), two (on the thread); a size hint too small and
        // one too large: the text must not depend on any of them.
        for (cores, hint) in [(1, rows), (2, rows), (1, 3), (2, 10 * rows)] {
            let mut stream = CsvStream::for_cores(3, hint, cores);
            assert_eq!(
                matches!(stream.formatter, Formatter::Thread { .. }),
                cores > 1
            );
            for i in 0..rows {
                stream.push(&[a[i], b[i], c[i]]);
            }
            assert_eq!(
                stream.finish(&names).as_ref(),
                Some(&expected),
                "{cores} cores"
            );
        }
    }

    #[test]
    fn an_empty_stream_is_the_header_alone() {
        assert_eq!(
            CsvStream::new(2, 0).finish(&["a", "b"]).as_deref(),
            Some("a,b\n")
        );
    }
}
