//! Campbell (fan) diagram: natural frequencies against rotor speed, modes
//! followed by shape, and their crossings with the n/rev excitation lines.
//!
//! The rotor speed is varied as a ratio x of the model's reference speed;
//! every node keeps its speed ratio, so the whole drive train scales with it
//! (centrifugal stiffening of the blades follows their own speed).
//!
//! [`campbell`] solves every speed on reduced parametric models where the
//! model allows it ([`super::fan`]: one Rayleigh-Ritz model per family,
//! bounded error) and falls back to [`campbell_exact`], which solves each
//! speed in full by the chosen method (in parallel, rayon).

use rayon::prelude::*;

use super::fan::{fast_steps, ReducedFan};
use super::modes::{AnalysisError, Method, ModalParams, Selection};
use super::tracking::{entries, track, Entry, Line};
use crate::model::Model;

/// One crossing of a mode with an n/rev line.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing {
    /// Rotor speed ratio at the crossing (linear interpolation between steps).
    pub speed_ratio: f64,
    /// Frequency there, Hz (= n x f_ref).
    pub frequency_hz: f64,
    /// The harmonic n.
    pub harmonic: u32,
    /// Index into [`Campbell::lines`].
    pub line: usize,
}

/// How a fan plot was computed.
#[derive(Clone, Debug, PartialEq)]
pub enum FanSolver {
    /// On reduced models ([`super::fan`]).
    Reduced(ReducedFan),
    /// Every speed in full; the reason the reduced path was not used.
    PerSpeed(String),
}

/// A fan plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Campbell {
    /// Speed ratios x (of the reference speed).
    pub speed_ratio: Vec<f64>,
    /// 1/rev at x = 1, Hz.
    pub reference_frequency_hz: f64,
    /// Tracked modes.
    pub lines: Vec<Line>,
    /// Harmonics considered.
    pub harmonics: Vec<u32>,
    /// Every crossing, by speed ratio.
    pub crossings: Vec<Crossing>,
    /// How the speeds were solved.
    pub solver: FanSolver,
}

/// The fan plot of `model` over `speed_ratio` (each > 0), modes selected per
/// speed by `selection`, crossings with the given harmonics: on reduced
/// models where possible (see the module docs), else as [`campbell_exact`].
pub fn campbell(
    model: &Model,
    method: Method,
    speed_ratio: &[f64],
    selection: Selection,
    harmonics: &[u32],
) -> Result<Campbell, AnalysisError> {
    check_speeds(model, speed_ratio)?;
    match fast_steps(model, method, speed_ratio, selection)? {
        Ok((steps, reduced)) => Ok(assemble(
            model,
            speed_ratio,
            harmonics,
            &steps,
            FanSolver::Reduced(reduced),
        )),
        Err(why) => {
            let mut c = campbell_exact(model, method, speed_ratio, selection, harmonics)?;
            c.solver = FanSolver::PerSpeed(why);
            Ok(c)
        }
    }
}

/// [`campbell`] with every speed solved in full by `method` (the reference
/// the reduced path is tested against).
pub fn campbell_exact(
    model: &Model,
    method: Method,
    speed_ratio: &[f64],
    selection: Selection,
    harmonics: &[u32],
) -> Result<Campbell, AnalysisError> {
    check_speeds(model, speed_ratio)?;
    let params = ModalParams {
        selection,
        ..ModalParams::default()
    };
    let steps = speed_ratio
        .par_iter()
        .map(|&x| {
            let mut m = model.clone();
            m.reference.speed *= x;
            super::modes(&m, method, &params).map(|r| entries(&m, &r))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(assemble(
        model,
        speed_ratio,
        harmonics,
        &steps,
        FanSolver::PerSpeed("requested".to_string()),
    ))
}

/// Speed ratios outside [1/this, this] are refused: at 1e300 the labels
/// ran to 300 digits and at 1e-300 every n/rev line fell below the first
/// mode, leaving empty tables with exit code 0.
pub const MAX_SPEED_RATIO: f64 = 1e6;

/// The speed ratios are positive, within [`MAX_SPEED_RATIO`], and turn no
/// rotor of `model` beyond [`super::modes::MAX_ROTATION_PARAMETER`].
fn check_speeds(model: &Model, speed_ratio: &[f64]) -> Result<(), AnalysisError> {
    if let Some(&bad) = speed_ratio.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        return Err(AnalysisError::BadSpeedRatio(bad));
    }
    if let Some(&bad) = speed_ratio
        .iter()
        .find(|x| !(1.0 / MAX_SPEED_RATIO..=MAX_SPEED_RATIO).contains(*x))
    {
        return Err(AnalysisError::SpeedRatioOutOfRange(bad));
    }
    let fastest = speed_ratio.iter().copied().fold(0.0, f64::max);
    super::modes::check_rotor_speeds(model, fastest)
}

/// Lines and crossings from the modes of each speed.
fn assemble(
    model: &Model,
    speed_ratio: &[f64],
    harmonics: &[u32],
    steps: &[Vec<Entry>],
    solver: FanSolver,
) -> Campbell {
    let nominal = speed_ratio
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - 1.0).abs().total_cmp(&(b.1 - 1.0).abs()))
        .map_or(0, |(i, _)| i);
    let lines = track(steps, nominal);
    let f_ref = model.reference_frequency_hz();
    let mut crossings = Vec::new();
    for (l, line) in lines.iter().enumerate() {
        for &n in harmonics {
            for s in 1..speed_ratio.len() {
                let (Some(f0), Some(f1)) = (line.frequency_hz[s - 1], line.frequency_hz[s]) else {
                    continue;
                };
                let (x0, x1) = (speed_ratio[s - 1], speed_ratio[s]);
                let g0 = f0 - n as f64 * x0 * f_ref;
                let g1 = f1 - n as f64 * x1 * f_ref;
                // A sign change, or an exact touch at the right end.
                if g0 != 0.0 && ((g0 < 0.0) != (g1 < 0.0) || g1 == 0.0) {
                    let x = x0 + (x1 - x0) * g0 / (g0 - g1);
                    crossings.push(Crossing {
                        speed_ratio: x,
                        frequency_hz: n as f64 * x * f_ref,
                        harmonic: n,
                        line: l,
                    });
                }
            }
        }
    }
    crossings.sort_by(|a, b| a.speed_ratio.total_cmp(&b.speed_ratio));
    Campbell {
        speed_ratio: speed_ratio.to_vec(),
        reference_frequency_hz: f_ref,
        lines,
        harmonics: harmonics.to_vec(),
        crossings,
        solver,
    }
}
