//! Classical fourth-order Runge-Kutta step for fixed-size states, the
//! engine's own integrator (the drive-train simulator brings its own).

/// One RK4 step of `dx/dt = f(t, x)` from `(t, x)` over `h`.
pub fn rk4_step<const N: usize, E>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t: f64,
    x: &[f64; N],
    h: f64,
) -> Result<[f64; N], E> {
    let k1 = f(t, x)?;
    rk4_step_from(f, t, x, h, &k1)
}

/// One RK4 step when the first stage `k1 = f(t, x)` is already known.
pub fn rk4_step_from<const N: usize, E>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t: f64,
    x: &[f64; N],
    h: f64,
    k1: &[f64; N],
) -> Result<[f64; N], E> {
    let add = |x: &[f64; N], k: &[f64; N], s: f64| {
        let mut y = *x;
        for i in 0..N {
            y[i] += s * k[i];
        }
        y
    };
    let k2 = f(t + 0.5 * h, &add(x, k1, 0.5 * h))?;
    let k3 = f(t + 0.5 * h, &add(x, &k2, 0.5 * h))?;
    let k4 = f(t + h, &add(x, &k3, h))?;
    let mut y = *x;
    for i in 0..N {
        y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator_error(h: f64) -> f64 {
        // x'' = -x from (1, 0): exact (cos t, -sin t) at t = 2.
        let mut f = |_t: f64, x: &[f64; 2]| Ok::<_, ()>([x[1], -x[0]]);
        let steps = (2.0 / h).round() as usize;
        let mut x = [1.0, 0.0];
        for k in 0..steps {
            x = rk4_step(&mut f, k as f64 * h, &x, h).unwrap();
        }
        ((x[0] - 2.0_f64.cos()).powi(2) + (x[1] + 2.0_f64.sin()).powi(2)).sqrt()
    }

    #[test]
    fn fourth_order_convergence_on_the_harmonic_oscillator() {
        let (e1, e2) = (oscillator_error(0.1), oscillator_error(0.05));
        // Error ratio 2^4 = 16 for a fourth-order method; 14..18 allows the
        // higher-order terms at these step sizes.
        let ratio = e1 / e2;
        assert!(ratio > 14.0 && ratio < 18.0, "ratio {ratio}");
        assert!(e2 < 1e-6);
    }

    #[test]
    fn time_dependent_right_hand_side_is_integrated_exactly_for_cubics() {
        // x' = 3 t^2 -> x = t^3; RK4 is exact for polynomials of degree <= 3 in t
        // (Simpson's rule).
        let mut f = |t: f64, _x: &[f64; 1]| Ok::<_, ()>([3.0 * t * t]);
        let x = rk4_step(&mut f, 1.0, &[1.0], 0.5).unwrap();
        assert!((x[0] - 1.5_f64.powi(3)).abs() < 1e-14);
    }
}
