//! Why an engine could not be read, matched or run.

use crate::input::Diagnostic;
use crate::text::sig;

/// Every failure of the engine layer; each names the file, table or quantity and the fix.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// A file could not be read.
    #[error("cannot read engine file `{path}`: {source}")]
    Io {
        /// Path as given.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The engine data file (TOML) has problems; every one is listed.
    #[error("{}", render(.diagnostics))]
    Data {
        /// Problems in file order.
        diagnostics: Vec<Diagnostic>,
    },
    /// A map table is malformed or not monotonic.
    #[error("error: {path}:{line}: {message}\n  = help: {help}")]
    Map {
        /// Map file.
        path: String,
        /// 1-based line (0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
        /// How to fix it.
        help: String,
    },
    /// The design point cannot be placed on the maps or balanced.
    #[error("error: design point not reachable: {0}")]
    DesignUnreachable(String),
    /// An operating point lies outside the maps by more than the allowed extrapolation.
    #[error("error: operating point off the {component} map: {detail}")]
    OffMap {
        /// `compressor` or `power turbine`.
        component: &'static str,
        /// Where and by how much.
        detail: String,
    },
    /// A requested fuel flow is below the lean flame-out limit.
    #[error("error: fuel flow {} kg/s is below the flame-out limit {} kg/s (fuel-air ratio {}); give a larger --fuel-flow", sig(*.fuel_flow, 4), sig(*.limit, 4), sig(*.far_limit, 4))]
    FlameOut {
        /// Requested fuel flow, kg/s.
        fuel_flow: f64,
        /// Smallest fuel flow that keeps the flame near that point, kg/s.
        limit: f64,
        /// Lean limit of the fuel-air ratio.
        far_limit: f64,
    },
    /// The steady matching did not converge.
    #[error("error: no steady operating point: {0}")]
    NoSteadyState(String),
    /// A quantity became NaN or infinite (a state outside the physical range).
    #[error("error: {0} is not finite; the state left the physical range")]
    NonFinite(&'static str),
    /// Arguments of a call are out of range.
    #[error("error: {0}")]
    InvalidArgument(String),
}

fn render(diagnostics: &[crate::input::Diagnostic]) -> String {
    let mut s: String = diagnostics.iter().map(|d| format!("{d}\n")).collect();
    s.push_str(&format!(
        "{} error{} in the engine file; nothing was computed",
        diagnostics.len(),
        if diagnostics.len() == 1 { "" } else { "s" }
    ));
    s
}
