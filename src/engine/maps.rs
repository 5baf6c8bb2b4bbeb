//! Component maps read from CSV tables: the compressor on beta lines
//! (Kurzke's auxiliary coordinate, seed 003) with surge and choke lines, and
//! the power turbine on a speed x pressure-ratio grid.
//!
//! Layouts (docs/engine.md): `#` starts a comment line; the first other line
//! is the header, then one row per map point, grouped by speed line.
//!
//! * compressor: `speed,beta,flow,pressure_ratio,efficiency`, every speed line
//!   with the same beta values from 0 (choke line) to 1 (surge line);
//! * power turbine: `speed,pressure_ratio,flow,efficiency`, every speed line
//!   with the same pressure ratios.
//!
//! Values are map units (scaled to the design point by the engine). Lookups
//! interpolate linearly; outside the table they extrapolate from the edge
//! segment and say so in [`OffMap`], so a transient can report surge or
//! choke as an event instead of failing.

use super::axis::Axis;
use super::error::EngineError;

/// Where a lookup left the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum OffMap {
    /// Beyond the surge line (beta > 1).
    Surge,
    /// Beyond the choke line (beta < 0).
    Choke,
    /// Corrected speed below the lowest speed line.
    SpeedBelow,
    /// Corrected speed above the highest speed line.
    SpeedAbove,
    /// Pressure ratio outside the turbine table.
    PressureRatio,
}

/// One point of the compressor map, in map units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompressorPoint {
    /// Beta-line coordinate (0 choke, 1 surge).
    pub beta: f64,
    /// Corrected flow.
    pub flow: f64,
    /// Total pressure ratio.
    pub pressure_ratio: f64,
    /// Isentropic efficiency.
    pub efficiency: f64,
    /// Set when the point is extrapolated.
    pub off_map: Option<OffMap>,
}

/// Compressor map on beta lines.
#[derive(Clone, Debug, PartialEq)]
pub struct CompressorMap {
    speeds: Axis,
    betas: Axis,
    flow: Vec<Vec<f64>>,
    pressure_ratio: Vec<Vec<f64>>,
    efficiency: Vec<Vec<f64>>,
}

/// Power-turbine map on a speed x pressure-ratio grid.
#[derive(Clone, Debug, PartialEq)]
pub struct TurbineMap {
    speeds: Axis,
    pressure_ratios: Axis,
    flow: Vec<Vec<f64>>,
    efficiency: Vec<Vec<f64>>,
}

fn lerp(a: f64, b: f64, w: f64) -> f64 {
    a + (b - a) * w
}

/// Bilinear interpolation of table `m` ([speed][second]) in cell (i, j) with weights
/// `ws` (speed) and `w` (second coordinate).
#[inline]
fn bilinear(m: &[Vec<f64>], (i, ws): (usize, f64), (j, w): (usize, f64)) -> f64 {
    let (lo, hi) = (&m[i][j..j + 2], &m[i + 1][j..j + 2]);
    lerp(lerp(lo[0], lo[1], w), lerp(hi[0], hi[1], w), ws)
}

impl CompressorMap {
    /// Read and check a compressor map file.
    pub fn from_file(path: &str) -> Result<Self, EngineError> {
        let text = std::fs::read_to_string(path).map_err(|source| EngineError::Io {
            path: path.to_string(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// Parse and check compressor map text; `path` names it in messages.
    pub fn parse(path: &str, text: &str) -> Result<Self, EngineError> {
        let columns = ["speed", "beta", "flow", "pressure_ratio", "efficiency"];
        let rows = read_table(path, text, &columns)?;
        let grid = Grid::build(path, &rows, "beta")?;
        let map = CompressorMap {
            speeds: Axis::new(grid.speeds),
            betas: Axis::new(grid.second),
            flow: grid.values[0].clone(),
            pressure_ratio: grid.values[1].clone(),
            efficiency: grid.values[2].clone(),
        };
        map.check(path, &grid.lines)?;
        Ok(map)
    }

    fn check(&self, path: &str, lines: &[Vec<usize>]) -> Result<(), EngineError> {
        let fail = |line: usize, message: String, help: &str| EngineError::Map {
            path: path.to_string(),
            line,
            message,
            help: help.to_string(),
        };
        if self.betas[0] != 0.0 || *self.betas.last().unwrap_or(&0.0) != 1.0 {
            return Err(fail(
                lines[0][0],
                "beta values must run from 0 (choke line) to 1 (surge line)".into(),
                "rescale the beta column so that the first point of each speed line is 0 and the last 1",
            ));
        }
        for (i, (s, line)) in self.speeds.iter().zip(lines).enumerate() {
            for (j, &at) in line.iter().enumerate() {
                let (pr, w, eta) = (
                    self.pressure_ratio[i][j],
                    self.flow[i][j],
                    self.efficiency[i][j],
                );
                if !(pr > 1.0 && w > 0.0 && eta > 0.0 && eta <= 1.0) {
                    return Err(fail(at, format!("speed line {s}: pressure ratio {pr}, flow {w} and efficiency {eta} must satisfy PR > 1, flow > 0, 0 < efficiency <= 1"), "correct this row"));
                }
                if j > 0 {
                    if pr <= self.pressure_ratio[i][j - 1] {
                        return Err(fail(at, format!("speed line {s} is not monotonic: pressure ratio {pr} at beta {} does not rise above {} at beta {}", self.betas[j], self.pressure_ratio[i][j - 1], self.betas[j - 1]), "pressure ratio must rise strictly from the choke line (beta 0) to the surge line (beta 1); cut the folded-over part of the speed line"));
                    }
                    if w > self.flow[i][j - 1] {
                        return Err(fail(at, format!("speed line {s} is not monotonic: flow {w} at beta {} exceeds {} at beta {}", self.betas[j], self.flow[i][j - 1], self.betas[j - 1]), "flow must not rise from the choke line to the surge line"));
                    }
                }
                if i > 0 && pr <= self.pressure_ratio[i - 1][j] {
                    return Err(fail(at, format!("speed lines {} and {s} cross: pressure ratio {pr} at beta {} is not above {}", self.speeds[i - 1], self.betas[j], self.pressure_ratio[i - 1][j]), "a higher speed line must have a higher pressure ratio on every beta line"));
                }
            }
        }
        Ok(())
    }

    /// Lowest and highest speed line.
    pub fn speed_range(&self) -> (f64, f64) {
        (
            self.speeds[0],
            *self.speeds.last().unwrap_or(&self.speeds[0]),
        )
    }

    /// The map at corrected speed `speed` and `beta`.
    pub fn at(&self, speed: f64, beta: f64) -> CompressorPoint {
        let (i, ws) = self.speeds.segment(speed);
        let (j, wb) = self.betas.segment(beta);
        self.interpolate(speed, (i, ws), beta, (j, wb))
    }

    /// The map at `speed` in speed segment `i` (weight `ws`) and `beta` in beta segment `j` (weight `wb`).
    fn interpolate(
        &self,
        speed: f64,
        (i, ws): (usize, f64),
        beta: f64,
        (j, wb): (usize, f64),
    ) -> CompressorPoint {
        let value = |m: &[Vec<f64>]| bilinear(m, (i, ws), (j, wb));
        CompressorPoint {
            beta,
            flow: value(&self.flow),
            pressure_ratio: value(&self.pressure_ratio),
            efficiency: value(&self.efficiency),
            off_map: self.off_map(speed, beta),
        }
    }

    /// The point of speed line `speed` with pressure ratio `pressure_ratio`
    /// (exact inverse of the piecewise-linear interpolation).
    pub fn at_pressure_ratio(&self, speed: f64, pressure_ratio: f64) -> CompressorPoint {
        let (i, ws) = self.speeds.segment(speed);
        let (lo, hi) = (&self.pressure_ratio[i], &self.pressure_ratio[i + 1]);
        let line = |j: usize| lerp(lo[j], hi[j], ws);
        // Along this interpolated line pressure ratio rises strictly with beta; the
        // segment is found as `segment` does, without building the line (no allocation
        // in the engine's step).
        let n = self.betas.len();
        let j = match (0..n).find(|&j| line(j) > pressure_ratio) {
            Some(0) => 0,
            Some(k) => k - 1,
            None => n - 2,
        }
        .min(n - 2);
        let w = (pressure_ratio - line(j)) / (line(j + 1) - line(j));
        let beta = lerp(self.betas[j], self.betas[j + 1], w);
        // Beta lies in segment j with weight w (outside the lines: the edge segment,
        // extrapolated, as `segment` would choose).
        self.interpolate(speed, (i, ws), beta, (j, w))
    }

    fn off_map(&self, speed: f64, beta: f64) -> Option<OffMap> {
        let (lo, hi) = self.speed_range();
        if beta > 1.0 {
            Some(OffMap::Surge)
        } else if beta < 0.0 {
            Some(OffMap::Choke)
        } else if speed < lo {
            Some(OffMap::SpeedBelow)
        } else if speed > hi {
            Some(OffMap::SpeedAbove)
        } else {
            None
        }
    }
}

/// One point of the power-turbine map, in map units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurbinePoint {
    /// Corrected flow.
    pub flow: f64,
    /// Isentropic efficiency.
    pub efficiency: f64,
    /// Set when the point is extrapolated.
    pub off_map: Option<OffMap>,
}

impl TurbineMap {
    /// Read and check a power-turbine map file.
    pub fn from_file(path: &str) -> Result<Self, EngineError> {
        let text = std::fs::read_to_string(path).map_err(|source| EngineError::Io {
            path: path.to_string(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// Parse and check power-turbine map text.
    pub fn parse(path: &str, text: &str) -> Result<Self, EngineError> {
        let columns = ["speed", "pressure_ratio", "flow", "efficiency"];
        let rows = read_table(path, text, &columns)?;
        let grid = Grid::build(path, &rows, "pressure_ratio")?;
        let map = TurbineMap {
            speeds: Axis::new(grid.speeds),
            pressure_ratios: Axis::new(grid.second),
            flow: grid.values[0].clone(),
            efficiency: grid.values[1].clone(),
        };
        for (i, s) in map.speeds.iter().enumerate() {
            for j in 0..map.pressure_ratios.len() {
                let at = grid.lines[i][j];
                let (w, eta) = (map.flow[i][j], map.efficiency[i][j]);
                let fail = |message: String, help: &str| EngineError::Map {
                    path: path.to_string(),
                    line: at,
                    message,
                    help: help.to_string(),
                };
                if !(w > 0.0 && eta > 0.0 && eta <= 1.0) || map.pressure_ratios[j] <= 1.0 {
                    return Err(fail(format!("speed line {s}: pressure ratio {}, flow {w}, efficiency {eta} must satisfy PR > 1, flow > 0, 0 < efficiency <= 1", map.pressure_ratios[j]), "correct this row"));
                }
                if j > 0 && w < map.flow[i][j - 1] {
                    return Err(fail(format!("speed line {s} is not monotonic: flow {w} at pressure ratio {} falls below {} at {}", map.pressure_ratios[j], map.flow[i][j - 1], map.pressure_ratios[j - 1]), "turbine flow must not fall as the pressure ratio rises"));
                }
            }
        }
        Ok(map)
    }

    /// The map at corrected speed `speed` and pressure ratio `pressure_ratio`.
    pub fn at(&self, speed: f64, pressure_ratio: f64) -> TurbinePoint {
        let (i, ws) = self.speeds.segment(speed);
        let (j, wp) = self.pressure_ratios.segment(pressure_ratio);
        let value = |m: &[Vec<f64>]| bilinear(m, (i, ws), (j, wp));
        let (s_lo, s_hi) = (self.speeds[0], self.speeds[self.speeds.len() - 1]);
        let (p_lo, p_hi) = (
            self.pressure_ratios[0],
            self.pressure_ratios[self.pressure_ratios.len() - 1],
        );
        let off_map = if speed < s_lo {
            Some(OffMap::SpeedBelow)
        } else if speed > s_hi {
            Some(OffMap::SpeedAbove)
        } else if pressure_ratio < p_lo || pressure_ratio > p_hi {
            Some(OffMap::PressureRatio)
        } else {
            None
        };
        TurbinePoint {
            flow: value(&self.flow).max(0.0),
            efficiency: value(&self.efficiency).clamp(0.05, 1.0),
            off_map,
        }
    }
}

/// A data row and its line number.
struct Row {
    line: usize,
    values: Vec<f64>,
}

fn read_table(path: &str, text: &str, columns: &[&str]) -> Result<Vec<Row>, EngineError> {
    let fail = |line: usize, message: String, help: String| EngineError::Map {
        path: path.to_string(),
        line,
        message,
        help,
    };
    let mut header = None;
    let mut rows = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = t.split(',').map(str::trim).collect();
        if header.is_none() {
            if cells != columns {
                return Err(fail(
                    line,
                    format!("header is `{t}`"),
                    format!(
                        "the first line that is not a comment must be `{}`",
                        columns.join(",")
                    ),
                ));
            }
            header = Some(line);
            continue;
        }
        if cells.len() != columns.len() {
            return Err(fail(
                line,
                format!("{} values, expected {}", cells.len(), columns.len()),
                format!(
                    "write {} comma-separated numbers: {}",
                    columns.len(),
                    columns.join(",")
                ),
            ));
        }
        let mut values = Vec::with_capacity(cells.len());
        for (c, cell) in cells.iter().enumerate() {
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(v),
                _ => {
                    return Err(fail(
                        line,
                        format!("`{cell}` in column `{}` is not a finite number", columns[c]),
                        "write a plain decimal number".into(),
                    ))
                }
            }
        }
        rows.push(Row { line, values });
    }
    if header.is_none() || rows.is_empty() {
        return Err(fail(
            0,
            "no header or no data rows".into(),
            format!(
                "write the header `{}` and the map points below it",
                columns.join(",")
            ),
        ));
    }
    Ok(rows)
}

/// Rows arranged as speed lines x second coordinate.
struct Grid {
    speeds: Vec<f64>,
    second: Vec<f64>,
    /// One matrix per remaining column, [speed][second].
    values: Vec<Vec<Vec<f64>>>,
    lines: Vec<Vec<usize>>,
}

impl Grid {
    fn build(path: &str, rows: &[Row], second_name: &str) -> Result<Grid, EngineError> {
        let fail = |line: usize, message: String, help: String| EngineError::Map {
            path: path.to_string(),
            line,
            message,
            help,
        };
        let mut speeds: Vec<f64> = Vec::new();
        let mut groups: Vec<Vec<&Row>> = Vec::new();
        for r in rows {
            let s = r.values[0];
            match speeds.last() {
                Some(&last) if last == s => groups.last_mut().expect("one group per speed").push(r),
                Some(&last) if s < last => {
                    return Err(fail(
                        r.line,
                        format!("speed {s} after speed line {last}"),
                        "list the speed lines in increasing speed, each line's rows together"
                            .into(),
                    ))
                }
                _ => {
                    speeds.push(s);
                    groups.push(vec![r]);
                }
            }
        }
        if speeds.len() < 2 {
            return Err(fail(
                rows[0].line,
                "the map has fewer than two speed lines".into(),
                "give at least two speed lines".into(),
            ));
        }
        let second: Vec<f64> = groups[0].iter().map(|r| r.values[1]).collect();
        if second.len() < 2 || second.windows(2).any(|w| w[1] <= w[0]) {
            return Err(fail(groups[0][0].line, format!("`{second_name}` must rise strictly along the first speed line, with at least two points"), format!("sort each speed line by {second_name}")));
        }
        let ncols = rows[0].values.len() - 2;
        let mut values = vec![Vec::new(); ncols];
        let mut lines = Vec::new();
        for g in &groups {
            let same =
                g.len() == second.len() && g.iter().zip(&second).all(|(r, b)| r.values[1] == *b);
            if !same {
                return Err(fail(g[0].line, format!("speed line {} does not have the same `{second_name}` values as the first line", g[0].values[0]), format!("give every speed line the {second_name} values {second:?}")));
            }
            for (c, col) in values.iter_mut().enumerate() {
                col.push(g.iter().map(|r| r.values[c + 2]).collect());
            }
            lines.push(g.iter().map(|r| r.line).collect());
        }
        Ok(Grid {
            speeds,
            second,
            values,
            lines,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "# two speed lines\nspeed,beta,flow,pressure_ratio,efficiency\n\
        0.8,0,10,2.0,0.80\n0.8,1,8,3.0,0.78\n1.0,0,14,3.0,0.84\n1.0,1,12,5.0,0.82\n";

    #[test]
    fn bilinear_values_and_the_exact_inverse() {
        let m = CompressorMap::parse("m.csv", SMALL).unwrap();
        // Hand-computed: at speed 0.9 the line runs PR 2.5 -> 4.0, flow 12 -> 10.
        let p = m.at(0.9, 0.5);
        assert!((p.pressure_ratio - 3.25).abs() < 1e-14 && (p.flow - 11.0).abs() < 1e-14);
        let q = m.at_pressure_ratio(0.9, 3.25);
        assert!((q.beta - 0.5).abs() < 1e-14 && q.off_map.is_none());
        assert_eq!(m.at_pressure_ratio(0.9, 4.5).off_map, Some(OffMap::Surge));
        assert_eq!(m.at_pressure_ratio(0.9, 2.0).off_map, Some(OffMap::Choke));
        assert_eq!(m.at(0.7, 0.5).off_map, Some(OffMap::SpeedBelow));
    }

    #[test]
    fn a_folded_speed_line_is_refused_with_its_line_number() {
        let bad = SMALL.replace("1.0,1,12,5.0,0.82", "1.0,1,12,2.9,0.82");
        let e = CompressorMap::parse("bad.csv", &bad)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("bad.csv:6") && e.contains("not monotonic"),
            "{e}"
        );
    }

    #[test]
    fn malformed_rows_name_line_and_column() {
        let e = CompressorMap::parse("m.csv", &SMALL.replace("0.8,1,8,3.0", "0.8,1,x,3.0"))
            .unwrap_err();
        assert!(
            e.to_string().contains("m.csv:4") && e.to_string().contains("`flow`"),
            "{e}"
        );
        let e = TurbineMap::parse("t.csv", "speed,pressure_ratio,flow\n").unwrap_err();
        assert!(e.to_string().contains("header"), "{e}");
    }
}
