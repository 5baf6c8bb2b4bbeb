//! Coupled lag-flap(-torsion) cubic-Hermite finite elements for pitched and
//! twisted blades, their assembly with the hub held or free (collective),
//! and the held-hub natural frequencies.
//!
//! # Element
//! Each node carries (v, v', w, w', phi, phi'): lag displacement and slope,
//! flap displacement and slope, torsion and its rate. The torsion slots are
//! used only by a blade that carries torsion ([`CoupledBlade::torsion`]);
//! otherwise they stay empty (constrained) and the matrices are those of
//! lag and flap alone. An element [x_a, x_b] has the twelve degrees of
//! freedom of its two nodes, node a first:
//!
//! ```text
//! q = (v_a, v'_a, w_a, w'_a, phi_a, phi'_a, v_b, v'_b, w_b, w'_b, phi_b, phi'_b)
//! ```
//!
//! so v = N^T q_v, w = N^T q_w and phi = N^T q_phi with the scalar Hermite
//! functions N of `rotating_beam::fem` on the element slots (0, 1, 6, 7),
//! (2, 3, 8, 9) and (4, 5, 10, 11). Torsion takes cubic Hermite functions
//! too: GJ is continuous, so phi' is continuous, and the free-tip condition
//! GJ phi' = 0 is natural. From the energies of the module docs of
//! `coupled` (u = (v, w), E the rotor-frame bending tensor, T the
//! centrifugal tension), bending:
//!
//! ```text
//! M  = int m [N N^T  0; 0  N N^T]                       (consistent, no lag-flap mass coupling)
//! K  = int [E_vv N''N''^T  E_vw N''N''^T; E_wv N''N''^T  E_ww N''N''^T]
//!    + int T [N' N'^T  0; 0  N' N'^T] - Omega^2 int m [N N^T  0; 0  0]
//! c  = int m (r0 + x) [N; 0]                           (hub coupling, lag only)
//! I  = int m (r0 + x)^2                                (rigid inertia about the axis)
//! ```
//!
//! The pitch couples lag and flap only through E_vw; mass, tension and the
//! centrifugal softening stay per direction, as in the scalar element. The
//! torsion terms (index p for phi, c_p the propeller coefficient, e the
//! mass-axis offset, r = r0 + x) are in `fem_torsion`:
//!
//! ```text
//! M_pp = int I_p N N^T       M_wp = int m e cos theta N N^T      M_vp = -int m e sin theta N N^T
//! K_pp = int GJ N' N'^T + Omega^2 int c_p cos(2 theta) N N^T
//! K_wp = Omega^2 int m e r cos theta N' N^T
//! K_vp = Omega^2 int m e sin theta (N N^T - r N' N^T)
//! c_phi = -int m e r sin theta N                       (hub coupling on the torsion slots)
//! ```
//!
//! # Quadrature
//! Six Gauss points per piece of the element inside one station interval.
//! m, EI_lag, EI_flap and theta are linear there, so the mass and tension
//! integrands are polynomials of degree <= 7 (exact, as for the scalar
//! element), but E(x) carries cos^2 theta, sin theta cos theta of a linear
//! theta and is not polynomial (the rule is exact to degree 11, so only the
//! Taylor terms of the trigonometric factors beyond degree 8 are missed).
//! Measured against a 20-point rule on the 20-element convergence blade of
//! the tests (pitch 0.3 rad, twist -0.3 rad, EI_lag / EI_flap = 3), the
//! largest element stiffness entry differs by 8e-15 of the element's largest
//! entry (10 points: 1.1e-15, the rounding level), far below the
//! discretisation error at 80 elements (4e-10 relative on mode 2, 4e-8 on
//! mode 6; test `six_point_quadrature_is_converged`). The torsion terms are
//! polynomial times a trigonometric factor of theta: I_p N N^T (degree 7),
//! GJ N' N'^T (5), m e N N^T and m e r N' N^T (8, m and e both linear) and
//! the hub coupling m e r N (6) are exact for a constant pitch; with twist
//! the rule misses only the trigonometric Taylor terms beyond degree 3.
//!
//! # Assembly
//! Nodes are the scalar element boundaries `fem::element_nodes` of the lag
//! beam (the flap beam has the same stations). Degrees of freedom are
//! numbered node by node from the root, (v, v', w, w', phi, phi') within a
//! node (the empty torsion slots skipped), so an element couples at most
//! twelve consecutive indices. Held hub: per bending direction, a clamped
//! root removes the displacement and slope, a hinged root removes the
//! displacement and adds its spring on the slope; in torsion a clamped root
//! removes phi(0) (phi'(0) stays free), a pitch-link spring k adds k on
//! phi(0). The collective assembly of N blades on a hub of inertia J_h (the
//! hub alone) appends the hub rotation psi, exactly as the scalar
//! `assemble_collective`:
//!
//! ```text
//! M = [ N M_b     N c         ]     K = [ N K_b  0 ]
//!     [ N c^T     J_h + N I_0 ]         [ 0      0 ]
//! ```
//!
//! A hub rotation moves the blade in the rotor plane only; with the pitch,
//! the flap-dominated modes feel the hub through E_vw, and an offset mass
//! axis couples it to the torsion (c_phi). The section's
//! own inertia m e^2 about the axis is left out of I_0 ((e / r)^2 ~ 1e-5).
//!
//! # Frequencies and accuracy
//! [`coupled_fem_frequencies`] solves the inverted pencil
//! M x = mu (K + shift M) x, which keeps the lowest modes accurate: 1e-11
//! relative on the first two modes of the pitched test blade at 40 elements
//! against 50-digit inverse iteration on the same matrices, where the
//! direct form K x = lambda M x lost 1e-8 on the first mode at 80 elements.
//! Measured by the tests: at zero pitch 40 elements meet the Wright et al.
//! (1982) tables B1-B3 to 1.1e-5, and the coupled and scalar assemblies
//! agree to 7e-12; on the pitched, twisted, tapered blade the observed
//! order between 20, 40 and 80 elements is 3.98-3.99. With torsion: see
//! the tests of `fem_torsion`.

use std::sync::OnceLock;

use crate::linalg::symmetric::{symmetric_definite_eigenvalues, Dense};

use super::super::blade::Root;
use super::super::fem::{element_nodes, hermite, BeamMatrices};
use super::super::gauss::GaussRule;
pub use super::element::{Component, CoupledElement};
use super::element::{ELEMENT_DOFS, FLAP_SLOTS, LAG_SLOTS, NODE_DOFS};
use super::fem_torsion::{add_torsion_terms, TorsionPoint};
use super::CoupledBlade;

/// Gauss points per station-interval piece of an element (see the module docs).
const GAUSS_POINTS: usize = 6;

/// The element rule, built once (its Newton iteration costs more than an element).
fn element_rule() -> &'static GaussRule {
    static RULE: OnceLock<GaussRule> = OnceLock::new();
    RULE.get_or_init(|| GaussRule::new(GAUSS_POINTS))
}

/// Matrices of the coupled element [x_a, x_b] (m from the root) of `blade`
/// at rotor speed `omega_rot` (rad/s).
pub fn coupled_element(blade: &CoupledBlade, omega_rot: f64, x_a: f64, x_b: f64) -> CoupledElement {
    element_with_rule(blade, omega_rot, x_a, x_b, element_rule())
}

/// [`coupled_element`] with the given quadrature rule per interval piece.
fn element_with_rule(
    blade: &CoupledBlade,
    omega_rot: f64,
    x_a: f64,
    x_b: f64,
    rule: &GaussRule,
) -> CoupledElement {
    let lag = blade.lag();
    let h = x_b - x_a;
    let r0 = lag.root_radius();
    let w2 = omega_rot * omega_rot;
    let mut e = CoupledElement {
        mass: [[0.0; ELEMENT_DOFS]; ELEMENT_DOFS],
        stiffness: [[0.0; ELEMENT_DOFS]; ELEMENT_DOFS],
        hub_coupling: [0.0; ELEMENT_DOFS],
        hub_inertia: 0.0,
        gyroscopic: [[0.0; ELEMENT_DOFS]; ELEMENT_DOFS],
        hub_gyroscopic: [0.0; ELEMENT_DOFS],
    };
    // Precone beta (module `precone`): the distance from the axis is
    // r0 + x cos beta, flap moves radially by -w sin beta (centrifugal
    // softening and Coriolis coupling with lag and the hub).
    let (sin_cone, cos_cone) = blade.precone().sin_cos();
    let coriolis = 2.0 * omega_rot * sin_cone;
    let first = lag.interval_index(x_a);
    let last = lag.interval_index(x_b);
    for (i, iv) in lag
        .intervals()
        .iter()
        .enumerate()
        .take(last + 1)
        .skip(first)
    {
        let (s0, s1) = (x_a.max(iv.x0), x_b.min(iv.x1));
        if s1 <= s0 {
            continue;
        }
        for (c, wq) in rule.nodes.iter().zip(&rule.weights) {
            let x = s0 + c * (s1 - s0);
            let dx = wq * (s1 - s0);
            let (n, d1, d2) = hermite((x - x_a) / h, h);
            let m = iv.mass_at(x);
            let t = w2 * blade.tension_per_omega2(i, x);
            let radius = r0 + x * cos_cone;
            let tensor = blade.tensor_in(i, x);
            for a in 0..4 {
                let (va, wa) = (LAG_SLOTS[a], FLAP_SLOTS[a]);
                for b in 0..4 {
                    let (vb, wb) = (LAG_SLOTS[b], FLAP_SLOTS[b]);
                    let mass = m * n[a] * n[b] * dx;
                    let tension = t * d1[a] * d1[b] * dx;
                    let curvature = d2[a] * d2[b] * dx;
                    e.mass[va][vb] += mass;
                    e.mass[wa][wb] += mass;
                    e.stiffness[va][vb] += tensor[0][0] * curvature + tension - w2 * mass;
                    e.stiffness[wa][wb] +=
                        tensor[1][1] * curvature + tension - w2 * sin_cone * sin_cone * mass;
                    e.stiffness[va][wb] += tensor[0][1] * curvature;
                    e.stiffness[wa][vb] += tensor[1][0] * curvature;
                    e.gyroscopic[va][wb] -= coriolis * mass;
                    e.gyroscopic[wa][vb] += coriolis * mass;
                }
                e.hub_coupling[va] += m * radius * n[a] * dx;
                e.hub_gyroscopic[wa] += coriolis * m * radius * n[a] * dx;
            }
            e.hub_inertia += m * radius * radius * dx;
            if let Some(section) = blade.torsion_in(i, x) {
                let point = TorsionPoint {
                    n,
                    d1,
                    dx,
                    mass: m,
                    radius: r0 + x,
                    pitch: blade.pitch_in(i, x),
                    omega2: w2,
                };
                add_torsion_terms(&mut e, &section, &point);
            }
        }
    }
    e
}

/// Assembled coupled matrices: six degrees of freedom per node,
/// (v, v', w, w', phi, phi') indexed by [`Component`], the torsion pair
/// `None` for a blade without torsion.
pub type CoupledMatrices = BeamMatrices<NODE_DOFS>;

impl CoupledMatrices {
    /// Global index of `component` at node `node`, `None` if constrained
    /// (or `node` out of range).
    pub fn dof(&self, node: usize, component: Component) -> Option<usize> {
        self.dofs.get(node).and_then(|d| d[component as usize])
    }

    /// Per blade degree of freedom (the hub excluded): whether it is flap
    /// (w or w').
    pub fn flap_dofs(&self) -> Vec<bool> {
        let mut flap = vec![false; self.hub.unwrap_or(self.mass.len())];
        for node in &self.dofs {
            for slot in [Component::Flap, Component::FlapSlope] {
                if let Some(i) = node[slot as usize] {
                    flap[i] = true;
                }
            }
        }
        flap
    }

    /// Nodal values of `component` in the vector `q` (0 where constrained):
    /// splits a mode shape into its lag and flap parts.
    pub fn nodal(&self, q: &[f64], component: Component) -> Vec<f64> {
        (0..self.dofs.len())
            .map(|node| self.dof(node, component).map_or(0.0, |i| q[i]))
            .collect()
    }

    /// The lag share of the blade's modal mass, q_v^T M_vv q_v / q_b^T M_bb q_b,
    /// over the blade degrees of freedom b (all but the hub) with v their lag
    /// part. In [0, 1] for a blade without torsion (lag and flap do not share
    /// mass terms); with a mass-axis offset the total includes the offset's
    /// bending-torsion cross terms (see [`Self::kinetic_shares`] for a split
    /// without them). 0 for a `q` without blade motion. `q` has one entry
    /// per degree of freedom of this assembly.
    pub fn lag_kinetic_share(&self, q: &[f64]) -> f64 {
        let blade: Vec<usize> = self.dofs.iter().flatten().flatten().copied().collect();
        let total = self.quadratic(q, &blade);
        if total > 0.0 {
            self.quadratic(q, &self.component_dofs([0, 1])) / total
        } else {
            0.0
        }
    }

    /// The blades' kinetic energy of the mode `q` split into lag
    /// (int m v^2), flap (int m w^2) and torsion (int I_p phi^2), each over
    /// their sum: three shares in [0, 1] adding to 1 ([0, 0, 0] for a `q`
    /// without blade motion). The offset's cross terms
    /// 2 int m e phi (w cos theta - v sin theta) belong to no one motion
    /// and are left out. `q` has one entry per degree of freedom of this
    /// assembly (the hub's, if any, is not used).
    pub fn kinetic_shares(&self, q: &[f64]) -> [f64; 3] {
        let parts = [[0, 1], [2, 3], [4, 5]].map(|c| self.quadratic(q, &self.component_dofs(c)));
        let total: f64 = parts.iter().sum();
        if total > 0.0 {
            parts.map(|p| p / total)
        } else {
            [0.0; 3]
        }
    }

    /// The free degrees of freedom of the nodal components `components`.
    fn component_dofs(&self, components: [usize; 2]) -> Vec<usize> {
        self.dofs
            .iter()
            .flat_map(|d| components.map(|c| d[c]))
            .flatten()
            .collect()
    }

    /// q_S^T M_SS q_S over the degrees of freedom `set`.
    fn quadratic(&self, q: &[f64], set: &[usize]) -> f64 {
        set.iter()
            .map(|&i| q[i] * set.iter().map(|&j| self.mass[i][j] * q[j]).sum::<f64>())
            .sum()
    }
}

/// Free (lag, flap) root degrees of freedom: (displacement, slope) of each.
fn root_free(root: Root) -> [bool; 2] {
    match root {
        Root::Clamped => [false, false],
        Root::Hinged { .. } => [false, true],
    }
}

/// The degree-of-freedom map of `nodes` nodes: node by node,
/// (v, v', w, w', phi, phi') within a node, the root's constrained
/// components and the torsion of a blade without torsion `None`.
pub(super) fn coupled_dof_map(
    blade: &CoupledBlade,
    nodes: usize,
) -> Vec<[Option<usize>; NODE_DOFS]> {
    let (lag, flap) = blade.roots();
    let [v, vs] = root_free(lag);
    let [w, ws] = root_free(flap);
    // Torsion at the root: clamped removes phi(0), a pitch-link spring keeps it.
    let [p, ps] = match blade.torsion() {
        None => [false, false],
        Some(t) => [t.root_spring.is_some(), true],
    };
    let torsion = blade.torsion().is_some();
    let mut next = 0;
    (0..nodes)
        .map(|node| {
            let free = if node == 0 {
                [v, vs, w, ws, p, ps]
            } else {
                [true, true, true, true, torsion, torsion]
            };
            free.map(|f| {
                f.then(|| {
                    next += 1;
                    next - 1
                })
            })
        })
        .collect()
}

/// Held-hub matrices of one blade, its hub coupling vector and rigid inertia.
fn assemble_with_hub_terms(
    blade: &CoupledBlade,
    omega_rot: f64,
    elements: usize,
) -> (CoupledMatrices, Vec<f64>, f64) {
    let nodes = element_nodes(blade.lag(), elements);
    let dofs = coupled_dof_map(blade, nodes.len());
    let n = dofs.iter().flatten().flatten().count();
    let mut out = CoupledMatrices {
        mass: vec![vec![0.0; n]; n],
        stiffness: vec![vec![0.0; n]; n],
        nodes,
        dofs,
        hub: None,
    };
    let mut coupling = vec![0.0; n];
    let mut inertia = 0.0;
    for k in 0..out.nodes.len() - 1 {
        let e = coupled_element(blade, omega_rot, out.nodes[k], out.nodes[k + 1]);
        let map = element_map(&out.dofs, k);
        for (i, gi) in map.iter().enumerate() {
            let Some(gi) = *gi else { continue };
            for (j, gj) in map.iter().enumerate() {
                if let Some(gj) = *gj {
                    out.mass[gi][gj] += e.mass[i][j];
                    out.stiffness[gi][gj] += e.stiffness[i][j];
                }
            }
            coupling[gi] += e.hub_coupling[i];
        }
        inertia += e.hub_inertia;
    }
    let (lag, flap) = blade.roots();
    for (root, slope) in [(lag, Component::LagSlope), (flap, Component::FlapSlope)] {
        if let (Root::Hinged { spring }, Some(i)) = (root, out.dof(0, slope)) {
            out.stiffness[i][i] += spring;
        }
    }
    let pitch_link = blade.torsion().and_then(|t| t.root_spring);
    if let (Some(spring), Some(i)) = (pitch_link, out.dof(0, Component::Torsion)) {
        out.stiffness[i][i] += spring;
    }
    (out, coupling, inertia)
}

/// Global indices of the twelve degrees of freedom of element `k` (between
/// nodes k and k + 1), `None` where constrained.
pub(super) fn element_map(
    dofs: &[[Option<usize>; NODE_DOFS]],
    k: usize,
) -> [Option<usize>; ELEMENT_DOFS] {
    let [a, b] = [dofs[k], dofs[k + 1]];
    std::array::from_fn(|i| {
        if i < NODE_DOFS {
            a[i]
        } else {
            b[i - NODE_DOFS]
        }
    })
}

/// One coupled blade with the hub held, about `elements` elements: per
/// direction the root constraints of the lag and flap `Root` (clamped
/// removes displacement and slope; hinged removes the displacement and adds
/// its spring on the slope), and for a blade with torsion its root
/// restraint (clamped removes phi(0); a pitch-link spring acts on phi(0)).
pub fn assemble_coupled_blade(
    blade: &CoupledBlade,
    omega_rot: f64,
    elements: usize,
) -> CoupledMatrices {
    assemble_with_hub_terms(blade, omega_rot, elements).0
}

/// `blades` identical coupled blades in collective motion on a free hub of
/// inertia `hub_inertia` (kg m^2, the hub alone): the blade degrees of
/// freedom of [`assemble_coupled_blade`] (standing for all N blades) and the
/// hub rotation last.
pub fn assemble_coupled_collective(
    blade: &CoupledBlade,
    blades: usize,
    hub_inertia: f64,
    omega_rot: f64,
    elements: usize,
) -> CoupledMatrices {
    let (single, coupling, inertia) = assemble_with_hub_terms(blade, omega_rot, elements);
    let n = single.mass.len();
    let nb = blades as f64;
    let mut out = CoupledMatrices {
        mass: vec![vec![0.0; n + 1]; n + 1],
        stiffness: vec![vec![0.0; n + 1]; n + 1],
        nodes: single.nodes,
        dofs: single.dofs,
        hub: Some(n),
    };
    for (i, c) in coupling.iter().enumerate() {
        for j in 0..n {
            out.mass[i][j] = nb * single.mass[i][j];
            out.stiffness[i][j] = nb * single.stiffness[i][j];
        }
        out.mass[i][n] = nb * c;
        out.mass[n][i] = nb * c;
    }
    out.mass[n][n] = hub_inertia + nb * inertia;
    out
}

/// The first `count` natural frequencies (rad/s, ascending) of the coupled
/// blade with the hub held, from about `elements` elements, by the
/// symmetric-definite eigen solver on the inverted pencil of the module
/// docs, torsion included when the blade carries it. Empty for a
/// non-finite `omega_rot`, or if the mass matrix is not positive definite
/// (a station interval without mass).
pub fn coupled_fem_frequencies(
    blade: &CoupledBlade,
    omega_rot: f64,
    elements: usize,
    count: usize,
) -> Vec<f64> {
    if !omega_rot.is_finite() {
        return Vec::new();
    }
    let scale = blade
        .lag()
        .frequency_scale()
        .min(blade.flap().frequency_scale());
    let fe = assemble_coupled_blade(blade, omega_rot, elements);
    lowest_frequencies(&fe, scale * scale, count)
}

/// The first `count` frequencies sqrt(lambda) of K x = lambda M x, solved
/// as M x = mu (K + shift M) x with lambda = 1/mu - shift.
///
/// Why inverted: the direct form's eigenvalues carry absolute errors of
/// rounding times the largest lambda (~1e10 times the first at 80
/// elements); mode 1 of the pitched test blade was off by 1e-8 relative,
/// which hides the h^4 convergence. Here the lowest modes have the largest
/// mu; their relative error is rounding times the condition of M (1e-11
/// measured, see the module docs). K is positive semi-definite for
/// r0 >= 0 (the tension energy bounds the centrifugal softening:
/// int m Omega^2 v^2 <= int T v'^2 when v(0) = 0), so any `shift` > 0 makes
/// K + shift M definite. A rigid mode comes out at the rounding of the
/// assembled K, lambda ~ 1e-16 of the largest eigenvalue (2e-5 rad/s on a
/// 16-element blade whose first elastic frequency is 16 rad/s); a negative
/// lambda from that rounding is reported as 0. Empty if a factorisation fails.
fn lowest_frequencies(fe: &CoupledMatrices, shift: f64, count: usize) -> Vec<f64> {
    let n = fe.mass.len();
    let m = Dense::from_fn(n, |i, j| fe.mass[i][j]);
    let shifted = Dense::from_fn(n, |i, j| fe.stiffness[i][j] + shift * fe.mass[i][j]);
    symmetric_definite_eigenvalues(&m, &shifted)
        .map(|mu| {
            mu.iter()
                .rev()
                .take(count)
                .map(|mu| (1.0 / mu - shift).max(0.0).sqrt())
                .collect()
        })
        .unwrap_or_default()
}

#[cfg(test)]
#[path = "fem_tests.rs"]
pub(super) mod tests;
