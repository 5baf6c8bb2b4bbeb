//! A drive shaft as stations (points where something happens) joined by
//! uniform spans, with the degree-of-freedom numbering shared by the
//! dynamic-stiffness count and the finite-element check.

use crate::model::drive_shaft::{DriveShaft, Restraint};

/// Everything acting at one point of the shaft.
#[derive(Clone, Debug)]
pub struct Station {
    /// Position, m.
    pub x: f64,
    /// Summed radial springs, N/m (rigid supports are in `radial_rigid`).
    pub radial_spring: f64,
    /// A rigid radial support is here.
    pub radial_rigid: bool,
    /// Summed tilt springs, N m/rad.
    pub tilt_spring: f64,
    /// A rigid tilt support is here.
    pub tilt_rigid: bool,
    /// Lumped mass, kg.
    pub mass: f64,
    /// Diametral inertia, kg m^2.
    pub diametral_inertia: f64,
    /// Coupling angular stiffness (0 = hinge), if a coupling is here.
    pub coupling: Option<f64>,
}

/// A uniform piece between two consecutive stations.
#[derive(Clone, Copy, Debug)]
pub struct Span {
    /// Length, m.
    pub length: f64,
    /// E I, N m^2.
    pub ei: f64,
    /// Mass per length, kg/m.
    pub mass_per_length: f64,
}

/// Degrees of freedom of one station; `None` where held rigidly.
#[derive(Clone, Copy, Debug)]
pub struct StationDofs {
    /// Deflection.
    pub y: Option<usize>,
    /// Slope on the left side (the side bearings and masses act on).
    pub theta_left: Option<usize>,
    /// Slope on the right side (differs from the left only at a coupling).
    pub theta_right: Option<usize>,
}

/// Stations, spans and DOF numbering of one shaft.
#[derive(Clone, Debug)]
pub struct Layout {
    /// Stations from x = 0 to x = L (at least two).
    pub stations: Vec<Station>,
    /// `stations.len() - 1` spans.
    pub spans: Vec<Span>,
    /// DOFs of each station.
    pub dofs: Vec<StationDofs>,
    /// Number of station DOFs.
    pub dof_count: usize,
    /// Total length, m.
    pub length: f64,
}

impl Layout {
    /// Build the layout; positions closer than 1e-9 L are one station.
    pub fn new(shaft: &DriveShaft) -> Self {
        let length = shaft.length();
        let snap = 1e-9 * length;
        let mut xs = vec![0.0];
        let mut x = 0.0;
        for s in &shaft.segments {
            x += s.length;
            xs.push(x);
        }
        xs.extend(shaft.bearings.iter().map(|b| b.position));
        xs.extend(shaft.masses.iter().map(|m| m.position));
        xs.extend(shaft.couplings.iter().map(|c| c.position));
        xs.sort_by(f64::total_cmp);
        xs.dedup_by(|a, b| (*a - *b).abs() <= snap);
        let at = |p: f64| {
            xs.iter()
                .position(|&s| (s - p).abs() <= snap)
                .unwrap_or(xs.len() - 1)
        };
        let mut stations: Vec<Station> = xs
            .iter()
            .map(|&x| Station {
                x,
                radial_spring: 0.0,
                radial_rigid: false,
                tilt_spring: 0.0,
                tilt_rigid: false,
                mass: 0.0,
                diametral_inertia: 0.0,
                coupling: None,
            })
            .collect();
        for b in &shaft.bearings {
            let s = &mut stations[at(b.position)];
            match b.radial {
                Restraint::Free => {}
                Restraint::Spring(k) => s.radial_spring += k,
                Restraint::Rigid => s.radial_rigid = true,
            }
            match b.tilt {
                Restraint::Free => {}
                Restraint::Spring(k) => s.tilt_spring += k,
                Restraint::Rigid => s.tilt_rigid = true,
            }
        }
        for m in &shaft.masses {
            let s = &mut stations[at(m.position)];
            s.mass += m.mass;
            s.diametral_inertia += m.diametral_inertia;
        }
        for c in &shaft.couplings {
            let s = &mut stations[at(c.position)];
            // Two couplings at one point act in series.
            s.coupling = Some(match s.coupling {
                None => c.angular_stiffness,
                Some(k) if k == 0.0 || c.angular_stiffness == 0.0 => 0.0,
                Some(k) => k * c.angular_stiffness / (k + c.angular_stiffness),
            });
        }
        let mut bounds = Vec::with_capacity(shaft.segments.len());
        let mut end = 0.0;
        for s in &shaft.segments {
            end += s.length;
            bounds.push(end);
        }
        let spans = xs
            .windows(2)
            .map(|w| {
                let mid = 0.5 * (w[0] + w[1]);
                let i = bounds
                    .iter()
                    .position(|&b| mid < b)
                    .unwrap_or(bounds.len() - 1);
                let seg = &shaft.segments[i];
                Span {
                    length: w[1] - w[0],
                    ei: seg.bending_stiffness,
                    mass_per_length: seg.mass_per_length,
                }
            })
            .collect();
        let mut next = 0;
        let mut take = |free: bool| {
            free.then(|| {
                next += 1;
                next - 1
            })
        };
        let dofs = stations
            .iter()
            .map(|s| {
                let y = take(!s.radial_rigid);
                let theta_left = take(!s.tilt_rigid);
                let theta_right = if s.coupling.is_some() {
                    take(true)
                } else {
                    theta_left
                };
                StationDofs {
                    y,
                    theta_left,
                    theta_right,
                }
            })
            .collect();
        Layout {
            stations,
            spans,
            dofs,
            dof_count: next,
            length,
        }
    }

    /// DOFs (y_0, theta_0, y_1, theta_1) of span `i`.
    pub fn span_dofs(&self, i: usize) -> [Option<usize>; 4] {
        let (a, b) = (self.dofs[i], self.dofs[i + 1]);
        [a.y, a.theta_right, b.y, b.theta_left]
    }

    /// Zero-frequency (mechanism) modes per plane: rigid pieces between
    /// hinges, each a line y = a + b (x - x_0), less the rank of what holds
    /// them (a bearing fixes y, a tilt restraint the slope, a hinge joins
    /// the deflections of its two pieces). Rank by elimination with partial
    /// pivoting on positions scaled by L.
    pub fn rigid_body_modes(&self) -> usize {
        let mut part = 0;
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let hinges = self
            .stations
            .iter()
            .filter(|s| s.coupling == Some(0.0))
            .count();
        let n = 2 * (hinges + 1);
        let line = |p: usize, x: f64| {
            let mut r = vec![0.0; n];
            r[2 * p] = 1.0;
            r[2 * p + 1] = x / self.length;
            r
        };
        for s in &self.stations {
            if s.radial_rigid || s.radial_spring > 0.0 {
                rows.push(line(part, s.x));
            }
            if s.tilt_rigid || s.tilt_spring > 0.0 {
                let mut r = vec![0.0; n];
                r[2 * part + 1] = 1.0;
                rows.push(r);
            }
            if s.coupling == Some(0.0) {
                let mut r = line(part, s.x);
                let right = line(part + 1, s.x);
                for (a, b) in r.iter_mut().zip(&right) {
                    *a -= b;
                }
                rows.push(r);
                part += 1;
            }
        }
        n - rank(rows, n)
    }
}

fn rank(mut rows: Vec<Vec<f64>>, n: usize) -> usize {
    let mut rank = 0;
    for c in 0..n {
        let Some(p) =
            (rank..rows.len()).max_by(|&i, &j| rows[i][c].abs().total_cmp(&rows[j][c].abs()))
        else {
            break;
        };
        if rows[p][c].abs() < 1e-9 {
            continue;
        }
        rows.swap(p, rank);
        let pivot = rows[rank].clone();
        for row in rows.iter_mut().skip(rank + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
        rank += 1;
    }
    rank
}
