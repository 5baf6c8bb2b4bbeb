//! Signal analysis of simulated (or measured) time histories.
//!
//! Pure functions on slices, in the conventions of numpy/scipy users:
//!
//! - [`series`]: input checks, the uniform step of a time column ([`uniform_step`]) and
//!   inclusive time-range selection ([`select_time_range`]);
//! - [`window`]: [`Window`] (none, or the periodic Hann of scipy);
//! - [`spectrum`]: one-sided amplitude spectrum ([`amplitude_spectrum`]), sines read
//!   their amplitude, the window's coherent gain corrected;
//! - [`peaks`]: spectral peaks ([`find_peaks`]) with sub-bin interpolation and n/rev
//!   order labels ([`nearest_order`]);
//! - [`butterworth`]: Butterworth design as second-order sections ([`butter`]), the
//!   response of `scipy.signal.butter(..., output="sos", fs=fs)`;
//! - [`filtfilt`]: [`sosfilt`] and zero-phase [`sosfiltfilt`] as scipy's;
//! - [`number`]: shortest round-trip text of a float ([`push_number`]), as `format!`;
//! - [`table`]: named numeric columns of a CSV time history ([`Table`]);
//! - [`csv_stream`]: CSV rows formatted on a second thread as a run produces them
//!   ([`CsvStream`]), the same text as [`to_csv`].
//!
//! Every failure is a [`SignalError`] carrying the offending index or value.
//!
//! Agreement with numpy 2.4 / scipy 1.17 is tested against reference values produced by
//! `tests/reference/scipy_signal_refs.py`.

pub mod butterworth;
pub mod csv_stream;
mod error;
pub mod filtfilt;
pub mod number;
pub mod peaks;
pub mod series;
pub mod spectrum;
pub mod table;
pub mod window;

#[cfg(test)]
mod reference_tests;

pub use butterworth::{butter, magnitude_response, Band, Section, MAX_ORDER};
pub use csv_stream::CsvStream;
pub use error::SignalError;
pub use filtfilt::{
    filtfilt_padlen, sosfilt, sosfilt_sample, sosfilt_with_state, sosfilt_zi, sosfiltfilt,
};
pub use number::push_number;
pub use peaks::{find_peaks, nearest_order, OrderLabel, Peak, PeakInterpolation, PeakOptions};
pub use series::{check_finite, select_time_range, uniform_step, DEFAULT_STEP_TOLERANCE};
pub use spectrum::{amplitude_spectrum, amplitude_spectrum_of_series, Spectrum};
pub use table::{to_csv, Table, TableError};
pub use window::{coherent_gain, Window};
