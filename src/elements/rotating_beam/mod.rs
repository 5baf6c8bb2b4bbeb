//! Elastic rotating blades as element-level building blocks (issue 3,
//! "Elastic rotating blades on a free hub"). It provides the rotating-beam
//! field transfer, the blade as a branch of the torsional TMM tree (hub
//! dynamic stiffness with its Wittrick-Williams count), and rotating beam
//! finite elements with the hub-coupled collective assembly.
//!
//! | file | purpose |
//! |---|---|
//! | `blade.rs` | sections, root attachment, tension T(x), mass moments |
//! | `coupled/` | pitched and twisted blades: lag and flap coupled by the principal axes |
//! | `transfer.rs` | field transfer over a span (Taylor series; collocation as reference) |
//! | `branch.rs` | segment dynamic stiffness; tip-to-root elimination: root reaction, hub dynamic stiffness and mass, J0 |
//! | `frequencies.rs` | count bisection + Brent refinement; blade alone, collective on a free hub |
//! | `fem.rs` | rotating cubic-Hermite element; blade and collective assembly |
//! | `gauss.rs`, `dense.rs` | Gauss-Legendre rules; small dense kernels |
//! | `benchmarks.rs`, `sturm.rs` | tests against `benchmarks.md` B1-B5, B7; test-only Sturm eigen solver |
//!
//! # Conventions
//! SI units. A blade runs from its root (the first station, at radius r0
//! from the rotor axis: the hub radius, or the hinge offset e of an
//! articulated blade) to its tip at r0 + L. Positions along the span are
//! x = r - r0. `omega_rot` (Omega) is the rotor speed and `omega` the
//! vibration frequency, both in rad/s. w is the flap (out-of-plane) and v
//! the lag (in-plane) displacement; v and the hub rotation phi are positive
//! in the same tangential direction. Benchmark units: omega_bar =
//! omega sqrt(m L^4/EI), lambda = Omega sqrt(m L^4/EI), delta = r0/L.
//!
//! # Field equations and state
//! Euler-Bernoulli beams, Coriolis and axial coupling neglected (the benchmark
//! convention):
//!
//! ```text
//! flap  EI w'''' - (T w')' + m w_tt = 0
//! lag   EI v'''' - (T v')' - m Omega^2 v + m v_tt = 0,    T(x) = Omega^2 int_x^L m (r0 + s) ds
//! ```
//!
//! At frequency omega both read (EI w'')'' - (T w')' = m Wf^2 w, with
//! Wf^2 = omega^2 (flap) or omega^2 + Omega^2 (lag). Lag is therefore flap at
//! a shifted frequency, and omega_lag^2 = omega_flap^2 - Omega^2 holds for
//! equal EI and root conditions with any distribution. The state is
//! y = (w, w', M, S), with M = EI w'' the bending moment and
//! S = (EI w'')' - T w' the shear of the Lagrangian (the force conjugate to w):
//!
//! ```text
//! w' = w',   (w')' = M / EI,   M' = S + T w',   S' = m Wf^2 w  [+ m omega^2 (r0 + x) phi, hub load]
//! ```
//!
//! Integrating U = 1/2 int (EI w''^2 + T w'^2 [- m Omega^2 v^2]) by parts leaves
//! the root terms S(0) dw(0) - M(0) dw'(0). So the support applies the
//! generalized forces (S(0), -M(0)) conjugate to (w(0), w'(0)). This is
//! the sign convention of every dynamic stiffness here. Boundary
//! conditions: free tip M(L) = S(L) = 0 (T(L) = 0); clamped root
//! w(0) = w'(0) = 0; hinged root with spring K: w(0) = 0, M(0) = K w'(0).
//! Any two solutions conserve w1 S2 - w1' M2 + M1 w2' - S1 w2 (the Lagrange
//! identity). Hence the transfer matrix is symplectic and the dynamic
//! stiffness symmetric.
//!
//! # Seed 000 eq. 8, and what is used instead
//! As printed, the rotating-beam transfer matrix cannot be used. It is a
//! 4 x 8 matrix for the 8-state vector of eq. 7, whereas the uncoupled
//! equations give a block-diagonal 8 x 8 with one 4 x 4 block per
//! direction. The square roots in s1..s4 are misplaced. "cosh s1" and
//! "cosh l s2" lose or swap the length. Gamma_1, Gamma_2 and Lambda_1 carry
//! Omega^2 m0 terms that no consistent shear variable produces. What it
//! attempts is the element with constant P, m and EI over a length l. There
//! EI w'''' - P w'' - m Wf^2 w = 0 has the characteristic equation
//! EI s^4 - P s^2 - m Wf^2 = 0, with roots +-s1 and +-i s2:
//!
//! ```text
//! s1^2 = (sqrt(P^2 + 4 EI m Wf^2) + P) / (2 EI),   s2^2 = (sqrt(P^2 + 4 EI m Wf^2) - P) / (2 EI)
//! ```
//!
//! (its s1, s2 with Wf^2 = omega^2 + Omega^2 for lag; its s3, s4 with
//! omega^2 for flap). The element transfer is exp(A l) of the constant
//! system above, made of cosh/sinh(s1 l) and cos/sin(s2 l). It is not used
//! here. T varies quadratically along the span, so a chain of constant-P
//! elements converges only as O(l^2). Instead `transfer.rs` integrates the
//! variable-coefficient system to rounding by Taylor series. Where the
//! coefficients are constant, that is exp(A l) (test
//! `uniform_nonrotating_matches_closed_form`).
//!
//! # Hub coupling (collective lag)
//! A hub rotation phi adds (r0 + x) phi to the in-plane displacement, in the
//! kinetic energy only (B5): T_kin = J_h phi_t^2 / 2 + N int m (v_t + (r0 + x)
//! phi_t)^2 / 2. The blade equation gains the Euler load m omega^2 (r0 + x) phi
//! in S'. Relative to the hub the root stays v(0) = v'(0) = 0 (clamped) or
//! v(0) = 0, M(0) = K v'(0) (hinged; the spring acts on the relative slope).
//! The hub equation is
//!
//! ```text
//! -omega^2 J_h phi + N D(omega) phi = Q,    D(omega) phi = -omega^2 int m (r0 + x) (v + (r0 + x) phi) dx
//! ```
//!
//! Multiply the blade equation by (r0 + x) and integrate, with
//! T' = -m Omega^2 (r0 + x) and T(L) = 0. This gives the root-torque identity
//! -omega^2 int m (r0+x)(v + (r0+x) phi) = -[(r0 + x) S - M + T v]_0^L =
//! r0 S(0) - M(0). So D is the torque the hub transmits: r0 times the root
//! shear plus the root moment. The blade's own rigid inertia is inside D
//! (D -> -omega^2 int m (r0 + x)^2 as omega -> 0). The hub pivot must
//! therefore carry J_h of the hub alone; adding the blades' inertia to J_h
//! as well would count it twice.
//!
//! In the total displacement u = v + (r0 + x) phi, the phi terms cancel
//! from the field equation. It becomes the homogeneous lag equation with
//! u(0) = r0 phi and u'(0) = phi, and the potential gains r0 T(0) phi^2 / 2.
//! Hence D = [r0 1] R [r0 1]^T + r0 T(0), with R the [`root_reaction`]
//! (test `hub_stiffness_limits_and_root_reaction_identity`). D is computed in
//! the relative form, where every term is O(omega^2). That keeps full
//! relative accuracy as omega -> 0, as the Holzer-form elimination of
//! `analysis::tmm` requires. B5 in benchmark units (eta = J_h/(N m L^3)):
//! D(omega_bar) = eta omega_bar^2.
//!
//! # The blade as a TMM branch (Wittrick-Williams)
//! [`BladeBranch`] cuts the span into segments without clamped-clamped
//! frequencies below the mesh limit (Rayleigh bound). It then eliminates
//! the nodes from the tip to the root: a Riccati recursion on 2 x 2 node
//! impedances, with the hub-rotation column carried along. J0 is the number
//! of negative eigenvalues of the pivots (plus the hinge-slope pivot):
//! the blade's natural frequencies below omega with the hub held. This is
//! Wittrick & Williams (1971), with each segment's own J0 zero by
//! construction. A blade therefore plugs into the tree exactly like a
//! shaft link. Add N D(omega) to the pivot of the hub degree of freedom.
//! Add N J0 to the pole count for the whole rotor, or J0 alone for the
//! collective subsystem: the N - 1 non-collective copies of each
//! fixed-hub mode stay at its frequency and never couple to the hub. A FEM
//! Sturm count would be wrong near the roots (FEM frequencies lie above the
//! exact ones). It serves only as a test oracle.
//!
//! # Accuracy (measured by the tests in `benchmarks.rs`)
//! The transfer agrees with an order-16 collocation reference to 1e-13.
//! The transfer-matrix frequencies reproduce B1-B5 to every printed digit
//! (largest deviation 0.5 of the last digit, 1.3e-5 relative).
//! They match 300-element FEM on a tapered blade to 4e-8. FEM with 40
//! elements meets the tables to 1.1e-5 and converges as h^4.
//! Relative accuracy degrades for blades that are very stiff against their
//! inertia loads (rounding of EI/h^3-sized segment stiffnesses). The UH-60A
//! articulated blade with EI = 1e11 N m^2 still meets the rigid-blade
//! formulas to 3e-7.
//!
//! # Use in the torsional tree
//! For a hub degree of freedom i carrying N blades, at each trial frequency:
//! `pivot[i] += N * c.stiffness` and `poles += N * c.poles` (or `c.poles`
//! for collective modes only), with `c = branch.hub_contribution(omega)`.
//! For mode normalisation, the mass product gains
//! `N * branch.hub_dynamic_mass(omega) * x[i] * y[i]`. Build one
//! [`BladeBranch`] per blade type. Its mesh grows with the frequency, so
//! results stay smooth within a root refinement.

pub mod blade;
pub mod branch;
pub mod coupled;
mod dense;
pub mod fem;
pub mod frequencies;
pub(crate) mod gauss;
pub mod transfer;

#[cfg(test)]
mod benchmarks;
#[cfg(test)]
mod sturm;

pub use blade::{Bending, Blade, BladeError, Root, Station};
pub use branch::{
    clamped_modes_below, hub_dynamic_mass, hub_dynamic_stiffness, root_reaction, BladeBranch,
    HubContribution, RootReaction,
};
pub use fem::{assemble_blade, assemble_collective, BeamMatrices, ElementMatrices};
pub use frequencies::{blade_frequencies, collective_frequencies};
pub use transfer::{field_transfer, FieldIntegrator, FieldTransfer};
