//! Errors of scenario loading and simulation.

use crate::input::{Diagnostic, LoadError};

/// Why a scenario could not be loaded or run.
#[derive(Debug, thiserror::Error)]
pub enum SimulateError {
    /// A preconed rotor: the simulation has no Coriolis terms.
    #[error(transparent)]
    Precone(#[from] crate::analysis::AnalysisError),
    /// The scenario file could not be read.
    #[error("error: cannot read scenario file `{path}`: {source}")]
    Io {
        /// Path as given.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The scenario file has problems (every one is listed).
    #[error("{}", render(.diagnostics))]
    Invalid {
        /// Problems in file order.
        diagnostics: Vec<Diagnostic>,
    },
    /// The model file the scenario names could not be loaded.
    #[error("{0}")]
    Model(#[from] LoadError),
    /// The scenario cannot be simulated as set up (checked before any step).
    #[error("error: {message}\n  = help: {help}")]
    Setup {
        /// What is wrong, naming the element and where it was written.
        message: String,
        /// What to change.
        help: String,
    },
    /// The integration failed part-way (nothing is written).
    #[error("error: the simulation failed at t = {time} s: {message}; nothing was written")]
    Failed {
        /// Simulated time reached.
        time: f64,
        /// What went wrong.
        message: String,
    },
}

fn render(diagnostics: &[Diagnostic]) -> String {
    let mut s: String = diagnostics.iter().map(|d| format!("{d}\n")).collect();
    s.push_str(&format!(
        "{} error{} in the scenario file; nothing was simulated",
        diagnostics.len(),
        if diagnostics.len() == 1 { "" } else { "s" }
    ));
    s
}

impl SimulateError {
    /// A setup error.
    pub fn setup(message: impl Into<String>, help: impl Into<String>) -> Self {
        SimulateError::Setup {
            message: message.into(),
            help: help.into(),
        }
    }
}
