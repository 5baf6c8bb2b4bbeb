//! rotordrive: rotorcraft drive-train dynamics.
//!
//! The workflow follows the folders:
//!
//! 1. [`input::load_file`] reads a model file (TOML, see `FORMAT.md`) into a
//!    validated [`model::Model`], or returns every problem of the file at once.
//! 2. [`analysis::modes()`] computes natural modes by the Transfer Matrix Method
//!    ([`analysis::Method::Tmm`]) or by lumped FEM ([`analysis::Method::Fem`]).
//! 3. [`report`] renders the result as a table, JSON, CSV or an SVG plot.
//!
//! ```
//! use rotordrive::analysis::{self, Method, ModalParams, Selection};
//! let model = rotordrive::input::load_str("m.toml", r#"
//!     [reference]
//!     node = "rotor"
//!     speed = "257.8 rpm"
//!     [[node]]
//!     name = "rotor"
//!     inertia = 500.0
//!     [[node]]
//!     name = "engine"
//!     inertia = 2.0
//!     [[shaft]]
//!     between = ["rotor", "engine"]
//!     stiffness = 2.0e5
//! "#).unwrap();
//! let params = ModalParams { selection: Selection::Count(1), ..ModalParams::default() };
//! let result = analysis::modes(&model, Method::Tmm, &params).unwrap();
//! let exact = (2.0e5_f64 * 502.0 / 1000.0).sqrt() / (2.0 * std::f64::consts::PI);
//! assert!((result.modes[1].frequency_hz - exact).abs() < 1e-9 * exact);
//! ```
//!
#![doc = include_str!("../docs/conventions.md")]
#![deny(missing_docs)]

pub mod aero;
pub mod analysis;
pub mod assembly;
pub mod control;
pub mod elements;
pub mod engine;
pub mod input;
pub(crate) mod linalg;
pub mod model;
pub mod report;
pub mod signal;
pub mod simulate;
pub mod text;
pub mod transmission;
pub mod units;
