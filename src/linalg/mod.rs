//! Dense linear algebra behind one door: the only module of the crate that names
//! faer, so that an API change of faer touches these files alone (and two sparse
//! kernels of its own, `band_lu.rs` and `envelope.rs`).
//!
//! | file | purpose |
//! |---|---|
//! | `symmetric.rs` | symmetric and symmetric-definite problems of the modal analyses: `Dense`, K x = lambda M x through the Cholesky factor of M, sparse Cholesky, tridiagonal eigen |
//! | `matrix.rs` | `Matrix`, the general dense matrix of the control design, the transmission network and the linearization, with its products |
//! | `band_lu.rs` | LU with partial pivoting of a banded matrix held dense (no faer): the inverse iterations on blade FEMs of `analysis::rotor_coupled` and `simulate::blades_coupled` |
//! | `gyroscopic.rs` | frequencies of undamped gyroscopic systems (the Coriolis terms of preconed blades) through a Hermitian eigenproblem, and the Routh elimination of their cyclic coordinates |
//! | `envelope.rs` | inertia and log-determinant of a sparse symmetric indefinite matrix by L D L^T in envelope storage (no faer): the Sturm counts of gyroscopic systems |
//! | `dense.rs` | general kernels on `Matrix`: solves, inverses with log-determinant, least squares, Cholesky, symmetric and general eigen, singular values |
//!
//! faer is built without its default threading (`default-features = false`):
//! sweeps are parallel with rayon instead. Its general QZ (`generalized_eigen`)
//! is not used: it was measured inaccurate on drive-train pencils.

pub(crate) mod band_lu;
pub(crate) mod dense;
pub(crate) mod envelope;
pub(crate) mod gyroscopic;
pub(crate) mod matrix;
pub(crate) mod symmetric;
