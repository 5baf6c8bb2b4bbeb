//! Errors of the command line and writing outputs without leaving partial files.

use std::io::Write;
use std::path::Path;

/// Everything that can stop a command; all exit with code 2.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// Bad arguments (clap's message).
    #[error("{0}")]
    Usage(String),
    /// The model file could not be loaded.
    #[error(transparent)]
    Load(#[from] rotordrive::input::LoadError),
    /// The analysis failed.
    #[error("error: {0}")]
    Analysis(#[from] rotordrive::analysis::AnalysisError),
    /// An output could not be written.
    #[error("error: cannot write `{path}`: {source}")]
    Write {
        /// Output path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The rotor aerodynamics gave no numbers (trim failure with its residuals, bad values).
    #[error("error: {0}")]
    Aero(String),
    /// A plot could not be drawn.
    #[error("error: {0}")]
    Plot(String),
}

/// Write `text` to `path` atomically (temporary file, then rename), or to stdout for `None`.
pub fn emit(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    let Some(path) = path else {
        let mut out = std::io::stdout().lock();
        // A closed pipe (e.g. `| head`) is not an error of ours.
        let _ = out.write_all(text.as_bytes());
        return Ok(());
    };
    let fail = |source| CliError::Write {
        path: path.display().to_string(),
        source,
    };
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, text).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail(e)
    })
}
