//! Rotating cubic-Hermite beam finite elements and their assembly for one
//! blade (clamped or hinged root) and for N blades on a free hub
//! (collective lag with one hub rotation degree of freedom).
//!
//! Element energies on [x_a, x_b], w = N(x)^T q, q = (w_a, w'_a, w_b, w'_b):
//!
//! ```text
//! M_e = int m N N^T                 (consistent mass)
//! K_e = int EI N'' N''^T + int T N' N'^T  [- Omega^2 M_e for lag]
//! c_e = int m (r0 + x) N            (hub coupling, lag)
//! I_e = int m (r0 + x)^2            (rigid inertia about the axis)
//! ```
//!
//! Quadrature: 4-point Gauss per piece of the element inside one station
//! interval, exact for these integrands (degree <= 7: T is cubic, m and EI
//! linear, N cubic), so the only discretisation error is the Hermite
//! interpolation (frequencies converge as h^4).
//!
//! Collective lag of N blades on a hub of inertia J_h (kinetic energy
//! J_h phi_t^2 / 2 + N int m (v_t + (r0 + x) phi_t)^2 / 2, potential N
//! times the blade's) gives, with the hub degree of freedom last,
//!
//! ```text
//! M = [ N M_b     N c       ]     K = [ N K_b  0 ]
//!     [ N c^T  J_h + N I_0  ]         [ 0      0 ]
//! ```

use std::sync::OnceLock;

use super::blade::{Bending, Blade, Root};
use super::gauss::GaussRule;

/// The 4-point Gauss rule of every element, built once (its Newton iteration for the
/// nodes costs more than an element).
fn element_rule() -> &'static GaussRule {
    static RULE: OnceLock<GaussRule> = OnceLock::new();
    RULE.get_or_init(|| GaussRule::new(4))
}

/// Matrices of one element, degrees of freedom (w_a, w'_a, w_b, w'_b).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ElementMatrices {
    /// Consistent mass, kg (per unit of each DOF pair).
    pub mass: [[f64; 4]; 4],
    /// Elastic + centrifugal stiffness (lag: minus Omega^2 times the mass).
    pub stiffness: [[f64; 4]; 4],
    /// int m (r0 + x) N dx: mass coupling with the hub rotation, kg m.
    pub hub_coupling: [f64; 4],
    /// int m (r0 + x)^2 dx over the element, kg m^2.
    pub hub_inertia: f64,
}

/// Cubic Hermite shape functions and their first two x-derivatives at
/// xi in [0, 1] on an element of length h.
pub(crate) fn hermite(xi: f64, h: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    (
        [
            1.0 - 3.0 * x2 + 2.0 * x3,
            h * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            h * (x3 - x2),
        ],
        [
            6.0 * (x2 - xi) / h,
            1.0 - 4.0 * xi + 3.0 * x2,
            6.0 * (xi - x2) / h,
            3.0 * x2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (h * h),
            (6.0 * xi - 4.0) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0) / h,
        ],
    )
}

/// Matrices of the element [x_a, x_b] (m from the root) of `blade` at rotor
/// speed `omega_rot` (rad/s).
pub fn element(
    blade: &Blade,
    bending: Bending,
    omega_rot: f64,
    x_a: f64,
    x_b: f64,
) -> ElementMatrices {
    let rule = element_rule();
    let h = x_b - x_a;
    let r0 = blade.root_radius();
    let w2 = omega_rot * omega_rot;
    let mut e = ElementMatrices {
        mass: [[0.0; 4]; 4],
        stiffness: [[0.0; 4]; 4],
        hub_coupling: [0.0; 4],
        hub_inertia: 0.0,
    };
    let first = blade.interval_index(x_a);
    let last = blade.interval_index(x_b);
    for iv in &blade.intervals()[first..=last] {
        let (s0, s1) = (x_a.max(iv.x0), x_b.min(iv.x1));
        if s1 <= s0 {
            continue;
        }
        for (c, wq) in rule.nodes.iter().zip(&rule.weights) {
            let x = s0 + c * (s1 - s0);
            let dx = wq * (s1 - s0);
            let (n, d1, d2) = hermite((x - x_a) / h, h);
            let m = iv.mass_at(x);
            let ei = iv.stiffness_at(x);
            let t = w2 * iv.tension_per_omega2(r0, x);
            for i in 0..4 {
                for j in 0..4 {
                    let nn = m * n[i] * n[j] * dx;
                    e.mass[i][j] += nn;
                    e.stiffness[i][j] += (ei * d2[i] * d2[j] + t * d1[i] * d1[j]) * dx;
                    if bending == Bending::Lag {
                        e.stiffness[i][j] -= w2 * nn;
                    }
                }
                e.hub_coupling[i] += m * (r0 + x) * n[i] * dx;
            }
            e.hub_inertia += m * (r0 + x) * (r0 + x) * dx;
        }
    }
    e
}

/// Assembled matrices with their degree-of-freedom map, for `D` degrees of
/// freedom per node: 2 for one bending direction (displacement, slope), 4 for
/// the coupled lag-flap blade (`coupled::fem`).
#[derive(Clone, Debug, PartialEq)]
pub struct BeamMatrices<const D: usize = 2> {
    /// Mass matrix, dense, symmetric.
    pub mass: Vec<Vec<f64>>,
    /// Stiffness matrix, dense, symmetric.
    pub stiffness: Vec<Vec<f64>>,
    /// Node positions, m from the root.
    pub nodes: Vec<f64>,
    /// Global index of each nodal degree of freedom (D = 2: 0 = displacement,
    /// 1 = slope), `None` if constrained.
    pub dofs: Vec<[Option<usize>; D]>,
    /// Index of the hub rotation (the last), for the collective assembly.
    pub hub: Option<usize>,
}

/// Element boundaries: every station, and about `elements` elements in
/// all, spread over the station intervals in proportion to their length
/// (at least one each).
pub fn element_nodes(blade: &Blade, elements: usize) -> Vec<f64> {
    let l = blade.length();
    let mut nodes = vec![0.0];
    for iv in blade.intervals() {
        let n = ((elements as f64 * iv.length() / l).round() as usize).max(1);
        for k in 1..=n {
            nodes.push(iv.x0 + iv.length() * k as f64 / n as f64);
        }
    }
    nodes
}

/// Global indices of (node, 0 = displacement | 1 = slope) for `nodes` nodes of `blade`,
/// numbered node by node from the root, `None` for the root's constrained DOFs
/// (displacement and slope if clamped, displacement if hinged). Every element couples
/// at most four consecutive indices: the assembled matrices have half-bandwidth 3.
pub fn dof_map(blade: &Blade, nodes: usize) -> Vec<[Option<usize>; 2]> {
    let mut next = 0;
    (0..nodes)
        .map(|i| {
            let free = match (i, blade.root()) {
                (0, Root::Clamped) => [false, false],
                (0, Root::Hinged { .. }) => [false, true],
                _ => [true, true],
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

/// Number of unconstrained DOFs of a [`dof_map`].
pub fn free_dofs(dofs: &[[Option<usize>; 2]]) -> usize {
    dofs.iter().flatten().filter(|d| d.is_some()).count()
}

/// The global indices of element `k`'s DOFs (w_a, w'_a, w_b, w'_b) in a [`dof_map`].
pub fn element_dofs(dofs: &[[Option<usize>; 2]], k: usize) -> [Option<usize>; 4] {
    [dofs[k][0], dofs[k][1], dofs[k + 1][0], dofs[k + 1][1]]
}

/// One blade with a fixed hub: root displacement (and slope if clamped)
/// removed; a hinge spring acts on the root slope.
pub fn assemble_blade(
    blade: &Blade,
    bending: Bending,
    omega_rot: f64,
    elements: usize,
) -> BeamMatrices {
    let nodes = element_nodes(blade, elements);
    let dofs = dof_map(blade, nodes.len());
    let n = free_dofs(&dofs);
    let mut out = BeamMatrices {
        mass: vec![vec![0.0; n]; n],
        stiffness: vec![vec![0.0; n]; n],
        nodes: nodes.clone(),
        dofs,
        hub: None,
    };
    for (k, w) in nodes.windows(2).enumerate() {
        let e = element(blade, bending, omega_rot, w[0], w[1]);
        let map = element_dofs(&out.dofs, k);
        for i in 0..4 {
            for j in 0..4 {
                if let (Some(a), Some(b)) = (map[i], map[j]) {
                    out.mass[a][b] += e.mass[i][j];
                    out.stiffness[a][b] += e.stiffness[i][j];
                }
            }
        }
    }
    if let (Root::Hinged { spring }, Some(a)) = (blade.root(), out.dofs[0][1]) {
        out.stiffness[a][a] += spring;
    }
    out
}

/// `blades` identical blades in collective lag on a free hub of inertia
/// `hub_inertia` (kg m^2, the hub alone): the blade degrees of freedom of
/// [`assemble_blade`] (standing for all N blades) and the hub rotation last.
pub fn assemble_collective(
    blade: &Blade,
    blades: usize,
    hub_inertia: f64,
    omega_rot: f64,
    elements: usize,
) -> BeamMatrices {
    let single = assemble_blade(blade, Bending::Lag, omega_rot, elements);
    let n = single.mass.len();
    let nb = blades as f64;
    let mut out = BeamMatrices {
        mass: vec![vec![0.0; n + 1]; n + 1],
        stiffness: vec![vec![0.0; n + 1]; n + 1],
        nodes: single.nodes.clone(),
        dofs: single.dofs.clone(),
        hub: Some(n),
    };
    for i in 0..n {
        for j in 0..n {
            out.mass[i][j] = nb * single.mass[i][j];
            out.stiffness[i][j] = nb * single.stiffness[i][j];
        }
    }
    let mut coupling = vec![0.0; n];
    let mut inertia = 0.0;
    for (k, w) in single.nodes.windows(2).enumerate() {
        let e = element(blade, Bending::Lag, omega_rot, w[0], w[1]);
        let map = element_dofs(&single.dofs, k);
        for (i, dof) in map.iter().enumerate() {
            if let Some(a) = dof {
                coupling[*a] += e.hub_coupling[i];
            }
        }
        inertia += e.hub_inertia;
    }
    for (i, c) in coupling.iter().enumerate() {
        out.mass[i][n] = nb * c;
        out.mass[n][i] = nb * c;
    }
    out.mass[n][n] = hub_inertia + nb * inertia;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Uniform element, no rotation: the textbook matrices
    /// EI/h^3 [12 6h -12 6h; ...] and m h/420 [156 22h 54 -13h; ...].
    #[test]
    fn uniform_element_is_textbook() {
        let (m, ei, h) = (2.0, 5.0, 0.7);
        let b = Blade::uniform(0.0, h, m, ei, Root::Clamped).unwrap();
        let e = element(&b, Bending::Flap, 0.0, 0.0, h);
        let k = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ];
        let mm = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((e.stiffness[i][j] - ei / h.powi(3) * k[i][j]).abs() < 1e-12);
                assert!((e.mass[i][j] - m * h / 420.0 * mm[i][j]).abs() < 1e-14);
            }
        }
    }

    /// The geometric stiffness reproduces the work of the tension on a
    /// rigid rotation w = x: int T dx (exact quadrature).
    #[test]
    fn geometric_stiffness_integrates_tension() {
        let b = Blade::uniform(0.2, 1.0, 1.3, 1.0, Root::Clamped).unwrap();
        let (w, h) = (3.0, 0.37);
        let e = element(&b, Bending::Flap, w, 0.25, 0.25 + h);
        let e0 = element(&b, Bending::Flap, 0.0, 0.25, 0.25 + h);
        // q of w = x: (x_a, 1, x_b, 1); elastic part vanishes.
        let q = [0.25, 1.0, 0.25 + h, 1.0];
        let mut energy = 0.0;
        for i in 0..4 {
            for j in 0..4 {
                energy += q[i] * (e.stiffness[i][j] - e0.stiffness[i][j]) * q[j];
            }
        }
        // int_a^b m W^2 [(L^2 - x^2)/2 + r0 (L - x)] dx
        let prim = |x: f64| 1.3 * 9.0 * ((x - x * x * x / 3.0) / 2.0 + 0.2 * (x - x * x / 2.0));
        let exact = prim(0.25 + h) - prim(0.25);
        assert!((energy - exact).abs() < 1e-13 * exact);
    }
}
