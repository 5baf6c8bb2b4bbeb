//! Radial quadrature stations of a blade: Gauss-Legendre points on each
//! interval between break points (root, airfoil segment ends, chord and twist
//! kinks, the tip-loss radius B, the tip), so that every interval's integrand
//! is smooth.

use super::rotor::RotorAero;
use crate::elements::rotating_beam::gauss::GaussRule;

/// One radial station.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Station {
    /// x = r/R.
    pub x: f64,
    /// Quadrature weight in x.
    pub weight: f64,
    /// Chord / R.
    pub chord: f64,
    /// Built-in twist, rad.
    pub twist: f64,
    /// Index of the airfoil.
    pub airfoil: usize,
    /// Whether the station carries lift (inboard of the tip-loss radius B).
    pub lifting: bool,
}

/// The stations of one blade for one tip-loss radius.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeGrid {
    /// Stations, root to tip.
    pub stations: Vec<Station>,
}

impl BladeGrid {
    /// Stations for `rotor` with lift inboard of `tip_b` (1 for no tip loss),
    /// about `points` in total (at least two per interval).
    pub fn new(rotor: &RotorAero, tip_b: f64, points: usize) -> Self {
        let x0 = rotor.root_cutout;
        let mut breaks: Vec<f64> = vec![x0, 1.0, tip_b.clamp(x0, 1.0)];
        breaks.extend(rotor.segments.iter().flat_map(|s| [s.from, s.to]));
        breaks.extend(rotor.chord.breaks());
        breaks.extend(rotor.twist.breaks());
        breaks.retain(|&b| b >= x0 && b <= 1.0);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let span = 1.0 - x0;
        let mut stations = Vec::with_capacity(points + 2 * breaks.len());
        for w in breaks.windows(2) {
            let (a, b) = (w[0], w[1]);
            let n = ((points as f64 * (b - a) / span).round() as usize).max(2);
            let rule = GaussRule::new(n);
            for (t, wt) in rule.nodes.iter().zip(&rule.weights) {
                let x = a + (b - a) * t;
                stations.push(Station {
                    x,
                    weight: (b - a) * wt,
                    chord: rotor.chord.at(x) / rotor.radius,
                    twist: rotor.twist.at(x),
                    airfoil: rotor.airfoil_index_at(x),
                    lifting: x < tip_b,
                });
            }
        }
        BladeGrid { stations }
    }
}
