//! Compliant planetary meshes (`mesh_stiffness`, `sun_mesh_stiffness`,
//! `ring_mesh_stiffness`) against independent references: two-inertia
//! closed forms, hand Lagrangians solved by the Jacobi solver of the tests,
//! and the ideal-mesh model as the stiffness grows.

mod common;

use common::jacobi::{add_rank_one, generalized_eigenvalues, unit};
use common::planetary::{FREE_PLANETARY, RING_FIXED_PLANETARY};
use common::{elastic_hz, model, rel, rotordrive, solve};
use rotordrive::analysis::{Method, Selection};
use rotordrive::assembly::constrained::ConstrainedSystem;

use std::f64::consts::PI;

/// Ring held, sun and carrier on their own inertias, planets without mass
/// or spin inertia; `meshes` is the mesh-stiffness text of the planetary.
fn ring_fixed(meshes: &str) -> String {
    format!(
        r#"
[reference]
node = "carrier"
speed = 100.0
[[node]]
name = "sun"
inertia = 0.03
[[node]]
name = "carrier"
inertia = 2.5
[[node]]
name = "housing"
inertia = 0.0
fixed = true
[[planetary]]
name = "p"
sun = "sun"
carrier = "carrier"
ring = "housing"
radii = {{ sun = "50 mm", ring = "150 mm" }}
planets = 3
{meshes}
"#
    )
}

/// Two inertias on a spring `k` referred to the first, the second geared by
/// `g` (second turns 1/g as fast): omega^2 = k (1/J_1 + g^2/J_2), in Hz.
fn two_inertia_hz(k: f64, j1: f64, j2: f64, g: f64) -> f64 {
    (k * (1.0 / j1 + g * g / j2)).sqrt() / (2.0 * PI)
}

#[test]
fn ring_fixed_compliant_sun_mesh_is_a_two_inertia_system() {
    // Ring held and ideal: phi_p = -r_c th_c / r_p, so the sun-mesh deflection is
    // d_sp = r_s th_s - r_c th_c + r_p phi_p = r_s (th_s - g th_c), g = 2 r_c / r_s = 4:
    // a torsional spring N k r_s^2 between the sun and the carrier seen through g.
    let (k, n, rs, g) = (2.0e8, 3.0, 0.05, 4.0);
    let fem = solve(
        &model(&ring_fixed("sun_mesh_stiffness = 2.0e8")),
        Method::Fem,
        Selection::Count(1),
    );
    assert_eq!(fem.modes.iter().filter(|m| m.rigid).count(), 1);
    let hz = elastic_hz(&fem);
    let exact = two_inertia_hz(n * k * rs * rs, 0.03, 2.5, g);
    // 1e-10: the two-inertia root is exact; the FEM eigenvalue comes from a
    // Rayleigh quotient of a 2-DOF problem (rounding ~1e-15).
    assert!(rel(hz[0], exact) < 1e-10, "{} vs {exact}", hz[0]);

    // Both meshes compliant, massless planet: the planet DOF is condensed and
    // the two meshes act in series on d_sp + d_rp = r_s th_s - 2 r_c th_c.
    let (ks, kr) = (2.0e8, 5.0e8);
    let fem = solve(
        &model(&ring_fixed(
            "sun_mesh_stiffness = 2.0e8\nring_mesh_stiffness = \"5e5 N/mm\"",
        )),
        Method::Fem,
        Selection::Count(1),
    );
    let series = ks * kr / (ks + kr);
    let exact = two_inertia_hz(n * series * rs * rs, 0.03, 2.5, g);
    let hz = elastic_hz(&fem);
    // 1e-10: as above; the static condensation is exact for a massless DOF.
    assert!(rel(hz[0], exact) < 1e-10, "{} vs {exact}", hz[0]);
}

#[test]
fn sun_fixed_compliant_ring_mesh_is_a_two_inertia_system() {
    // Sun held (ideal sun mesh): phi_p = r_c th_c / r_p, so
    // d_rp = r_r th_r - r_c th_c - r_p phi_p = r_r (th_r - (2 r_c / r_r) th_c):
    // a spring N k r_r^2 on the ring, the carrier through g = 2 r_c / r_r = 4/3.
    let text = r#"
[reference]
node = "carrier"
speed = 100.0
[[node]]
name = "housing"
inertia = 0.0
fixed = true
[[node]]
name = "carrier"
inertia = 2.5
[[node]]
name = "ring"
inertia = 0.7
[[planetary]]
name = "p"
sun = "housing"
carrier = "carrier"
ring = "ring"
radii = { sun = "50 mm", ring = "150 mm" }
planets = 4
ring_mesh_stiffness = "300 kN/mm"
"#;
    let fem = solve(&model(text), Method::Fem, Selection::Count(1));
    let exact = two_inertia_hz(4.0 * 3.0e8 * 0.15 * 0.15, 0.7, 2.5, 0.2 / 0.15);
    let hz = elastic_hz(&fem);
    // 1e-10: exact root of a 2-DOF problem, as above.
    assert!(rel(hz[0], exact) < 1e-10, "{} vs {exact}", hz[0]);
}

/// The free planetary of tests/planetary.rs (three shafts to inertias,
/// planet inertia and mass), with `meshes` added to the planetary.
fn free(meshes: &str) -> String {
    format!("{FREE_PLANETARY}{meshes}\n")
}

const RS: f64 = 0.05;
const RR: f64 = 0.15;
const RC: f64 = 0.1;
const RP: f64 = 0.05;

/// Hand Lagrangian of [`free`] on x = (th_s, th_c, th_r, phi_p, th_a, th_b, th_c2)
/// with both meshes compliant: T = 1/2 (sum J th'^2 + N J_p phi'^2 + N m_p r_c^2 th_c'^2),
/// U = 1/2 (shafts + N k_s d_sp^2 + N k_r d_rp^2),
/// d_sp = r_s th_s - r_c th_c + r_p phi_p, d_rp = r_r th_r - r_c th_c - r_p phi_p.
fn free_both_compliant(ks: f64, kr: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = 7;
    let inertia = [
        0.03,
        0.4 + 3.0 * 1.2 * RC * RC,
        0.9,
        3.0 * 0.002,
        0.2,
        5.0,
        1.1,
    ];
    let mut m = vec![vec![0.0; n]; n];
    for (i, j) in inertia.iter().enumerate() {
        add_rank_one(&mut m, &unit(n, i), *j);
    }
    let mut k = vec![vec![0.0; n]; n];
    let strain = |i: usize, j: usize| {
        let mut v = unit(n, i);
        v[j] -= 1.0;
        v
    };
    add_rank_one(&mut k, &strain(0, 4), 3.0e3);
    add_rank_one(&mut k, &strain(1, 5), 8.0e4);
    add_rank_one(&mut k, &strain(2, 6), 2.5e4);
    add_rank_one(&mut k, &[RS, -RC, 0.0, RP, 0.0, 0.0, 0.0], 3.0 * ks);
    add_rank_one(&mut k, &[0.0, -RC, RR, -RP, 0.0, 0.0, 0.0], 3.0 * kr);
    (k, m)
}

/// The same with only the sun mesh compliant, on x = (th_s, th_c, th_r, th_a,
/// th_b, th_c2): the ideal ring mesh gives phi_p = (r_r th_r - r_c th_c) / r_p.
fn free_sun_compliant(ks: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let n = 6;
    let spin = [0.0, -RC / RP, RR / RP, 0.0, 0.0, 0.0];
    let mut m = vec![vec![0.0; n]; n];
    for (i, j) in [0.03, 0.4 + 3.0 * 1.2 * RC * RC, 0.9, 0.2, 5.0, 1.1]
        .iter()
        .enumerate()
    {
        add_rank_one(&mut m, &unit(n, i), *j);
    }
    add_rank_one(&mut m, &spin, 3.0 * 0.002);
    let mut k = vec![vec![0.0; n]; n];
    let strain = |i: usize, j: usize| {
        let mut v = unit(n, i);
        v[j] -= 1.0;
        v
    };
    add_rank_one(&mut k, &strain(0, 3), 3.0e3);
    add_rank_one(&mut k, &strain(1, 4), 8.0e4);
    add_rank_one(&mut k, &strain(2, 5), 2.5e4);
    // d_sp = r_s th_s - r_c th_c + r_p phi_p = r_s th_s - 2 r_c th_c + r_r th_r.
    add_rank_one(&mut k, &[RS, -2.0 * RC, RR, 0.0, 0.0, 0.0], 3.0 * ks);
    (k, m)
}

fn hand_hz(k: &[Vec<f64>], m: &[Vec<f64>], rigid: usize) -> Vec<f64> {
    let lambda = generalized_eigenvalues(k, m);
    let top = *lambda.last().unwrap();
    for l in &lambda[..rigid] {
        // 1e-12 of the largest: the rigid modes are exact null vectors of K.
        assert!(l.abs() < 1e-12 * top, "{lambda:?}");
    }
    // The next one is clearly elastic (rigid count by the hand model itself).
    assert!(lambda[rigid] > 1e-6 * top, "{lambda:?}");
    lambda[rigid..]
        .iter()
        .map(|l| l.sqrt() / (2.0 * PI))
        .collect()
}

#[test]
fn free_planetary_with_compliant_meshes_matches_hand_lagrangians() {
    // Mesh stiffnesses of the order of the shafts' (N k r^2 ~ 1e4..1e5 N m/rad),
    // so that every mode strains the meshes.
    let (ks, kr) = (2.0e6, 7.0e6);
    let cases = [
        (
            format!("sun_mesh_stiffness = {ks:e}\nring_mesh_stiffness = {kr:e}"),
            free_both_compliant(ks, kr),
            5,
        ),
        (
            format!("mesh_stiffness = {ks:e}"),
            free_both_compliant(ks, ks),
            5,
        ),
        (
            format!("sun_mesh_stiffness = {ks:e}"),
            free_sun_compliant(ks),
            4,
        ),
    ];
    for (meshes, (k, m), elastic) in cases {
        let hand = hand_hz(&k, &m, 2);
        assert_eq!(hand.len(), elastic);
        let fem = solve(
            &model(&free(&meshes)),
            Method::Fem,
            Selection::Count(elastic),
        );
        // Two rigid-body modes: the meshes unstrained leave the Willis row.
        assert_eq!(fem.modes.iter().filter(|m| m.rigid).count(), 2, "{meshes}");
        let got = elastic_hz(&fem);
        assert_eq!(got.len(), elastic, "{meshes}");
        for (x, y) in got.iter().zip(&hand) {
            // 1e-10: two dense eigen solvers on a 6-7 DOF problem agree to
            // ~1e-14; margin for the Jacobi stopping rule.
            assert!(rel(*x, *y) < 1e-10, "{meshes}: FEM {x} vs hand {y}");
        }
    }
}

#[test]
fn rigid_modes_strain_no_mesh_and_the_planet_rolls_on_both() {
    // The rigid-body modes come from the kinematics (Willis with the meshes made
    // rigid), the mesh springs from the deflections: with both deflections zero
    // they must agree, so no rigid mode may strain a mesh, and the reported
    // planet spin is the ideal-mesh value (r_c th_c - r_s th_s) / r_p.
    for meshes in [
        "mesh_stiffness = 2e6",
        "sun_mesh_stiffness = 2e6",
        "ring_mesh_stiffness = 2e6",
    ] {
        let m = model(&free(meshes));
        let sys = ConstrainedSystem::new(&m, &[1, 1, 1]);
        let fem = solve(&m, Method::Fem, Selection::Count(1));
        let rigid: Vec<_> = fem.modes.iter().filter(|x| x.rigid).collect();
        assert_eq!(rigid.len(), 2, "{meshes}");
        for mode in rigid {
            let th = &mode.shape_own_speed;
            let expect = (RC * th[1] - RS * th[0]) / RP;
            // 1e-12: rounding of the elimination on O(1) entries.
            assert!((mode.planet_spin[0] - expect).abs() < 1e-12, "{meshes}");
            let ring = (RR * th[2] - RC * th[1]) / RP;
            assert!((mode.planet_spin[0] - ring).abs() < 1e-12, "{meshes}");
            // Physical DOFs: the six nodes, then the planet when it has its own.
            let mut theta = th.clone();
            theta.resize(sys.physical_to_q.len(), mode.planet_spin[0]);
            let strain = sys.strain_energy2(&theta);
            // Against the energy of one mesh deflected by r_s (unit angle): 1e-20
            // relative, i.e. deflections below 1e-10 of r_s (rounding).
            let scale = 3.0 * 2e6 * RS * RS;
            assert!(strain.abs() < 1e-20 * scale, "{meshes}: {strain}");
        }
    }
}

#[test]
fn stiff_meshes_converge_to_the_ideal_model_like_one_over_k() {
    let ideal = elastic_hz(&solve(&model(&free("")), Method::Fem, Selection::Count(3)));
    // Mesh stiffness k = s x the stiffest shaft's 8e4 (N/m against N m/rad), s = 1e6..1e12:
    // referred to the sun, N k r_s^2 = 7.5e-3 s x 8e4, so 7.5e3..7.5e9 times the shaft.
    let errors: Vec<(f64, Vec<f64>)> = (6..=12)
        .map(|e| {
            let s = 10f64.powi(e);
            let r = solve(
                &model(&free(&format!("mesh_stiffness = {:e}", s * 8.0e4))),
                Method::Fem,
                Selection::Count(3),
            );
            let got = elastic_hz(&r);
            assert_eq!(got.len(), 3);
            (
                s,
                got.iter().zip(&ideal).map(|(a, b)| rel(*a, *b)).collect(),
            )
        })
        .collect();
    for mode in 0..3 {
        // First-order perturbation of a penalty: f(k) = f_ideal (1 - c / k + O(1/k^2)),
        // so s x error is a constant c. Checked where the error (>= 3e-10) is far
        // above the rounding floor (~1e-12 here): from s = 1e6 to 1e9 each decade
        // divides the error by 10 within 1 %.
        for w in errors[..4].windows(2) {
            let ratio = w[0].1[mode] / w[1].1[mode];
            assert!((ratio - 10.0).abs() < 0.1, "mode {mode}: ratio {ratio}");
        }
        let c = errors[0].0 * errors[0].1[mode];
        assert!(c > 0.0 && c.is_finite(), "mode {mode}: c = {c}");
        // Stiffer still, the error is c / k plus rounding, which grows like
        // eps x (mesh / shaft stiffness): below 1e-10 up to s = 1e12 (7.5e9).
        for (s, err) in &errors[4..] {
            assert!(err[mode] < c / s + 1e-10, "mode {mode} at {s:e}: {err:?}");
        }
    }
}

/// Engine - shaft - sun, carrier - shaft - rotor, ring held; both meshes compliant.
fn gearbox() -> String {
    format!("{RING_FIXED_PLANETARY}mesh_stiffness = \"1 MN/mm\"\n")
}

#[test]
fn modes_json_linearize_and_control_design_take_compliant_meshes() {
    let dir = std::env::temp_dir().join(format!("rotordrive-compliant-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("gearbox.toml");
    std::fs::write(&path, gearbox()).unwrap();
    let p = path.to_str().unwrap();
    let (code, out, err) = rotordrive(&["modes", p, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("\"planet_spin\"") && out.contains("\"main\":"),
        "{out}"
    );
    let (code, out, err) = rotordrive(&["linearize", p, "--input", "engine", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("\"main.planet.angle\"") && out.contains("\"main.planet.speed\""),
        "{out}"
    );
    let (code, out, err) = rotordrive(&["control-design", p, "--input", "engine"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("closed zeta"), "{out}");

    // A massless planet with both meshes compliant has no state-space form.
    let massless = dir.join("massless.toml");
    std::fs::write(
        &massless,
        gearbox().replace("planet_inertia = 0.05", "planet_inertia = 0.0"),
    )
    .unwrap();
    let (code, out, err) =
        rotordrive(&["linearize", massless.to_str().unwrap(), "--input", "engine"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("massless.toml:28:8") && err.contains("give planet_inertia > 0"),
        "{err}"
    );
    // The modes condense it (the meshes in series) and still answer.
    let (code, _, err) = rotordrive(&["modes", massless.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}
