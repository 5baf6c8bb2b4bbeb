//! Blade torsion across a fan plot: the torsion pencils assembled once.
//!
//! The linear-element torsion stiffness is GJ plus the propeller moment
//! Omega^2 cos(2 pitch(r)) I_prop (`elements::rotor::torsion_matrices`), and
//! the mass does not depend on the speed, so K(Omega) = K(0) + Omega^2 K2
//! exactly; K2 = (K(Omega_ref) - K(0)) / Omega_ref^2 from two assemblies.
//! Each speed of the fan then forms its pencils in O(n) instead of
//! re-integrating every element (the assembly cost more than the Sturm
//! solve), and solves them as [`super::rotor::torsion_family`] does.

use super::rotor::{torsion_frequencies, torsion_pencil, TORSION_ELEMENTS};
use super::sturm::Tridiagonal;
use crate::elements::rotor::TorsionBeam;

/// One torsion mesh as K0 + Omega^2 K2 with its fixed mass.
struct Affine {
    at_rest: Tridiagonal,
    /// K2 diagonal and off-diagonal, per (rad/s)^2.
    k2_diagonal: Vec<f64>,
    k2_off: Vec<f64>,
}

impl Affine {
    fn new(beam: &TorsionBeam, reference_speed: f64, elements: usize) -> Affine {
        let at_rest = torsion_pencil(beam, 0.0, elements);
        let w2 = reference_speed * reference_speed;
        let (k2_diagonal, k2_off) = if w2 > 0.0 {
            let turning = torsion_pencil(beam, reference_speed, elements);
            let per = |a: &[f64], b: &[f64]| -> Vec<f64> {
                a.iter().zip(b).map(|(x, y)| (x - y) / w2).collect()
            };
            (
                per(&turning.k_diagonal, &at_rest.k_diagonal),
                per(&turning.k_off, &at_rest.k_off),
            )
        } else {
            (
                vec![0.0; at_rest.k_diagonal.len()],
                vec![0.0; at_rest.k_off.len()],
            )
        };
        Affine {
            at_rest,
            k2_diagonal,
            k2_off,
        }
    }

    fn at(&self, speed: f64) -> Tridiagonal {
        let w2 = speed * speed;
        let add = |a: &[f64], b: &[f64]| -> Vec<f64> {
            a.iter().zip(b).map(|(x, y)| x + w2 * y).collect()
        };
        Tridiagonal {
            k_diagonal: add(&self.at_rest.k_diagonal, &self.k2_diagonal),
            k_off: add(&self.at_rest.k_off, &self.k2_off),
            m_diagonal: self.at_rest.m_diagonal.clone(),
            m_off: self.at_rest.m_off.clone(),
        }
    }
}

/// The torsion pencils of one blade, both meshes, for every rotor speed.
pub(crate) struct TorsionFan {
    coarse: Affine,
    fine: Affine,
}

impl TorsionFan {
    /// Assemble `beam` at rest and at `reference_speed` (rad/s).
    pub(crate) fn new(beam: &TorsionBeam, reference_speed: f64) -> TorsionFan {
        TorsionFan {
            coarse: Affine::new(beam, reference_speed, TORSION_ELEMENTS),
            fine: Affine::new(beam, reference_speed, 2 * TORSION_ELEMENTS),
        }
    }

    /// [`super::rotor::torsion_family`] at rotor speed `speed` (rad/s).
    pub(crate) fn family(&self, speed: f64, limit: Option<f64>, count: usize) -> Vec<f64> {
        torsion_frequencies(&self.coarse.at(speed), &self.fine.at(speed), limit, count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The affine pencil equals a fresh assembly at another speed to
    /// rounding (the stiffness is exactly affine in Omega^2), and so do the
    /// frequencies. Tolerances: 1e-12 of the largest stiffness entry on the
    /// matrices (a few ulps through the difference K(Omega_ref) - K(0));
    /// 1e-10 relative on the frequencies, since an entry perturbation of
    /// eps ||K|| moves lambda_1 by up to eps lambda_max / lambda_1 (~1e5 on
    /// these meshes), and the Richardson step amplifies it (measured 1e-12).
    #[test]
    fn affine_pencil_matches_fresh_assembly() {
        let beam = TorsionBeam {
            radius: vec![0.5, 3.0, 5.5],
            rigidity: vec![8.0e4, 5.0e4, 3.0e4],
            inertia: vec![0.9, 0.6, 0.4],
            propeller: vec![0.8, 0.5, 0.35],
            pitch: vec![0.1, 0.05, -0.02],
            root_spring: Some(2.0e4),
        };
        let fan = TorsionFan::new(&beam, 27.0);
        for speed in [0.0, 20.0, 27.0, 31.0] {
            for (affine, n) in [
                (&fan.coarse, TORSION_ELEMENTS),
                (&fan.fine, 2 * TORSION_ELEMENTS),
            ] {
                let fresh = torsion_pencil(&beam, speed, n);
                let got = affine.at(speed);
                let scale = fresh.k_diagonal.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                for (x, y) in got.k_diagonal.iter().zip(&fresh.k_diagonal) {
                    assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
                }
                for (x, y) in got.k_off.iter().zip(&fresh.k_off) {
                    assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
                }
                assert_eq!(got.m_diagonal, fresh.m_diagonal);
            }
            let fast = fan.family(speed, None, 4);
            let exact = super::super::rotor::torsion_family(&beam, speed, None, 4);
            assert_eq!(fast.len(), 4);
            for (a, b) in fast.iter().zip(&exact) {
                assert!((a - b).abs() <= 1e-10 * b, "{a} vs {b}");
            }
        }
    }
}
