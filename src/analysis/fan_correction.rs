//! From the reduced FEM to the TMM for the fast fan plot (`--method tmm`).
//!
//! The reduced models reproduce the FEM discretization ([`BLADE_ELEMENTS`]
//! elements per blade) to their bound; the TMM is exact for the continuous
//! blade. Their ratio differs from 1 by up to 1e-3 on the UH-60A coupled
//! modes (docs/campbell.md), far above the fan plot's tolerance, but it is
//! a smooth function of the speed ratio x for each root. So the TMM root of
//! each listed mode is found exactly (root number by Wittrick-Williams
//! count, Brent refinement: [`root_number`]) at Chebyshev-Lobatto speeds
//! of the fan, c(x) = omega_tmm / omega_ritz - 1 is interpolated
//! (barycentric Lagrange), and the interpolant is checked against exact
//! roots at the speeds halfway between (in angle); the check speeds join
//! the nodes (5, 9, 17 nodes) until the largest check error is below
//! [`CORRECTION_TOLERANCE`]. Fans of few speeds are solved exactly at every
//! speed.
//!
//! [`BLADE_ELEMENTS`]: crate::assembly::constrained::BLADE_ELEMENTS

use rayon::prelude::*;

use super::tmm::{Tmm, Workspace};
use crate::assembly::reduced::ReducedTree;
use crate::elements::rotating_beam::frequencies::{blade_root_number, root_number};
use crate::elements::rotating_beam::Bending;
use crate::model::Model;

/// Largest error of the interpolated correction at the check speeds,
/// relative on frequency: 1e-8.
pub const CORRECTION_TOLERANCE: f64 = 1e-8;

/// Most interpolation nodes before giving up (the fan is then solved per speed).
const MAX_NODES: usize = 17;

/// Initial relative half-width of the TMM bracket around a FEM estimate
/// (the UH-60A coupled modes differ by up to 1e-3; the bracket widens itself).
const FEM_SPREAD: f64 = 2e-3;

/// Half-width around an interpolated estimate.
const INTERPOLATED_SPREAD: f64 = 1e-6;

/// Which TMM frequency equation a family's roots belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equation {
    /// The coupled tree (root numbers count the rigid mode).
    Coupled,
    /// A rotor's blade with the hub held.
    Blade {
        /// Rotor index.
        rotor: usize,
        /// Lag or flap.
        bending: Bending,
    },
}

/// The interpolated correction of one family.
#[derive(Clone, Debug)]
pub struct Correction {
    /// Speed indices solved exactly.
    nodes: Vec<usize>,
    /// Correction at each node, by root then node.
    values: Vec<Vec<f64>>,
    /// First root number corrected (the rigid mode is not).
    first: usize,
    /// Largest check error, relative on frequency.
    pub check_error: f64,
}

/// Exact roots `first..first + estimates.len()` of `equation` for model `m`.
fn exact_roots(
    m: &Model,
    equation: Equation,
    first: usize,
    estimates: &[f64],
    spread: &[f64],
) -> Option<Vec<f64>> {
    match equation {
        Equation::Coupled => {
            let tree = ReducedTree::new(m);
            let mut tmm = Tmm::new(&tree);
            let mut ws = Workspace::default();
            estimates
                .iter()
                .zip(spread)
                .enumerate()
                .map(|(k, (&e, &d))| root_number(|w| tmm.trial(w, &mut ws), first + k, e, d))
                .collect()
        }
        Equation::Blade { rotor, bending } => {
            let r = &m.rotors[rotor];
            let speed = (m.speed_ratio[r.hub] * m.reference.speed).abs();
            let blade = match bending {
                Bending::Lag => &r.beams.lag,
                Bending::Flap => &r.beams.flap,
            };
            estimates
                .iter()
                .zip(spread)
                .enumerate()
                .map(|(k, (&e, &d))| blade_root_number(blade, bending, speed, first + k, e, d))
                .collect()
        }
    }
}

/// Chebyshev-Lobatto points of level `n` (n - 1 a power of two) on the
/// index range of `x`, as the nearest speed indices.
fn lobatto(x: &[f64], n: usize) -> Vec<usize> {
    let (a, b) = (x[0], x[x.len() - 1]);
    let mut out: Vec<usize> = (0..n)
        .map(|j| {
            let t = 0.5 * (a + b)
                + 0.5 * (b - a) * (std::f64::consts::PI * j as f64 / (n - 1) as f64).cos();
            (0..x.len())
                .min_by(|&i, &k| (x[i] - t).abs().total_cmp(&(x[k] - t).abs()))
                .unwrap_or(0)
        })
        .collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// Barycentric Lagrange interpolation through (xs, fs) at t.
fn interpolate(xs: &[f64], fs: &[f64], t: f64) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for (j, &xj) in xs.iter().enumerate() {
        if t == xj {
            return fs[j];
        }
        let w: f64 = xs
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != j)
            .map(|(_, &xk)| 1.0 / (xj - xk))
            .product();
        num += w / (t - xj) * fs[j];
        den += w / (t - xj);
    }
    num / den
}

impl Correction {
    /// c(x) for root number `root` at speed index `s`.
    pub fn at(&self, x: &[f64], root: usize, s: usize) -> f64 {
        let k = root - self.first;
        if let Some(j) = self.nodes.iter().position(|&n| n == s) {
            return self.values[k][j];
        }
        let xs: Vec<f64> = self.nodes.iter().map(|&n| x[n]).collect();
        interpolate(&xs, &self.values[k], x[s])
    }

    /// Build the correction of the roots `first..first + count` of
    /// `equation`; `ritz(s, root)` is the reduced-model frequency (rad/s).
    /// `None` if a TMM root cannot be found near its estimate or the check
    /// fails at [`MAX_NODES`] nodes.
    pub fn build(
        models: &[Model],
        x: &[f64],
        equation: Equation,
        first: usize,
        count: usize,
        ritz: &(dyn Fn(usize, usize) -> f64 + Sync),
    ) -> Option<Correction> {
        let solve = |s: usize, estimate: &dyn Fn(usize) -> f64, spread: f64| -> Option<Vec<f64>> {
            let e: Vec<f64> = (first..first + count).map(estimate).collect();
            let roots = exact_roots(&models[s], equation, first, &e, &vec![spread; count])?;
            Some(
                roots
                    .iter()
                    .enumerate()
                    .map(|(k, w)| w / ritz(s, first + k) - 1.0)
                    .collect(),
            )
        };
        let by_node = |nodes: &[usize], c: &Option<Correction>| -> Option<Vec<Vec<f64>>> {
            nodes
                .par_iter()
                .map(|&s| match c {
                    None => solve(s, &|p| ritz(s, p), FEM_SPREAD),
                    Some(c) => solve(
                        s,
                        &|p| ritz(s, p) * (1.0 + c.at(x, p, s)),
                        INTERPOLATED_SPREAD,
                    ),
                })
                .collect()
        };
        let transpose = |rows: Vec<Vec<f64>>| -> Vec<Vec<f64>> {
            (0..count)
                .map(|k| rows.iter().map(|r| r[k]).collect())
                .collect()
        };
        if count == 0 {
            return Some(Correction {
                nodes: Vec::new(),
                values: Vec::new(),
                first,
                check_error: 0.0,
            });
        }
        let mut n = 5;
        if x.len() < 2 * n {
            let all: Vec<usize> = (0..x.len()).collect();
            let values = transpose(by_node(&all, &None)?);
            return Some(Correction {
                nodes: all,
                values,
                first,
                check_error: 0.0,
            });
        }
        let nodes = lobatto(x, n);
        let values = transpose(by_node(&nodes, &None)?);
        let mut c = Correction {
            nodes,
            values,
            first,
            check_error: f64::INFINITY,
        };
        loop {
            let finer = lobatto(x, 2 * n - 1);
            let checks: Vec<usize> = finer
                .iter()
                .copied()
                .filter(|s| !c.nodes.contains(s))
                .collect();
            if checks.is_empty() {
                c.check_error = 0.0;
                return Some(c);
            }
            let exact = by_node(&checks, &Some(c.clone()))?;
            let mut error: f64 = 0.0;
            for (row, &s) in exact.iter().zip(&checks) {
                for (k, v) in row.iter().enumerate() {
                    error = error.max((v - c.at(x, first + k, s)).abs());
                }
            }
            // Join the checks to the nodes (their exact values are known).
            let mut merged: Vec<(usize, Vec<f64>)> = c
                .nodes
                .iter()
                .enumerate()
                .map(|(j, &s)| (s, (0..count).map(|k| c.values[k][j]).collect()))
                .chain(checks.iter().copied().zip(exact))
                .collect();
            merged.sort_by_key(|(s, _)| *s);
            let nodes = merged.iter().map(|(s, _)| *s).collect();
            let values = transpose(merged.into_iter().map(|(_, v)| v).collect());
            if error <= CORRECTION_TOLERANCE {
                // The check error bounds the coarser interpolant; the finer
                // one (all nodes) is used, which is at least as good on a
                // smooth correction.
                return Some(Correction {
                    nodes,
                    values,
                    first,
                    check_error: error,
                });
            }
            n = 2 * n - 1;
            if n > MAX_NODES {
                return None;
            }
            c = Correction {
                nodes,
                values,
                first,
                check_error: error,
            };
        }
    }
}
