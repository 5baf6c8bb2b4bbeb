//! Element library: local physics of each kind of element.
//!
//! Elements know nothing of the model file or of the assembled system.

pub mod identification;
pub mod rotating_beam;
pub mod rotor;
pub mod shaft;
