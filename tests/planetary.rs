//! Planetary gear sets inside the torsional model: FEM with the general
//! constraint elimination against independent references (a TMM model with
//! an equivalent gear, hand-derived Lagrangians solved by a Jacobi
//! eigen solver written here, the transmission module's kinematic matrix).

mod common;

use common::jacobi::{add_rank_one, generalized_eigenvalues, unit};
use common::planetary::{FREE_PLANETARY, RING_FIXED_PLANETARY};
use common::{elastic_hz, model, rel, rotordrive, solve};
use rotordrive::analysis::{Method, Selection};
use rotordrive::assembly::constrained::ConstrainedSystem;
use rotordrive::input::planetary::load_transmission_file;

#[test]
fn ring_fixed_planetary_is_a_gear_with_the_reflected_planet_inertia() {
    let fem = solve(
        &model(RING_FIXED_PLANETARY),
        Method::Fem,
        Selection::Count(3),
    );
    // By hand: ring held, w_s = (1 + z_r/z_s) w_c; the planet spin
    // w_p = (r_c w_c - r_s w_s)/r_p = (r_c - r_s - r_r) w_c / r_p = -r_c w_c / r_p,
    // so the planets add N (J_p r_c^2 / r_p^2 + m_p r_c^2) to the carrier.
    // Module 4 mm: r_c = m (z_s + z_r)/4 = 0.29 m, r_p = m z_p / 2 = 0.166 m.
    let (rc, rp): (f64, f64) = (0.004 * 290.0 / 4.0, 0.004 * 83.0 / 2.0);
    let added = 5.0 * (0.05 * (rc / rp).powi(2) + 6.0 * rc * rc);
    let gear = format!(
        r#"
[reference]
node = "carrier"
speed = "258 rpm"
[[node]]
name = "engine"
inertia = 0.5
[[node]]
name = "sun"
inertia = 0.02
[[node]]
name = "carrier"
inertia = {:.17e}
[[node]]
name = "rotor"
inertia = 9000.0
[[shaft]]
between = ["engine", "sun"]
stiffness = 2.0e4
[[shaft]]
between = ["carrier", "rotor"]
stiffness = 3.0e6
[[gear]]
between = ["sun", "carrier"]
ratio = "290:62"
"#,
        1.5 + added
    );
    let tmm = solve(&model(&gear), Method::Tmm, Selection::Count(3));
    let (a, b) = (elastic_hz(&fem), elastic_hz(&tmm));
    assert_eq!(a.len(), 2);
    assert_eq!(b.len(), 2);
    for (x, y) in a.iter().zip(&b) {
        // 1e-10: both are exact for lumped models; the TMM roots are refined
        // to ~1e-12, the FEM frequencies come from the Rayleigh quotient.
        assert!(rel(*x, *y) < 1e-10, "FEM {x} vs TMM {y}");
    }
    assert_eq!(fem.modes.iter().filter(|m| m.rigid).count(), 1);
    // The housing stands still: its speed ratio is 0, and the sun turns
    // 1 + 228/62 times faster than the carrier (the reference).
    let m = model(RING_FIXED_PLANETARY);
    assert_eq!(m.speed_ratio[3], 0.0);
    assert!(rel(m.speed_ratio[1], 290.0 / 62.0) < 1e-14);
}

/// The free planetary's Lagrangian by hand on x = (th_s, th_c, th_a, th_b, th_c2):
/// th_r = ((r_s + r_r) th_c - r_s th_s) / r_r (Willis), planet spin
/// w_p = (r_c w_c - r_s w_s) / r_p with r_c = 0.1, r_p = 0.05.
fn free_hand_matrices() -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (rs, rr) = (0.05, 0.15);
    let (rc, rp) = (0.5 * (rs + rr), 0.5 * (rr - rs));
    let n = 5;
    let ring = [-rs / rr, (rs + rr) / rr, 0.0, 0.0, 0.0];
    let spin = [-rs / rp, rc / rp, 0.0, 0.0, 0.0];
    let mut m = vec![vec![0.0; n]; n];
    add_rank_one(&mut m, &unit(n, 0), 0.03);
    add_rank_one(&mut m, &unit(n, 1), 0.4 + 3.0 * 1.2 * rc * rc);
    add_rank_one(&mut m, &ring, 0.9);
    add_rank_one(&mut m, &spin, 3.0 * 0.002);
    add_rank_one(&mut m, &unit(n, 2), 0.2);
    add_rank_one(&mut m, &unit(n, 3), 5.0);
    add_rank_one(&mut m, &unit(n, 4), 1.1);
    let mut k = vec![vec![0.0; n]; n];
    let strain = |i: &[f64], j: usize| -> Vec<f64> {
        let mut v = i.to_vec();
        v[j] -= 1.0;
        v
    };
    add_rank_one(&mut k, &strain(&unit(n, 0), 2), 3.0e3);
    add_rank_one(&mut k, &strain(&unit(n, 1), 3), 8.0e4);
    add_rank_one(&mut k, &strain(&ring, 4), 2.5e4);
    (k, m)
}

#[test]
fn free_planetary_matches_a_hand_lagrangian() {
    let (k, m) = free_hand_matrices();
    let lambda = generalized_eigenvalues(&k, &m);
    // Two rigid-body modes (two kinematic degrees of freedom), three elastic.
    let scale = lambda[4];
    assert!(lambda[0].abs() < 1e-12 * scale && lambda[1].abs() < 1e-12 * scale);
    let hand: Vec<f64> = lambda[2..]
        .iter()
        .map(|l| l.sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    let fem = solve(&model(FREE_PLANETARY), Method::Fem, Selection::Count(3));
    assert_eq!(fem.modes.iter().filter(|m| m.rigid).count(), 2);
    let got = elastic_hz(&fem);
    assert_eq!(got.len(), 3);
    for (x, y) in got.iter().zip(&hand) {
        // 1e-10: two dense eigen solvers on a 5x5 problem agree to ~1e-14;
        // margin for the Jacobi stopping rule (off-diagonal 1e-16 relative).
        assert!(rel(*x, *y) < 1e-10, "FEM {x} vs hand {y}");
    }
    // The rigid modes strain no shaft.
    for mode in fem.modes.iter().filter(|m| m.rigid) {
        let top = mode.shape.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        for t in &mode.shaft_torque {
            // 1e-9 of k * |shape|: rounding of the elimination.
            assert!(t[0].abs() < 1e-9 * 8.0e4 * top, "{t:?}");
        }
    }
}

#[test]
fn speeds_come_from_the_willis_equation() {
    // Carrier 100 rad/s (reference), ring 50 rad/s given:
    // w_s = ((r_s + r_r) w_c - r_r w_r) / r_s = (0.2 * 100 - 0.15 * 50) / 0.05 = 250.
    let m = model(FREE_PLANETARY);
    let expect = [2.5, 1.0, 0.5, 2.5, 1.0, 0.5];
    for (got, want) in m.speed_ratio.iter().zip(expect) {
        // 1e-14: a 2x2 elimination of exact decimal data.
        assert!((got - want).abs() < 1e-14, "{:?}", m.speed_ratio);
    }
}

/// Arrangement A of models/uh60a_arch1.toml (same stages and final
/// planetary) as a torsional model with inertias on every member.
const SPLIT: &str = r#"
[reference]
node = "rotor"
speed = "258 rpm"
[[node]]
name = "engine"
inertia = 0.6
speed = "3982 rpm"
[[node]]
name = "cs_input"
inertia = 0.05
[[node]]
name = "cs_output"
inertia = 0.08
[[node]]
name = "variator_a"
inertia = 0.3
[[node]]
name = "variator_b"
inertia = 0.25
[[node]]
name = "main_sun"
inertia = 0.04
[[node]]
name = "rotor"
inertia = 9000.0
[[node]]
name = "housing"
inertia = 0.0
fixed = true
[[shaft]]
between = ["engine", "cs_input"]
stiffness = 5.0e4
[[gear]]
name = "cs to main sun"
between = ["cs_output", "main_sun"]
ratio = 1.0
[[planetary]]
name = "stage 1"
sun = "cs_input"
carrier = "cs_output"
ring = "variator_a"
teeth = { sun = 24, ring = 84, planet = 30 }
planets = 4
[[planetary]]
name = "stage 2"
sun = "cs_input"
carrier = "cs_output"
ring = "variator_b"
teeth = { sun = 30, ring = 60, planet = 15 }
planets = 3
[[planetary]]
name = "main planetary"
sun = "main_sun"
carrier = "rotor"
ring = "housing"
teeth = { sun = 62, ring = 228, planet = 83 }
planets = 5
"#;

#[test]
fn compound_split_null_space_matches_the_transmission_kinematic_matrix() {
    let m = model(SPLIT);
    let sys = ConstrainedSystem::new(&m, &vec![1; m.shafts.len()]);
    // Free members: engine, and two of the split (input and output turn independently).
    assert_eq!(sys.n, 3);
    let tf = load_transmission_file(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/uh60a_arch1.toml"),
    )
    .unwrap();
    let t = &tf.transmission;
    let net = &t.network;
    let node = |name: &str| m.node_id(name).unwrap();
    for k in 0..sys.n {
        let mut q = vec![0.0; sys.n];
        q[k] = 1.0;
        let theta = sys.physical(&q);
        let (tin, tout) = (theta[node("cs_input")], theta[node("rotor")]);
        for (s, shaft) in net.shafts.iter().enumerate() {
            let expect = t.kinematic[s][0] * tin + t.kinematic[s][1] * tout;
            let got = theta[node(shaft)];
            // 1e-12: two independent eliminations (SVD least squares in the
            // transmission module, full-pivot Gauss-Jordan here) of tooth ratios.
            assert!(
                (got - expect).abs() <= 1e-12 * (tin.abs() + tout.abs()),
                "{shaft}: {got} vs {expect}"
            );
        }
    }
    // Speeds at 100 %: the variators turn as the transmission computes them.
    let op = t.operating_point(1.0).unwrap();
    for s in &op.shafts {
        let i = node(&s.name);
        let own = m.speed_ratio[i] * m.reference.speed;
        // 1e-9: the transmission file's input speed 3982 rpm is rounded, so
        // compare at the model's own input speed (also 3982 rpm) to rounding.
        assert!(
            (own - s.speed).abs() < 1e-9 * s.speed.abs().max(1.0),
            "{}: {own} vs {}",
            s.name,
            s.speed
        );
    }
}

#[test]
fn compound_split_kinetic_energy_equals_the_reduced_mass() {
    let mut text = SPLIT.replace(
        "teeth = { sun = 24, ring = 84, planet = 30 }\nplanets = 4",
        "teeth = { sun = 24, ring = 84, planet = 30 }\nplanets = 4\nmodule = \"3 mm\"\nplanet_inertia = 0.004\nplanet_mass = 2.0",
    );
    text = text.replace(
        "teeth = { sun = 30, ring = 60, planet = 15 }\nplanets = 3",
        "teeth = { sun = 30, ring = 60, planet = 15 }\nplanets = 3\nmodule = \"3 mm\"\nplanet_inertia = 0.001\nplanet_mass = 0.8",
    );
    let m = model(&text);
    let sys = ConstrainedSystem::new(&m, &vec![1; m.shafts.len()]);
    let n = sys.n;
    let mut mass = vec![vec![0.0; n]; n];
    for (i, j, v) in sys.mass_triplets() {
        mass[i][j] += v;
    }
    let node = |name: &str| m.node_id(name).unwrap();
    for (seed, qd) in [[1.0, 0.3, -0.7], [-0.2, 1.5, 0.9], [0.0, 0.0, 1.0]]
        .iter()
        .enumerate()
    {
        let w = sys.physical(qd);
        // By hand: every node's J w^2, and per planet stage
        // N (J_p w_p^2 + m_p r_c^2 w_c^2), w_p = (r_c w_c - r_s w_s)/r_p, radii = 3 mm z / 2.
        let mut twice_t: f64 = m
            .nodes
            .iter()
            .zip(&w)
            .map(|(nd, x)| nd.inertia * x * x)
            .sum();
        for (zs, zr, zp, planets, jp, mp, ring) in [
            (24.0, 84.0, 30.0, 4.0, 0.004, 2.0, "variator_a"),
            (30.0, 60.0, 15.0, 3.0, 0.001, 0.8, "variator_b"),
        ] {
            let (rs, rp) = (0.0015 * zs, 0.0015 * zp);
            let rc = rs + rp;
            let (ws, wc, wr) = (w[node("cs_input")], w[node("cs_output")], w[node(ring)]);
            // Rolling at the ring mesh gives the same planet spin (check of the Willis row).
            let wp = (rc * wc - rs * ws) / rp;
            let wp_ring = (0.0015 * zr * wr - rc * wc) / rp;
            assert!((wp - wp_ring).abs() < 1e-12 * wp.abs().max(1.0), "{seed}");
            twice_t += planets * (jp * wp * wp + mp * rc * rc * wc * wc);
        }
        let quadratic: f64 = (0..n)
            .map(|i| (0..n).map(|j| qd[i] * mass[i][j] * qd[j]).sum::<f64>())
            .sum();
        // 1e-12: the same sum in two orders.
        assert!(rel(quadratic, twice_t) < 1e-12, "{quadratic} vs {twice_t}");
    }
}

#[test]
fn compound_split_modes_match_the_eliminated_hand_form() {
    // Hand elimination with the input and output angles as coordinates:
    // x = (th_engine, th_in, th_out); variator_k = ((z_s + z_r) th_out - z_s th_in)/z_r,
    // main_sun = th_out, rotor = z_s th_out / (z_s + z_r) of the main stage.
    // Variator b is held by a spring to ground so the system keeps one rigid mode.
    let text = SPLIT.replace(
        "[[shaft]]\nbetween = [\"engine\", \"cs_input\"]",
        "[[node]]\nname = \"ground\"\ninertia = 0.0\nfixed = true\n[[shaft]]\nbetween = [\"variator_b\", \"ground\"]\nstiffness = 4.0e3\n[[shaft]]\nbetween = [\"engine\", \"cs_input\"]",
    );
    let n = 3;
    let va = [0.0, -24.0 / 84.0, 108.0 / 84.0];
    let vb = [0.0, -30.0 / 60.0, 90.0 / 60.0];
    let rotor = [0.0, 0.0, 62.0 / 290.0];
    let mut m = vec![vec![0.0; n]; n];
    add_rank_one(&mut m, &unit(n, 0), 0.6);
    add_rank_one(&mut m, &unit(n, 1), 0.05);
    add_rank_one(&mut m, &unit(n, 2), 0.08 + 0.04);
    add_rank_one(&mut m, &va, 0.3);
    add_rank_one(&mut m, &vb, 0.25);
    add_rank_one(&mut m, &rotor, 9000.0);
    let mut k = vec![vec![0.0; n]; n];
    add_rank_one(&mut k, &[1.0, -1.0, 0.0], 5.0e4);
    add_rank_one(&mut k, &vb, 4.0e3);
    let lambda = generalized_eigenvalues(&k, &m);
    assert!(lambda[0].abs() < 1e-12 * lambda[2]);
    let fem = solve(&model(&text), Method::Fem, Selection::Count(2));
    assert_eq!(fem.modes.iter().filter(|m| m.rigid).count(), 1);
    for (x, l) in elastic_hz(&fem).iter().zip(&lambda[1..]) {
        let y = l.sqrt() / (2.0 * std::f64::consts::PI);
        // 1e-10: dense solvers on a 3x3 problem agree to ~1e-14.
        assert!(rel(*x, y) < 1e-10, "FEM {x} vs hand {y}");
    }
}

#[test]
fn the_tmm_refuses_planetaries_and_the_cli_defaults_to_fem() {
    let dir = std::env::temp_dir().join(format!("rotordrive-planetary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ring_fixed.toml");
    std::fs::write(&path, RING_FIXED_PLANETARY).unwrap();
    let p = path.to_str().unwrap();
    let (code, out, err) = rotordrive(&["modes", p, "--method", "tmm"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        err.contains("ring_fixed.toml:28:8")
            && err.contains("the transfer-matrix method needs a tree: use --method fem"),
        "{err}"
    );
    let (code, out, err) = rotordrive(&["modes", p, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\"method\": \"fem\""), "{out}");
}

#[test]
fn shipped_compound_split_turns_as_the_transmission_file_says() {
    // models/uh60a_compound_split*.toml carry the stages of models/uh60a_arch1.toml;
    // at the same engine (split input) speed and rotor speed, every split shaft must
    // turn as the transmission module's operating point (independent code path).
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let tf = load_transmission_file(root.join("models/uh60a_arch1.toml")).unwrap();
    let t = &tf.transmission;
    for (file, nominal) in [
        ("models/uh60a_compound_split.toml", 1.0),
        ("models/uh60a_compound_split_80.toml", 0.8),
    ] {
        let m = rotordrive::input::load_file(root.join(file)).unwrap();
        let rotor = m.node_speed(m.node_id("mast_foot").unwrap());
        assert!(rel(rotor, nominal * 27.0) < 1e-14, "{file}");
        let op = t.operating_point(rotor / t.nominal_output_speed).unwrap();
        for s in &op.shafts {
            let name = if s.name == "rotor" {
                "mast_foot"
            } else {
                &s.name
            };
            let own = m.node_speed(m.node_id(name).unwrap());
            // 1e-9: both solve the same tooth ratios; the input speeds
            // (3982 rpm in both files) agree exactly.
            assert!(
                (own - s.speed).abs() < 1e-9 * s.speed.abs().max(1.0),
                "{file} {}: {own} vs {}",
                s.name,
                s.speed
            );
        }
        let fem = solve(&m, Method::Fem, Selection::Count(7));
        // The machines' speed loops hold the drive train: no rigid-body mode.
        assert!(fem.modes.iter().all(|x| !x.rigid), "{file}");
        assert_eq!(elastic_hz(&fem).len(), 7);
    }
}
