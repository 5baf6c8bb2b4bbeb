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
    /// The critical-speed analysis failed.
    #[error("error: {0}")]
    CriticalSpeed(#[from] rotordrive::analysis::critical_speeds::CriticalSpeedError),
    /// An output could not be written.
    #[error("error: cannot write `{path}`: {source}")]
    Write {
        /// Output path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The engine data could not be read or the engine could not be run.
    #[error("{0}")]
    Engine(String),
    /// The rotor aerodynamics gave no numbers (trim failure with its residuals, bad values).
    #[error("error: {0}")]
    Aero(String),
    /// A plot could not be drawn.
    #[error("error: {0}")]
    Plot(String),
    /// The signal of an input file could not be analysed or filtered.
    #[error("error: {file}: {source}")]
    Signal {
        /// The CSV file as given.
        file: String,
        /// What is wrong with its signal.
        source: rotordrive::signal::SignalError,
    },
    /// A CSV input could not be read.
    #[error("error: {0}")]
    Table(#[from] rotordrive::signal::TableError),
    /// An input file could not be read.
    #[error("error: cannot read `{path}`: {source}")]
    Read {
        /// Input path.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// A linear model or control design could not be built (message names the file).
    #[error("error: {0}")]
    Control(String),
    /// A scenario could not be loaded or simulated.
    #[error("{0}")]
    Simulate(#[from] rotordrive::simulate::SimulateError),
}

/// Read a whole input file, naming it on failure.
pub fn read_input(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.display().to_string(),
        source,
    })
}

/// Refuse an output path that names the input file itself: writing it would replace the
/// data being read with the command's few columns.
pub fn refuse_overwriting_input(input: &Path, output: Option<&Path>) -> Result<(), CliError> {
    let Some(output) = output else {
        return Ok(());
    };
    let same = match (std::fs::canonicalize(input), std::fs::canonicalize(output)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(CliError::Usage(format!(
            "error: the output `{}` is the input file `{}`: writing it would replace the input data\n\
             help: give --output another file name",
            output.display(),
            input.display()
        )));
    }
    Ok(())
}

/// Write `text` to `path` whole or not at all ([`rotordrive::report::file`]), or to stdout for `None`.
pub fn emit(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    let Some(path) = path else {
        let mut out = std::io::stdout().lock();
        // A closed pipe (e.g. `| head`) is not an error of ours.
        let _ = out.write_all(text.as_bytes());
        return Ok(());
    };
    rotordrive::report::file::write_atomically(path, text.as_bytes()).map_err(|source| {
        CliError::Write {
            path: path.display().to_string(),
            source,
        }
    })
}

/// Map a signal error to [`CliError::Signal`] naming `file`.
pub fn in_file(file: &str) -> impl Fn(rotordrive::signal::SignalError) -> CliError + '_ {
    move |source| CliError::Signal {
        file: file.to_string(),
        source,
    }
}
