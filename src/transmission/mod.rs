//! Variable-ratio transmissions (issue 6): planetary gear sets, compound
//! splits in the arrangements A-D, their kinematics and power flow, and the
//! electric variator machines.
//!
//! * [`Planetary`]: Willis equation, planet speed, tooth-count checks;
//! * [`Network`]: any set of shafts tied by planetaries, couplings and fixed
//!   shafts; the kinematic matrix of seed 002 eq. 5 is derived from it for
//!   any arrangement ([`Network::kinematic_matrix`]);
//! * [`Arrangement`]: the compound-split arrangements A-D;
//! * [`Transmission`]: input, output, load, limits, the two machines;
//!   [`Transmission::operating_point`] gives every speed, torque and power;
//! * [`Machine`], [`Battery`]: limits, efficiency, first-order torque lag,
//!   state of charge.

mod compound;
mod error;
mod machine;
mod network;
mod planetary;
mod power;

#[cfg(test)]
mod tests;

pub use compound::{Arrangement, INPUT, OUTPUT, VARIATOR_A, VARIATOR_B};
pub use error::TransmissionError;
pub use machine::{Battery, Machine};
pub use network::{ConstraintSource, Coupling, Network};
pub use planetary::{Planetary, PlanetaryInertia};
pub use power::{MachineState, MemberState, OperatingPoint, ShaftState, Transmission};
