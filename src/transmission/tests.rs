//! Transmission tests against closed forms: benchmarks.md B11 (Willis
//! ratios, the variator power of a generic 2-DOF power split), the
//! kinematic matrix of seed 002 eq. 5 derived by hand, and power balances.

use super::*;

fn no_inertia() -> PlanetaryInertia {
    PlanetaryInertia::default()
}

fn machine(name: &str, shaft: &str, efficiency: f64) -> Machine {
    Machine {
        name: name.into(),
        shaft: shaft.into(),
        gear_ratio: 1.0,
        max_torque: f64::INFINITY,
        max_speed: f64::INFINITY,
        max_power: f64::INFINITY,
        efficiency,
        time_constant: 0.0,
    }
}

fn split(arr: Arrangement, teeth: [[u32; 3]; 2], planets: [usize; 2], eta: f64) -> Transmission {
    let net = arr.network(teeth, planets).unwrap();
    let draft = Transmission::new(
        "cs",
        net.clone(),
        INPUT,
        OUTPUT,
        [600.0, 1.0],
        1.0e6,
        [0.5, 1.5],
        &[],
        vec![machine("A", VARIATOR_A, eta), machine("B", VARIATOR_B, eta)],
    )
    .unwrap();
    // Nominal output speed: the geometric mean of the mechanical points, so
    // that the range [0.5, 1.5] of nominal contains both.
    let mp: Vec<f64> = draft
        .mechanical_points()
        .into_iter()
        .map(|m| m.unwrap())
        .collect();
    let nominal = (mp[0] * mp[1]).sqrt();
    Transmission::new(
        "cs",
        net,
        INPUT,
        OUTPUT,
        [600.0, nominal],
        1.0e6,
        [0.5, 1.5],
        &[],
        vec![machine("A", VARIATOR_A, eta), machine("B", VARIATOR_B, eta)],
    )
    .unwrap()
}

/// Tooth counts used for every arrangement: stage 1 k = 78/30, stage 2 k = 100/20.
const TEETH: [[u32; 3]; 2] = [[30, 78, 24], [20, 100, 40]];

#[test]
fn b11_simple_planetary_ratios() {
    // benchmarks.md B11, k = 228/62: ring fixed -> w_s/w_c = 1 + k = 4.6774;
    // sun fixed -> w_r/w_c = (1+k)/k = 1.2719; carrier fixed -> w_s/w_r = -k.
    let p = Planetary::from_teeth("pg", ["s", "c", "r"], [62, 228, 83], 5, no_inertia()).unwrap();
    let k = 228.0 / 62.0;
    for (fixed, indep, dep, exact) in [
        ("r", "c", "s", 1.0 + k),
        ("s", "c", "r", (1.0 + k) / k),
        ("c", "r", "s", -k),
    ] {
        let net = Network::new(vec![p.clone()], vec![], &[fixed.to_string()]).unwrap();
        assert_eq!(net.degrees_of_freedom(), 1);
        let n = net.kinematic_matrix(&[net.shaft(indep).unwrap()]).unwrap();
        let got = n[net.shaft(dep).unwrap()][0];
        assert!(
            (got - exact).abs() < 1e-14 * exact.abs(),
            "{fixed} fixed: {got} vs {exact}"
        );
    }
    assert!((1.0 + k - 4.6774).abs() < 5e-5 && ((1.0 + k) / k - 1.2719).abs() < 5e-5);
    // planet spin with the carrier held: w_p = -w_s r_s / r_p = -62/83 w_s.
    assert!((p.planet_speed(1.0, 0.0) + 62.0 / 83.0).abs() < 1e-15);
}

#[test]
fn tooth_count_errors_name_the_fix() {
    let e =
        Planetary::from_teeth("pg", ["s", "c", "r"], [30, 80, 24], 3, no_inertia()).unwrap_err();
    assert!(
        e.to_string()
            .contains("z_ring = z_sun + 2 z_planet (e.g. ring = 78)"),
        "{e}"
    );
    let e =
        Planetary::from_teeth("pg", ["s", "c", "r"], [30, 78, 24], 5, no_inertia()).unwrap_err();
    assert!(e.to_string().contains("divisible by 5"), "{e}");
    let e = Planetary::from_radii("pg", ["s", "s", "r"], [1.0, 2.0], 3, no_inertia()).unwrap_err();
    assert!(e.to_string().contains("three different shafts"), "{e}");
}

#[test]
fn seed002_eq5_kinematic_matrix_is_derived_for_arrangement_b() {
    // Arrangement B is the module of seed 002 Fig. 10: suns on the input,
    // ring 1 on variator A (EM), carrier 1 = ring 2 on variator B (EG), carrier
    // 2 the output. By hand (Willis on each stage, r_c = (r_s + r_r)/2):
    //   w_r2 = -(r_s2/r_r2) w_s + (2 r_c2/r_r2) w_c2,
    //   w_r1 = -(r_s1 r_r2 + 2 r_c1 r_s2)/(r_r1 r_r2) w_s + 4 r_c1 r_c2/(r_r1 r_r2) w_c2.
    // (The printed denominator of row 2 is garbled by the OCR.)
    let net = Arrangement::B.network(TEETH, [3, 4]).unwrap();
    let n = net
        .kinematic_matrix(&[net.shaft(INPUT).unwrap(), net.shaft(OUTPUT).unwrap()])
        .unwrap();
    let (rs1, rr1, rs2, rr2) = (30.0, 78.0, 20.0, 100.0);
    let (rc1, rc2) = ((rs1 + rr1) / 2.0, (rs2 + rr2) / 2.0);
    let a = &n[net.shaft(VARIATOR_A).unwrap()];
    let b = &n[net.shaft(VARIATOR_B).unwrap()];
    let exact_b = [-rs2 / rr2, 2.0 * rc2 / rr2];
    let exact_a = [
        -(rs1 * rr2 + 2.0 * rc1 * rs2) / (rr1 * rr2),
        4.0 * rc1 * rc2 / (rr1 * rr2),
    ];
    for j in 0..2 {
        assert!((b[j] - exact_b[j]).abs() < 1e-14, "{b:?} vs {exact_b:?}");
        assert!((a[j] - exact_a[j]).abs() < 1e-14, "{a:?} vs {exact_a:?}");
    }
}

#[test]
fn every_arrangement_keeps_willis_power_balance_and_b11_variator_power() {
    for arr in Arrangement::ALL {
        let t = split(arr, TEETH, [3, 4], 1.0);
        let mp: Vec<f64> = t
            .mechanical_points()
            .into_iter()
            .map(|m| m.unwrap())
            .collect();
        let (t1, t2) = (mp[0].min(mp[1]), mp[0].max(mp[1]));
        assert!(t1 > 0.0 && t2 > t1, "{arr:?}: mechanical points {mp:?}");
        for i in 0..=40 {
            let rho = 0.5 + i as f64 * 0.025;
            let p = t.operating_point(rho).unwrap();
            // 1e-12: the Willis residual and each element's power sum are
            // rounding-level sums of O(1) terms.
            assert!(
                p.constraint_defect < 1e-12,
                "{arr:?} {rho}: Willis {}",
                p.constraint_defect
            );
            assert!(
                p.element_power_defect < 1e-12,
                "{arr:?} {rho}: element power {}",
                p.element_power_defect
            );
            // lossless: input power equals output power, DC link balanced
            assert!(
                (p.input_power - p.output_power).abs() < 1e-12 * p.output_power,
                "{arr:?} {rho}"
            );
            let dc: f64 = p.machines.iter().map(|m| m.electric_power).sum();
            assert!(
                dc.abs() < 1e-12 * p.output_power,
                "{arr:?} {rho}: DC link {dc}"
            );
            // benchmarks.md B11: P_var/P_in = (t - t1)(t2 - t)/((t2 - t1) t)
            let exact = (rho - t1) * (t2 - rho) / ((t2 - t1) * rho);
            assert!(
                (p.variator_fraction - exact).abs() < 1e-12,
                "{arr:?} {rho}: variator fraction {} vs {exact}",
                p.variator_fraction
            );
        }
    }
}

#[test]
fn spread_two_compound_split_needs_17_percent_variator_power() {
    // Arrangement A has mechanical points 1/(1+k1) and 1/(1+k2): k1 = 5 and
    // k2 = 2 give a spread of exactly 2. benchmarks.md B11: the variator
    // power peaks at t = sqrt(t1 t2) with (sqrt(phi) - 1)/(sqrt(phi) + 1) =
    // 0.17157 (Paschinger et al. 2017: about 17 %).
    let t = split(Arrangement::A, [[20, 100, 40], [30, 60, 15]], [4, 3], 1.0);
    let mp: Vec<f64> = t
        .mechanical_points()
        .into_iter()
        .map(|m| m.unwrap())
        .collect();
    assert!((mp[0].max(mp[1]) / mp[0].min(mp[1]) - 2.0).abs() < 1e-14);
    let peak = t.operating_point(1.0).unwrap(); // nominal = sqrt(t1 t2)
    let exact = (2f64.sqrt() - 1.0) / (2f64.sqrt() + 1.0);
    assert!(
        (peak.variator_fraction - exact).abs() < 1e-13,
        "{}",
        peak.variator_fraction
    );
    assert!((exact - 0.17157).abs() < 5e-6);
    // and it is the maximum over the range between the mechanical points
    let sweep = t.sweep(201).unwrap();
    let max = sweep
        .iter()
        .map(|p| p.variator_fraction)
        .fold(f64::MIN, f64::max);
    assert!(max <= exact + 1e-13);
}

#[test]
fn machine_losses_close_the_power_balance() {
    // eta = 0.945 (seed 003): the network is lossless, so
    // P_in - P_out = sum(P_electric - P_mechanical) over the machines, and the
    // DC link still balances (no battery).
    let t = split(Arrangement::C, TEETH, [3, 4], 0.945);
    for rho in [0.6, 0.9, 1.0, 1.3] {
        let p = t.operating_point(rho).unwrap();
        let losses: f64 = p
            .machines
            .iter()
            .map(|m| m.electric_power - m.mechanical_power)
            .sum();
        let dc: f64 = p.machines.iter().map(|m| m.electric_power).sum();
        assert!(dc.abs() < 1e-9 * p.output_power, "{rho}: {dc}");
        assert!(((p.input_power - p.output_power) - losses).abs() < 1e-9 * p.output_power);
        assert!(losses >= 0.0 && p.input_power >= p.output_power);
        // at a mechanical point no power goes through the variators
    }
    let mp = t.mechanical_points()[0].unwrap();
    let p = t.operating_point(mp).unwrap();
    assert!(
        p.variator_power < 1e-9 * p.output_power,
        "{}",
        p.variator_power
    );
    assert!((p.input_power - p.output_power).abs() < 1e-9 * p.output_power);
}

#[test]
fn bad_networks_and_unreachable_ratios_are_refused() {
    // stage 2's sun left uncoupled from the input: 5 shafts, 2 Willis rows, 3 DOF
    let s1 = Planetary::from_teeth(
        "stage 1",
        [INPUT, OUTPUT, VARIATOR_A],
        TEETH[0],
        3,
        no_inertia(),
    )
    .unwrap();
    let s2 = Planetary::from_teeth(
        "stage 2",
        ["sun 2", OUTPUT, VARIATOR_B],
        TEETH[1],
        4,
        no_inertia(),
    )
    .unwrap();
    let net = Network::new(vec![s1, s2], vec![], &[]).unwrap();
    let e = Transmission::new(
        "x",
        net,
        INPUT,
        OUTPUT,
        [1.0, 1.0],
        1.0,
        [0.7, 1.1],
        &[],
        vec![machine("A", VARIATOR_A, 1.0), machine("B", VARIATOR_B, 1.0)],
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            TransmissionError::DegreesOfFreedom {
                dof: 3,
                expected: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("add the missing couplings"), "{e}");
    // shaft limit: the output may not exceed 1.2 x its nominal speed
    let mut t = split(Arrangement::D, TEETH, [3, 4], 1.0);
    t.shaft_limits[t.output] = Some(1.2 * t.nominal_output_speed);
    assert!(t.checked_point(1.1).is_ok());
    let e = t.checked_point(1.3).unwrap_err();
    assert!(
        e.to_string().contains("shaft `output`") && e.to_string().contains("above its limit"),
        "{e}"
    );
    assert!(t.operating_point(-0.5).is_err());
}
