//! Time stepping: the generalized-alpha step on the system of [`super::system`], with
//! prescribed speeds and the Willis relations of planetary gear sets as constraints
//! (Lagrange multipliers), freewheel events located inside the step, and the output samples.

use crate::model::{Model, NodeId};

use super::alpha::AlphaParams;
use super::dense::{ColumnLu, Lu, Matrix};
use super::scenario::{ramp_share, Scenario, TorqueLaw, TorqueSource};
use super::speed_update::SpeedUpdate;
use super::step_plan::StepPlan;
use super::system::{Coefficient, Matrices, System};
use super::SimulateError;

/// State at one time: velocities, strains and their rates.
#[derive(Clone, Debug)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Generalized velocities.
    pub v: Vec<f64>,
    /// Row strains (angles for the angle rows).
    pub s: Vec<f64>,
    /// Rates of v (the method's acceleration variable).
    pub vd: Vec<f64>,
    /// Rates of s.
    pub sd: Vec<f64>,
    /// Constraint multipliers of the last solve: the prescribed speeds first (minus the
    /// driving torque per unit c), then the Willis rows (the tangential tooth force of
    /// the planetary per unit tooth count, with sign).
    pub lambda: Vec<f64>,
}

/// A freewheel that engaged or released.
#[derive(Clone, Debug, PartialEq)]
pub struct ClutchEvent {
    /// Time located inside the step, s.
    pub time: f64,
    /// Shaft index.
    pub shaft: usize,
    /// True when it engaged, false when it released.
    pub engaged: bool,
}

/// One prescribed speed in generalized coordinates.
#[derive(Clone, Debug)]
pub struct Constraint {
    /// Physical DOF (node) driven.
    pub dof: usize,
    /// Its coordinate.
    pub q: usize,
    /// Index into `scenario.speeds`.
    pub speed: usize,
}

/// A planetary's Willis relation on the generalized velocities,
/// `sum_j a_j c_j(t) v_{q_j} = 0` (a clamped member drops out; terms on one q add).
#[derive(Clone, Debug)]
pub struct WillisRow {
    /// Index into `model.planetaries`.
    pub planetary: usize,
    /// (physical DOF, Willis coefficient a_j) of sun, carrier and ring.
    pub terms: [(usize, f64); 3],
}

impl WillisRow {
    /// The row of planetary `i` of the model.
    pub fn of(model: &Model, i: usize) -> Self {
        WillisRow {
            planetary: i,
            terms: model.planetaries[i].willis(),
        }
    }

    /// `(q, a c, a c')` of each member that is not clamped, with the coefficients
    /// `coefficients` of one time.
    pub fn in_coordinates<'c>(
        &'c self,
        coefficients: &'c [Coefficient],
    ) -> impl Iterator<Item = (usize, f64, f64)> + 'c {
        self.terms.iter().filter_map(move |&(dof, a)| {
            coefficients[dof].map(|(q, c, c_rate)| (q, a * c, a * c_rate))
        })
    }
}

/// One freewheel: its row and state.
#[derive(Clone, Debug)]
pub struct Clutch {
    /// Shaft index.
    pub shaft: usize,
    /// Row (first element of the shaft).
    pub row: usize,
    /// Largest twist seen, for the release tolerance.
    pub twist_scale: f64,
}

struct Factored {
    h: f64,
    /// Built while a schedule changed the matrices: not reusable.
    varying: bool,
    mats: Matrices,
    lu: ColumnLu,
    /// Corrects the solve to each step's blade speeds.
    update: SpeedUpdate,
    /// The matrices laid out for the step.
    plan: StepPlan,
}

/// Per-step vectors kept between steps, so that a step allocates nothing.
#[derive(Clone, Debug, Default)]
struct Workspace {
    speeds: Vec<f64>,
    v_hat: Vec<f64>,
    v_p: Vec<f64>,
    rhs: Vec<f64>,
    bvp: Vec<f64>,
    sigma: Vec<f64>,
    /// One blade block's predicted Ritz displacements.
    y: Vec<f64>,
}

/// The integrator for one scenario.
pub struct Integrator<'a> {
    /// The model.
    pub model: &'a Model,
    /// The scenario.
    pub scenario: &'a Scenario,
    /// The assembled system.
    pub system: System,
    /// Method parameters.
    pub params: AlphaParams,
    /// Prescribed speeds (multipliers `0..constraints.len()`).
    pub constraints: Vec<Constraint>,
    /// Willis rows of the planetaries (multipliers after those of the prescribed speeds).
    pub loops: Vec<WillisRow>,
    /// Freewheels.
    pub clutches: Vec<Clutch>,
    /// Row activity (false: open clutch).
    pub active: Vec<bool>,
    /// Located events.
    pub events: Vec<ClutchEvent>,
    /// Number of factorizations of the iteration matrix.
    pub factorizations: usize,
    /// Torques per model node held constant over the next step (the engines'), N m.
    pub held_torques: Vec<f64>,
    /// Machine torques per model node held over the next step (the `[controller]`'s), N m.
    pub control_torques: Vec<f64>,
    cache: Option<Factored>,
    /// Boxed so that lending it to a step moves a pointer, not seven vectors.
    work: Option<Box<Workspace>>,
    /// A state of an earlier step whose vectors the next step reuses.
    spare: Option<State>,
    /// Per `scenario.blade_loads` entry: its rotor's blade block and blade count, found
    /// once (the forcing runs every step); `None` when the rotor has no elastic blades.
    blade_load_targets: Vec<Option<(usize, f64)>>,
}

impl<'a> Integrator<'a> {
    /// Set up (no checks beyond the structure; see [`super::prepare`]).
    pub fn new(
        model: &'a Model,
        scenario: &'a Scenario,
        system: System,
        constraints: Vec<Constraint>,
        loops: Vec<WillisRow>,
        clutches: Vec<Clutch>,
    ) -> Self {
        let active = vec![true; system.rows.len()];
        let blade_load_targets = scenario
            .blade_loads
            .iter()
            .map(|load| {
                let block = system
                    .blades
                    .iter()
                    .position(|x| x.reduced.rotor == load.rotor)?;
                Some((block, model.rotors[load.rotor].blades as f64))
            })
            .collect();
        Integrator {
            model,
            scenario,
            params: AlphaParams::new(scenario.settings.rho_inf),
            system,
            constraints,
            loops,
            clutches,
            active,
            events: Vec::new(),
            factorizations: 0,
            held_torques: Vec::new(),
            control_torques: Vec::new(),
            cache: None,
            work: None,
            spare: None,
            blade_load_targets,
        }
    }

    /// Value of a source's law at `t`, `None` outside its window.
    pub(crate) fn source_value(&self, src: &TorqueSource, t: f64, state: &State) -> Option<f64> {
        if t < src.start || src.duration.is_some_and(|d| t >= src.start + d) {
            return None;
        }
        Some(match &src.law {
            TorqueLaw::Constant(v) => *v,
            TorqueLaw::Table(p) => p.value(t),
            TorqueLaw::Harmonic {
                amplitude,
                order,
                of,
                phase,
            } => amplitude * (order * self.angle_speed_at(*of, t, state).0 + phase).cos(),
            TorqueLaw::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * (2.0 * std::f64::consts::PI * frequency * t + phase).cos(),
            TorqueLaw::Aero { load, scale, ramp } => {
                let (psi, omega) = self.angle_speed_at(src.node, t, state);
                ramp_share(*ramp, t - src.start) * scale * load.torque(omega, psi)
            }
        })
    }

    /// Angle and speed of a node at `t >= state.t`: exact for a prescribed node; else the
    /// angle extrapolated with the speed of `state`, and that speed (explicit over the step).
    fn angle_speed_at(&self, node: usize, t: f64, state: &State) -> (f64, f64) {
        if let Some(c) = self.constraints.iter().find(|c| c.dof == node) {
            let profile = &self.scenario.speeds[c.speed].profile;
            return (profile.integral(t), profile.value(t));
        }
        let row = self.angle_row(node);
        (state.s[row] + (t - state.t) * state.sd[row], state.sd[row])
    }

    /// Generalized external force T^T tau at `t` (harmonic phases from `state`, which is
    /// at `state.t <= t`, extrapolated with its speeds), held engine torques and blade
    /// loads included.
    pub(crate) fn forcing(
        &self,
        t: f64,
        state: &State,
        coefficients: &[super::system::Coefficient],
    ) -> Vec<f64> {
        let mut b = vec![0.0; self.system.n];
        self.forcing_into(t, state, coefficients, &mut b);
        b
    }

    /// [`Self::forcing`] added into `b` (length n).
    fn forcing_into(&self, t: f64, state: &State, coefficients: &[Coefficient], b: &mut [f64]) {
        for src in &self.scenario.torques {
            if let (Some(tau), Some((q, c, _))) =
                (self.source_value(src, t, state), coefficients[src.node])
            {
                b[q] += c * tau;
            }
        }
        for torques in [&self.held_torques, &self.control_torques] {
            for (node, &tau) in torques.iter().enumerate() {
                if let Some((q, c, _)) = coefficients[node] {
                    b[q] += c * tau;
                }
            }
        }
        let loads = self
            .scenario
            .blade_loads
            .iter()
            .zip(&self.blade_load_targets);
        for (load, &target) in loads {
            let Some((block, blades)) = target else {
                continue;
            };
            let Some(moment) = self.source_value(&load.source, t, state) else {
                continue;
            };
            let block = &self.system.blades[block];
            // Virtual work of the m r-distributed load on v + r theta_hub: N M on the hub.
            if let Some((q, c, _)) = coefficients[block.reduced.hub] {
                b[q] += c * blades * moment;
            }
            for (&q, f) in block.q.iter().zip(&block.reduced.load) {
                b[q] += f * moment;
            }
        }
    }

    /// Rotor speed for each blade block's centrifugal stiffness in a step from `st`
    /// evaluated at `t`: the prescribed speed at `t` when the hub's group is driven,
    /// else the hub speed of `st` (explicit; see [`super::blades`]).
    pub fn rotor_speeds(&self, st: &State, t: f64) -> Vec<f64> {
        let mut out = Vec::new();
        self.rotor_speeds_into(st, t, &mut out);
        out
    }

    /// [`Self::rotor_speeds`] into `out` (cleared first).
    fn rotor_speeds_into(&self, st: &State, t: f64, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.system.blades.iter().map(|b| {
            let hub = b.reduced.hub;
            let Some((q, ch, _)) = self.system.coefficient(hub, t) else {
                return 0.0;
            };
            if let Some(c) = self.constraints.iter().find(|c| c.q == q) {
                let cd = self.system.coefficient(c.dof, t).map_or(1.0, |x| x.1);
                return self.scenario.speeds[c.speed].profile.value(t) * ch / cd;
            }
            let ch0 = self.system.coefficient(hub, st.t).map_or(0.0, |x| x.1);
            ch0 * st.v[q]
        }));
    }

    /// Subtract the blade blocks' elastic force K(Omega) y from `rhs`, with y per row.
    fn blade_forces(&self, speeds: &[f64], y: impl Fn(usize) -> f64, rhs: &mut [f64]) {
        for (b, &omega) in self.system.blades.iter().zip(speeds) {
            for (i, &qi) in b.q.iter().enumerate() {
                let f: f64 = b
                    .rows
                    .iter()
                    .enumerate()
                    .map(|(j, &row)| b.reduced.stiffness(i, j, omega) * y(row))
                    .sum();
                rhs[qi] -= f;
            }
        }
    }

    /// A node's own speed in the state `st`, rad/s (0 for a clamped node).
    pub fn node_speed(&self, st: &State, node: NodeId) -> f64 {
        self.system
            .coefficient(node, st.t)
            .map_or(0.0, |(q, c, _)| c * st.v[q])
    }

    /// Kinetic plus elastic energy of a state, J (open clutches hold none).
    pub fn energy(&self, st: &State) -> f64 {
        let speeds = self.rotor_speeds(st, st.t);
        let mats = self.system.matrices(st.t, &self.active, &speeds);
        let mut mv = vec![0.0; self.system.n];
        mats.mass.mul_add(1.0, &st.v, &mut mv);
        let kinetic: f64 = 0.5 * mv.iter().zip(&st.v).map(|(a, b)| a * b).sum::<f64>();
        let springs: f64 = self
            .system
            .rows
            .iter()
            .enumerate()
            .filter(|&(k, _)| self.active[k])
            .map(|(k, r)| 0.5 * r.stiffness * st.s[k] * st.s[k])
            .sum();
        let mut force = vec![0.0; self.system.n];
        self.blade_forces(&speeds, |row| -st.s[row], &mut force);
        let blades: f64 = self
            .system
            .blades
            .iter()
            .flat_map(|b| b.q.iter().zip(&b.rows))
            .map(|(&q, &row)| 0.5 * force[q] * st.s[row])
            .sum();
        kinetic + springs + blades
    }

    /// Row index of a node's angle.
    pub fn angle_row(&self, node: usize) -> usize {
        self.system.rows.len() - self.model.nodes.len() + node
    }

    /// Number of multipliers: prescribed speeds and Willis rows.
    pub fn multipliers(&self) -> usize {
        self.constraints.len() + self.loops.len()
    }

    /// The (n + multipliers) saddle matrix [[H, C^T], [C, 0]] factorized at step h.
    fn factor(&mut self, t: f64, h: f64, speeds: &[f64]) -> Result<(), SimulateError> {
        let p = self.params;
        let t_a = t + p.alpha_f * h;
        let mats = self.system.matrices(t_a, &self.active, speeds);
        let coeff_end = self.system.coefficients(t + h);
        let n = self.system.n;
        let nc = self.multipliers();
        let beta = p.alpha_f * p.gamma * h;
        let mut a = Matrix::zeros(n + nc);
        for i in 0..n {
            for j in 0..n {
                let hij = p.alpha_m * mats.mass.get(i, j)
                    + beta * mats.damping.get(i, j)
                    + beta * beta / p.alpha_m * mats.stiffness.get(i, j);
                a.add(i, j, hij);
            }
        }
        // Each constraint row holds at the step's end (t + h); its reaction acts with the
        // other forces at t + alpha_f h (with a scheduled ratio the two differ, and a
        // reaction at the end would be a first-order error).
        for (k, c) in self.constraints.iter().enumerate() {
            let row = coeff_end[c.dof].map_or(0.0, |x| x.1);
            let reaction = mats.coefficients[c.dof].map_or(0.0, |x| x.1);
            a.add(n + k, c.q, row);
            a.add(c.q, n + k, reaction);
        }
        let first_loop = n + self.constraints.len();
        for (k, w) in self.loops.iter().enumerate() {
            for (q, ac, _) in w.in_coordinates(&coeff_end) {
                a.add(first_loop + k, q, ac);
            }
            for (q, ac, _) in w.in_coordinates(&mats.coefficients) {
                a.add(q, first_loop + k, ac);
            }
        }
        let lu = Lu::new(&a)
            .map_err(|e| SimulateError::Failed {
                time: t,
                message: format!(
                    "the iteration matrix is singular at coordinate {} (a part of the drive train \
                     without inertia or constraint)",
                    e.column
                ),
            })?
            .by_columns();
        self.factorizations += 1;
        let varying = self.system.varies_between(t, t + h);
        let update = SpeedUpdate::new(&lu, n + nc, &self.system.blades);
        let plan = StepPlan::new(&mats, &self.system.rows, &self.active, &self.system.blades);
        self.cache = Some(Factored {
            h,
            varying,
            mats,
            lu,
            update,
            plan,
        });
        Ok(())
    }

    /// One step of length h from `st`.
    pub fn step(&mut self, st: &State, h: f64) -> Result<State, SimulateError> {
        let mut next = self.spare.take().unwrap_or_else(|| st.clone());
        let mut work = self.work.take().unwrap_or_default();
        let done = self.step_with(st, h, &mut next, &mut work);
        self.work = Some(work);
        done.map(|()| next)
    }

    /// One step of length h from `st` into `next`, with the vectors of `w`.
    fn step_with(
        &mut self,
        st: &State,
        h: f64,
        next: &mut State,
        w: &mut Workspace,
    ) -> Result<(), SimulateError> {
        let p = self.params;
        let t1 = st.t + h;
        self.rotor_speeds_into(st, st.t + p.alpha_f * h, &mut w.speeds);
        let varies = self.system.varies_between(st.t, t1);
        let stale = match &self.cache {
            None => true,
            Some(f) => {
                f.varying || f.h != h || !speeds_close(&f.mats.rotor_speeds, &w.speeds) || varies
            }
        };
        if stale {
            self.factor(st.t, h, &w.speeds)?;
        }
        let Some(f) = self.cache.as_ref() else {
            return Err(SimulateError::Failed {
                time: st.t,
                message: "no factorization".into(),
            });
        };
        let n = self.system.n;
        let (am, af, g) = (p.alpha_m, p.alpha_f, p.gamma);
        let beta = af * g * h;
        let t_a = st.t + af * h;
        // The step's constants, each grouped as the formulas of the method group them.
        let (h_1g, af_h_1g, beta_am, one_am, g_h) = (
            h * (1.0 - g),
            af * h * (1.0 - g),
            beta / am,
            1.0 - am,
            g * h,
        );
        // The vectors keep their lengths from step to step: resizing is a check, and
        // the loops below write through slices (no growth checks per entry).
        let nc = self.multipliers();
        w.v_hat.resize(n, 0.0);
        w.v_p.resize(n, 0.0);
        w.rhs.resize(n + nc, 0.0);
        w.bvp.resize(st.s.len(), 0.0);
        for (((v_hat, v_p), v), vd) in w.v_hat.iter_mut().zip(&mut w.v_p).zip(&st.v).zip(&st.vd) {
            *v_hat = v + h_1g * vd;
            *v_p = v + af_h_1g * vd;
        }
        w.rhs.fill(0.0);
        self.forcing_into(t_a, st, &f.mats.coefficients, &mut w.rhs[..n]);
        let plan = &f.plan;
        // - (1 - am) M v'_n - (D + G) v_p
        plan.mass.mul_add(-one_am, &st.vd, &mut w.rhs);
        plan.damping.mul_add(-1.0, &w.v_p, &mut w.rhs);
        // - B^T K [s_p + beta/am (B v_p - (1 - am) s'_n)]
        for (u, &[(q0, c0), (q1, c1)]) in w.bvp.iter_mut().zip(&plan.rows) {
            *u = c0 * w.v_p[q0] + c1 * w.v_p[q1];
        }
        for &(k, kk) in &plan.springs {
            let [(q0, c0), (q1, c1)] = plan.rows[k];
            let s_p = st.s[k] + af_h_1g * st.sd[k];
            let z = kk * (s_p + beta_am * (w.bvp[k] - one_am * st.sd[k]));
            w.rhs[q0] -= c0 * z;
            w.rhs[q1] -= c1 * z;
        }
        // Blade rows: the same predictor through the rotor's dense stiffness.
        for (b, &omega) in plan.blades.iter().zip(&w.speeds) {
            w.y.resize(b.rows.len(), 0.0);
            for (y, &k) in w.y.iter_mut().zip(&b.rows) {
                *y = st.s[k] + af_h_1g * st.sd[k] + beta_am * (w.bvp[k] - one_am * st.sd[k]);
            }
            b.subtract_force(omega, &w.y, &mut w.rhs);
        }
        let scheduled;
        let coeff_end: &[Coefficient] = if varies {
            scheduled = self.system.coefficients(t1);
            &scheduled
        } else {
            &f.mats.coefficients
        };
        let (constraint_rhs, loop_rhs) = w.rhs[n..].split_at_mut(self.constraints.len());
        for (rhs, c) in constraint_rhs.iter_mut().zip(&self.constraints) {
            let target = self.scenario.speeds[c.speed].profile.value(t1);
            let coeff = coeff_end[c.dof].map_or(1.0, |x| x.1);
            // c v_{n+1} = target with v_{n+1} = v_hat + gamma h a.
            *rhs = (target - coeff * w.v_hat[c.q]) / (g * h);
        }
        for (rhs, row) in loop_rhs.iter_mut().zip(&self.loops) {
            // sum a c v_{n+1} = 0 with v_{n+1} = v_hat + gamma h a.
            let now: f64 = row
                .in_coordinates(coeff_end)
                .map(|(q, ac, _)| ac * w.v_hat[q])
                .sum();
            *rhs = -now / (g * h);
        }
        // The blade stiffness at this step's speeds: sigma_b = scale d(Omega_b^2).
        let scale = beta * beta / am;
        w.sigma.resize(w.speeds.len(), 0.0);
        for ((sigma, &s), &sf) in w.sigma.iter_mut().zip(&w.speeds).zip(&f.mats.rotor_speeds) {
            *sigma = scale * (s * s - sf * sf);
        }
        let Some(f) = self.cache.as_mut() else {
            return Err(SimulateError::Failed {
                time: st.t,
                message: "no factorization".into(),
            });
        };
        f.lu.solve(&mut w.rhs);
        f.update.apply(&w.sigma, &mut w.rhs);
        let (a, lambda) = w.rhs.split_at(n);
        next.t = t1;
        next.v.resize(n, 0.0);
        for ((v, v_hat), ai) in next.v.iter_mut().zip(&w.v_hat).zip(a) {
            *v = v_hat + g_h * ai;
        }
        next.vd.resize(n, 0.0);
        next.vd.copy_from_slice(a);
        next.lambda.resize(nc, 0.0);
        next.lambda.copy_from_slice(lambda);
        next.s.resize(st.s.len(), 0.0);
        next.sd.resize(st.sd.len(), 0.0);
        let old = st.s.iter().zip(&st.sd);
        let new = next.s.iter_mut().zip(next.sd.iter_mut());
        let rows = f.plan.rows.iter().zip(&w.bvp).zip(old).zip(new);
        for (((&[(q0, c0), (q1, c1)], &bvp), (&s0, &sd0)), (s1, sd1)) in rows {
            let ba = c0 * a[q0] + c1 * a[q1];
            let a_s = (bvp + beta * ba - one_am * sd0) / am;
            *sd1 = a_s;
            *s1 = s0 + h_1g * sd0 + g_h * a_s;
        }
        Ok(())
    }

    /// Rates consistent with the equations at `st.t` (start, and after a clutch switch).
    pub fn consistent_rates(&mut self, st: &mut State) -> Result<(), SimulateError> {
        let t = st.t;
        let speeds = self.rotor_speeds(st, t);
        let mats = self.system.matrices(t, &self.active, &speeds);
        let n = self.system.n;
        let nc = self.multipliers();
        let mut a = Matrix::zeros(n + nc);
        for i in 0..n {
            for j in 0..n {
                a.add(i, j, mats.mass.get(i, j));
            }
        }
        let mut rhs = self.forcing(t, st, &mats.coefficients);
        mats.damping.mul_add(-1.0, &st.v, &mut rhs);
        for (k, terms) in mats.rows_q.iter().enumerate() {
            let live = terms.iter().filter(|x| x.0 != usize::MAX);
            let u: f64 = live.clone().map(|&(q, c)| c * st.v[q]).sum();
            st.sd[k] = u;
            let kk = if self.active[k] {
                self.system.rows[k].stiffness
            } else {
                0.0
            };
            for &(q, c) in live {
                rhs[q] -= c * kk * st.s[k];
            }
        }
        self.blade_forces(&speeds, |k| st.s[k], &mut rhs);
        for (k, c) in self.constraints.iter().enumerate() {
            let (coeff, rate) = mats.coefficients[c.dof].map_or((1.0, 0.0), |x| (x.1, x.2));
            a.add(n + k, c.q, coeff);
            a.add(c.q, n + k, coeff);
            let g_rate = self.scenario.speeds[c.speed].profile.rate(t);
            rhs.push(g_rate - rate * st.v[c.q]);
        }
        let first_loop = n + self.constraints.len();
        for (k, w) in self.loops.iter().enumerate() {
            // d/dt sum a c v = 0: sum a c v' = -sum a c' v.
            let mut rate = 0.0;
            for (q, ac, ac_rate) in w.in_coordinates(&mats.coefficients) {
                a.add(first_loop + k, q, ac);
                a.add(q, first_loop + k, ac);
                rate += ac_rate * st.v[q];
            }
            rhs.push(-rate);
        }
        let lu = Lu::new(&a).map_err(|e| {
            SimulateError::setup(
                format!(
                    "the mass matrix is singular at coordinate {}: {} has no inertia and is not \
                     geared to a node with inertia",
                    e.column,
                    self.nodes_of_q(e.column)
                ),
                "give the node an inertia (it may be small), or join it to a neighbour by an ideal gear",
            )
        })?;
        lu.solve(&mut rhs);
        st.vd = rhs[..n].to_vec();
        st.lambda = rhs[n..].to_vec();
        self.cache = None;
        Ok(())
    }

    /// Names of the nodes sharing coordinate q (for messages).
    pub fn nodes_of_q(&self, q: usize) -> String {
        let names: Vec<String> = (0..self.model.nodes.len())
            .filter(|&i| self.system.q_of(i) == Some(q))
            .map(|i| format!("node `{}`", self.model.nodes[i].name))
            .collect();
        if names.is_empty() {
            "an interior point of a continuous shaft".into()
        } else {
            names.join(", ")
        }
    }

    /// Relative speed across a clutch row (first minus second), whether open or closed.
    fn slip_speed(&self, clutch: &Clutch, st: &State, use_rates: bool) -> f64 {
        let x = if use_rates { &st.vd } else { &st.v };
        // The row's own coefficients only: called twice per clutch and step.
        self.system.rows[clutch.row]
            .terms
            .iter()
            .map(|&(dof, c)| {
                self.system
                    .coefficient(dof, st.t)
                    .map_or(0.0, |(q, cq, _)| c * cq * x[q])
            })
            .sum()
    }

    /// Advance from `st` to `st.t + h`, stopping at torque discontinuities (starts and
    /// ends of steps and pulses, table corners) and at clutch events located inside.
    pub fn advance(&mut self, st: State, h: f64) -> Result<State, SimulateError> {
        let t_end = st.t + h;
        let mut cur = st;
        for _ in 0..32 {
            if t_end - cur.t <= 1e-12 * h {
                return Ok(cur);
            }
            let target = self.next_breakpoint(cur.t, t_end, h).unwrap_or(t_end);
            let left = target - cur.t;
            let trial = self.step(&cur, left)?;
            match self.first_event(&cur, &trial) {
                None if target < t_end => {
                    // A torque jumps here: restart the rates with the torque after the jump.
                    cur = trial;
                    self.consistent_rates(&mut cur)?;
                }
                None => {
                    // The vectors of the state left behind serve the next step.
                    self.spare = Some(cur);
                    return Ok(trial);
                }
                Some((theta, index)) => {
                    let mut at = if theta * left > 1e-12 * h {
                        self.step(&cur, theta * left)?
                    } else {
                        cur.clone()
                    };
                    self.switch(index, &mut at)?;
                    cur = at;
                }
            }
        }
        Err(SimulateError::Failed {
            time: cur.t,
            message: "more than 32 torque jumps or freewheel switches in one step (chatter)".into(),
        })
    }

    /// The earliest time in (t0, t1) where an external torque is discontinuous or kinked.
    fn next_breakpoint(&self, t0: f64, t1: f64, h: f64) -> Option<f64> {
        let margin = 1e-9 * h;
        let mut best: Option<f64> = None;
        let mut consider = |x: f64| {
            if x > t0 + margin && x < t1 - margin && best.map_or(true, |b| x < b) {
                best = Some(x);
            }
        };
        let blade_sources = self.scenario.blade_loads.iter().map(|b| &b.source);
        for src in self.scenario.torques.iter().chain(blade_sources) {
            consider(src.start);
            if let Some(d) = src.duration {
                consider(src.start + d);
            }
            match &src.law {
                TorqueLaw::Table(super::profile::Profile::Table(points)) => {
                    points.iter().for_each(|p| consider(p.0));
                }
                TorqueLaw::Aero { ramp, .. } if *ramp > 0.0 => consider(src.start + ramp),
                _ => {}
            }
        }
        best
    }

    /// Earliest clutch event in (st, trial]: (fraction of the step, clutch index).
    fn first_event(&self, st: &State, trial: &State) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        let h = trial.t - st.t;
        for (i, c) in self.clutches.iter().enumerate() {
            let (y0, d0, y1, d1, tol) = if self.active[c.row] {
                // Closed: releases when the twist would turn negative.
                let tol = 1e-9 * c.twist_scale + 1e-15;
                (
                    st.s[c.row],
                    st.sd[c.row],
                    trial.s[c.row],
                    trial.sd[c.row],
                    tol,
                )
            } else {
                // Open: engages when the first node catches up with the second.
                let y0 = -self.slip_speed(c, st, false);
                let y1 = -self.slip_speed(c, trial, false);
                let scale = 1e-12 * (1.0 + st.v.iter().fold(0.0_f64, |m, x| m.max(x.abs())));
                (
                    y0,
                    -self.slip_speed(c, st, true),
                    y1,
                    -self.slip_speed(c, trial, true),
                    scale,
                )
            };
            if y1 < -tol && y0 >= -tol {
                let theta = hermite_root(y0.max(0.0), d0 * h, y1, d1 * h);
                if best.map_or(true, |b| theta < b.0) {
                    best = Some((theta, i));
                }
            }
        }
        best
    }

    /// Open or close clutch `index` at state `st` and restart the rates.
    fn switch(&mut self, index: usize, st: &mut State) -> Result<(), SimulateError> {
        let row = self.clutches[index].row;
        let engage = !self.active[row];
        self.active[row] = engage;
        st.s[row] = 0.0;
        self.events.push(ClutchEvent {
            time: st.t,
            shaft: self.clutches[index].shaft,
            engaged: engage,
        });
        self.consistent_rates(st)?;
        if !engage {
            st.sd[row] = 0.0;
        }
        Ok(())
    }

    /// Record twist scales for the release tolerance.
    pub fn observe(&mut self, st: &State) {
        for c in &mut self.clutches {
            c.twist_scale = c.twist_scale.max(st.s[c.row].abs());
        }
    }

    /// Torque in row k at state st: K s + C s'.
    pub fn row_torque(&self, k: usize, st: &State) -> f64 {
        if !self.active[k] {
            return 0.0;
        }
        let r = &self.system.rows[k];
        r.stiffness * st.s[k] + r.damping * st.sd[k]
    }
}

/// Relative change of Omega^2 above which the iteration matrix is refactored rather
/// than corrected (see `simulate/speed_update.rs`). The correction is exact at any
/// speed; the threshold only keeps `I + D W` near the identity (|sigma lambda| <= 1.1e-3
/// measured at this value on the shipped rotors).
pub const SPEED_REFACTOR: f64 = 0.1;

/// Whether blade stiffness at `a` may be corrected to `b` without refactoring.
fn speeds_close(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let scale = (x * x).max(y * y);
        (x * x - y * y).abs() <= SPEED_REFACTOR * scale
    })
}

/// Root in [0, 1] of the cubic Hermite through (0, y0, d0) and (1, y1, d1), y0 >= 0 > y1
/// (derivatives per unit of the interval), by bisection.
pub fn hermite_root(y0: f64, d0: f64, y1: f64, d1: f64) -> f64 {
    let p = |x: f64| {
        let (x2, x3) = (x * x, x * x * x);
        (2.0 * x3 - 3.0 * x2 + 1.0) * y0
            + (x3 - 2.0 * x2 + x) * d0
            + (-2.0 * x3 + 3.0 * x2) * y1
            + (x3 - x2) * d1
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p(mid) >= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
