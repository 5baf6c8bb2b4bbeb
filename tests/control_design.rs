//! Drive-train LQR (`control::drive_train`): steady state of the closed
//! loop by the matrix exponential against the pre-gain and feed-forward
//! formulas, equal machine torques against the penalty limit, and the speed
//! schedule on the UH-60A elastic-blade model.

use rotordrive::analysis::{self, BladeMotion, Method, ModalParams, RotorSymmetry, Selection};
use rotordrive::assembly::linear::{linearize, LinearModel, LinearParams};
use rotordrive::control::drive_train::{
    closed_loop_step, damping_ratio, design, poles, schedule, Design, DesignSpec,
    ScheduledController,
};
use rotordrive::control::{lqr, Eigenvalue};
use rotordrive::model::Model;

fn load(path: &str) -> Model {
    rotordrive::input::load_file(format!("{}/{path}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("{e}"))
}

fn lin(m: &Model, inputs: &[&str], speed: f64) -> LinearModel {
    linearize(
        m,
        &LinearParams {
            speed,
            inputs: inputs.iter().map(|s| s.to_string()).collect(),
            disturbances: vec!["hub".into()],
            ..LinearParams::default()
        },
    )
    .unwrap_or_else(|e| panic!("{e}"))
}

fn spec(m: &Model, equal: bool) -> DesignSpec {
    DesignSpec {
        target_mode: 1,
        target_weight: 1.0,
        other_weight: 1e-3,
        speed_weight: 1e-2,
        input_weight: 1e-2,
        equal_inputs: equal,
        tracked: vec![m.node_id("hub").unwrap()],
        max_frequency_ratio: 10.0,
    }
}

/// Slowest closed-loop decay rate (excluding the rigid angle's exact 0).
fn slowest_rate(d: &Design) -> f64 {
    let big = d
        .closed_poles
        .iter()
        .fold(0.0_f64, |s, p| s.max(p.re.hypot(p.im)));
    d.closed_poles
        .iter()
        // The rigid angle's exact 0 comes out of the eigen solver as ~1e-8.
        .filter(|p| p.re.hypot(p.im) > 1e-6 * big)
        .filter(|p| -p.re > 1e-6 * p.re.hypot(p.im))
        .map(|p| -p.re)
        .fold(f64::INFINITY, f64::min)
}

fn hub_speed(m: &Model, l: &LinearModel, x: &[f64]) -> f64 {
    let row = l.node_speed_row(m.node_id("hub").unwrap()).unwrap();
    row.iter().zip(x).map(|(a, b)| a * b).sum()
}

#[test]
fn reference_and_disturbance_steps_settle_without_error() {
    let m = load("models/uh60a.toml");
    let l = lin(&m, &["main_gearbox"], 1.0);
    // Every controllable mode in the design (mode 5 is 21.6 x the target):
    // a mode left out stays undamped and, excited by the machine torque,
    // would never settle.
    let d = design(
        &l,
        &DesignSpec {
            max_frequency_ratio: 100.0,
            ..spec(&m, false)
        },
    )
    .unwrap();
    assert!(d.residual_modes.is_empty());
    // No unstable pole. (The rigid angle's 0 and the antisymmetric engine
    // mode, which no gearbox torque reaches, stay on the imaginary axis; the
    // steps below do not excite that mode.) 1e-8 of the largest pole: the
    // eigen solver's rounding.
    let big = d
        .closed_poles
        .iter()
        .fold(0.0_f64, |s, p| s.max(p.re.hypot(p.im)));
    assert!(
        d.closed_poles.iter().all(|p| p.re < 1e-8 * big),
        "{:?}",
        d.closed_poles
    );
    assert_eq!(d.uncontrollable_modes, vec![4]);
    // 40 time constants of the slowest pole: e^-40 ~ 4e-18 of the transient left.
    let t = 40.0 / slowest_rate(&d);
    // Reference step r = 1 rad/s on the hub speed, no disturbance.
    let x = closed_loop_step(&l, &d, &[1.0], &[0.0], t);
    let y = hub_speed(&m, &l, &x);
    // 1e-5: the exponential of [[A_cl, g], [0, 0]] T with |A_cl T| ~ 1e6
    // takes ~30 squarings; the measured error is 4.3e-6.
    assert!((y - 1.0).abs() < 1e-5, "reference step: hub speed {y}");
    // Disturbance step of 1 kN m on the hub with the feed-forward: no error.
    let x = closed_loop_step(&l, &d, &[0.0], &[1000.0], t);
    let y = hub_speed(&m, &l, &x);
    assert!(
        y.abs() < 1e-8,
        "disturbance step with feed-forward: hub speed {y}"
    );
    // Without the feed-forward the same step leaves an error (the test can fail).
    let mut no_ff = d.clone();
    no_ff.feed_forward = vec![vec![0.0]];
    let x = closed_loop_step(&l, &no_ff, &[0.0], &[1000.0], t);
    assert!(
        hub_speed(&m, &l, &x).abs() > 1e-3,
        "feed-forward had no effect"
    );
    // Independent check of that steady state: at constant speed the net
    // external power on a free drive train is zero, s_gb u + s_hub d = 0
    // (speed ratios; the rigid mode r = s has r^T K = r^T D = 0).
    let s_gb = m.speed_ratio[m.node_id("main_gearbox").unwrap()];
    let s_hub = m.speed_ratio[m.node_id("hub").unwrap()];
    let u = |x: &[f64], r: f64, dist: f64| -> f64 {
        -d.k[0].iter().zip(x).map(|(k, x)| k * x).sum::<f64>() + d.pre_gain[0][0] * r
            - d.feed_forward[0][0] * dist
    };
    let x = closed_loop_step(&l, &d, &[0.0], &[1000.0], t);
    // 1e-8 of the disturbance torque, as above.
    assert!((s_gb * u(&x, 0.0, 1000.0) + s_hub * 1000.0).abs() < 1e-8 * 1000.0 * s_hub.abs());
    let x = closed_loop_step(&l, &d, &[1.0], &[0.0], t);
    // After the reference step u = -K x + N r is a difference of O(N r)
    // terms, so the exponential's error on x (the 1e-5 admitted for y above)
    // carries over: 1e-5 of N r. Measured 4.7e-6 absolute (4e-8 of N); a
    // 1e-14 change in K (rounding in the CARE) moved it from below 1e-8 N.
    assert!(u(&x, 1.0, 0.0).abs() < 1e-5 * d.pre_gain[0][0].abs());
}

#[test]
fn equal_torques_are_the_limit_of_a_large_difference_penalty() {
    // Two machines, on the combining gearbox and the tail-rotor drive: the
    // shared torque u = 1 v against R + rho (u1 - u2)^2 for rho -> inf.
    let m = load("models/uh60a.toml");
    let l = lin(&m, &["main_gearbox", "tail_rotor"], 1.0);
    let equal = design(&l, &spec(&m, true)).unwrap();
    assert_eq!(equal.k[0], equal.k[1], "shared torque: identical gain rows");
    let two = spec(&m, false);
    let free = design(&l, &two).unwrap();
    assert_eq!(free.uncontrollable_modes, equal.uncontrollable_modes);
    let z = &free.reduced;
    let r = 1e-2;
    let kz_equal = &equal.reduced.k[0];
    let gap = |k: &[Vec<f64>]| -> f64 {
        let scale = kz_equal.iter().fold(0.0_f64, |s, x| s.max(x.abs()));
        k.iter()
            .flat_map(|row| row.iter().zip(kz_equal).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max)
            / scale
    };
    let penalised = |rho: f64| {
        let rr = vec![vec![r + rho, -rho], vec![-rho, r + rho]];
        lqr(&z.a, &z.b, &z.q, &rr).unwrap().k
    };
    // Unpenalised the two machines differ a lot; the penalty closes the gap
    // like r/rho (1e-6 relative at rho = 1e6 r, plus the CARE's 1e-12).
    assert!(gap(&penalised(0.0)) > 1e-2);
    let g6 = gap(&penalised(1e6 * r));
    let g8 = gap(&penalised(1e8 * r));
    assert!(g6 < 1e-4 && g8 < 1e-6, "{g6} {g8}");
}

#[test]
fn scheduled_design_damps_the_collective_lag_mode_at_every_speed() {
    // uh60a_elastic.toml, machine torque on the combining gearbox (the
    // variator shaft of architecture 1: one compound split after the bevel),
    // aerodynamic torque disturbance on the hub, hub speed tracked. Target:
    // mode 1, the collective lag / drive-train mode RD_L1 (2.29 Hz at 100 %).
    let m = load("models/uh60a_elastic.toml");
    let params = LinearParams {
        inputs: vec!["main_gearbox".into()],
        disturbances: vec!["hub".into()],
        ..LinearParams::default()
    };
    let speeds: Vec<f64> = (0..9).map(|i| 0.70 + 0.05 * i as f64).collect();
    let points = schedule(&m, &params, &spec(&m, false), &speeds).unwrap();
    let mut last_hz = 0.0;
    for p in &points {
        let (open, closed) = (p.design.open_target, p.design.closed_target);
        let hz = open.im / (2.0 * std::f64::consts::PI);
        // The centrifugal stiffening raises RD_L1 with speed (1.79 -> 2.46 Hz).
        assert!(
            hz > last_hz && (1.7..2.6).contains(&hz),
            "speed {}: {hz} Hz",
            p.speed
        );
        last_hz = hz;
        // The model is undamped: open loop exactly on the imaginary axis.
        assert_eq!(damping_ratio(open), 0.0, "speed {}", p.speed);
        assert!(damping_ratio(closed) > 0.1, "speed {}: {closed:?}", p.speed);
    }
    // Gains interpolated between the scheduled speeds: the full closed loop
    // at the midpoints still damps every pole between 1 and 4 Hz (where
    // RD_L1 lives over the range and no other mode does).
    let ctl = ScheduledController::new(&points).unwrap();
    for w in speeds.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let l = linearize(
            &m,
            &LinearParams {
                speed: mid,
                ..params.clone()
            },
        )
        .unwrap();
        let ns = l.a.len();
        let mut k = vec![vec![0.0; ns]; 1];
        for (j, kj) in k[0].iter_mut().enumerate() {
            let mut x = vec![0.0; ns];
            x[j] = 1.0;
            let mut u = [0.0];
            ctl.control(mid, &x, &mut u);
            *kj = -u[0];
        }
        let acl: Vec<Vec<f64>> = (0..ns)
            .map(|i| (0..ns).map(|j| l.a[i][j] - l.b[i][0] * k[0][j]).collect())
            .collect();
        let band: Vec<Eigenvalue> = poles(&acl)
            .unwrap()
            .into_iter()
            .filter(|p| {
                p.im > 0.0
                    && (1.0..4.0).contains(&(p.re.hypot(p.im) / (2.0 * std::f64::consts::PI)))
            })
            .collect();
        assert!(!band.is_empty(), "speed {mid}: no pole in 1-4 Hz");
        for p in band {
            assert!(damping_ratio(p) > 0.1, "speed {mid}: {p:?}");
        }
    }
}

/// Every pole of the full model (the `control-design` JSON's `open_poles` and
/// `closed_poles`) on the UH-60A elastic model with 80 blade elements, where
/// the blade mesh's modes reach 4e6 rad/s. The model is dissipative, so no
/// open-loop pole may lie right of the axis, and the design stabilizes what it
/// keeps and leaves the rest at their open-loop poles: no closed-loop pole
/// either. The bound is rounding of the modal state matrix, 1e-14 of the
/// largest |pole| (eigenvalues of raw A put open poles at Re = +2e4 /s here).
/// The low open poles (undamped: +-i w) against the TMM's collective modes
/// (`analysis::modes`), and the design's targeted closed-loop pole (from the
/// reduced model) among the full ones.
#[test]
fn full_poles_of_a_fine_blade_mesh_stay_left_of_the_axis() {
    let m = load("models/uh60a_elastic.toml");
    let l = linearize(
        &m,
        &LinearParams {
            inputs: vec!["main_gearbox".into()],
            blade_elements: 80,
            ..LinearParams::default()
        },
    )
    .unwrap();
    let d = design(&l, &spec(&m, true)).unwrap();
    let big = d
        .open_poles
        .iter()
        .fold(0.0_f64, |s, p| s.max(p.re.hypot(p.im)));
    assert!(big > 1e6, "the mesh is fine: largest |pole| {big}");
    for (name, set) in [("open", &d.open_poles), ("closed", &d.closed_poles)] {
        let worst = set.iter().fold(f64::MIN, |s, p| s.max(p.re));
        assert!(worst < 1e-14 * big, "{name} loop: a pole at Re = {worst}");
    }
    let low = |p: &[Eigenvalue]| -> Vec<f64> {
        let mut w: Vec<f64> = p
            .iter()
            .filter(|p| p.im > 0.0)
            .map(|p| p.re.hypot(p.im))
            .collect();
        w.sort_by(f64::total_cmp);
        w.truncate(20);
        w
    };
    // The TMM's exact blade against the linear model's 80 cubic elements on the
    // 46-station blade: 2e-5 (measured 5e-6 on RD_L3). The eigenvalues of raw A
    // were 0.8 % off on RD_L1 (14.302 rad/s against 14.419).
    let params = ModalParams {
        selection: Selection::MaxFrequency(50.0),
        ..ModalParams::default()
    };
    let tmm: Vec<f64> = analysis::modes(&m, Method::Tmm, &params)
        .unwrap()
        .modes
        .iter()
        .filter(|x| !x.rigid && x.kind.symmetry != Some(RotorSymmetry::Cyclic))
        .filter(|x| {
            !matches!(
                x.kind.blade_motion,
                Some(BladeMotion::Flap | BladeMotion::Torsion)
            )
        })
        .map(|x| 2.0 * std::f64::consts::PI * x.frequency_hz)
        .collect();
    assert_eq!(
        tmm.len(),
        6,
        "RD_L1, RD_TR, RD_L2, RD_E, RD_L3, RD_main_gearbox"
    );
    for (a, b) in low(&d.open_poles).iter().zip(&tmm) {
        assert!((a / b - 1.0).abs() < 2e-5, "{a} against the TMM's {b}");
    }
    let t = d.closed_target;
    let nearest = d
        .closed_poles
        .iter()
        .map(|p| (p.re - t.re).hypot(p.im - t.im))
        .fold(f64::INFINITY, f64::min);
    assert!(
        nearest < 1e-9 * t.re.hypot(t.im),
        "targeted pole {t:?}: {nearest}"
    );
}
