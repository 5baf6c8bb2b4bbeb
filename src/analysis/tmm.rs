//! Transfer Matrix Method on branched trees, in Riccati form, with
//! Wittrick-Williams root counting.
//!
//! # Formulation
//! Along a chain, the state z = (theta, T) is carried by point matrices
//! (disk: T -> T - w^2 J theta) and field matrices (shafts, see
//! [`crate::elements::shaft`]). Products of many such matrices lose digits at
//! high frequency and on long chains because they mix growing and decaying
//! solutions. The Riccati transformation carries instead the ratio
//! T = Z theta (the dynamic stiffness of everything already passed), which
//! the 2x2 transfer matrix maps by a Moebius transformation. On a tree, the
//! leaf-to-root pass of that recursion is exactly Gaussian elimination of
//! the global dynamic stiffness D(w) = K(w) - w^2 M in post-order: the pivot
//! of a degree of freedom is its disk's -w^2 J plus the diagonal dynamic
//! stiffnesses of its links minus what each child subtree transmits,
//! d_i = D_ii - sum_children D_ic^2 / d_c. No fill-in occurs, each pass is
//! O(n), and the junctions of branches are simple sums: the "additional
//! connection elements" of seed 000 eq. 5 become additions of subtree
//! dynamic stiffnesses.
//!
//! # Counting roots
//! By Sylvester's law of inertia the number of negative pivots s{D(w)} is
//! the number of eigenvalues of the discrete system below w. Wittrick and
//! Williams (1971) add J0(w), the number of natural frequencies below w of
//! every continuous element with its ends clamped (floor(mu / pi) per
//! shaft): N(w) = J0(w) + s{D(w)} counts every natural frequency below w,
//! with multiplicity. Roots are found by bisection on N (which separates
//! repeated and near-coincident frequencies and gives multiplicities), then
//! refined by the Illinois method on the sign of det D = prod d_i once a
//! single root is isolated between two poles.
//!
//! # Mode shapes
//! Inverse iteration with the same O(n) factorisation at the converged
//! frequency, one start vector per multiplicity, M(w)-orthonormalised
//! (M = -dD/dw^2, exact for continuous shafts).

use super::hub_branch::{hub_frequency_scale, HubBranch};
use super::modes::{
    check_frequency_limit, lumped_torques, normalise, refuse_precone, start_vectors, AnalysisError,
    Method, ModalResult, Mode, ModeKind, Selection, SolverInfo,
};
use crate::assembly::reduced::{ReducedTree, NO_PARENT};
use crate::elements::rotating_beam::frequencies::Trial;
use crate::elements::shaft::{clamped_modes_below, dynamic_mass, dynamic_stiffness};
use crate::model::{Model, ShaftKind};

/// Scratch memory of one elimination pass, reusable across frequencies.
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    pivot: Vec<f64>,
    off: Vec<f64>,
}

/// Outcome of one elimination at a trial frequency.
#[derive(Clone, Copy, Debug)]
struct Sweep {
    /// Natural frequencies below the trial frequency (with multiplicity).
    below: usize,
    /// Number of clamped-element poles below it (J0).
    poles: usize,
    /// ln |det D|.
    log_det: f64,
    /// Sign of det D.
    negative_pivots: usize,
}

/// The TMM solver over a reduced tree.
pub struct Tmm<'a> {
    tree: &'a ReducedTree,
    /// One blade branch per rotor hub (`tree.hubs`), in the same order.
    branches: Vec<HubBranch<'a>>,
    evaluations: usize,
    /// Accumulate ln|det D| in sweeps (only the refinement needs it).
    with_determinant: bool,
}

impl<'a> Tmm<'a> {
    /// Solver over `tree`.
    pub fn new(tree: &'a ReducedTree) -> Self {
        let branches = tree.hubs.iter().map(HubBranch::new).collect();
        Tmm {
            tree,
            branches,
            evaluations: 0,
            with_determinant: false,
        }
    }

    /// Number of natural frequencies (rigid ones included) strictly below `omega` rad/s.
    pub fn count_below(&mut self, omega: f64, ws: &mut Workspace) -> usize {
        self.sweep(omega, ws).below
    }

    /// One evaluation at `omega` as a frequency-equation [`Trial`]: the
    /// count below, the poles (J0), and sign and ln|det D|.
    pub fn trial(&mut self, omega: f64, ws: &mut Workspace) -> Trial {
        self.with_determinant = true;
        let s = self.sweep(omega, ws);
        self.with_determinant = false;
        Trial {
            count: s.below,
            poles: s.poles,
            negative: s.negative_pivots % 2 == 1,
            log_abs: s.log_det,
        }
    }

    /// Factorise D(omega) in post-order; pivots and links stay in `ws`.
    ///
    /// Arithmetic in Holzer form: each subtree's own dynamic stiffness
    /// e_i = -w^2 J_i + sum of what its children transmit is formed first,
    /// the pivot is d_i = e_i + a_i (a_i, b_i the link's dynamic stiffness),
    /// and the subtree transmits Z_i = a_i - b_i^2 / d_i = (a_i e_i + (a_i^2 - b_i^2)) / d_i with
    /// a^2 - b^2 = -k w^2 J_s in closed form. At low frequency e_i is
    /// O(w^2) and is never obtained as a difference of stiffness-sized
    /// numbers, so small frequencies keep full relative accuracy even when
    /// stiffnesses span many decades.
    fn sweep(&mut self, omega: f64, ws: &mut Workspace) -> Sweep {
        self.evaluations += 1;
        let t = self.tree;
        let n = t.len();
        let w2 = omega * omega;
        ws.pivot.clear();
        ws.pivot.extend(t.inertia.iter().map(|j| -w2 * j));
        ws.off.clear();
        ws.off.resize(n, 0.0);
        let mut poles = 0;
        let mut negative = 0;
        let mut log_det = 0.0;
        // Collective lag of each rotor: N s^2 D(w) on the hub's own pivot
        // (D is O(w^2) at low frequency, so the Holzer form is kept), and one
        // copy of the blade's held-hub frequencies in J0.
        for (hub, branch) in t.hubs.iter().zip(self.branches.iter_mut()) {
            let c = branch.hub_contribution(omega);
            ws.pivot[hub.dof] += hub.factor * c.stiffness;
            poles += c.poles;
        }
        for i in 0..n {
            let p = t.parent[i];
            let own = ws.pivot[i];
            let (a, b, det) = if p == NO_PARENT {
                (0.0, 0.0, 0.0)
            } else {
                let l = &t.link[i];
                if l.inertia == 0.0 {
                    (l.stiffness, -l.stiffness, 0.0)
                } else {
                    poles += clamped_modes_below(l.stiffness, l.inertia, omega);
                    let (a, b) = dynamic_stiffness(l.stiffness, l.inertia, omega);
                    (a, b, -l.stiffness * w2 * l.inertia)
                }
            };
            ws.off[i] = b;
            if t.fixed[i] {
                // A clamped end: the link acts on the parent as a spring to ground.
                if p != NO_PARENT {
                    ws.pivot[p] += a;
                }
                continue;
            }
            let mut d = own + a;
            if d == 0.0 {
                // An exact zero pivot: perturb by one ulp of the local scale.
                d = f64::EPSILON
                    * (a.abs() + (w2 * t.inertia[i]).abs()).max(f64::MIN_POSITIVE.sqrt());
            }
            ws.pivot[i] = d;
            negative += usize::from(d < 0.0);
            if self.with_determinant {
                log_det += d.abs().ln();
            }
            if p != NO_PARENT && !t.fixed[p] {
                ws.pivot[p] += (a * own + det) / d;
            }
        }
        Sweep {
            below: negative + poles,
            poles,
            log_det,
            negative_pivots: negative,
        }
    }

    /// Solve D(omega) x = b in place with the factors left in `ws` by `sweep`.
    fn solve(&self, ws: &Workspace, x: &mut [f64]) {
        let t = self.tree;
        let n = t.len();
        for i in 0..n {
            if t.fixed[i] {
                x[i] = 0.0;
                continue;
            }
            let p = t.parent[i];
            if p != NO_PARENT && !t.fixed[p] {
                x[p] -= ws.off[i] / ws.pivot[i] * x[i];
            }
        }
        for i in (0..n).rev() {
            if t.fixed[i] {
                x[i] = 0.0;
                continue;
            }
            let p = t.parent[i];
            let xp = if p != NO_PARENT && !t.fixed[p] {
                x[p]
            } else {
                0.0
            };
            x[i] = (x[i] - ws.off[i] * xp) / ws.pivot[i];
        }
    }

    /// Degrees of freedom that are not clamped and carry inertia: a massless
    /// free node adds no finite natural frequency (the mass matrix has one
    /// rank per inertia).
    fn free_dofs(&self) -> usize {
        let t = self.tree;
        (0..t.len())
            .filter(|&i| !t.fixed[i] && (t.inertia[i] > 0.0 || t.link[i].inertia > 0.0))
            .count()
    }

    /// Rigid-body modes of the tree.
    fn rigid_modes(&self) -> usize {
        usize::from(!self.tree.fixed.iter().any(|&f| f) && !self.tree.is_empty())
    }

    /// Natural frequencies (rad/s) with multiplicities, ascending; rigid modes excluded.
    pub fn frequencies(
        &mut self,
        selection: Selection,
        ws: &mut Workspace,
        warnings: &mut Vec<String>,
    ) -> Result<Vec<(f64, usize)>, AnalysisError> {
        let rigid = self.rigid_modes();
        let (hi, c_hi, target) = match selection {
            Selection::MaxFrequency(f) => {
                check_frequency_limit(f)?;
                let hi = 2.0 * std::f64::consts::PI * f;
                let c = self.sweep(hi, ws).below;
                (hi, c, c)
            }
            Selection::Count(n) => {
                let mut target = rigid + n;
                let finite = !self.tree.has_continuous() && self.tree.hubs.is_empty();
                if finite && target > self.free_dofs() {
                    warnings.push(format!(
                        "{n} elastic modes were requested but the lumped model has only {}",
                        self.free_dofs().saturating_sub(rigid)
                    ));
                    target = self.free_dofs();
                }
                let mut hi = self.initial_bracket();
                let mut c = self.sweep(hi, ws).below;
                let mut doublings = 0;
                while c < target {
                    hi *= 2.0;
                    c = self.sweep(hi, ws).below;
                    doublings += 1;
                    if doublings > 2000 || !hi.is_finite() {
                        return Err(AnalysisError::NotBracketed {
                            // Capped at f64::MAX once the doubling has overflowed.
                            limit_hz: hi.min(f64::MAX) / (2.0 * std::f64::consts::PI),
                            requested: n,
                        });
                    }
                }
                (hi, c, target)
            }
        };
        let mut roots = Vec::new();
        let hi_poles = self.sweep(hi, ws).poles;
        self.isolate(
            (0.0, rigid, 0),
            (hi, c_hi, hi_poles),
            target,
            ws,
            &mut roots,
        );
        Ok(roots)
    }

    /// A trial frequency of the order of the system's fastest local mode.
    fn initial_bracket(&self) -> f64 {
        let t = self.tree;
        let mut best: f64 = 0.0;
        for i in 0..t.len() {
            let p = t.parent[i];
            if p == NO_PARENT {
                continue;
            }
            let j = t.inertia[i].max(f64::MIN_POSITIVE) + t.link[i].inertia;
            best = best.max((t.link[i].stiffness / j).sqrt());
        }
        for h in &t.hubs {
            best = best.max(hub_frequency_scale(h));
        }
        if best.is_finite() && best > 0.0 {
            best
        } else {
            1.0
        }
    }

    /// Roots between `lo` and `hi` (frequency, count, poles), recursively.
    fn isolate(
        &mut self,
        lo: (f64, usize, usize),
        hi: (f64, usize, usize),
        target: usize,
        ws: &mut Workspace,
        out: &mut Vec<(f64, usize)>,
    ) {
        let (a, ca, pa) = lo;
        let (b, cb, pb) = hi;
        if cb <= ca || ca >= target {
            return;
        }
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b || b - a <= 4.0 * f64::EPSILON * b {
            out.push((mid, cb.min(target) - ca));
            return;
        }
        if cb - ca == 1 && pa == pb && a > 0.0 {
            out.push((self.refine(a, b, ws), 1));
            return;
        }
        let s = self.sweep(mid, ws);
        self.isolate(lo, (mid, s.below, s.poles), target, ws, out);
        self.isolate((mid, s.below, s.poles), hi, target, ws, out);
    }

    /// Illinois (modified regula falsi) on sign(det D) exp(ln|det D| - ref),
    /// safeguarded by bisection, for a single root in (a, b) with no pole.
    fn refine(&mut self, a: f64, b: f64, ws: &mut Workspace) -> f64 {
        self.with_determinant = true;
        let root = self.illinois(a, b, ws);
        self.with_determinant = false;
        root
    }

    /// The Illinois iteration of [`Self::refine`].
    fn illinois(&mut self, mut a: f64, mut b: f64, ws: &mut Workspace) -> f64 {
        let sa = self.sweep(a, ws);
        let reference = sa.log_det;
        let value = |s: Sweep| -> f64 {
            let sign = if s.negative_pivots % 2 == 0 {
                1.0
            } else {
                -1.0
            };
            sign * (s.log_det - reference).clamp(-700.0, 700.0).exp()
        };
        let mut fa = value(sa);
        let mut fb = value(self.sweep(b, ws));
        let mut side = 0i8;
        for _ in 0..200 {
            if b - a <= 2.0 * f64::EPSILON * b {
                break;
            }
            let mut x = (a * fb - b * fa) / (fb - fa);
            // Fall back to bisection if interpolation is unusable or too timid.
            let width = b - a;
            if !(x > a && x < b && x.is_finite()) {
                x = 0.5 * (a + b);
            }
            let fx = value(self.sweep(x, ws));
            if fx == 0.0 {
                return x;
            }
            if (fx < 0.0) == (fa < 0.0) {
                a = x;
                fa = fx;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                b = x;
                fb = fx;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
            if b - a > 0.5 * width {
                // Slow progress: take a bisection step as well.
                let m = 0.5 * (a + b);
                let fm = value(self.sweep(m, ws));
                if (fm < 0.0) == (fa < 0.0) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                    fb = fm;
                }
                side = 0;
            }
        }
        0.5 * (a + b)
    }

    /// Mode shapes (reduced DOF vectors) at a converged frequency of multiplicity `m`.
    fn shapes(&mut self, omega: f64, m: usize, ws: &mut Workspace) -> Vec<Vec<f64>> {
        self.sweep(omega, ws);
        let n = self.tree.len();
        let mut vectors = start_vectors(0x9e37_79b9_7f4a_7c15_u64 ^ omega.to_bits(), m, n);
        let hub_mass = self.hub_masses(omega);
        for _ in 0..3 {
            for v in vectors.iter_mut() {
                self.solve(ws, v);
            }
            self.orthonormalise(omega, &hub_mass, &mut vectors);
        }
        vectors
    }

    /// Reduced dynamic mass -d(N s^2 D)/dw^2 of each rotor's blades at `omega`, kg m^2.
    fn hub_masses(&mut self, omega: f64) -> Vec<f64> {
        self.tree
            .hubs
            .iter()
            .zip(self.branches.iter_mut())
            .map(|(h, b)| h.factor * b.hub_dynamic_mass(omega))
            .collect()
    }

    /// x^T M(omega) y with the exact dynamic mass of continuous links and
    /// of the blades (`hub_mass` from [`Self::hub_masses`]).
    fn mass_product(&self, omega: f64, hub_mass: &[f64], x: &[f64], y: &[f64]) -> f64 {
        let t = self.tree;
        let mut s: f64 = t
            .hubs
            .iter()
            .zip(hub_mass)
            .map(|(h, m)| m * x[h.dof] * y[h.dof])
            .sum();
        for i in 0..t.len() {
            s += t.inertia[i] * x[i] * y[i];
            let p = t.parent[i];
            if p != NO_PARENT && t.link[i].inertia > 0.0 {
                let (md, mo) = dynamic_mass(t.link[i].stiffness, t.link[i].inertia, omega);
                s += md * (x[i] * y[i] + x[p] * y[p]) + mo * (x[i] * y[p] + x[p] * y[i]);
            }
        }
        s
    }

    /// Modified Gram-Schmidt in the M(omega) inner product (twice, for stability).
    fn orthonormalise(&self, omega: f64, hub_mass: &[f64], vectors: &mut [Vec<f64>]) {
        for _ in 0..2 {
            for k in 0..vectors.len() {
                let (done, rest) = vectors.split_at_mut(k);
                let v = &mut rest[0];
                for u in done.iter() {
                    let c = self.mass_product(omega, hub_mass, u, v);
                    for (vi, ui) in v.iter_mut().zip(u) {
                        *vi -= c * ui;
                    }
                }
                let norm = self.mass_product(omega, hub_mass, v, v).abs().sqrt();
                let norm = if norm > 0.0 && norm.is_finite() {
                    norm
                } else {
                    v.iter()
                        .map(|x| x * x)
                        .sum::<f64>()
                        .sqrt()
                        .max(f64::MIN_POSITIVE)
                };
                for vi in v.iter_mut() {
                    *vi /= norm;
                }
            }
        }
    }

    /// Evaluations of the factorisation so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
}

/// The TMM eliminates leaf to root: a model with planetaries (loops) is refused.
///
/// # Errors
/// [`AnalysisError::NeedsTree`] naming the first planetary.
pub fn refuse_planetaries(model: &Model) -> Result<(), AnalysisError> {
    match model.planetaries.first() {
        Some(p) => Err(AnalysisError::NeedsTree {
            planetary: p.name.clone(),
            origin: p.origin.to_string(),
        }),
        None => Ok(()),
    }
}

/// Natural modes of `model` by the TMM.
pub fn modes(model: &Model, selection: Selection) -> Result<ModalResult, AnalysisError> {
    refuse_planetaries(model)?;
    refuse_precone(
        model,
        "the TMM (the transfer matrix of a coned blade is not derived)",
    )?;
    let tree = ReducedTree::new(model);
    let mut tmm = Tmm::new(&tree);
    let mut ws = Workspace::default();
    let mut warnings = Vec::new();
    let roots = tmm.frequencies(selection, &mut ws, &mut warnings)?;
    let mut modes = Vec::new();
    if tmm.rigid_modes() == 1 {
        let dofs = vec![1.0; tree.len()];
        let hub_mass = tmm.hub_masses(0.0);
        modes.push(make_mode(model, &tree, &tmm, &hub_mass, 0.0, &dofs, true));
    }
    for (omega, multiplicity) in roots {
        if !omega.is_finite() {
            return Err(AnalysisError::NonFinite {
                what: "a TMM natural frequency",
            });
        }
        let hub_mass = tmm.hub_masses(omega);
        for v in tmm.shapes(omega, multiplicity, &mut ws) {
            modes.push(make_mode(model, &tree, &tmm, &hub_mass, omega, &v, false));
        }
    }
    if modes.iter().any(|m| m.shape.iter().any(|x| !x.is_finite())) {
        return Err(AnalysisError::NonFinite {
            what: "a TMM mode shape",
        });
    }
    Ok(ModalResult {
        method: Method::Tmm,
        modes,
        warnings,
        info: SolverInfo {
            dofs: tree.len(),
            count_evaluations: tmm.evaluations(),
            ..SolverInfo::default()
        },
    })
}

/// Node shapes, torques and modal inertia from a reduced DOF vector.
fn make_mode(
    model: &Model,
    tree: &ReducedTree,
    tmm: &Tmm<'_>,
    hub_mass: &[f64],
    omega: f64,
    dofs: &[f64],
    rigid: bool,
) -> Mode {
    let mut shape: Vec<f64> = tree
        .dof_of_node
        .iter()
        .map(|&d| if tree.fixed[d] { 0.0 } else { dofs[d] })
        .collect();
    let scale = normalise(&mut shape);
    let scaled: Vec<f64> = dofs.iter().map(|x| x * scale).collect();
    let modal_inertia = tmm.mass_product(omega, hub_mass, &scaled, &scaled);
    let mut rotor_inertia = vec![0.0; model.rotors.len()];
    for (h, m) in tree.hubs.iter().zip(hub_mass) {
        rotor_inertia[h.rotor] = m * scaled[h.dof] * scaled[h.dof];
    }
    let own: Vec<f64> = shape
        .iter()
        .zip(&model.speed_ratio)
        .map(|(p, s)| p * s)
        .collect();
    let (mut shaft_torque, gear_torque) = lumped_torques(model, &own);
    for (i, shaft) in model.shafts.iter().enumerate() {
        if let ShaftKind::Continuous {
            stiffness, inertia, ..
        } = shaft.kind
        {
            let s = model.speed_ratio[shaft.first];
            let (d11, d12) = dynamic_stiffness(s * s * stiffness, s * s * inertia, omega);
            let (pa, pb) = (shape[shaft.first], shape[shaft.second]);
            // Reduced end torques; physical torque = reduced / s.
            shaft_torque[i] = [(d11 * pa + d12 * pb) / s, -(d12 * pa + d11 * pb) / s];
        }
    }
    Mode {
        frequency_hz: omega / (2.0 * std::f64::consts::PI),
        rigid,
        shape,
        shape_own_speed: own,
        shaft_torque,
        gear_torque,
        modal_inertia,
        // The TMM refuses models with planetaries.
        planet_spin: Vec::new(),
        rotor_inertia,
        kind: ModeKind::default(),
        tracking_shape: None,
    }
}
