//! Condensed drive train (seed 001 section 4.4, Table 4): the single inertia
//! J_DT on a spring k_DT below the hub that reproduces the RD_L1 and RD_L2
//! frequencies of the full model, beside the accumulated values.
//!
//! Accumulated values, referred to the hub's speed: J_DT^accu is the sum of
//! the reduced inertias of every node except the hub (shaft inertia
//! included); k_DT^accu the static stiffness at the hub with the engines
//! held (seed 001: "all flexible elements in the load path between the rotor
//! hub and the engines' low pressure stages"), parallel branches combined. The fit solves
//! ln f_i(J, k) = ln f_i^full (i = 1, 2) by Newton's method in (ln J, ln k)
//! with a central-difference Jacobian, starting from the accumulated values.

use super::modes::{
    AnalysisError, BladeMotion, Method, ModalParams, Mode, RotorSymmetry, Selection,
};
use super::tmm;
use crate::assembly::constrained::ConstrainedSystem;
use crate::linalg::symmetric::solve_spd;
use crate::model::{Model, Node, Origin, Reference, Shaft, ShaftKind};

/// Result of the fit.
#[derive(Clone, Debug, PartialEq)]
pub struct CondensedFit {
    /// Rotor index.
    pub rotor: usize,
    /// RD_L1, RD_L2 of the full model, Hz.
    pub target_hz: [f64; 2],
    /// Accumulated J_DT (kg m^2) and k_DT (N m/rad), at hub speed.
    pub accumulated: (f64, f64),
    /// RD_L1, RD_L2 of the condensed model with the accumulated values, Hz.
    pub accumulated_hz: [f64; 2],
    /// Fitted J_DT and k_DT.
    pub fitted: (f64, f64),
    /// RD_L1, RD_L2 with the fitted values, Hz.
    pub fitted_hz: [f64; 2],
    /// Newton iterations.
    pub iterations: usize,
    /// The method every model was solved by: the TMM, or the FEM for a
    /// preconed rotor.
    pub method: Method,
}

/// Why the fit failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// No such rotor, or the hub is held.
    #[error("{0}")]
    Setup(String),
    /// A modal solve failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Newton did not converge.
    #[error("the condensed-model fit did not converge in {iterations} iterations (residual {residual:.3e} in ln f); the two modes may not be reachable by one inertia on one spring")]
    NoConvergence {
        /// Iterations done.
        iterations: usize,
        /// Last residual norm.
        residual: f64,
    },
}

/// Fit the condensed drive train of rotor `rotor` of `model`: by the TMM,
/// or, for a model with a preconed rotor (which the TMM does not take), by
/// the FEM of `modes`, whose collective lag modes are told from the
/// collective flap modes that then couple with the hub too.
pub fn fit_condensed(model: &Model, rotor: usize) -> Result<CondensedFit, FitError> {
    super::modes::check_rotor_speeds(model, 1.0)?;
    let method = match model.preconed_rotor() {
        Some(_) => Method::Fem,
        None => Method::Tmm,
    };
    let r = model
        .rotors
        .get(rotor)
        .ok_or_else(|| FitError::Setup(format!("the model has no rotor number {}", rotor + 1)))?;
    if model.nodes[r.hub].fixed {
        return Err(FitError::Setup(format!(
            "the hub of rotor `{}` is held (fixed = true): there is no drive train to condense",
            r.name
        )));
    }
    let lag = match method {
        Method::Tmm => collective_lag(model, rotor, method, Selection::Count(12))?,
        // The FEM lists the blade families too: more modes until two
        // collective lag modes are among them.
        Method::Fem => {
            let mut count = 24;
            loop {
                let lag = collective_lag(model, rotor, method, Selection::Count(count))?;
                if lag.len() >= 2 || count >= 384 {
                    break lag;
                }
                count *= 2;
            }
        }
    };
    if lag.len() < 2 {
        return Err(FitError::Setup(format!(
            "rotor `{}` has fewer than two coupled collective lag modes among the modes searched (the first 12 of the TMM tree, or up to 384 by the FEM)",
            r.name
        )));
    }
    let target = [lag[0], lag[1]];
    let accumulated = accumulate(model, r.hub);
    let eval = |j: f64, k: f64| -> Result<[f64; 2], FitError> {
        let m = condensed(model, rotor, j, k);
        // Hub and J_DT: RD_L1 and RD_L2 are the first two modes of the TMM
        // tree; the FEM lists the blade families and the collective flap
        // modes among them, so it takes every mode up to 1.5 x RD_L2 (the
        // Newton steps keep the condensed RD_L2 near it).
        let selection = match method {
            Method::Tmm => Selection::Count(2),
            Method::Fem => Selection::MaxFrequency(1.5 * target[1]),
        };
        match collective_lag(&m, 0, method, selection)?[..] {
            [first, second, ..] => Ok([first, second]),
            _ => Err(FitError::Setup(format!(
                "the condensed model of rotor `{}` has fewer than two collective lag modes below 1.5 x the full model's RD_L2",
                model.rotors[rotor].name
            ))),
        }
    };
    let accumulated_hz = eval(accumulated.0, accumulated.1)?;
    let mut p = [accumulated.0.ln(), accumulated.1.ln()];
    let residual = |f: [f64; 2]| [(f[0] / target[0]).ln(), (f[1] / target[1]).ln()];
    let mut iterations = 0;
    let mut res = residual(accumulated_hz);
    // The TMM's frequencies are exact to rounding; the FEM's carry about
    // 1e-10 from its mode vectors (their frequency is the gyroscopic
    // Rayleigh root of the vector), which Newton cannot go below.
    let tolerance = match method {
        Method::Tmm => 1e-11,
        Method::Fem => 1e-9,
    };
    while res[0].hypot(res[1]) > tolerance {
        if iterations >= 60 {
            return Err(FitError::NoConvergence {
                iterations,
                residual: res[0].hypot(res[1]),
            });
        }
        iterations += 1;
        let h = 1e-5;
        let mut jac = [[0.0; 2]; 2];
        for c in 0..2 {
            let mut up = p;
            let mut down = p;
            up[c] += h;
            down[c] -= h;
            let fu = residual(eval(up[0].exp(), up[1].exp())?);
            let fd = residual(eval(down[0].exp(), down[1].exp())?);
            for row in 0..2 {
                jac[row][c] = (fu[row] - fd[row]) / (2.0 * h);
            }
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        if det == 0.0 || !det.is_finite() {
            return Err(FitError::NoConvergence {
                iterations,
                residual: res[0].hypot(res[1]),
            });
        }
        let step = [
            (jac[1][1] * res[0] - jac[0][1] * res[1]) / det,
            (-jac[1][0] * res[0] + jac[0][0] * res[1]) / det,
        ];
        // Damped: at most a factor e per iteration in either parameter.
        let scale = 1.0_f64.min(1.0 / step[0].abs().max(step[1].abs()).max(1e-300));
        p = [p[0] - scale * step[0], p[1] - scale * step[1]];
        res = residual(eval(p[0].exp(), p[1].exp())?);
    }
    let fitted = (p[0].exp(), p[1].exp());
    Ok(CondensedFit {
        rotor,
        target_hz: target,
        accumulated,
        accumulated_hz,
        fitted,
        fitted_hz: eval(fitted.0, fitted.1)?,
        iterations,
        method,
    })
}

/// The frequencies (Hz) of the collective lag modes of rotor `rotor` that
/// couple with the drive train (its blades carry at least
/// [`super::rotor::BLADE_SHARE`] of the modal inertia) among the modes of
/// `model` that `selection` takes by `method` (the TMM's are the tree's).
fn collective_lag(
    model: &Model,
    rotor: usize,
    method: Method,
    selection: Selection,
) -> Result<Vec<f64>, AnalysisError> {
    let coupled = |m: &&Mode| {
        !m.rigid && m.rotor_inertia[rotor] >= super::rotor::BLADE_SHARE * m.modal_inertia
    };
    Ok(match method {
        // The tree's modes are the coupled ones: lag and the drive train.
        Method::Tmm => tmm::modes(model, selection)?
            .modes
            .iter()
            .filter(coupled)
            .map(|m| m.frequency_hz)
            .collect(),
        Method::Fem => {
            let params = ModalParams {
                selection,
                ..ModalParams::default()
            };
            super::modes(model, Method::Fem, &params)?
                .modes
                .iter()
                .filter(|m| {
                    m.kind.rotor == Some(rotor)
                        && m.kind.symmetry == Some(RotorSymmetry::Collective)
                        && m.kind.blade_motion == Some(BladeMotion::Lag)
                })
                .filter(coupled)
                .map(|m| m.frequency_hz)
                .collect()
        }
    })
}

/// Accumulated (J, k) below `hub`, referred to the hub's speed.
fn accumulate(model: &Model, hub: usize) -> (f64, f64) {
    let sh = model.speed_ratio[hub];
    let reduce = |i: usize| (model.speed_ratio[i] / sh).powi(2);
    let mut j: f64 = (0..model.nodes.len())
        .filter(|&i| i != hub)
        .map(|i| model.nodes[i].inertia * reduce(i))
        .sum();
    j += model
        .shafts
        .iter()
        .map(|s| s.kind.distributed_inertia() * reduce(s.first))
        .sum::<f64>();
    j += model
        .rotors
        .iter()
        .filter(|r| r.hub != hub)
        .map(|r| {
            let b = &r.beams.lag;
            reduce(r.hub) * r.blades as f64 * (b.axis_inertia() + r.beams.inboard_inertia)
        })
        .sum::<f64>();
    (j, static_stiffness(model, hub))
}

/// Static stiffness at the hub with the engines held (nodes tagged `engine`;
/// without any, the node of largest reduced inertia): a unit torque on the
/// hub, K theta = e_hub on the drive train without blades, k = 1/theta_hub.
/// Parallel branches (two engines) combine as they do in the structure.
fn static_stiffness(model: &Model, hub: usize) -> f64 {
    let sh = model.speed_ratio[hub];
    let mut m = model.clone();
    m.rotors.clear();
    let engines: Vec<usize> = (0..m.nodes.len())
        .filter(|&i| {
            i != hub
                && m.nodes[i]
                    .tags
                    .iter()
                    .any(|t| t.eq_ignore_ascii_case("engine"))
        })
        .collect();
    let held = if engines.is_empty() {
        (0..m.nodes.len())
            .filter(|&i| i != hub)
            .max_by(|&a, &b| {
                let ja = m.nodes[a].inertia * (m.speed_ratio[a] / sh).powi(2);
                let jb = m.nodes[b].inertia * (m.speed_ratio[b] / sh).powi(2);
                ja.total_cmp(&jb)
            })
            .into_iter()
            .collect()
    } else {
        engines
    };
    for &i in &held {
        m.nodes[i].fixed = true;
    }
    let system = ConstrainedSystem::new(&m, &vec![1; m.shafts.len()]);
    let hub_q = &system.physical_to_q[hub];
    if hub_q.is_empty() {
        return f64::INFINITY;
    }
    let n = system.n;
    let mut k = vec![vec![0.0; n]; n];
    for (a, b, v) in system.stiffness_triplets() {
        k[a][b] += v;
    }
    // Unit torque on the hub: generalized force c; compliance = its work.
    let mut rhs = vec![0.0; n];
    for &(q, c) in hub_q {
        rhs[q] = c;
    }
    match solve_spd(&k, &[rhs]) {
        Ok(x) => 1.0 / hub_q.iter().map(|&(q, c)| c * x[0][q]).sum::<f64>(),
        Err(_) => f64::NAN,
    }
}

/// Hub (with the rotor) on a spring k to one inertia J, all at hub speed.
fn condensed(model: &Model, rotor: usize, j: f64, k: f64) -> Model {
    let r = &model.rotors[rotor];
    let hub = &model.nodes[r.hub];
    let speed = (model.speed_ratio[r.hub] * model.reference.speed).abs();
    let node = |name: &str, inertia: f64| Node {
        name: name.to_string(),
        inertia,
        fixed: false,
        tags: Vec::new(),
        origin: Origin::default(),
    };
    let mut rotor_copy = r.clone();
    rotor_copy.hub = 0;
    Model {
        name: format!("{} (condensed)", model.name),
        reference: Reference { node: 0, speed },
        nodes: vec![node(&hub.name, hub.inertia), node("J_DT", j)],
        shafts: vec![Shaft {
            name: "k_DT".to_string(),
            first: 0,
            second: 1,
            kind: ShaftKind::Lumped { stiffness: k },
            damping: 0.0,
            origin: Origin::default(),
        }],
        gears: Vec::new(),
        rotors: vec![rotor_copy],
        engines: Vec::new(),
        speed_ratio: vec![1.0, 1.0],
        planetaries: Vec::new(),
    }
}
