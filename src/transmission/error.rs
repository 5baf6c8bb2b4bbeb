//! Errors of the transmission (kinematics, power flow, machines) layer.

use thiserror::Error;

use crate::signal::number::number_text;

/// Why a transmission could not be built or evaluated. Every message names
/// the element and says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TransmissionError {
    /// Tooth counts of a planetary gear do not fit together.
    #[error("planetary `{name}`: {detail}")]
    InconsistentTeeth {
        /// The planetary gear.
        name: String,
        /// What does not fit and what to change.
        detail: String,
    },
    /// A shaft name used by an element is not a shaft of the network.
    #[error("{element}: unknown shaft `{shaft}`")]
    UnknownShaft {
        /// The element that refers to it.
        element: String,
        /// The name.
        shaft: String,
    },
    /// The constraints contradict each other or leave the wrong number of
    /// degrees of freedom.
    #[error("the gear network has {dof} kinematic degrees of freedom but {expected} are needed ({detail})")]
    DegreesOfFreedom {
        /// Degrees of freedom found (shafts minus independent constraints).
        dof: usize,
        /// Degrees of freedom needed.
        expected: usize,
        /// Hint.
        detail: String,
    },
    /// The chosen independent shafts do not determine the others.
    #[error("the speeds of `{first}` and `{second}` do not determine the other shafts: {detail}")]
    NotIndependent {
        /// First independent shaft.
        first: String,
        /// Second independent shaft.
        second: String,
        /// Hint.
        detail: String,
    },
    /// A requested output speed the transmission cannot reach.
    #[error("output speed {} of nominal is outside what the transmission reaches: {detail}", number_text(*.ratio))]
    Unreachable {
        /// Requested output speed, ratio of nominal.
        ratio: f64,
        /// Which limit and where.
        detail: String,
    },
    /// An impossible parameter.
    #[error("{element}: {detail}")]
    Parameter {
        /// The element.
        element: String,
        /// What is wrong and the fix.
        detail: String,
    },
    /// A linear solve met a singular matrix.
    #[error("the torque balance of the network is singular ({detail}); a variator shaft is probably rigidly tied to the input or output")]
    Singular {
        /// Where.
        detail: String,
    },
}
