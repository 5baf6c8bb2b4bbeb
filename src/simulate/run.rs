//! Checks before the first step, the initial state, the stepping loop and the samples.

use std::f64::consts::PI;

use crate::elements::shaft::elements_for;
use crate::linalg::symmetric::{symmetric_definite_eigenvalues, Dense};
use crate::model::{Model, ShaftKind};

use super::alpha::{oscillator_errors, AlphaParams};
use super::blades::reduce_rotors;
use super::controller::Controller;
use super::engines::{EngineNote, Engines};
use super::integrate::{Clutch, ClutchEvent, Constraint, Integrator, State, WillisRow};
use super::planetary::{check_independent, null_space, steady_node_speeds, willis_rows};
use super::scenario::{Scenario, AUTO_PERIOD_ERROR, MAX_AUTO_SUBSTEPS};
use super::system::{Owner, System};
use super::SimulateError;

/// Fewest integration steps per period of the fastest retained mode. At 10 steps the
/// trapezoidal period error is (2 pi / 10)^2 / 12 = 3.3 %; below it a mode is not resolved.
pub const MIN_STEPS_PER_PERIOD: f64 = 10.0;

/// The samples of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct SimResult {
    /// Column names, `time` first.
    pub names: Vec<String>,
    /// Columns of equal length.
    pub columns: Vec<Vec<f64>>,
    /// Freewheel engagements and releases.
    pub events: Vec<ClutchEvent>,
    /// Engine failures, flame-outs and limiters that acted.
    pub engine_events: Vec<EngineNote>,
    /// Things the user should know (not errors).
    pub warnings: Vec<String>,
    /// Integration steps taken.
    pub steps: usize,
    /// Factorizations of the iteration matrix.
    pub factorizations: usize,
    /// Highest natural frequency of the initial system, Hz (constraints applied).
    pub highest_mode_hz: f64,
    /// Integration steps per output step used.
    pub substeps: usize,
}

impl SimResult {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
}

/// Everything checked and assembled, ready to run.
pub struct Prepared<'a> {
    integrator: Integrator<'a>,
    initial: State,
    warnings: Vec<String>,
    highest_mode_hz: f64,
    substeps: usize,
    engines: Option<Engines>,
    controller: Option<Controller>,
}

/// Check the scenario against the model and assemble the system (nothing is stepped).
///
/// # Errors
/// [`SimulateError::Setup`] for conflicting constraints, a step that cannot resolve the
/// fastest retained mode, impossible schedules or an unbalanced initial state.
pub fn prepare<'a>(
    model: &'a Model,
    scenario: &'a Scenario,
) -> Result<Prepared<'a>, SimulateError> {
    crate::analysis::modes::refuse_precone(
        model,
        "the time simulation (its blade model has no Coriolis terms)",
    )?;
    let loops = willis_rows(model)?;
    let set = &scenario.settings;
    // Shaft discretisation resolves the Nyquist frequency of the output step.
    let h_int = set.step;
    let mut schedule = vec![None; model.gears.len()];
    for r in &scenario.ratios {
        let (lo, hi) = r.profile.range();
        if !(lo > 0.0 || hi < 0.0) || !lo.is_finite() || !hi.is_finite() {
            return Err(SimulateError::setup(
                format!(
                    "ratio schedule of gear `{}` ({}) passes through zero ({lo} .. {hi})",
                    model.gears[r.gear].name, r.origin
                ),
                "a gear ratio keeps its sign; give values of one sign",
            ));
        }
        if schedule[r.gear].is_some() {
            return Err(SimulateError::setup(
                format!(
                    "gear `{}` has two ratio schedules ({})",
                    model.gears[r.gear].name, r.origin
                ),
                "give one [[ratio]] per gear",
            ));
        }
        schedule[r.gear] = Some(r.profile.clone());
    }
    let elements: Vec<usize> = model
        .shafts
        .iter()
        .map(|s| match s.kind {
            ShaftKind::Continuous {
                stiffness, inertia, ..
            } => elements_for(stiffness, inertia, PI / h_int, 1e-2).min(32),
            ShaftKind::Lumped { .. } => 1,
        })
        .collect();
    let system = System::new(model, &elements, schedule, reduce_rotors(model)?);
    let constraints = constraints(model, scenario, &system)?;
    check_independent(model, scenario, &system, &constraints, &loops)?;
    let mut clutches = Vec::new();
    for f in &scenario.freewheels {
        let row = system
            .row_of(Owner::Shaft {
                shaft: f.shaft,
                element: 0,
            })
            .ok_or_else(|| SimulateError::setup("freewheel shaft has no row", "report this"))?;
        if clutches.iter().any(|c: &Clutch| c.row == row) {
            return Err(SimulateError::setup(
                format!(
                    "shaft `{}` has two freewheels ({})",
                    model.shafts[f.shaft].name, f.origin
                ),
                "give one [[freewheel]] per shaft",
            ));
        }
        clutches.push(Clutch {
            shaft: f.shaft,
            row,
            twist_scale: 0.0,
        });
    }
    for &node in &scenario.output.drive_torques {
        if !constraints.iter().any(|c| c.dof == node) {
            return Err(SimulateError::setup(
                format!(
                    "[output] drive_torques names node `{}`, whose speed is not prescribed",
                    model.nodes[node].name
                ),
                "list only nodes that have a [[speed]]",
            ));
        }
    }
    let mut warnings = Vec::new();
    let (highest_mode_hz, substeps) = check_resolution(
        model,
        scenario,
        &system,
        &constraints,
        &loops,
        &mut warnings,
    )?;
    let controller = match &scenario.controller {
        Some(spec) => Some(Controller::new(
            model,
            scenario,
            spec,
            &system,
            &constraints,
        )?),
        None => None,
    };
    let mut integrator = Integrator::new(model, scenario, system, constraints, loops, clutches);
    let mut initial = initial_state(model, scenario, &integrator, &mut warnings)?;
    let engines = super::engine_trim::start(
        model,
        scenario,
        &mut integrator,
        &mut initial,
        &mut warnings,
    )?;
    // A clutch whose driven side already turns faster starts open.
    for i in 0..integrator.clutches.len() {
        let row = integrator.clutches[i].row;
        let coeff = integrator.system.coefficients(0.0);
        let slip: f64 = integrator.system.rows[row]
            .terms
            .iter()
            .map(|&(dof, c)| coeff[dof].map_or(0.0, |(q, cq, _)| c * cq * initial.v[q]))
            .sum();
        if slip < 0.0 {
            integrator.active[row] = false;
        }
    }
    integrator.consistent_rates(&mut initial)?;
    Ok(Prepared {
        integrator,
        initial,
        warnings,
        highest_mode_hz,
        substeps,
        engines,
        controller,
    })
}

fn constraints(
    model: &Model,
    scenario: &Scenario,
    system: &System,
) -> Result<Vec<Constraint>, SimulateError> {
    let mut out: Vec<Constraint> = Vec::new();
    for (i, sp) in scenario.speeds.iter().enumerate() {
        let name = &model.nodes[sp.node].name;
        let Some(q) = system.q_of(sp.node) else {
            return Err(SimulateError::setup(
                format!(
                    "[[speed]] at {}: node `{name}` is clamped (fixed = true, or geared to a fixed node) \
                     and cannot follow a prescribed speed",
                    sp.origin
                ),
                "prescribe the speed of a free node, or remove `fixed` from the model",
            ));
        };
        if let Some(other) = out.iter().find(|c| c.q == q) {
            let o = &scenario.speeds[other.speed];
            let other_name = &model.nodes[o.node].name;
            let how = if o.node == sp.node {
                "is prescribed twice".to_string()
            } else {
                format!("is joined by ideal gears to node `{other_name}`, whose speed is prescribed at {}", o.origin)
            };
            return Err(SimulateError::setup(
                format!(
                    "[[speed]] at {}: node `{name}` {how}; the two constraints conflict",
                    sp.origin
                ),
                "prescribe one speed per rigidly geared group of nodes (remove one [[speed]])",
            ));
        }
        out.push(Constraint {
            dof: sp.node,
            q,
            speed: i,
        });
    }
    Ok(out)
}

/// Highest natural frequency (Hz) and the substeps: checks the step against the fastest
/// retained mode and chooses automatic substeps from the method's closed-form period error.
fn check_resolution(
    model: &Model,
    scenario: &Scenario,
    system: &System,
    constraints: &[Constraint],
    loops: &[WillisRow],
    warnings: &mut Vec<String>,
) -> Result<(f64, usize), SimulateError> {
    let set = &scenario.settings;
    // Blades at their reference speed (where the basis was built).
    let speeds = system.reference_rotor_speeds();
    let mats = system.matrices(0.0, &vec![true; system.rows.len()], &speeds);
    // The motions every constraint allows, v = T y: T^T K T and T^T M T (with prescribed
    // speeds only, T selects the coordinates that are not prescribed).
    let (basis, free) = null_space(system.n, constraints, loops, &mats.coefficients);
    let project = |m: &super::dense::Matrix| -> Vec<(usize, usize, f64)> {
        let mut t = Vec::new();
        for (i, bi) in basis.iter().enumerate() {
            for (j, bj) in basis.iter().enumerate() {
                let mij = m.get(i, j);
                if mij == 0.0 {
                    continue;
                }
                for &(a, ca) in bi {
                    for &(b, cb) in bj {
                        t.push((a, b, ca * mij * cb));
                    }
                }
            }
        }
        t
    };
    let k = Dense::from_triplets(free, &project(&mats.stiffness));
    let m = Dense::from_triplets(free, &project(&mats.mass));
    let Ok(values) = symmetric_definite_eigenvalues(&k, &m) else {
        // Singular mass: reported with the node's name when the initial rates are solved.
        return Ok((f64::NAN, set.substeps.unwrap_or(1)));
    };
    let hz: Vec<f64> = values
        .iter()
        .map(|&l| l.max(0.0).sqrt() / (2.0 * PI))
        .collect();
    let highest = hz.iter().copied().fold(0.0, f64::max);
    let retained = hz
        .iter()
        .copied()
        .filter(|&f| set.retain_below.map_or(true, |cut| f <= cut))
        .fold(0.0, f64::max);
    let params = AlphaParams::new(set.rho_inf);
    let omega = 2.0 * PI * retained;
    let substeps = match set.substeps {
        Some(k) => k,
        None if retained > 0.0 => (1..=MAX_AUTO_SUBSTEPS)
            .find(|&k| {
                oscillator_errors(&params, omega, set.step / k as f64)
                    .0
                    .abs()
                    <= AUTO_PERIOD_ERROR
            })
            .unwrap_or(MAX_AUTO_SUBSTEPS),
        None => 1,
    };
    let h_int = set.step / substeps as f64;
    if retained > 0.0 {
        let period = 1.0 / retained;
        let limit = period / MIN_STEPS_PER_PERIOD;
        if h_int > limit * (1.0 + 1e-12) || set.step > period / 2.0 {
            return Err(SimulateError::setup(
                format!(
                    "[simulation] at {}: the step {} s cannot resolve the fastest retained mode of `{}` \
                     at {retained:.6} Hz (period {period:.6} s): the output step must be below half \
                     the period and step / substeps at most period / {MIN_STEPS_PER_PERIOD} = {limit:.3e} s",
                    set.origin, set.step, model.name
                ),
                format!(
                    "reduce `step` below {:.3e} s, or set `retain_below` under {retained:.3} Hz to \
                     leave faster modes to the numerical damping (rho_inf < 1)",
                    period / 2.0
                ),
            ));
        }
        let (error, _) = oscillator_errors(&params, omega, h_int);
        if error.abs() > 10.0 * AUTO_PERIOD_ERROR {
            warnings.push(format!(
                "the fastest retained mode ({retained:.3} Hz) is integrated with a period error of \
                 {:.2e} (step / substeps = {h_int:.3e} s)",
                error.abs()
            ));
        }
    }
    if highest > retained * (1.0 + 1e-9) && set.rho_inf >= 1.0 {
        warnings.push(format!(
            "modes up to {highest:.1} Hz are above retain_below and rho_inf = 1 leaves them undamped; \
             they will ring at the step's aliased frequencies (set rho_inf < 1)"
        ));
    }
    Ok((highest, substeps))
}

fn initial_state(
    model: &Model,
    scenario: &Scenario,
    integ: &Integrator<'_>,
    warnings: &mut Vec<String>,
) -> Result<State, SimulateError> {
    let system = &integ.system;
    let n = system.n;
    let coeff = system.coefficients(0.0);
    let mut v = vec![0.0; n];
    if !model.planetaries.is_empty() {
        // Loops: the rigid kinematics give every node's speed, consistent with the Willis
        // rows and with the speeds given in the scenario.
        let speeds =
            with_interior_speeds(model, system, steady_node_speeds(model, scenario, system)?);
        for (dof, c) in coeff.iter().enumerate() {
            if let Some((q, cq, _)) = c {
                v[*q] = speeds[dof] / cq;
            }
        }
    } else if let Some(omega) = scenario.initial.speed {
        let speeds = steady_speeds(model, system, omega);
        for (dof, c) in coeff.iter().enumerate() {
            if let Some((q, cq, _)) = c {
                v[*q] = speeds[dof] / cq;
            }
        }
    }
    let mut set_by: Vec<Option<(usize, f64)>> = vec![None; n];
    for &(node, omega) in &scenario.initial.node_speeds {
        let Some((q, cq, _)) = coeff[node] else {
            if omega != 0.0 {
                return Err(SimulateError::setup(
                    format!(
                        "[initial] gives node `{}` a speed, but it is clamped",
                        model.nodes[node].name
                    ),
                    "remove it from [initial] nodes",
                ));
            }
            continue;
        };
        let value = omega / cq;
        if let Some((other, val)) = set_by[q] {
            if (val - value).abs() > 1e-12 * val.abs().max(value.abs()) {
                return Err(SimulateError::setup(
                    format!(
                        "[initial] gives nodes `{}` and `{}` speeds that their ideal gears do not allow",
                        model.nodes[other].name, model.nodes[node].name
                    ),
                    "give one speed per rigidly geared group of nodes",
                ));
            }
        }
        set_by[q] = Some((node, value));
        v[q] = value;
    }
    for c in &integ.constraints {
        let sp = &scenario.speeds[c.speed];
        let target = sp.profile.value(0.0);
        let cq = coeff[c.dof].map_or(1.0, |x| x.1);
        let now = v[c.q] * cq;
        if (now - target).abs() > 1e-9 * target.abs().max(1.0) {
            warnings.push(format!(
                "node `{}` starts at its prescribed speed {target} rad/s while [initial] gives it {now} rad/s; \
                 give [initial] speed = {target} (at the reference node: scaled by the gear ratios) for a steady start",
                model.nodes[c.dof].name
            ));
            v[c.q] = target / cq;
        }
    }
    let rows = system.rows.len();
    Ok(State {
        t: 0.0,
        v,
        s: vec![0.0; rows],
        vd: vec![0.0; n],
        sd: vec![0.0; rows],
        lambda: vec![0.0; integ.multipliers()],
    })
}

/// Steady speed of every physical DOF when the reference node turns at `omega`, through
/// shafts (equal speeds) and gears (ratios at t = 0).
fn steady_speeds(model: &Model, system: &System, omega: f64) -> Vec<f64> {
    let n_nodes = model.nodes.len();
    let mut speed = vec![f64::NAN; n_nodes];
    speed[model.reference.node] = omega;
    // The model is a tree: n - 1 relaxation sweeps reach every node.
    for _ in 0..n_nodes {
        for s in &model.shafts {
            if speed[s.first].is_nan() && !speed[s.second].is_nan() {
                speed[s.first] = speed[s.second];
            } else if speed[s.second].is_nan() && !speed[s.first].is_nan() {
                speed[s.second] = speed[s.first];
            }
        }
        for (g, gear) in model.gears.iter().enumerate() {
            let r = system.ratio(g, 0.0).0;
            if speed[gear.first].is_nan() && !speed[gear.second].is_nan() {
                speed[gear.first] = r * speed[gear.second];
            } else if speed[gear.second].is_nan() && !speed[gear.first].is_nan() {
                speed[gear.second] = speed[gear.first] / r;
            }
        }
    }
    let out: Vec<f64> = speed
        .iter()
        .zip(&model.nodes)
        .map(|(&w, node)| if w.is_nan() || node.fixed { 0.0 } else { w })
        .collect();
    with_interior_speeds(model, system, out)
}

/// Node speeds extended to every physical DOF: interior DOFs of continuous shafts turn
/// with the shaft, blade coordinates are at rest.
fn with_interior_speeds(model: &Model, system: &System, mut out: Vec<f64>) -> Vec<f64> {
    let n_nodes = model.nodes.len();
    out.resize(system.n_physical, 0.0);
    for row in &system.rows {
        if let Owner::Shaft { shaft, .. } = row.owner {
            let w = out[model.shafts[shaft].first];
            for &(dof, _) in &row.terms {
                if dof >= n_nodes {
                    out[dof] = w;
                }
            }
        }
    }
    out
}

/// An output node's sources, found once before the run.
struct OutputNode {
    /// Its physical DOF.
    dof: usize,
    /// The row of its angle.
    angle_row: usize,
    /// Index into `scenario.speeds` when its speed is prescribed.
    prescribed: Option<usize>,
}

/// An output torque's row and, when no ratio is scheduled, its strain-rate terms
/// (found once before the run; else per output row).
struct OutputTorque {
    /// The incidence row.
    row: usize,
    /// [`super::system::System::row_rate_terms`] of a system with constant coefficients.
    terms: Option<[Option<(usize, f64)>; 2]>,
}

impl<'a> Prepared<'a> {
    /// Warnings found while preparing.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The `[controller]`'s design at each scheduled speed, one line each (empty without one).
    pub fn controller_summary(&self) -> &[String] {
        self.controller.as_ref().map_or(&[], |c| c.summary())
    }

    /// The integrator, the initial state and the controller, for stepping by hand (tests,
    /// benchmarks of one controller sample).
    pub fn parts(&mut self) -> (&mut Integrator<'a>, &mut State, Option<&mut Controller>) {
        (
            &mut self.integrator,
            &mut self.initial,
            self.controller.as_mut(),
        )
    }

    /// Run to the end; `progress` is called with the fraction done (0..=1) now and then.
    ///
    /// # Errors
    /// [`SimulateError::Failed`] if the state stops being finite or a clutch chatters.
    pub fn run(self, progress: &mut dyn FnMut(f64)) -> Result<SimResult, SimulateError> {
        self.run_with_rows(progress, &mut |_| {})
    }

    /// Rows the run will produce: t = 0 and every output step to the duration.
    pub fn output_rows(&self) -> usize {
        let set = &self.integrator.scenario.settings;
        (set.duration / set.step + 1e-9).floor() as usize + 1
    }

    /// [`Self::run`], handing each output row (the values of [`SimResult::names`], in
    /// order) to `row` as soon as it is complete: a CSV can be formatted while the
    /// run goes on (`signal::CsvStream`).
    ///
    /// # Errors
    /// As [`Self::run`].
    pub fn run_with_rows(
        mut self,
        progress: &mut dyn FnMut(f64),
        row: &mut dyn FnMut(&[f64]),
    ) -> Result<SimResult, SimulateError> {
        let scenario = self.integrator.scenario;
        let model = self.integrator.model;
        let set = &scenario.settings;
        let samples = self.output_rows() - 1;
        let h = set.step / self.substeps as f64;
        let out = &scenario.output;
        let mut names = vec!["time".to_string()];
        let nodes: Vec<OutputNode> = out
            .nodes
            .iter()
            .map(|&node| {
                let n = &model.nodes[node].name;
                names.push(format!("{n}.angle"));
                names.push(format!("{n}.speed"));
                OutputNode {
                    dof: node,
                    angle_row: self.integrator.angle_row(node),
                    prescribed: self
                        .integrator
                        .constraints
                        .iter()
                        .find(|c| c.dof == node)
                        .map(|c| c.speed),
                }
            })
            .collect();
        let shaft_rows: Vec<usize> = out
            .shafts
            .iter()
            .map(|&s| {
                names.push(format!("{}.torque", model.shafts[s].name));
                self.integrator
                    .system
                    .row_of(Owner::Shaft {
                        shaft: s,
                        element: 0,
                    })
                    .unwrap_or(0)
            })
            .collect();
        let gear_rows: Vec<usize> = out
            .gears
            .iter()
            .map(|&g| {
                names.push(format!("{}.torque", model.gears[g].name));
                self.integrator.system.row_of(Owner::Gear(g)).unwrap_or(0)
            })
            .collect();
        let drive: Vec<usize> = out
            .drive_torques
            .iter()
            .filter_map(|&node| {
                names.push(format!("{}.drive_torque", model.nodes[node].name));
                self.integrator
                    .constraints
                    .iter()
                    .position(|c| c.dof == node)
            })
            .collect();
        if let Some(e) = &self.engines {
            names.extend(e.column_names(&out.engines));
        }
        let blade_blocks: Vec<usize> = out
            .rotors
            .iter()
            .map(|&r| {
                let name = &model.rotors[r].name;
                names.push(format!("{name}.lag_tip"));
                names.push(format!("{name}.lag_angle"));
                self.integrator
                    .system
                    .blades
                    .iter()
                    .position(|b| b.reduced.rotor == r)
                    .unwrap_or(0)
            })
            .collect();
        if out.energy {
            names.push("energy".into());
        }
        if let Some(c) = &self.controller {
            names.extend(c.column_names(model));
        }
        let system = &self.integrator.system;
        let torques: Vec<OutputTorque> = shaft_rows
            .iter()
            .chain(&gear_rows)
            .map(|&row| OutputTorque {
                row,
                terms: system.is_fixed().then(|| system.row_rate_terms(row, 0.0)),
            })
            .collect();
        let mut columns = vec![Vec::with_capacity(samples + 1); names.len()];
        let mut values = Vec::with_capacity(names.len());
        let mut st = self.initial.clone();
        let mut steps = 0;
        let report_every = (samples / 100).max(1);
        for i in 0..=samples {
            if i > 0 {
                // The engines step at the output step, their torques held over its substeps.
                if let Some(e) = &mut self.engines {
                    e.advance(scenario, &mut self.integrator, &st, set.step)?;
                }
                for _ in 0..self.substeps {
                    if let Some(c) = &mut self.controller {
                        c.before_step(&mut self.integrator, &st, h);
                    }
                    st = self.integrator.advance(st, h)?;
                    self.integrator.observe(&st);
                    steps += 1;
                }
                if let Some(e) = &mut self.engines {
                    e.observe(&self.integrator, &st)?;
                }
                // Land exactly on the output grid (no drift of t by rounding).
                st.t = i as f64 * set.step;
            }
            if !(st.v.iter().all(|x| x.is_finite()) && st.s.iter().all(|x| x.is_finite())) {
                return Err(SimulateError::Failed {
                    time: st.t,
                    message: "the state is no longer finite".into(),
                });
            }
            // The row first, then its values appended to the columns.
            values.clear();
            self.record(&st, &nodes, &torques, &drive, &mut values);
            for &b in &blade_blocks {
                let block = &self.integrator.system.blades[b];
                let tip: f64 = block
                    .reduced
                    .tip
                    .iter()
                    .zip(&block.rows)
                    .map(|(p, &row)| p * st.s[row])
                    .sum();
                values.push(tip);
                values.push(tip / block.reduced.length);
            }
            if out.energy {
                values.push(self.integrator.energy(&st));
            }
            if let Some(c) = &mut self.controller {
                if i == 0 {
                    // The first sampling instant, so that row 0 shows its command.
                    c.prime(&self.integrator, &st);
                }
                c.columns(&self.integrator, &st, &mut |x| values.push(x));
            }
            for (column, &x) in columns.iter_mut().zip(&values) {
                column.push(x);
            }
            row(&values);
            if i % report_every == 0 {
                progress(i as f64 / samples.max(1) as f64);
            }
        }
        if let Some(c) = &self.controller {
            self.warnings.extend(c.clipping_note());
            self.warnings.extend(c.battery_note());
        }
        Ok(SimResult {
            names,
            columns,
            events: self.integrator.events.clone(),
            engine_events: self.engines.map(|e| e.notes).unwrap_or_default(),
            warnings: self.warnings,
            steps,
            factorizations: self.integrator.factorizations,
            highest_mode_hz: self.highest_mode_hz,
            substeps: self.substeps,
        })
    }

    /// Append the time, node, torque, drive-torque and engine values of `st` to `values`.
    fn record(
        &self,
        st: &State,
        nodes: &[OutputNode],
        torques: &[OutputTorque],
        drive: &[usize],
        values: &mut Vec<f64>,
    ) {
        let integ = &self.integrator;
        let scenario = integ.scenario;
        // Each output DOF's own coefficient: all of them (`coefficients`) cost a Vec
        // and the powf of every node, per output row.
        let coeff = |dof: usize| integ.system.coefficient(dof, st.t);
        values.push(st.t);
        for node in nodes {
            let (angle, speed) = match node.prescribed {
                Some(speed) => {
                    let profile = &scenario.speeds[speed].profile;
                    (profile.integral(st.t), profile.value(st.t))
                }
                None => (
                    st.s[node.angle_row],
                    coeff(node.dof).map_or(0.0, |(q, c, _)| c * st.v[q]),
                ),
            };
            values.push(angle);
            values.push(speed);
        }
        for torque in torques {
            // Torque K s + C s' with the strain rate B v at this instant.
            let k = torque.row;
            let r = &integ.system.rows[k];
            let terms = torque
                .terms
                .unwrap_or_else(|| integ.system.row_rate_terms(k, st.t));
            let u: f64 = terms
                .iter()
                .map(|term| term.map_or(0.0, |(q, c)| c * st.v[q]))
                .sum();
            let torque = if integ.active[k] {
                r.stiffness * st.s[k] + r.damping * u
            } else {
                0.0
            };
            values.push(torque);
        }
        for &c in drive {
            // The stage equation carries -c lambda as the constraint's generalized force.
            values.push(-st.lambda[c]);
        }
        if let Some(e) = &self.engines {
            e.sample(&scenario.output.engines, integ, st, &mut |x| values.push(x));
        }
    }
}
