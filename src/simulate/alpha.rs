//! The generalized-alpha method for first-order systems (Jansen, Whiting & Hulbert 2000,
//! the first-order form of Chung & Hulbert 1993) and its closed-form spectral properties.
//!
//! For `E y' = f(y, t)` with step h, unknown rate `a = y'_{n+1}`:
//!
//! ```text
//! y_{n+1}      = y_n + h y'_n + gamma h (a - y'_n)
//! y'_{n+am}    = y'_n + alpha_m (a - y'_n)
//! y_{n+af}     = y_n + alpha_f (y_{n+1} - y_n)
//! E y'_{n+am}  = f(y_{n+af}, t_n + alpha_f h)
//! alpha_m = (3 - rho) / (2 (1 + rho)),  alpha_f = 1 / (1 + rho),  gamma = 1/2 + alpha_m - alpha_f
//! ```
//!
//! With this choice the method is second-order accurate and unconditionally stable on
//! linear problems, and both roots of its amplification matrix tend to `-rho` as
//! `|lambda h| -> infinity` (`rho = rho_inf`, 0..=1): `rho = 1` is the trapezoidal rule
//! (no numerical damping), `rho = 0` annihilates the highest frequencies in one step.
//! On `y' = lambda y` one step multiplies the physical component by the principal root
//! of [`characteristic`]; [`principal_root`] gives it, hence the numerical period error
//! and amplitude decay per step at any `omega h` (tested in `tests/simulate_integrator.rs`).

use rustfft::num_complex::Complex64;

/// The parameters of the method for one `rho_inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaParams {
    /// Spectral radius at infinity.
    pub rho_inf: f64,
    /// alpha_m.
    pub alpha_m: f64,
    /// alpha_f.
    pub alpha_f: f64,
    /// gamma.
    pub gamma: f64,
}

impl AlphaParams {
    /// Parameters for `rho_inf` in [0, 1] (clamped).
    pub fn new(rho_inf: f64) -> Self {
        let rho = rho_inf.clamp(0.0, 1.0);
        let alpha_m = (3.0 - rho) / (2.0 * (1.0 + rho));
        let alpha_f = 1.0 / (1.0 + rho);
        AlphaParams {
            rho_inf: rho,
            alpha_m,
            alpha_f,
            gamma: 0.5 + alpha_m - alpha_f,
        }
    }
}

/// Coefficients `[c2, c1, c0]` of the characteristic polynomial `c2 mu^2 + c1 mu + c0` of
/// one step on `y' = lambda y`, `z = lambda h`.
///
/// From the step equations in the state `(y, h y')`:
/// `det(R - mu L) = 0` with `L = [[1, -gamma], [-z af, am]]` and
/// `R = [[1, 1 - gamma], [z (1 - af), -(1 - am)]]`.
pub fn characteristic(p: &AlphaParams, z: Complex64) -> [Complex64; 3] {
    let (am, af, g) = (p.alpha_m, p.alpha_f, p.gamma);
    let one = Complex64::new(1.0, 0.0);
    [
        am * one - z * (g * af),
        (1.0 - 2.0 * am) * one - z * ((1.0 - g) * af + g * (1.0 - af)),
        -(1.0 - am) * one - z * ((1.0 - g) * (1.0 - af)),
    ]
}

/// Both roots of [`characteristic`], the principal one (nearest `exp(z)`) first.
pub fn roots(p: &AlphaParams, z: Complex64) -> [Complex64; 2] {
    let [a, b, c] = characteristic(p, z);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let r1 = (-b + disc) / (2.0 * a);
    let r2 = (-b - disc) / (2.0 * a);
    let e = z.exp();
    if (r1 - e).norm() <= (r2 - e).norm() {
        [r1, r2]
    } else {
        [r2, r1]
    }
}

/// The principal root: one step's factor on the physical mode `exp(lambda t)`.
pub fn principal_root(p: &AlphaParams, z: Complex64) -> Complex64 {
    roots(p, z)[0]
}

/// Numerical behaviour of an undamped mode of angular frequency `omega` at step `h`:
/// (relative period elongation `T_h / T - 1`, amplitude factor per period).
pub fn oscillator_errors(p: &AlphaParams, omega: f64, h: f64) -> (f64, f64) {
    let mu = principal_root(p, Complex64::new(0.0, omega * h));
    let phase = mu.arg();
    let steps_per_period = 2.0 * std::f64::consts::PI / (omega * h);
    (omega * h / phase - 1.0, mu.norm().powf(steps_per_period))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_tend_to_minus_rho_at_infinity_and_to_one_at_zero() {
        for rho in [0.0, 0.5, 0.8, 0.9, 1.0] {
            let p = AlphaParams::new(rho);
            // At rho = 0 the two roots meet at 0 and split as |z|^(-1/2):
            // z = -1e15 puts them within 3e-8 of the limit.
            let far = roots(&p, Complex64::new(-1e15, 0.0));
            for r in far {
                assert!(
                    (r.re + rho).abs() < 1e-6 && r.im.abs() < 1e-6,
                    "rho {rho}: {r}"
                );
            }
            let big_imag = roots(&p, Complex64::new(0.0, 1e15));
            assert!((big_imag[0].norm() - rho).abs() < 1e-6);
            let near = roots(&p, Complex64::new(0.0, 0.0));
            assert!((near[0] - 1.0).norm() < 1e-15);
            // Spurious root at z = 0: -(1 - am)/am.
            assert!((near[1].re + (1.0 - p.alpha_m) / p.alpha_m).abs() < 1e-15);
        }
    }

    #[test]
    fn second_order_accuracy_of_the_principal_root() {
        // |mu(z) - exp(z)| = O(z^3): halving z divides the local error by 8 (7.5..8.5).
        for rho in [0.6, 0.9, 1.0] {
            let p = AlphaParams::new(rho);
            let err = |x: f64| {
                let z = Complex64::new(-0.3 * x, x);
                (principal_root(&p, z) - z.exp()).norm()
            };
            let ratio = err(0.02) / err(0.01);
            assert!((7.5..8.5).contains(&ratio), "rho {rho}: ratio {ratio}");
        }
        // rho = 1 is the trapezoidal rule: mu = (1 + z/2) / (1 - z/2) exactly.
        let p = AlphaParams::new(1.0);
        let z = Complex64::new(-0.2, 0.7);
        let trap = (1.0 + z / 2.0) / (1.0 - z / 2.0);
        assert!((principal_root(&p, z) - trap).norm() < 1e-14);
    }
}
