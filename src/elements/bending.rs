//! Lateral bending of a non-rotating-frame shaft segment (Euler-Bernoulli,
//! distributed mass): field and point transfer matrices, the exact dynamic
//! stiffness, the clamped-clamped pole count for Wittrick-Williams, and the
//! cubic-Hermite finite element used as the independent check.
//!
//! State vector z = [y, theta, M, Q] with theta = y', M = EI y'', Q = EI y'''
//! (so M' = Q). Free harmonic motion y(x) cos(omega t) obeys
//! EI y'''' = m omega^2 y, i.e. y'''' = beta^4 y with beta^4 = m omega^2 / EI.
//! Seed 000 eq. 10 is the static limit (omega = 0) of [`field_transfer`]; its
//! printed second row (l^2/2EI, l^3/6EI) is a typo for (l/EI, l^2/2EI).
//!
//! Point conditions follow from the boundary terms of the virtual work
//! int(EI y'' dy'' - m omega^2 y dy) = [M dtheta - Q dy]: a point force F
//! makes Q jump by F, a point couple C makes M jump by -C. Hence a radial
//! spring k: Q+ = Q- - k y; a mass m: Q+ = Q- + m omega^2 y; a diametral
//! inertia J: M+ = M- - J omega^2 theta; a tilt spring k_t: M+ = M- + k_t theta;
//! a coupling of angular stiffness k_c: theta+ = theta- + M / k_c.

/// 4x4 transfer matrix acting on [y, theta, M, Q].
pub type Transfer = [[f64; 4]; 4];

/// Below this u = beta L the Krylov functions are summed as power series
/// (their closed forms cancel); above it the closed forms are exact enough.
const SERIES_LIMIT: f64 = 3.0;

/// Krylov-Duncan functions scaled to be entire in q = u^4:
/// `[S(u), T(u)/u, U(u)/u^2, V(u)/u^3]` with S = (cosh u + cos u)/2,
/// T = (sinh u + sin u)/2, U = (cosh u - cos u)/2, V = (sinh u - sin u)/2.
pub fn krylov(q: f64) -> [f64; 4] {
    let u = q.sqrt().sqrt();
    if u < SERIES_LIMIT {
        // S = sum q^k/(4k)!, T/u = sum q^k/(4k+1)!, U/u^2 = sum q^k/(4k+2)!, V/u^3 = sum q^k/(4k+3)!.
        let mut out = [0.0; 4];
        let mut term = [1.0, 1.0, 0.5, 1.0 / 6.0];
        for k in 0..40 {
            for (o, t) in out.iter_mut().zip(&term) {
                *o += t;
            }
            if term[0] < 1e-18 * out[0] && k > 1 {
                break;
            }
            for (j, t) in term.iter_mut().enumerate() {
                let n = (4 * k + j) as f64;
                *t *= q / ((n + 1.0) * (n + 2.0) * (n + 3.0) * (n + 4.0));
            }
        }
        out
    } else {
        let (ch, sh, c, s) = (u.cosh(), u.sinh(), u.cos(), u.sin());
        [
            0.5 * (ch + c),
            0.5 * (sh + s) / u,
            0.5 * (ch - c) / (u * u),
            0.5 * (sh - s) / (u * u * u),
        ]
    }
}

/// q = (beta L)^4 = m omega^2 L^4 / EI.
pub fn frequency_parameter(length: f64, ei: f64, mass_per_length: f64, omega: f64) -> f64 {
    mass_per_length * omega * omega * length.powi(4) / ei
}

/// Field transfer matrix of a uniform segment: z(L) = F z(0).
pub fn field_transfer(length: f64, ei: f64, mass_per_length: f64, omega: f64) -> Transfer {
    let l = length;
    let q = frequency_parameter(l, ei, mass_per_length, omega);
    let [s, t, w, v] = krylov(q);
    [
        [s, l * t, l * l / ei * w, l * l * l / ei * v],
        [q / l * v, s, l / ei * t, l * l / ei * w],
        [ei * q / (l * l) * w, ei * q / l * v, s, l * t],
        [ei * q / (l * l * l) * t, ei * q / (l * l) * w, q / l * v, s],
    ]
}

/// Point transfer of a lumped mass and diametral inertia at frequency omega.
pub fn point_mass(mass: f64, diametral_inertia: f64, omega: f64) -> Transfer {
    let w2 = omega * omega;
    let mut p = identity();
    p[2][1] = -diametral_inertia * w2;
    p[3][0] = mass * w2;
    p
}

/// Point transfer of a radial spring (N/m) and a tilt spring (N m/rad) to ground.
pub fn point_spring(radial: f64, tilt: f64) -> Transfer {
    let mut p = identity();
    p[2][1] = tilt;
    p[3][0] = -radial;
    p
}

/// Point transfer of a coupling of angular stiffness `k` (> 0, N m/rad).
pub fn point_coupling(k: f64) -> Transfer {
    let mut p = identity();
    p[1][2] = 1.0 / k;
    p
}

/// 4x4 identity.
pub fn identity() -> Transfer {
    let mut p = [[0.0; 4]; 4];
    for (i, row) in p.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    p
}

/// Exact dynamic stiffness of a uniform segment: the generalized end forces
/// (Q_0, -M_0, -Q_L, M_L), conjugate to (y_0, theta_0, y_L, theta_L), are
/// K(omega) times those displacements. Derived from the field transfer
/// blocks [[A, B], [C, D]] (displacements d = (y, theta), forces f = (M, Q)):
/// f_0 = B^-1 (d_L - A d_0), f_L = C d_0 + D f_0. Accurate for
/// beta L up to about 4 (callers subdivide longer segments); infinite at the
/// clamped-clamped natural frequencies, where B is singular.
pub fn dynamic_stiffness(length: f64, ei: f64, mass_per_length: f64, omega: f64) -> Transfer {
    let f = field_transfer(length, ei, mass_per_length, omega);
    let a = [[f[0][0], f[0][1]], [f[1][0], f[1][1]]];
    let b = [[f[0][2], f[0][3]], [f[1][2], f[1][3]]];
    let c = [[f[2][0], f[2][1]], [f[3][0], f[3][1]]];
    let d = [[f[2][2], f[2][3]], [f[3][2], f[3][3]]];
    let det = b[0][0] * b[1][1] - b[0][1] * b[1][0];
    let bi = [
        [b[1][1] / det, -b[0][1] / det],
        [-b[1][0] / det, b[0][0] / det],
    ];
    let bia = mul2(&bi, &a);
    let dbi = mul2(&d, &bi);
    let dbia = mul2(&d, &bia);
    // f_0 = -B^-1 A d_0 + B^-1 d_L ; f_L = (C - D B^-1 A) d_0 + D B^-1 d_L.
    let f0 = [neg2(&bia), bi];
    let fl = [sub2(&c, &dbia), dbi];
    let mut k = [[0.0; 4]; 4];
    for side in 0..2 {
        for j in 0..2 {
            // Row 0: Q_0 = f0[1]; row 1: -M_0 = -f0[0]; row 2: -Q_L; row 3: M_L.
            k[0][2 * side + j] = f0[side][1][j];
            k[1][2 * side + j] = -f0[side][0][j];
            k[2][2 * side + j] = -fl[side][1][j];
            k[3][2 * side + j] = fl[side][0][j];
        }
    }
    k
}

/// Number of natural frequencies below omega of the segment clamped at both
/// ends (Wittrick and Williams 1971, the J_0 term): with u = beta L,
/// i = floor(u / pi), J_0 = i - (1 - (-1)^i sgn(1 - cosh u cos u)) / 2.
pub fn clamped_modes_below(length: f64, ei: f64, mass_per_length: f64, omega: f64) -> usize {
    let u = frequency_parameter(length, ei, mass_per_length, omega)
        .sqrt()
        .sqrt();
    let i = (u / std::f64::consts::PI).floor();
    let sign_i = if (i as i64) % 2 == 0 { 1.0 } else { -1.0 };
    // 1 - cosh u cos u, written as cosh u (sech u - cos u) to stay finite.
    let g = 1.0 / u.cosh() - u.cos();
    let s = if g >= 0.0 { 1.0 } else { -1.0 };
    (i - 0.5 * (1.0 - sign_i * s)).max(0.0) as usize
}

/// Cubic-Hermite beam element stiffness on (y_0, theta_0, y_1, theta_1).
pub fn hermite_stiffness(length: f64, ei: f64) -> Transfer {
    let l = length;
    let c = ei / (l * l * l);
    [
        [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
        [6.0 * l * c, 4.0 * l * l * c, -6.0 * l * c, 2.0 * l * l * c],
        [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
        [6.0 * l * c, 2.0 * l * l * c, -6.0 * l * c, 4.0 * l * l * c],
    ]
}

/// Cubic-Hermite consistent mass matrix on (y_0, theta_0, y_1, theta_1).
pub fn hermite_mass(length: f64, mass_per_length: f64) -> Transfer {
    let l = length;
    let c = mass_per_length * l / 420.0;
    [
        [156.0 * c, 22.0 * l * c, 54.0 * c, -13.0 * l * c],
        [
            22.0 * l * c,
            4.0 * l * l * c,
            13.0 * l * c,
            -3.0 * l * l * c,
        ],
        [54.0 * c, 13.0 * l * c, 156.0 * c, -22.0 * l * c],
        [
            -13.0 * l * c,
            -3.0 * l * l * c,
            -22.0 * l * c,
            4.0 * l * l * c,
        ],
    ]
}

type M2 = [[f64; 2]; 2];

fn mul2(a: &M2, b: &M2) -> M2 {
    let mut c = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    c
}

fn sub2(a: &M2, b: &M2) -> M2 {
    [
        [a[0][0] - b[0][0], a[0][1] - b[0][1]],
        [a[1][0] - b[1][0], a[1][1] - b[1][1]],
    ]
}

fn neg2(a: &M2) -> M2 {
    [[-a[0][0], -a[0][1]], [-a[1][0], -a[1][1]]]
}

/// Product a b of 4x4 transfer matrices.
pub fn mul(a: &Transfer, b: &Transfer) -> Transfer {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Clamped-clamped beta L roots (Blevins, Formulas for Natural Frequency
    /// and Mode Shape, Table 8-1): 4.73004074, 7.85320462, 10.9956078.
    const CLAMPED: [f64; 3] = [4.730_040_74, 7.853_204_62, 10.995_607_8];

    #[test]
    fn series_and_closed_forms_agree_at_the_switch() {
        // Both branches are exact; near u = 3 the closed form loses only a few ulps.
        let q = SERIES_LIMIT.powi(4);
        let below = krylov(q * (1.0 - 1e-12));
        let u = SERIES_LIMIT;
        let closed = [
            0.5 * (u.cosh() + u.cos()),
            0.5 * (u.sinh() + u.sin()) / u,
            0.5 * (u.cosh() - u.cos()) / (u * u),
            0.5 * (u.sinh() - u.sin()) / (u * u * u),
        ];
        for (a, b) in below.iter().zip(&closed) {
            assert!((a - b).abs() < 1e-11 * b.abs(), "{a} vs {b}");
        }
    }

    #[test]
    fn static_limit_is_the_printed_equation_with_its_typo_fixed() {
        let (l, ei) = (1.7, 3.0e4);
        let f = field_transfer(l, ei, 5.0, 0.0);
        let want = [
            [1.0, l, l * l / (2.0 * ei), l.powi(3) / (6.0 * ei)],
            [0.0, 1.0, l / ei, l * l / (2.0 * ei)],
            [0.0, 0.0, 1.0, l],
            [0.0, 0.0, 0.0, 1.0],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((f[i][j] - want[i][j]).abs() < 1e-15 * (1.0 + want[i][j].abs()));
            }
        }
    }

    #[test]
    fn transfer_over_two_halves_equals_the_whole() {
        // Group property of the exact field solution; 1e-12 allows the
        // rounding of a product of two matrices with entries up to ~1e3.
        let (l, ei, m, w) = (2.0, 1.0e5, 3.0, 900.0);
        let whole = field_transfer(l, ei, m, w);
        let half = field_transfer(l / 2.0, ei, m, w);
        let prod = mul(&half, &half);
        for i in 0..4 {
            for j in 0..4 {
                let scale = whole[i][j].abs().max(1e-6);
                assert!((prod[i][j] - whole[i][j]).abs() < 1e-12 * scale.max(1.0));
            }
        }
    }

    #[test]
    fn determinant_of_the_field_transfer_is_one() {
        // The field equations are Hamiltonian, so det F = 1 for every omega.
        let f = field_transfer(1.0, 2.0, 3.0, 10.0);
        let det = det4(&f);
        assert!((det - 1.0).abs() < 1e-10, "{det}");
    }

    fn det4(a: &Transfer) -> f64 {
        let mut m = *a;
        let mut det = 1.0;
        for c in 0..4 {
            let p = (c..4)
                .max_by(|&i, &j| m[i][c].abs().total_cmp(&m[j][c].abs()))
                .unwrap();
            if p != c {
                m.swap(p, c);
                det = -det;
            }
            det *= m[c][c];
            let pivot = m[c];
            for row in m.iter_mut().skip(c + 1) {
                let f = row[c] / pivot[c];
                for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                    *x -= f * p;
                }
            }
        }
        det
    }

    #[test]
    fn dynamic_stiffness_is_symmetric_and_static_limit_is_hermite() {
        let (l, ei, m) = (0.8, 2.5e4, 4.0);
        let k0 = dynamic_stiffness(l, ei, m, 0.0);
        let h = hermite_stiffness(l, ei);
        for i in 0..4 {
            for j in 0..4 {
                assert!((k0[i][j] - h[i][j]).abs() < 1e-9 * h[0][0], "{i}{j}");
            }
        }
        let kw = dynamic_stiffness(l, ei, m, 300.0);
        for i in 0..4 {
            for j in 0..4 {
                assert!((kw[i][j] - kw[j][i]).abs() < 1e-9 * kw[0][0].abs());
            }
        }
    }

    #[test]
    fn dynamic_stiffness_low_frequency_mass_is_the_consistent_mass() {
        // K(w) = K0 - w^2 M_consistent + O(w^4) (the Hermite shapes are the
        // static solutions); the finite difference error is O(w^2) ~ 1e-7 here.
        let (l, ei, m) = (1.0, 1.0, 1.0);
        let w = 1e-2;
        let k0 = dynamic_stiffness(l, ei, m, 0.0);
        let kw = dynamic_stiffness(l, ei, m, w);
        let mc = hermite_mass(l, m);
        for i in 0..4 {
            for j in 0..4 {
                let est = (k0[i][j] - kw[i][j]) / (w * w);
                assert!(
                    (est - mc[i][j]).abs() < 1e-5,
                    "{i}{j}: {est} vs {}",
                    mc[i][j]
                );
            }
        }
    }

    #[test]
    fn clamped_pole_count_steps_at_the_tabulated_roots() {
        // u = (m w^2 L^4 / EI)^(1/4): with L = EI = m = 1, omega = u^2.
        for (n, &u) in CLAMPED.iter().enumerate() {
            let below = clamped_modes_below(1.0, 1.0, 1.0, (u * (1.0 - 1e-6)).powi(2));
            let above = clamped_modes_below(1.0, 1.0, 1.0, (u * (1.0 + 1e-6)).powi(2));
            assert_eq!((below, above), (n, n + 1), "root {u}");
        }
        assert_eq!(clamped_modes_below(1.0, 1.0, 1.0, 1.0), 0);
    }
}
