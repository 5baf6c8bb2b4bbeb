//! Errors of the control-design functions.

use thiserror::Error;

/// Why a Riccati / LQR computation was refused or failed. Every message
/// names the offending matrix or mode and says what to change.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// A matrix has no rows or no columns.
    #[error("matrix {matrix} is empty: the system needs at least one state and one input")]
    Empty {
        /// Which matrix (`"A"`, `"B"`, ...).
        matrix: &'static str,
    },
    /// A row of a matrix has a different length than its first row.
    #[error("matrix {matrix} is ragged: row {row} has {len} entries but row 0 has {expected}; give every row the same length")]
    Ragged {
        /// Which matrix.
        matrix: &'static str,
        /// The first row whose length differs.
        row: usize,
        /// Its length.
        len: usize,
        /// The length of row 0.
        expected: usize,
    },
    /// A matrix has the wrong shape for the system.
    #[error(
        "matrix {matrix} is {rows}x{cols} but must be {expected_rows}x{expected_cols} ({reason})"
    )]
    DimensionMismatch {
        /// Which matrix.
        matrix: &'static str,
        /// Its row count.
        rows: usize,
        /// Its column count.
        cols: usize,
        /// The row count it must have.
        expected_rows: usize,
        /// The column count it must have.
        expected_cols: usize,
        /// Which dimensions fix that shape.
        reason: &'static str,
    },
    /// An entry is NaN or infinite.
    #[error("matrix {matrix} has a non-finite entry {value} at row {row}, column {col} (0-based): replace it by a finite number")]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the entry (0-based).
        row: usize,
        /// Column of the entry (0-based).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// A weighting matrix that must be symmetric is not.
    #[error("matrix {matrix} is not symmetric: entry ({row},{col}) = {upper:e} but ({col},{row}) = {lower:e}; pass (M + M^T)/2")]
    NotSymmetric {
        /// Which matrix (`"Q"` or `"R"`).
        matrix: &'static str,
        /// Row of the upper entry (0-based).
        row: usize,
        /// Column of the upper entry (0-based).
        col: usize,
        /// Entry `(row, col)`.
        upper: f64,
        /// Entry `(col, row)`.
        lower: f64,
    },
    /// The state weight Q has a negative eigenvalue.
    #[error("state weight Q is not positive semidefinite: its most negative eigenvalue is {min_eigenvalue:e} (largest {max_eigenvalue:e}); build Q as C^T C or a nonnegative diagonal")]
    QNotPositiveSemidefinite {
        /// The most negative eigenvalue of Q.
        min_eigenvalue: f64,
        /// The largest eigenvalue of Q, for scale.
        max_eigenvalue: f64,
    },
    /// The input weight R is not positive definite.
    #[error("input weight R is not positive definite: its smallest eigenvalue is {min_eigenvalue:e} (largest {max_eigenvalue:e}); every input needs a strictly positive cost")]
    RNotPositiveDefinite {
        /// The smallest eigenvalue of R.
        min_eigenvalue: f64,
        /// The largest eigenvalue of R, for scale.
        max_eigenvalue: f64,
    },
    /// A mode of A that is not asymptotically stable cannot be moved by B.
    #[error("(A, B) is not stabilizable: the mode at s = {re:e} {im:+e}i is not asymptotically stable and the inputs cannot move it (PBH: smallest singular value of [A - sI, B] is {pbh_margin:e} of their norm); add an actuator that acts on this mode, or remove / ground it (e.g. a free rigid-body rotation)")]
    NotStabilizable {
        /// Real part of the offending eigenvalue of A.
        re: f64,
        /// Imaginary part of the offending eigenvalue of A.
        im: f64,
        /// Relative smallest singular value of `[A - sI, B]`.
        pbh_margin: f64,
    },
    /// A mode of A on the imaginary axis is not seen by Q: the Hamiltonian
    /// has eigenvalues on the imaginary axis and no stabilizing solution
    /// exists.
    #[error("(Q, A) has an unobservable mode on the imaginary axis at s = {re:e} {im:+e}i (PBH: smallest singular value of [A - sI; Q] is {pbh_margin:e} of their norm), so the Hamiltonian has an eigenvalue on the imaginary axis and no stabilizing solution exists; put weight on this mode in Q")]
    NotDetectable {
        /// Real part of the offending eigenvalue of A.
        re: f64,
        /// Imaginary part of the offending eigenvalue of A.
        im: f64,
        /// Relative smallest singular value of `[A - sI; Q]`.
        pbh_margin: f64,
    },
    /// The iteration finished but did not give a stabilizing solution (the
    /// problem is numerically on the edge of stabilizability/detectability).
    #[error("no stabilizing Riccati solution found: {detail}{}. Check that every lightly damped or unstable mode is both actuated (B) and weighted (Q), or rescale the model", worst_pole(*.re, *.im))]
    NoStabilizingSolution {
        /// What went wrong.
        detail: String,
        /// Real part of the worst closed-loop eigenvalue (NaN if unknown).
        re: f64,
        /// Imaginary part of the worst closed-loop eigenvalue (NaN if unknown).
        im: f64,
    },
    /// The solve failed, while the same system with the input weight R
    /// multiplied by `10^balance_exponent` is solved: the weights, not the
    /// system, are out of scale.
    #[error("the weights are out of scale with the system: q b^2 / (r a^2) (largest entries, r through its Cholesky factor) is about 1e{balance_exponent}, so the terms of the Riccati equation differ by more than double precision resolves and no stabilizing solution was found, while the same system with the input weight R multiplied by 1e{balance_exponent} is solved; bring the weights within about 1e10 of that balance, e.g. multiply R by 1e{balance_exponent} or divide Q by it")]
    WeightScaling {
        /// Decimal exponent of `|Q| |B L^-T|^2 / |A|^2` (max-norms, `R = L L^T`).
        balance_exponent: i32,
    },
    /// A dense factorisation failed.
    #[error("numerical failure in {operation}: {detail}")]
    Numerical {
        /// Which step.
        operation: &'static str,
        /// Details.
        detail: String,
    },
    /// The pre-gain needs as many outputs as inputs.
    #[error("the reference pre-gain needs a square DC gain: C has {outputs} rows (outputs) but B has {inputs} columns (inputs); track as many outputs as there are inputs")]
    PreGainNotSquare {
        /// Rows of C.
        outputs: usize,
        /// Columns of B.
        inputs: usize,
    },
    /// `A - B K` is singular, so the closed loop has no DC gain.
    #[error("A - B K is singular (reciprocal condition {rcond:e}): the closed loop has a pole at s = 0 and no steady state; use a stabilizing K")]
    ClosedLoopSingular {
        /// Smallest over largest singular value of `A - B K`.
        rcond: f64,
    },
    /// `C (A - B K)^-1 B` is singular: a reference cannot be tracked.
    #[error("the closed-loop DC gain C (A - B K)^-1 B is singular (reciprocal condition {rcond:e}): the outputs cannot be held at an arbitrary constant reference with these inputs (plant zero at s = 0, or dependent outputs); choose other outputs or add integral action")]
    SingularDcGain {
        /// Smallest over largest singular value of the DC gain.
        rcond: f64,
    },
}

/// The worst closed-loop pole for a message, or nothing when the iteration
/// ended before there was one (NaN).
fn worst_pole(re: f64, im: f64) -> String {
    if re.is_finite() && im.is_finite() {
        format!("; closed-loop eigenvalue with largest real part is {re:e} {im:+e}i")
    } else {
        String::new()
    }
}
