//! Reports: tables, JSON, CSV and plots of analysis results.
//!
//! Results are plain data ([`crate::analysis`]); everything here only renders them.

pub mod campbell;
pub mod chart;
pub mod check;
pub mod control;
pub mod critical_speeds;
pub mod file;
pub mod history;
pub mod linear;
pub mod modes;
pub mod number;
pub mod performance;
pub mod plot;
pub mod sweep;
pub mod transmission;
