//! Section aerodynamic coefficients: C81 tables (bilinear in angle of attack and
//! Mach number) or an analytic linear airfoil for closed-form checks.

use std::f64::consts::PI;
use std::sync::Arc;

/// Lift, drag and quarter-chord moment coefficients of a section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SectionCoefficients {
    /// Lift coefficient c_l.
    pub lift: f64,
    /// Drag coefficient c_d.
    pub drag: f64,
    /// Pitching-moment coefficient c_m (quarter chord, nose up positive).
    pub moment: f64,
}

/// One coefficient against angle of attack (rows) and Mach number (columns).
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientTable {
    /// Mach numbers, strictly ascending.
    pub mach: Vec<f64>,
    /// Angles of attack in rad, strictly ascending.
    pub alpha: Vec<f64>,
    /// `values[i * mach.len() + j]` at `alpha[i]`, `mach[j]`.
    pub values: Vec<f64>,
}

impl CoefficientTable {
    /// Bilinear interpolation; outside the table the nearest edge value is
    /// used (the Mach range is clamped, as rotorcraft codes do with C81 data).
    pub fn at(&self, alpha: f64, mach: f64) -> f64 {
        self.in_cell(bracket(&self.alpha, alpha), bracket(&self.mach, mach))
    }

    /// The bilinear value in the cell found by [`bracket`] on each axis.
    fn in_cell(&self, (i, ta): (usize, f64), (j, tm): (usize, f64)) -> f64 {
        let nm = self.mach.len();
        let v = |ii: usize, jj: usize| self.values[ii * nm + jj];
        let i1 = (i + 1).min(self.alpha.len() - 1);
        let j1 = (j + 1).min(nm - 1);
        let low = v(i, j) + tm * (v(i, j1) - v(i, j));
        let high = v(i1, j) + tm * (v(i1, j1) - v(i1, j));
        low + ta * (high - low)
    }
}

/// Index `i` and fraction `t` in [0, 1] with `x ~ grid[i] + t (grid[i+1] - grid[i])`, clamped.
fn bracket(grid: &[f64], x: f64) -> (usize, f64) {
    let n = grid.len();
    if n == 1 || x <= grid[0] {
        return (0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 2, 1.0);
    }
    let i = grid.partition_point(|&g| g <= x) - 1;
    (i, (x - grid[i]) / (grid[i + 1] - grid[i]))
}

/// An airfoil read from a C81 file.
#[derive(Clone, Debug, PartialEq)]
pub struct AirfoilTable {
    /// Name from the file's header (first 30 characters).
    pub name: String,
    /// Lift coefficient.
    pub lift: CoefficientTable,
    /// Drag coefficient.
    pub drag: CoefficientTable,
    /// Moment coefficient.
    pub moment: CoefficientTable,
    /// Lift and drag on the same (alpha, Mach) grid (as in most C81 files): one cell
    /// search serves both.
    lift_drag_shared: bool,
}

impl AirfoilTable {
    /// From the three coefficient tables.
    pub fn new(
        name: String,
        lift: CoefficientTable,
        drag: CoefficientTable,
        moment: CoefficientTable,
    ) -> Self {
        let lift_drag_shared = lift.alpha == drag.alpha && lift.mach == drag.mach;
        AirfoilTable {
            name,
            lift,
            drag,
            moment,
            lift_drag_shared,
        }
    }
}

/// Analytic section: `c_l = a (alpha - alpha_0)`, `c_d = d0 + d1 alpha + d2 alpha^2`,
/// constant `c_m`; no stall, no compressibility. For closed-form checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearAirfoil {
    /// Lift-curve slope a, 1/rad.
    pub lift_slope: f64,
    /// Zero-lift angle alpha_0, rad.
    pub zero_lift_angle: f64,
    /// Drag polynomial coefficients d0, d1 (1/rad), d2 (1/rad^2).
    pub drag: [f64; 3],
    /// Moment coefficient.
    pub moment: f64,
}

/// The aerodynamics of one section.
#[derive(Clone, Debug, PartialEq)]
pub enum Airfoil {
    /// C81 table (shared between segments that use the same file).
    Table(Arc<AirfoilTable>),
    /// Analytic linear airfoil.
    Linear(LinearAirfoil),
}

/// Wrap an angle into [-pi, pi).
pub fn wrap_angle(alpha: f64) -> f64 {
    (alpha + PI).rem_euclid(2.0 * PI) - PI
}

impl Airfoil {
    /// Coefficients at angle of attack `alpha` (rad, any value) and Mach number `mach`.
    pub fn coefficients(&self, alpha: f64, mach: f64) -> SectionCoefficients {
        match self {
            Airfoil::Table(t) => {
                let a = wrap_angle(alpha);
                SectionCoefficients {
                    lift: t.lift.at(a, mach),
                    drag: t.drag.at(a, mach),
                    moment: t.moment.at(a, mach),
                }
            }
            Airfoil::Linear(l) => SectionCoefficients {
                lift: l.lift_slope * (alpha - l.zero_lift_angle),
                drag: l.drag[0] + alpha * (l.drag[1] + alpha * l.drag[2]),
                moment: l.moment,
            },
        }
    }

    /// Lift and drag only (the rotor solution does not need c_m).
    #[inline]
    pub fn lift_drag(&self, alpha: f64, mach: f64) -> (f64, f64) {
        match self {
            Airfoil::Table(t) if t.lift_drag_shared => {
                // The cell search is most of a lookup (40 % of a performance map): once.
                let a = wrap_angle(alpha);
                let cell = (bracket(&t.lift.alpha, a), bracket(&t.lift.mach, mach));
                (
                    t.lift.in_cell(cell.0, cell.1),
                    t.drag.in_cell(cell.0, cell.1),
                )
            }
            Airfoil::Table(t) => {
                let a = wrap_angle(alpha);
                (t.lift.at(a, mach), t.drag.at(a, mach))
            }
            Airfoil::Linear(l) => (
                l.lift_slope * (alpha - l.zero_lift_angle),
                l.drag[0] + alpha * (l.drag[1] + alpha * l.drag[2]),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> CoefficientTable {
        // f(alpha, M) = 2 alpha + 3 M + 1 is reproduced exactly by bilinear interpolation.
        let mach = vec![0.0, 0.5, 1.0];
        let alpha = vec![-1.0, 0.0, 2.0];
        let values = alpha
            .iter()
            .flat_map(|&a| mach.iter().map(move |&m| 2.0 * a + 3.0 * m + 1.0))
            .collect();
        CoefficientTable {
            mach,
            alpha,
            values,
        }
    }

    #[test]
    fn bilinear_interpolation_is_exact_for_a_bilinear_function_and_clamps_outside() {
        let t = table();
        for &(a, m) in &[(-0.3, 0.2), (1.7, 0.9), (0.0, 0.5), (-1.0, 0.0), (2.0, 1.0)] {
            assert!((t.at(a, m) - (2.0 * a + 3.0 * m + 1.0)).abs() < 1e-14);
        }
        // Clamped: beyond the last Mach number and angle, the edge values.
        assert!((t.at(5.0, 3.0) - (2.0 * 2.0 + 3.0 + 1.0)).abs() < 1e-14);
        assert!((t.at(-5.0, -1.0) - (-2.0 + 1.0)).abs() < 1e-14);
    }

    #[test]
    fn one_cell_search_for_lift_and_drag_gives_the_separate_lookups() {
        // Drag on the same grid (c_d = (2 alpha + 3 M + 1)^2 at the nodes), and on another.
        let lift = table();
        let mut drag = table();
        drag.values.iter_mut().for_each(|v| *v *= *v);
        let mut other = table();
        other.alpha = vec![-1.0, 0.5, 2.0];
        let probes = [
            (-0.3, 0.2),
            (1.7, 0.9),
            (0.0, 0.5),
            (-1.0, 0.0),
            (5.0, 3.0),
            (7.0, -1.0),
        ];
        for drag in [drag, other] {
            let t = AirfoilTable::new("t".into(), lift.clone(), drag.clone(), table());
            assert_eq!(t.lift_drag_shared, drag.alpha == lift.alpha);
            let foil = Airfoil::Table(Arc::new(t));
            for &(a, m) in &probes {
                let w = wrap_angle(a);
                let (cl, cd) = foil.lift_drag(a, m);
                assert_eq!(cl.to_bits(), lift.at(w, m).to_bits());
                assert_eq!(cd.to_bits(), drag.at(w, m).to_bits());
            }
        }
    }

    #[test]
    fn angles_wrap_into_the_half_open_circle() {
        assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-14);
        assert!((wrap_angle(-PI) + PI).abs() < 1e-14);
        assert!((wrap_angle(0.25) - 0.25).abs() < 1e-15);
    }
}
