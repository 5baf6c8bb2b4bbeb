//! Property test: the TMM and the FEM, two independent formulations (reduced
//! tree elimination vs. physical coordinates with gear constraints and a
//! dense symmetric-definite eigen solver), give the same frequencies on
//! random geared trees, including trees with identical branches on one hub
//! (repeated frequencies).
//!
//! Tolerance 1e-9 relative. The generator keeps each node's speed ratio in
//! [0.1, 10] and the parameter ranges to three decades, which bounds the
//! eigenvalue spread to about 1e10; the FEM's Rayleigh-quotient frequencies
//! then carry relative errors of order eps^2 * spread^2 ~ 1e-12 and the TMM's
//! bisection resolves roots to a few ulps.

mod common;

use common::model;
use proptest::prelude::*;
use rotordrive::analysis::{self, Method, ModalParams, Selection};

/// One generated connection: parent index, kind, value.
#[derive(Clone, Debug)]
enum Link {
    Shaft(f64),
    Gear(f64),
    Mesh(f64, f64),
}

#[derive(Clone, Debug)]
struct Tree {
    inertia: Vec<f64>,
    links: Vec<(usize, Link)>,
    /// Hub that gets `copies` identical copies of a branch.
    branch: Option<(usize, usize, Vec<f64>, Vec<f64>)>,
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn tree_strategy() -> impl Strategy<Value = Tree> {
    (2usize..25).prop_flat_map(|n| {
        let inertia = prop::collection::vec(log_uniform(0.1, 100.0), n);
        let links = prop::collection::vec(
            (
                any::<prop::sample::Index>(),
                0u8..10,
                log_uniform(1e4, 1e7),
                log_uniform(0.1, 10.0),
            ),
            n - 1,
        );
        let branch = prop::option::of((
            any::<prop::sample::Index>(),
            2usize..5,
            prop::collection::vec(log_uniform(0.1, 100.0), 1..4),
            prop::collection::vec(log_uniform(1e4, 1e7), 3),
        ));
        (inertia, links, branch).prop_map(move |(inertia, links, branch)| Tree {
            inertia,
            links: links
                .into_iter()
                .enumerate()
                .map(|(i, (parent, kind, k, r))| {
                    let link = match kind {
                        0..=5 => Link::Shaft(k),
                        6..=8 => Link::Gear(r),
                        _ => Link::Mesh(r, k),
                    };
                    (parent.index(i + 1), link)
                })
                .collect(),
            branch: branch.map(|(hub, copies, j, k)| (hub.index(n), copies, j, k)),
        })
    })
}

/// TOML of a generated tree; gear ratios are flipped where needed so that
/// every node's speed ratio to n0 stays within [0.1, 10].
fn to_toml(t: &Tree) -> String {
    let mut s = String::from("[reference]\nnode = \"n0\"\nspeed = 100.0\n");
    let mut speed = vec![1.0_f64; t.inertia.len()];
    for (i, j) in t.inertia.iter().enumerate() {
        s.push_str(&format!("[[node]]\nname = \"n{i}\"\ninertia = {j:e}\n"));
    }
    for (c, (p, link)) in t.links.iter().enumerate() {
        let child = c + 1;
        match link {
            Link::Shaft(k) => {
                speed[child] = speed[*p];
                s.push_str(&format!(
                    "[[shaft]]\nbetween = [\"n{p}\", \"n{child}\"]\nstiffness = {k:e}\n"
                ));
            }
            Link::Gear(r) | Link::Mesh(r, _) => {
                // speed(parent)/speed(child) = r.
                let mut r = *r;
                if !(0.1..=10.0).contains(&(speed[*p] / r)) {
                    r = 1.0 / r;
                }
                if !(0.1..=10.0).contains(&(speed[*p] / r)) {
                    r = 1.0;
                }
                speed[child] = speed[*p] / r;
                s.push_str(&format!(
                    "[[gear]]\nbetween = [\"n{p}\", \"n{child}\"]\nratio = {r:e}\n"
                ));
                if let Link::Mesh(_, k) = link {
                    s.push_str(&format!("mesh_stiffness = {k:e}\n"));
                }
            }
        }
    }
    if let Some((hub, copies, j, k)) = &t.branch {
        for c in 0..*copies {
            let mut prev = format!("n{hub}");
            for (d, jd) in j.iter().enumerate() {
                let name = format!("b{c}_{d}");
                s.push_str(&format!("[[node]]\nname = \"{name}\"\ninertia = {jd:e}\n"));
                s.push_str(&format!(
                    "[[shaft]]\nbetween = [\"{prev}\", \"{name}\"]\nstiffness = {:e}\n",
                    k[d % k.len()]
                ));
                prev = name;
            }
        }
    }
    s
}

/// A tree proptest found on 2026-12-24 (shrunk): its first elastic mode (0.356 Hz,
/// lambda = 5.0) sits under stiffnesses of up to 1e9 N m/rad, so the FEM's inverse
/// iteration, shifted a relative 1e-10 below lambda, met an exactly zero pivot below
/// the factorization's rounding and returned an infinite vector ("a non-finite value
/// appeared in an FEM mode"). The TMM is the reference, to 1e-9 as in the proptest.
#[test]
fn fem_shapes_survive_a_shift_below_the_rounding_of_a_stiff_tree() {
    use Link::{Gear, Mesh, Shaft};
    let tree = Tree {
        inertia: vec![
            0.6612932858175992,
            41.92562293570057,
            0.2666517697546312,
            86.6147641066493,
            0.2943755201730888,
            34.80995444531659,
            20.79618782091186,
            0.11944172479106249,
            0.5513506910865305,
            5.805590285043748,
            2.3476141385644036,
            0.10236721159794053,
            0.12433463491703195,
            97.53744430574558,
            0.8869415051688458,
            23.324278337760994,
            1.5127473966993357,
            15.480003571893324,
            0.2140747495456387,
            0.606572130655444,
        ],
        links: vec![
            (0, Gear(0.1551875338239395)),
            (0, Shaft(12137.606205339764)),
            (2, Mesh(0.10053906368284814, 175117.47456512938)),
            (1, Gear(0.658866496698445)),
            (0, Shaft(218460.14983591315)),
            (3, Shaft(424946.46442474076)),
            (4, Shaft(8788134.964745821)),
            (3, Gear(0.15326988197777966)),
            (2, Shaft(6867612.9404319795)),
            (2, Shaft(99351.64135783563)),
            (4, Gear(0.6237760920651603)),
            (3, Gear(1.551922202785977)),
            (6, Gear(1.3861251941815784)),
            (2, Mesh(1.473402071913234, 33933.78600847987)),
            (7, Gear(2.153590425533333)),
            (0, Shaft(82870.35839483344)),
            (14, Gear(0.26527099155780776)),
            (4, Gear(0.3750476136820636)),
            (16, Shaft(3426080.6577427164)),
        ],
        branch: Some((
            11,
            2,
            vec![0.9327191482246945, 2.282401263857776, 1.4319858309959963],
            vec![2907915.8439841326, 46694.845914523925, 41475.87167741715],
        )),
    };
    if let Err(e) = tmm_matches_fem(&tree) {
        panic!("{e}");
    }
}

/// The TMM and FEM spectra of `tree` agree (see the proptest below).
fn tmm_matches_fem(tree: &Tree) -> Result<(), TestCaseError> {
    let m = model(&to_toml(tree));
    let all = m.nodes.len();
    let params = ModalParams {
        selection: Selection::Count(all),
        ..ModalParams::default()
    };
    let tmm = analysis::modes(&m, Method::Tmm, &params).unwrap();
    let fem = analysis::modes(&m, Method::Fem, &params).unwrap();
    prop_assert_eq!(tmm.modes.len(), fem.modes.len());
    let top = fem.modes.last().map_or(1.0, |m| m.frequency_hz);
    for (a, b) in tmm.modes.iter().zip(&fem.modes) {
        prop_assert_eq!(a.rigid, b.rigid);
        let err = (a.frequency_hz - b.frequency_hz).abs() / b.frequency_hz.max(1e-300);
        // Rigid modes are exactly 0 in both.
        prop_assert!(
            a.rigid || err < 1e-9,
            "TMM {} Hz vs FEM {} Hz (rel {:e}, top {} Hz)",
            a.frequency_hz,
            b.frequency_hz,
            err,
            top
        );
    }
    if let Some((_, copies, _, _)) = &tree.branch {
        // Identical branches: at least one frequency repeated copies-1 times.
        let f: Vec<f64> = tmm.modes.iter().map(|m| m.frequency_hz).collect();
        let max_run = f
            .windows(2)
            .fold((1, 1), |(run, best), w| {
                let r = if (w[1] - w[0]).abs() <= 1e-9 * w[1] {
                    run + 1
                } else {
                    1
                };
                (r, best.max(r))
            })
            .1;
        prop_assert!(
            max_run >= copies - 1,
            "expected a frequency repeated {} times",
            copies - 1
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1200, ..ProptestConfig::default() })]

    #[test]
    fn tmm_and_fem_agree_on_random_geared_trees(tree in tree_strategy()) {
        tmm_matches_fem(&tree)?;
    }
}

/// Trees of continuous shafts (distributed inertia) mixed with disks and
/// gears: the TMM is exact, the FEM refines to its 1e-4 target, so they must
/// agree within 1e-4 (the FEM's stated accuracy) on every requested mode,
/// which exercises the Wittrick-Williams pole count J0 on branched trees.
fn continuous_tree() -> impl Strategy<Value = String> {
    (2usize..10).prop_flat_map(|n| {
        (
            prop::collection::vec(log_uniform(0.01, 10.0), n),
            prop::collection::vec(
                (
                    any::<prop::sample::Index>(),
                    0u8..4,
                    log_uniform(1e4, 1e6),
                    log_uniform(0.05, 5.0),
                    log_uniform(0.5, 2.0),
                ),
                n - 1,
            ),
        )
            .prop_map(|(inertia, links)| {
                let mut s = String::from("[reference]\nnode = \"n0\"\nspeed = 50.0\n");
                for (i, j) in inertia.iter().enumerate() {
                    s.push_str(&format!("[[node]]\nname = \"n{i}\"\ninertia = {j:e}\n"));
                }
                for (c, (p, kind, k, js, r)) in links.iter().enumerate() {
                    let p = p.index(c + 1);
                    let child = c + 1;
                    if *kind == 0 {
                        s.push_str(&format!(
                            "[[gear]]\nbetween = [\"n{p}\", \"n{child}\"]\nratio = {r:e}\n"
                        ));
                    } else {
                        s.push_str(&format!(
                            "[[shaft]]\nbetween = [\"n{p}\", \"n{child}\"]\nstiffness = {k:e}\ninertia = {js:e}\n"
                        ));
                    }
                }
                s
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn tmm_and_refined_fem_agree_on_continuous_trees(toml in continuous_tree()) {
        let m = model(&toml);
        let params = ModalParams { selection: Selection::Count(8), ..ModalParams::default() };
        let tmm = analysis::modes(&m, Method::Tmm, &params).unwrap();
        let fem = analysis::modes(&m, Method::Fem, &params).unwrap();
        prop_assert_eq!(tmm.modes.len(), fem.modes.len());
        for (a, b) in tmm.modes.iter().zip(&fem.modes) {
            let err = (a.frequency_hz - b.frequency_hz).abs() / a.frequency_hz.max(1e-300);
            prop_assert!(a.rigid || err < 1e-4, "TMM {} vs FEM {} (rel {:e})", a.frequency_hz, b.frequency_hz, err);
            // Linear consistent-mass elements bound frequencies from above.
            prop_assert!(a.rigid || b.frequency_hz >= a.frequency_hz * (1.0 - 1e-12));
        }
    }
}
