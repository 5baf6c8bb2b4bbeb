//! Reports: tables, JSON, CSV and plots of analysis results.
//!
//! Results are plain data ([`crate::analysis`]); everything here only renders them.

pub mod check;
pub mod modes;
pub mod number;
pub mod performance;
pub mod plot;
