//! The boundary determinant of the transfer-matrix chain (seed 000 eqs.
//! 12-13, with distributed mass and every point condition of the layout).
//!
//! The state at any point is Z c, Z a 4x2 matrix, c the two unknowns left
//! free by the boundary conditions. The first end is free (M = Q = 0), so
//! Z = [e_y, e_theta]; a bearing or clamp at x = 0 is a point condition like
//! any other. A rigid condition "row r of the state vanishes, component s
//! jumps by a new unknown" (rigid bearing: y = 0, Q jumps; rigid tilt:
//! theta = 0, M jumps; hinge: M = 0, theta jumps) keeps the combination
//! n = (a_1, -a_0) / |a| of the columns that satisfies it (a = row r of Z)
//! and adds e_s for the new unknown. At the far end (free) the determinant
//! of the M and Q rows is Delta(omega). Columns are rescaled by positive
//! factors as they go, so Delta keeps the sign of the analytic determinant
//! and is continuous in omega: its sign changes are the natural frequencies.

use super::layout::Layout;
use crate::elements::bending::{
    field_transfer, point_coupling, point_mass, point_spring, Transfer,
};

type State = [[f64; 2]; 4];

fn apply(p: &Transfer, z: &State) -> State {
    let mut out = [[0.0; 2]; 4];
    for i in 0..4 {
        for j in 0..2 {
            out[i][j] = (0..4).map(|k| p[i][k] * z[k][j]).sum();
        }
    }
    out
}

fn rescale(z: &mut State) {
    for j in 0..2 {
        let m = (0..4).map(|i| z[i][j].abs()).fold(0.0, f64::max);
        if m > 0.0 && m.is_finite() {
            for row in z.iter_mut() {
                row[j] /= m;
            }
        }
    }
}

/// Impose "state row `r` = 0" and add a new unknown jump in component `s`.
fn condition(z: &State, r: usize, s: usize) -> State {
    let (a0, a1) = (z[r][0], z[r][1]);
    let norm = a0.hypot(a1);
    let (n0, n1) = if norm > 0.0 {
        (a1 / norm, -a0 / norm)
    } else {
        (1.0, 0.0)
    };
    let mut out = [[0.0; 2]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        row[0] = z[i][0] * n0 + z[i][1] * n1;
        row[1] = if i == s { 1.0 } else { 0.0 };
    }
    out[r][0] = 0.0;
    out
}

/// Delta(omega), scaled by a positive factor.
pub fn boundary_determinant(layout: &Layout, omega: f64) -> f64 {
    let mut z: State = [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0], [0.0, 0.0]];
    for (i, st) in layout.stations.iter().enumerate() {
        if st.mass > 0.0 || st.diametral_inertia > 0.0 {
            z = apply(&point_mass(st.mass, st.diametral_inertia, omega), &z);
        }
        if st.radial_spring > 0.0 || st.tilt_spring > 0.0 {
            z = apply(&point_spring(st.radial_spring, st.tilt_spring), &z);
        }
        if st.radial_rigid {
            z = condition(&z, 0, 3);
        }
        if st.tilt_rigid {
            z = condition(&z, 1, 2);
        }
        match st.coupling {
            Some(k) if k > 0.0 => z = apply(&point_coupling(k), &z),
            Some(_) => z = condition(&z, 2, 1),
            None => {}
        }
        if let Some(span) = layout.spans.get(i) {
            let f = field_transfer(span.length, span.ei, span.mass_per_length, omega);
            z = apply(&f, &z);
        }
        rescale(&mut z);
    }
    z[2][0] * z[3][1] - z[2][1] * z[3][0]
}
