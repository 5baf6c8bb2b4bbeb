//! The `[controller]`'s gains on the simulate state, designed before the run.
//!
//! At each scheduled speed sigma the model is linearized as the simulation integrates it
//! ([`design_model`]): a node whose speed is prescribed cannot move about the operating
//! point, so it is `fixed` in the design model (no rigid spin is left when one is); a
//! `[[ratio]]` schedule takes the ratio that gives the rotor speed sigma with the other
//! side of the gear at its nominal speed; the blades use the simulate mesh
//! ([`BLADE_ELEMENTS`]) and the continuous shafts the simulate's element count.
//!
//! **State map x = T y.** The sensors y are the strains of the elastic rows, the blades'
//! Ritz displacements, each coordinate's speed minus its rigid-spin speed and the Ritz
//! velocities. The design gain has no component on the rigid angle (it acts through the
//! elastic modes only), so the angles need only be known up to a rigid rotation: they
//! are the least-squares solution of the incidence equations B q = s (exact for the
//! consistent strains of a tree; one angle pinned when the model spins freely). Blade FE
//! coordinates are the Ritz basis times the Ritz coordinates (x_blade = Phi eta: the
//! simulate's basis lives on the same mesh). Speeds: q' = (omega_d - omega_rigid,d) / c_d.
//! The gain on the simulate state is G = K T, once per scheduled speed.
//!
//! **Feed-forward.** K x_ss = H f with x_ss = [q_ss; 0] the static equilibrium under the
//! node torques f (q_ss = K_s^-1 F f when clamped; for a free drive train the
//! inertia-relief solution, the twist of the uniformly accelerated state: K_s q =
//! f - M r (r^T f) / (r^T M r)). For a free drive train the gain's component on the rigid
//! speed is dropped as well: the machine regulates no speed (pure damper).

use crate::assembly::constrained::{ConstrainedSystem, BLADE_ELEMENTS};
use crate::assembly::linear::{linearize, LinearParams};
use crate::control::drive_train::{
    damping_ratio, design_gains, Design, SchedulePoint, ScheduledController,
};
use crate::linalg::dense;
use crate::linalg::matrix::Matrix;
use crate::model::{Model, NodeId, ShaftKind};

use super::controller_spec::ControllerSpec;
use super::integrate::{Constraint, Integrator, State};
use super::scenario::Scenario;
use super::system::{Owner, System};
use super::SimulateError;

/// One input of the controller's gain, read from the simulate state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Sensor {
    /// Strain of row k (elastic row, or a blade's Ritz displacement).
    Strain(usize),
    /// Speed of physical DOF d minus its rigid-spin speed, rad/s.
    Speed(usize),
    /// Velocity of generalized coordinate q (a blade's Ritz velocity).
    Rate(usize),
    /// External torque on a node (scenario sources and held engine torques), N m.
    Load(NodeId),
    /// Lag moment per blade of `scenario.blade_loads[i]`, N m.
    BladeLoad(usize),
    /// Rigid-spin acceleration of physical DOF d, rad/s^2 (its inertial load enters the
    /// static equilibrium of a clamped design model: speed changes at held engine speed).
    Acceleration(usize),
}

impl Sensor {
    /// Its value in state `st`; `omega_ref` is the reference node's rigid-spin speed.
    pub(crate) fn read(
        &self,
        integ: &Integrator<'_>,
        st: &State,
        rigid: &RigidSpin,
        omega_ref: f64,
    ) -> f64 {
        match *self {
            Sensor::Strain(k) => st.s[k],
            Sensor::Rate(q) => st.v[q],
            Sensor::Speed(d) => {
                let own = integ
                    .system
                    .coefficient(d, st.t)
                    .map_or(0.0, |(q, c, _)| c * st.v[q]);
                own - rigid.speed(integ, d, st.t, omega_ref)
            }
            Sensor::Load(node) => {
                let sources: f64 = integ
                    .scenario
                    .torques
                    .iter()
                    .filter(|s| s.node == node)
                    .filter_map(|s| integ.source_value(s, st.t, st))
                    .sum();
                sources + integ.held_torques.get(node).copied().unwrap_or(0.0)
            }
            Sensor::BladeLoad(i) => {
                let source = &integ.scenario.blade_loads[i].source;
                integ.source_value(source, st.t, st).unwrap_or(0.0)
            }
            Sensor::Acceleration(d) => rigid.acceleration(integ, d, st.t, omega_ref),
        }
    }
}

/// How a link of the speed tree relates a node to its parent.
#[derive(Clone, Copy, Debug)]
enum Link {
    Shaft,
    /// The node is the gear's first wheel: speed(node) = ratio speed(parent).
    First(usize),
    /// The node is the gear's second wheel: speed(node) = speed(parent) / ratio.
    Second(usize),
}

/// Speed ratios of a rigid spin at the current gear ratios (the tree walked from the
/// reference node), and where the reference speed comes from.
#[derive(Clone, Debug)]
pub(crate) struct RigidSpin {
    order: Vec<(NodeId, NodeId, Link)>,
    reference: NodeId,
    n_nodes: usize,
    /// Shaft-interior physical DOF -> the node whose speed it shares.
    interior_node: Vec<NodeId>,
    /// A prescribed speed (physical DOF, index into `scenario.speeds`).
    anchor: Option<(usize, usize)>,
    /// Behind planetaries: (index into `scenario.speeds`, every node's speed per unit of
    /// it) of each prescribed speed; the rigid spin is their sum (no single ratio).
    kinematic: Option<Vec<(usize, Vec<f64>)>>,
}

impl RigidSpin {
    pub(crate) fn new(
        model: &Model,
        scenario: &Scenario,
        system: &System,
        constraints: &[Constraint],
    ) -> Self {
        let n_nodes = model.nodes.len();
        let mut seen = vec![false; n_nodes];
        seen[model.reference.node] = true;
        let mut order = Vec::new();
        let mut frontier = vec![model.reference.node];
        while let Some(p) = frontier.pop() {
            let mut visit = |node: NodeId, link: Link| {
                if !seen[node] {
                    seen[node] = true;
                    order.push((node, p, link));
                    frontier.push(node);
                }
            };
            for s in &model.shafts {
                if s.first == p {
                    visit(s.second, Link::Shaft);
                } else if s.second == p {
                    visit(s.first, Link::Shaft);
                }
            }
            for (g, gear) in model.gears.iter().enumerate() {
                if gear.second == p {
                    visit(gear.first, Link::First(g));
                } else if gear.first == p {
                    visit(gear.second, Link::Second(g));
                }
            }
        }
        let mut interior_node = Vec::new();
        for row in &system.rows {
            if let Owner::Shaft { shaft, .. } = row.owner {
                for &(dof, _) in &row.terms {
                    if dof >= n_nodes && dof - n_nodes >= interior_node.len() {
                        interior_node.resize(dof - n_nodes + 1, model.shafts[shaft].first);
                    }
                }
            }
        }
        RigidSpin {
            order,
            reference: model.reference.node,
            n_nodes,
            interior_node,
            anchor: constraints.first().map(|c| (c.dof, c.speed)),
            // One constraint per [[speed]], in their order (`run::constraints`).
            kinematic: super::planetary::prescribed_speed_map(model, scenario)
                .map(|map| map.into_iter().enumerate().collect()),
        }
    }

    /// Whether the spin follows the prescribed speeds through planetaries.
    pub(crate) fn is_kinematic(&self) -> bool {
        self.kinematic.is_some()
    }

    /// Rigid-spin speed of physical DOF `dof` at `t`, rad/s.
    pub(crate) fn speed(&self, integ: &Integrator<'_>, dof: usize, t: f64, omega_ref: f64) -> f64 {
        match &self.kinematic {
            Some(map) => self.kinematic_sum(integ, map, self.node_of(dof), |p| p.value(t)),
            None => self.ratio(&integ.system, dof, t) * omega_ref,
        }
    }

    /// `sum_i a_i(node) f(profile_i)` over the prescribed speeds of a planetary model.
    fn kinematic_sum(
        &self,
        integ: &Integrator<'_>,
        map: &[(usize, Vec<f64>)],
        node: NodeId,
        f: impl Fn(&super::profile::Profile) -> f64,
    ) -> f64 {
        map.iter()
            .map(|(speed, a)| a[node] * f(&integ.scenario.speeds[*speed].profile))
            .sum()
    }

    /// Rigid-spin speed of physical DOF `dof` per unit reference speed at `t`.
    pub(crate) fn ratio(&self, system: &System, dof: usize, t: f64) -> f64 {
        self.node_ratio(system, self.node_of(dof), t)
    }

    /// The same for a node: the product of the gear ratios on its path.
    fn node_ratio(&self, system: &System, node: NodeId, t: f64) -> f64 {
        self.node_ratio_and_log_rate(system, node, t).0
    }

    /// (ratio, d ln(ratio)/dt) of a node: the gear ratios on its path and their rates.
    fn node_ratio_and_log_rate(&self, system: &System, node: NodeId, t: f64) -> (f64, f64) {
        let (mut ratio, mut log_rate) = (1.0, 0.0);
        let mut at = node;
        while at != self.reference {
            let Some(&(_, parent, link)) = self.order.iter().find(|x| x.0 == at) else {
                return (0.0, 0.0);
            };
            let (exponent, g) = match link {
                Link::Shaft => (0.0, None),
                Link::First(g) => (1.0, Some(g)),
                Link::Second(g) => (-1.0, Some(g)),
            };
            if let Some(g) = g {
                let (r, rate) = system.ratio(g, t);
                ratio *= r.powf(exponent);
                log_rate += exponent * rate / r;
            }
            at = parent;
        }
        (ratio, log_rate)
    }

    fn node_of(&self, dof: usize) -> NodeId {
        if dof < self.n_nodes {
            dof
        } else {
            self.interior_node
                .get(dof - self.n_nodes)
                .copied()
                .unwrap_or(self.reference)
        }
    }

    /// Rigid-spin acceleration of physical DOF `dof` at `t`, rad/s^2: d/dt (s_d Omega_ref)
    /// with Omega_ref = omega_p / s_p from the prescribed speed (0 without one).
    pub(crate) fn acceleration(
        &self,
        integ: &Integrator<'_>,
        dof: usize,
        t: f64,
        omega_ref: f64,
    ) -> f64 {
        if let Some(map) = &self.kinematic {
            return self.kinematic_sum(integ, map, self.node_of(dof), |p| p.rate(t));
        }
        let Some((p, speed)) = self.anchor else {
            return 0.0;
        };
        let system = &integ.system;
        let (s_p, l_p) = self.node_ratio_and_log_rate(system, self.node_of(p), t);
        if s_p == 0.0 {
            return 0.0;
        }
        let profile = &integ.scenario.speeds[speed].profile;
        // Omega_ref' = (omega_p' - s_p' Omega_ref) / s_p.
        let reference_rate = (profile.rate(t) - s_p * l_p * omega_ref) / s_p;
        let (s_d, l_d) = self.node_ratio_and_log_rate(system, self.node_of(dof), t);
        s_d * (l_d * omega_ref + reference_rate)
    }

    /// The reference node's rigid-spin speed, rad/s: from the prescribed speed when
    /// there is one, else the reference node's own speed in the state.
    pub(crate) fn reference_speed(&self, integ: &Integrator<'_>, st: &State) -> f64 {
        if let Some(map) = &self.kinematic {
            return self.kinematic_sum(integ, map, self.reference, |p| p.value(st.t));
        }
        match self.anchor {
            Some((dof, speed)) => {
                let r = self.ratio(&integ.system, dof, st.t);
                let w = integ.scenario.speeds[speed].profile.value(st.t);
                if r == 0.0 {
                    0.0
                } else {
                    w / r
                }
            }
            None => integ.node_speed(st, self.reference),
        }
    }
}

/// The schedule on the simulate state.
pub(crate) struct Gains {
    /// u = -K_aug [y; f] with K_aug = [G, -H] per scheduled speed.
    pub(crate) controller: ScheduledController,
    /// What y and f are.
    pub(crate) sensors: Vec<Sensor>,
    /// One line per scheduled speed (targeted pole, open and closed loop).
    pub(crate) summary: Vec<String>,
    /// T per scheduled speed (rows: linear states; columns: the sensors before the loads).
    pub(crate) maps: Vec<Vec<Vec<f64>>>,
}

/// The model the design at rotor speed ratio `sigma` linearizes (module doc).
pub fn design_model(model: &Model, scenario: &Scenario, sigma: f64) -> Model {
    let mut dm = model.clone();
    for sp in &scenario.speeds {
        dm.nodes[sp.node].fixed = true;
    }
    if let Some(r) = scenario.ratios.first() {
        dm.gears[r.gear].ratio = ratio_at(model, r.gear, sigma);
    }
    dm.speed_ratio = speed_ratios(&dm);
    dm
}

/// The ratio of gear `g` that turns the reference node at `sigma` times its speed with
/// the gear's far side at its nominal speed.
pub fn ratio_at(model: &Model, g: usize, sigma: f64) -> f64 {
    let base = model.gears[g].ratio;
    if reference_on_first_side(model, g) {
        base * sigma
    } else {
        base / sigma
    }
}

/// Rotor speed ratio of gear `g` at ratio `ratio` (inverse of [`ratio_at`]).
pub fn speed_of_ratio(model: &Model, g: usize, ratio: f64) -> f64 {
    let base = model.gears[g].ratio;
    if reference_on_first_side(model, g) {
        ratio / base
    } else {
        base / ratio
    }
}

fn reference_on_first_side(model: &Model, g: usize) -> bool {
    let n = model.nodes.len();
    let mut seen = vec![false; n];
    let mut stack = vec![model.reference.node];
    seen[model.reference.node] = true;
    while let Some(p) = stack.pop() {
        let shafts = model.shafts.iter().map(|s| (s.first, s.second));
        let gears = model
            .gears
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != g)
            .map(|(_, x)| (x.first, x.second));
        for (a, b) in shafts.chain(gears) {
            for (from, to) in [(a, b), (b, a)] {
                if from == p && !seen[to] {
                    seen[to] = true;
                    stack.push(to);
                }
            }
        }
    }
    seen[model.gears[g].first]
}

/// Node speed ratios to the reference through shafts (equal) and gears (ratios).
fn speed_ratios(model: &Model) -> Vec<f64> {
    let n = model.nodes.len();
    let mut s = vec![f64::NAN; n];
    s[model.reference.node] = 1.0;
    for _ in 0..n {
        for sh in &model.shafts {
            if s[sh.first].is_nan() {
                s[sh.first] = s[sh.second];
            } else if s[sh.second].is_nan() {
                s[sh.second] = s[sh.first];
            }
        }
        for gear in &model.gears {
            if s[gear.first].is_nan() {
                s[gear.first] = gear.ratio * s[gear.second];
            } else if s[gear.second].is_nan() {
                s[gear.second] = s[gear.first] / gear.ratio;
            }
        }
    }
    s.iter()
        .map(|x| if x.is_nan() { 0.0 } else { *x })
        .collect()
}

/// The range of rotor speed ratios the scenario's own laws give: the initial speed, a
/// prescribed speed of the reference node, the rotor speeds the prescribed speeds impose
/// through planetaries, and the rotor speed a `[[ratio]]` implies with the gear's far
/// side at its nominal speed. `None` when none of them is given.
pub fn scenario_speed_range(model: &Model, scenario: &Scenario) -> Option<(f64, f64)> {
    let nominal = model.reference.speed;
    let mut values = Vec::new();
    if let Some(w) = scenario.initial.speed {
        values.push(w / nominal);
    }
    for sp in scenario
        .speeds
        .iter()
        .filter(|s| s.node == model.reference.node)
    {
        let (lo, hi) = sp.profile.range();
        values.extend([lo / nominal, hi / nominal]);
    }
    // Behind planetaries the prescribed speeds (machines, engines) set the rotor's.
    values.extend(
        super::planetary::kinematic_rotor_speeds(model, scenario)
            .iter()
            .map(|w| w / nominal),
    );
    for r in &scenario.ratios {
        let (lo, hi) = r.profile.range();
        values.extend([
            speed_of_ratio(model, r.gear, lo),
            speed_of_ratio(model, r.gear, hi),
        ]);
    }
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (!values.is_empty()).then_some((lo.abs().min(hi.abs()), lo.abs().max(hi.abs())))
}

/// Design at every scheduled speed and express the gains on the simulate state.
pub(crate) fn scheduled_gains(
    model: &Model,
    scenario: &Scenario,
    spec: &ControllerSpec,
    system: &System,
) -> Result<Gains, SimulateError> {
    let fail = |what: String, help: &str| {
        SimulateError::setup(format!("[controller] at {}: {what}", spec.origin), help)
    };
    if scenario.ratios.len() > 1 {
        return Err(fail(
            "more than one [[ratio]] schedule: the design does not know which one sets the rotor speed".into(),
            "schedule one gear ratio when a controller runs",
        ));
    }
    let elements = element_counts(model, system);
    let continuous: Vec<usize> = model
        .shafts
        .iter()
        .zip(&elements)
        .filter(|(s, _)| matches!(s.kind, ShaftKind::Continuous { .. }))
        .map(|(_, &e)| e)
        .collect();
    if continuous.windows(2).any(|w| w[0] != w[1]) {
        return Err(fail(
            format!(
                "the continuous shafts have different element counts in the simulation ({continuous:?}); \
                 the linear model uses one count for all"
            ),
            "model the shafts as lumped, or give them similar stiffness-to-inertia ratios",
        ));
    }
    let shaft_elements = continuous.first().copied().unwrap_or(4);
    let dt_rows: Vec<usize> = (0..system.rows.len())
        .filter(|&k| matches!(system.rows[k].owner, Owner::Shaft { .. } | Owner::Gear(_)))
        .collect();
    let mut load_nodes: Vec<NodeId> = scenario.torques.iter().map(|s| s.node).collect();
    if scenario.engines.enabled {
        load_nodes.extend(model.engines.iter().map(|e| e.node));
    }
    load_nodes.sort_unstable();
    load_nodes.dedup();
    let loads: Vec<Sensor> = load_nodes
        .into_iter()
        .map(Sensor::Load)
        .chain((0..scenario.blade_loads.len()).map(Sensor::BladeLoad))
        .collect();

    let mut sensors: Vec<Sensor> = dt_rows.iter().map(|&k| Sensor::Strain(k)).collect();
    for b in &system.blades {
        sensors.extend(b.rows.iter().map(|&k| Sensor::Strain(k)));
    }
    let mut layout: Option<Vec<usize>> = None;
    let mut points = Vec::new();
    let mut summary = Vec::new();
    let mut maps = Vec::new();
    let inputs: Vec<String> = spec
        .inputs
        .iter()
        .map(|&i| model.nodes[i].name.clone())
        .collect();
    for &sigma in &spec.speeds {
        let dm = design_model(model, scenario, sigma);
        let params = LinearParams {
            speed: sigma,
            inputs: inputs.clone(),
            disturbances: Vec::new(),
            outputs: Vec::new(),
            shaft_elements,
            blade_elements: BLADE_ELEMENTS,
        };
        let lin = linearize(&dm, &params).map_err(|e| {
            fail(
                format!("the model cannot be linearized at speed {sigma}: {e}"),
                "fix the model or the controller's inputs",
            )
        })?;
        let clamped = lin.rigid_body_modes == 0;
        let dspec = spec.design_spec(if clamped {
            Vec::new()
        } else {
            vec![model.reference.node]
        });
        let d = design_gains(&lin, &dspec).map_err(|e| {
            fail(
                format!("the design at speed {sigma} failed: {e}"),
                "change the weights (target_mode, input_weight, max_frequency_ratio)",
            )
        })?;
        let sys = ConstrainedSystem::with_blade_elements(&dm, &elements, BLADE_ELEMENTS);
        let n = lin.dofs();
        let speed_dofs = representative_dofs(&sys, model.nodes.len() + interior_count(&sys));
        if layout.is_none() {
            sensors.extend(speed_dofs.iter().map(|&d| Sensor::Speed(d)));
            for b in &system.blades {
                sensors.extend(b.q.iter().map(|&q| Sensor::Rate(q)));
            }
            sensors.extend(&loads);
            if clamped {
                sensors.extend(speed_dofs.iter().map(|&d| Sensor::Acceleration(d)));
            }
            layout = Some(speed_dofs.clone());
        } else if layout.as_ref() != Some(&speed_dofs) {
            return Err(fail(
                "the design models' coordinates differ between scheduled speeds".into(),
                "report this",
            ));
        }
        let k = regulator_gain(&d, n, clamped);
        let t_map = state_map(&dm, system, &sys, &dt_rows, &speed_dofs, clamped)
            .ok_or_else(|| fail("the state map cannot be built".into(), "report this"))?;
        let g = k.mul(&t_map);
        maps.push(t_map.to_rows());
        let mut f = load_forces(model, scenario, system, &sys, &loads);
        if clamped {
            // The rigid acceleration a_d of each coordinate loads it with -M[:, q] a_d / c.
            let mass = Matrix::from_rows(&lin.mass, n);
            let inertial = Matrix::from_fn(n, speed_dofs.len(), |i, k| {
                sys.single_term(speed_dofs[k])
                    .map_or(0.0, |(q, c)| -mass[(i, q)] / c)
            });
            f = Matrix::from_fn(n, f.cols() + inertial.cols(), |i, j| {
                if j < f.cols() {
                    f[(i, j)]
                } else {
                    inertial[(i, j - f.cols())]
                }
            });
        }
        let h = feed_forward(&dm, &sys, &lin, &k, &f, clamped).ok_or_else(|| {
            fail(
                format!("the static response at speed {sigma} is singular"),
                "check the model's stiffnesses",
            )
        })?;
        let m = k.rows();
        let aug = Matrix::from_fn(m, g.cols() + h.cols(), |i, j| {
            if j < g.cols() {
                g[(i, j)]
            } else {
                -h[(i, j - g.cols())]
            }
        });
        summary.push(format!(
            "controller `{}` at speed {sigma}: targeted mode {:.4} Hz, open-loop zeta {:.4}; \
             closed loop {:.4} Hz, zeta {:.4}",
            spec.name,
            d.open_target.re.hypot(d.open_target.im) / (2.0 * std::f64::consts::PI),
            damping_ratio(d.open_target),
            d.closed_target.re.hypot(d.closed_target.im) / (2.0 * std::f64::consts::PI),
            damping_ratio(d.closed_target),
        ));
        points.push(SchedulePoint {
            speed: sigma,
            design: Design {
                k: aug.to_rows(),
                ..d
            },
        });
    }
    let controller = ScheduledController::new(&points)
        .ok_or_else(|| fail("no scheduled speed".into(), "give speeds = [1.0]"))?;
    Ok(Gains {
        controller,
        sensors,
        summary,
        maps,
    })
}

/// Elements per shaft as the simulation built them (1 for a lumped shaft).
fn element_counts(model: &Model, system: &System) -> Vec<usize> {
    let mut counts = vec![0; model.shafts.len()];
    for row in &system.rows {
        if let Owner::Shaft { shaft, .. } = row.owner {
            counts[shaft] += 1;
        }
    }
    counts
}

fn interior_count(sys: &ConstrainedSystem) -> usize {
    sys.interior.iter().map(Vec::len).sum()
}

/// For each drive-train coordinate of the linear model (in q order), the first physical
/// DOF (node or shaft interior) that moves with it.
fn representative_dofs(sys: &ConstrainedSystem, drive_train_dofs: usize) -> Vec<usize> {
    let mut first: Vec<Option<usize>> = vec![None; sys.n];
    for d in 0..drive_train_dofs {
        if let Some((q, _)) = sys.single_term(d) {
            first[q].get_or_insert(d);
        }
    }
    first.into_iter().flatten().collect()
}

/// K on the linear state; for a free drive train without its rigid-speed component.
fn regulator_gain(d: &Design, n: usize, clamped: bool) -> Matrix {
    let mut k = Matrix::from_rows(&d.k, 2 * n);
    if clamped {
        return k;
    }
    // z = [w eta (ne); eta' (rigid, then ne)]: the rigid speed is z[ne].
    let nz = d.reduced.p.len();
    let ne = (nz - 1) / 2;
    for i in 0..k.rows() {
        let kz = d.reduced.k.get(i).unwrap_or(&d.reduced.k[0])[ne];
        for c in 0..2 * n {
            k[(i, c)] -= kz * d.reduced.p[ne][c];
        }
    }
    k
}

/// T (2n x sensors without loads): x = T y (module doc).
fn state_map(
    dm: &Model,
    system: &System,
    sys: &ConstrainedSystem,
    dt_rows: &[usize],
    speed_dofs: &[usize],
    clamped: bool,
) -> Option<Matrix> {
    let n = sys.n;
    let blade_rows: usize = system.blades.iter().map(|b| b.rows.len()).sum();
    let cols = dt_rows.len() + blade_rows + speed_dofs.len() + blade_rows;
    let mut t = Matrix::zeros(2 * n, cols);
    // Drive-train angles by least squares on the incidence rows.
    let dt_q: Vec<usize> = speed_dofs
        .iter()
        .filter_map(|&d| sys.single_term(d).map(|x| x.0))
        .collect();
    let col_of = |q: usize| dt_q.iter().position(|&x| x == q);
    let mut b = Matrix::zeros(dt_rows.len(), dt_q.len());
    for (i, &k) in dt_rows.iter().enumerate() {
        let row = &system.rows[k];
        for (slot, &(dof, coeff)) in row.terms.iter().enumerate() {
            let coeff = match (slot, row.mesh_of) {
                (1, Some(g)) => -dm.gears[g].ratio,
                _ => coeff,
            };
            // Behind a planetary a node's angle is a combination of several q.
            for &(q, c) in &sys.physical_to_q[dof] {
                if let Some(j) = col_of(q) {
                    b[(i, j)] += coeff * c;
                }
            }
        }
    }
    if !dt_q.is_empty() {
        let mut normal = b.t().mul(&b);
        if !clamped {
            // Pin the rigid rotation (the reference angle, a combination of q behind a
            // planetary): the gain does not see it.
            let scale = (0..normal.rows()).map(|i| normal[(i, i)]).sum::<f64>() / dt_q.len() as f64;
            let scale = if scale > 0.0 { scale } else { 1.0 };
            let mut pin = vec![0.0; dt_q.len()];
            for &(q, c) in &sys.physical_to_q[dm.reference.node] {
                pin[col_of(q)?] += c;
            }
            if pin.iter().all(|&x| x == 0.0) {
                return None;
            }
            for (i, &pi) in pin.iter().enumerate() {
                for (j, &pj) in pin.iter().enumerate() {
                    normal[(i, j)] += scale * pi * pj;
                }
            }
        }
        let l = dense::solve(&normal, &b.t())?;
        for (j, &q) in dt_q.iter().enumerate() {
            for i in 0..dt_rows.len() {
                t[(q, i)] = l[(j, i)];
            }
        }
    }
    // Blades: x_FE = Phi eta (angles) and Phi eta' (rates).
    let mut col = dt_rows.len();
    let rate0 = dt_rows.len() + blade_rows + speed_dofs.len();
    for blade in &system.blades {
        let lb = sys.blades.iter().find(|x| x.rotor == blade.reduced.rotor)?;
        for (j, shape) in blade.reduced.shapes.iter().enumerate() {
            if shape.len() != lb.dofs.len() {
                return None;
            }
            for (i, &pd) in lb.dofs.iter().enumerate() {
                let (q, c) = sys.single_term(pd)?;
                t[(q, col + j)] += shape[i] / c;
                t[(n + q, rate0 + col - dt_rows.len() + j)] += shape[i] / c;
            }
        }
        col += blade.rows.len();
    }
    // Speeds relative to the rigid spin.
    for (k, &d) in speed_dofs.iter().enumerate() {
        let (q, c) = sys.single_term(d)?;
        t[(n + q, dt_rows.len() + blade_rows + k)] = 1.0 / c;
    }
    Some(t)
}

/// Generalized forces of the linear model per unit load (n x loads): a node torque on
/// its coordinate; a lag moment M per blade distributed as m r / I_e over each blade (the
/// simulation's [[blade_load]]): N M on the hub and N int m r N_i / I_e M on the FE DOFs.
fn load_forces(
    model: &Model,
    scenario: &Scenario,
    system: &System,
    sys: &ConstrainedSystem,
    loads: &[Sensor],
) -> Matrix {
    let mut f = Matrix::zeros(sys.n, loads.len());
    for (j, load) in loads.iter().enumerate() {
        match *load {
            Sensor::Load(node) => {
                for &(q, c) in &sys.physical_to_q[node] {
                    f[(q, j)] += c;
                }
            }
            Sensor::BladeLoad(i) => {
                let rotor = scenario.blade_loads[i].rotor;
                let (Some(lb), Some(rb)) = (
                    sys.blades.iter().find(|b| b.rotor == rotor),
                    system.blades.iter().find(|b| b.reduced.rotor == rotor),
                ) else {
                    continue;
                };
                // I_e from the reduced blade: load = coupling / I_e per coordinate.
                let Some(k) = rb.reduced.load.iter().position(|&x| x != 0.0) else {
                    continue;
                };
                let inertia = rb.reduced.coupling[k] / rb.reduced.load[k];
                let r = &model.rotors[rotor];
                for &(q, c) in &sys.physical_to_q[r.hub] {
                    f[(q, j)] += c * r.blades as f64;
                }
                for (p, &d) in lb.dofs.iter().enumerate() {
                    if let Some((q, c)) = sys.single_term(d) {
                        f[(q, j)] += c * lb.coupling[p] / inertia;
                    }
                }
            }
            _ => {}
        }
    }
    f
}

/// H (m x loads): K x_ss = H f (module doc), f the generalized forces per unit load.
fn feed_forward(
    dm: &Model,
    sys: &ConstrainedSystem,
    lin: &crate::assembly::linear::LinearModel,
    k: &Matrix,
    f: &Matrix,
    clamped: bool,
) -> Option<Matrix> {
    let n = sys.n;
    let stiffness = Matrix::from_rows(&lin.stiffness, n);
    let q_ss = if clamped {
        dense::solve(&stiffness, f)?
    } else {
        let mass = Matrix::from_rows(&lin.mass, n);
        let mut r = Matrix::zeros(n, 1);
        for d in 0..dm.nodes.len() {
            if let Some((q, c)) = sys.single_term(d) {
                r[(q, 0)] = dm.speed_ratio[d] / c;
            }
        }
        for (s, interior) in sys.interior.iter().enumerate() {
            for &d in interior {
                if let Some((q, c)) = sys.single_term(d) {
                    r[(q, 0)] = dm.speed_ratio[dm.shafts[s].first] / c;
                }
            }
        }
        let mr = mass.mul(&r);
        let rmr = r.t().mul(&mr)[(0, 0)];
        let relieved = f.sub(&mr.mul(&r.t().mul(f)).scale(1.0 / rmr));
        let mean_k = (0..n).map(|i| stiffness[(i, i)]).sum::<f64>() / n as f64;
        let mm = mr.t().mul(&mr)[(0, 0)];
        let a = stiffness.add(&mr.mul(&mr.t()).scale(mean_k / mm));
        dense::solve(&a, &relieved)?
    };
    let k_angles = Matrix::from_fn(k.rows(), n, |i, j| k[(i, j)]);
    Some(k_angles.mul(&q_ss))
}
