//! A blade as a branch of the torsional tree: its exact dynamic stiffness
//! at the root (and at the hub) with the Wittrick-Williams count J0.
//!
//! The span is cut into segments short enough that none has a natural
//! frequency of its own, with both ends clamped, below the mesh's frequency
//! limit. Each segment's field transfer gives its exact 4x4 dynamic
//! stiffness; the nodes are then eliminated from the tip to the root, which
//! is the Riccati recursion in a form that stays finite at every frequency
//! except the (measure-zero) eigenvalues of partial spans. By Wittrick and
//! Williams, the number of negative pivot eigenvalues plus the segments'
//! own clamped counts (zero by construction) is the number of blade
//! natural frequencies below omega with the root held: J0.

use super::blade::{Bending, Blade, Root};
use super::dense::{self, M2};
use super::transfer::{FieldIntegrator, FieldTransfer};

/// Largest k h of a segment, k = max(beta, kappa) with
/// beta = (m_max Wf^2 / EI_min)^(1/4) and kappa = sqrt(T_max / EI_min) over
/// the segment.
///
/// The first clamped-clamped frequency of a segment satisfies
/// Wf^2 >= (4.7300 / h)^4 EI_min / m_max (Rayleigh quotient; T >= 0 only
/// adds stiffness), so beta h < 4.73 guarantees that no segment adds a
/// pole (J0 of every segment is 0); 3.0 keeps a margin. kappa h <= 3
/// bounds the growth of the tension boundary-layer solutions e^(kappa x)
/// over a segment, which keeps its dynamic stiffness well conditioned.
const SEGMENT_PHASE: f64 = 3.0;

/// Segment boundaries of a blade, valid for frequencies up to `omega_max`.
#[derive(Clone, Debug, PartialEq)]
pub struct BladeMesh {
    nodes: Vec<f64>,
    omega_max: f64,
}

impl BladeMesh {
    /// Segments as long as the segment phase limit (3.0) allows at `omega_max` (rad/s),
    /// independent of the stations (a segment's transfer crosses them):
    /// short station intervals, as in step tables, then cost nothing and
    /// do not bring stiffness-sized numbers EI/h^3 into the elimination.
    pub fn new(blade: &Blade, bending: Bending, omega_rot: f64, omega_max: f64) -> Self {
        let wf2 = bending.effective_frequency_squared(omega_rot, omega_max);
        let w2 = omega_rot * omega_rot;
        let intervals = blade.intervals();
        let length = blade.length();
        let mut nodes = vec![0.0];
        let mut start = 0.0;
        let mut i = 0;
        while start < length {
            // Bounds over the whole intervals the segment touches
            // (conservative); T is largest at the segment start.
            let tension = w2 * intervals[i].tension_per_omega2(blade.root_radius(), start);
            let reach = |m: f64, ei: f64| {
                let k = (wf2 * m / ei).powf(0.25).max((tension / ei).sqrt());
                if k > 0.0 {
                    start + SEGMENT_PHASE / k
                } else {
                    f64::INFINITY
                }
            };
            let (mut m_max, mut ei_min) = (0.0f64, f64::INFINITY);
            let mut j = i;
            let end = loop {
                let iv = &intervals[j];
                m_max = m_max.max(iv.mass[0]).max(iv.mass[1]);
                ei_min = ei_min.min(iv.stiffness[0]).min(iv.stiffness[1]);
                let r = reach(m_max, ei_min);
                if r <= iv.x1 || j + 1 == intervals.len() {
                    break r.min(length);
                }
                // Stop at this station if the next interval's properties
                // would not even let the segment reach it.
                let next = &intervals[j + 1];
                let m_next = m_max.max(next.mass[0]).max(next.mass[1]);
                let ei_next = ei_min.min(next.stiffness[0]).min(next.stiffness[1]);
                if reach(m_next, ei_next) < next.x0 {
                    break iv.x1;
                }
                j += 1;
            };
            // A step lost to rounding (absurdly large k) still advances.
            let end = if end > start { end } else { intervals[i].x1 };
            nodes.push(end);
            start = end;
            while i + 1 < intervals.len() && intervals[i].x1 <= start {
                i += 1;
            }
        }
        BladeMesh {
            nodes,
            omega_max: omega_max.max(0.0),
        }
    }

    /// Highest frequency (rad/s) for which the count is exact.
    pub fn omega_max(&self) -> f64 {
        self.omega_max
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.nodes.len() - 1
    }

    /// Node positions, m from the root.
    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }
}

/// Exact dynamic stiffness of one segment and its hub-rotation load.
///
/// End loads F = (S_a, -M_a, -S_b, M_b) applied to the segment, conjugate
/// to U = (w_a, w'_a, w_b, w'_b): F = D U + f phi, and the hub torque
/// needed by the segment is f^T U + d phi.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentStiffness {
    /// D_aa.
    pub aa: M2,
    /// D_ab (D_ba = D_ab^T).
    pub ab: M2,
    /// D_bb.
    pub bb: M2,
    /// f_a.
    pub load_a: [f64; 2],
    /// f_b.
    pub load_b: [f64; 2],
    /// d: hub torque per unit phi with both ends clamped (relative to the hub).
    pub hub: f64,
}

impl SegmentStiffness {
    /// From a field transfer over [x_a, x_b] with radii `r_a`, `r_b` from
    /// the rotor axis.
    ///
    /// With Phi = [A B; C D] on (U, V), V = (M, S), and J (M, S) = (S, -M):
    /// V_a = B^-1 (U_b - A U_a - p_U phi), so
    /// D = [-J B^-1 A, J B^-1; -J (C - D B^-1 A), -J D B^-1],
    /// f = (-J B^-1 p_U, J (D B^-1 p_U - p_V)), and d = rho^T f with
    /// rho = (r_a, 1, r_b, 1): the torque identity
    /// -omega^2 int m (r0+x)(v + (r0+x) phi) = -[(r0+x) S - M + T v]_a^b.
    pub fn from_transfer(t: &FieldTransfer, r_a: f64, r_b: f64) -> Self {
        let m = &t.matrix;
        let a = [[m[0][0], m[0][1]], [m[1][0], m[1][1]]];
        let b = [[m[0][2], m[0][3]], [m[1][2], m[1][3]]];
        let c = [[m[2][0], m[2][1]], [m[3][0], m[3][1]]];
        let d = [[m[2][2], m[2][3]], [m[3][2], m[3][3]]];
        let j = |v: [f64; 2]| [v[1], -v[0]];
        let jm = |x: M2| [x[1], [-x[0][0], -x[0][1]]];
        let neg = |x: M2| [[-x[0][0], -x[0][1]], [-x[1][0], -x[1][1]]];
        let binv = dense::inverse(&b);
        let binv_a = dense::mul(&binv, &a);
        let aa = neg(jm(binv_a));
        let ab = jm(binv);
        let d_binv = dense::mul(&d, &binv);
        let d_binv_a = dense::mul(&d_binv, &a);
        let ba = neg(jm([
            [c[0][0] - d_binv_a[0][0], c[0][1] - d_binv_a[0][1]],
            [c[1][0] - d_binv_a[1][0], c[1][1] - d_binv_a[1][1]],
        ]));
        let bb = neg(jm(d_binv));
        let pu = [t.load[0], t.load[1]];
        let pv = [t.load[2], t.load[3]];
        let bp = dense::mul_vec(&binv, &pu);
        let jbp = j(bp);
        let load_a = [-jbp[0], -jbp[1]];
        let dbp = dense::mul_vec(&d, &bp);
        let load_b = j([dbp[0] - pv[0], dbp[1] - pv[1]]);
        let hub = r_a * load_a[0] + load_a[1] + r_b * load_b[0] + load_b[1];
        // Symmetric in exact arithmetic (symplectic transfer); average the rounding.
        let sym = |x: M2| {
            let o = 0.5 * (x[0][1] + x[1][0]);
            [[x[0][0], o], [o, x[1][1]]]
        };
        let abt = dense::transpose(&ba);
        SegmentStiffness {
            aa: sym(aa),
            ab: [
                [0.5 * (ab[0][0] + abt[0][0]), 0.5 * (ab[0][1] + abt[0][1])],
                [0.5 * (ab[1][0] + abt[1][0]), 0.5 * (ab[1][1] + abt[1][1])],
            ],
            bb: sym(bb),
            load_a,
            load_b,
            hub,
        }
    }
}

/// The blade's interior eliminated down to its root node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elimination {
    /// Root 2x2 dynamic stiffness in total coordinates: loads (S, -M) the
    /// support applies per unit root (w, w'), every other node free.
    pub root: M2,
    /// Coupling of the hub rotation with the root (w, w') (relative coordinates).
    pub coupling: [f64; 2],
    /// Hub torque per unit hub rotation with the root clamped to the hub.
    pub hub: f64,
    /// Negative pivot eigenvalues of the interior (tip included, root excluded).
    pub negative: usize,
    /// ln |det| of the interior dynamic stiffness.
    pub log_det: f64,
}

/// Root loads per unit root motion and the count of fixed-root frequencies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RootReaction {
    /// Generalized loads the support applies to the blade per unit support
    /// motion (w0, theta0): rows (shear S(0), -M(0)), columns (w0, theta0).
    /// Hinged: theta0 is the hub side of the hinge spring (a zero column and
    /// row for a free hinge). Symmetric.
    pub matrix: M2,
    /// Natural frequencies of the blade with the support held, below omega (J0).
    pub poles: usize,
}

/// The frequency equation of a blade on a fixed hub at one frequency:
/// det of the dynamic stiffness of every free node (hub held).
///
/// On a fixed mesh det is smooth in omega (no segment has a pole) and
/// changes sign exactly at the natural frequencies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Characteristic {
    /// Natural frequencies strictly below omega (J0).
    pub below: usize,
    /// det < 0.
    pub negative: bool,
    /// ln |det| (det in mixed units; only differences matter).
    pub log_det: f64,
}

/// What a blade contributes to the hub pivot of the torsional tree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HubContribution {
    /// Hub torque per unit hub rotation for one blade, N m/rad; its rigid
    /// inertia included (D -> -omega^2 int m (r0+x)^2 as omega -> 0).
    pub stiffness: f64,
    /// J0: lag natural frequencies of the blade with the hub held, below omega.
    pub poles: usize,
}

/// Reusable evaluator of one blade at many frequencies.
///
/// The mesh grows (doubling its frequency limit) when asked for a frequency
/// above it; between growths the results are smooth in omega, which root
/// refinement needs.
#[derive(Clone, Debug)]
pub struct BladeBranch<'a> {
    blade: &'a Blade,
    bending: Bending,
    omega_rot: f64,
    mesh: BladeMesh,
    integrator: FieldIntegrator,
}

impl<'a> BladeBranch<'a> {
    /// Evaluator for `blade` bending in `bending` at rotor speed `omega_rot`
    /// (rad/s), meshed for frequencies up to `omega_max` (rad/s).
    pub fn new(blade: &'a Blade, bending: Bending, omega_rot: f64, omega_max: f64) -> Self {
        BladeBranch {
            blade,
            bending,
            omega_rot,
            mesh: BladeMesh::new(blade, bending, omega_rot, omega_max),
            integrator: FieldIntegrator::shared().clone(),
        }
    }

    /// The same evaluator with another integrator (accuracy studies).
    pub fn with_integrator(mut self, integrator: FieldIntegrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// The current mesh.
    pub fn mesh(&self) -> &BladeMesh {
        &self.mesh
    }

    /// The blade.
    pub fn blade(&self) -> &Blade {
        self.blade
    }

    /// Bending direction.
    pub fn bending(&self) -> Bending {
        self.bending
    }

    /// Grow the mesh (doubling its limit at least) to cover `omega`.
    fn ensure(&mut self, omega: f64) {
        if omega.abs() > self.mesh.omega_max {
            let limit = omega.abs().max(2.0 * self.mesh.omega_max);
            self.mesh = BladeMesh::new(self.blade, self.bending, self.omega_rot, limit);
        }
    }

    /// Eliminate every node but the root at `omega` (rad/s).
    pub fn eliminate(&mut self, omega: f64) -> Elimination {
        self.eliminate_squared(omega * omega)
    }

    /// [`BladeBranch::eliminate`] at omega^2 = `omega2` (negative allowed).
    pub fn eliminate_squared(&mut self, omega2: f64) -> Elimination {
        self.eliminate_with(omega2, true)
    }

    /// [`BladeBranch::eliminate`] at `omega` without the hub load, for the
    /// held-hub quantities: `root`, `negative` and `log_det` are the same
    /// to the last bit, `coupling` and `hub` come out zero, and a lag
    /// blade costs four transfer columns per step instead of five.
    fn eliminate_held(&mut self, omega: f64) -> Elimination {
        self.eliminate_with(omega * omega, false)
    }

    /// Elimination at omega^2, with the hub load if `hub_load`.
    fn eliminate_with(&mut self, omega2: f64, hub_load: bool) -> Elimination {
        self.ensure(omega2.abs().sqrt());
        let r0 = self.blade.root_radius();
        let mut z = [[0.0; 2]; 2];
        let mut g = [0.0; 2];
        let mut hub = 0.0;
        let mut negative = 0;
        let mut log_det = 0.0;
        for w in self.mesh.nodes.windows(2).rev() {
            let transfer = if hub_load {
                FieldIntegrator::transfer_squared
            } else {
                FieldIntegrator::transfer_squared_unloaded
            };
            let t = transfer(
                &self.integrator,
                self.blade,
                self.bending,
                self.omega_rot,
                omega2,
                w[0],
                w[1],
            );
            let s = SegmentStiffness::from_transfer(&t, r0 + w[0], r0 + w[1]);
            let mut p = [
                [z[0][0] + s.bb[0][0], z[0][1] + s.bb[0][1]],
                [z[1][0] + s.bb[1][0], z[1][1] + s.bb[1][1]],
            ];
            regularise(&mut p);
            let gb = [g[0] + s.load_b[0], g[1] + s.load_b[1]];
            hub += s.hub;
            negative += dense::negative_eigenvalues(&p);
            log_det += dense::det(&p).abs().ln();
            let pinv = dense::inverse(&p);
            let x = dense::mul(&s.ab, &pinv);
            let xz = dense::mul(&x, &dense::transpose(&s.ab));
            z = [
                [s.aa[0][0] - xz[0][0], s.aa[0][1] - xz[0][1]],
                [s.aa[1][0] - xz[1][0], s.aa[1][1] - xz[1][1]],
            ];
            let xg = dense::mul_vec(&x, &gb);
            g = [s.load_a[0] - xg[0], s.load_a[1] - xg[1]];
            let pg = dense::mul_vec(&pinv, &gb);
            hub -= gb[0] * pg[0] + gb[1] * pg[1];
        }
        // Exact symmetry of the Schur complement (rounding only).
        let o = 0.5 * (z[0][1] + z[1][0]);
        z[0][1] = o;
        z[1][0] = o;
        Elimination {
            root: z,
            coupling: g,
            hub,
            negative,
            log_det,
        }
    }

    /// Root reaction at `omega` (rad/s); see [`RootReaction`].
    pub fn root_reaction(&mut self, omega: f64) -> RootReaction {
        let e = self.eliminate_held(omega);
        match self.blade.root() {
            Root::Clamped => RootReaction {
                matrix: e.root,
                poles: e.negative,
            },
            Root::Hinged { spring: k } => {
                // Blade-side slope theta_b is internal: energy adds K/2 (theta_b - theta0)^2.
                let z = e.root;
                let p = hinge_pivot(z[1][1] + k);
                let off = z[0][1] * k / p;
                RootReaction {
                    matrix: [
                        [z[0][0] - z[0][1] * z[0][1] / p, off],
                        [off, k * z[1][1] / p],
                    ],
                    poles: e.negative + usize::from(p < 0.0),
                }
            }
        }
    }

    /// The fixed-hub frequency equation at `omega`; see [`Characteristic`].
    pub fn characteristic(&mut self, omega: f64) -> Characteristic {
        let e = self.eliminate_held(omega);
        let (below, log_det) = match self.blade.root() {
            Root::Clamped => (e.negative, e.log_det),
            Root::Hinged { spring } => {
                let p = hinge_pivot(e.root[1][1] + spring);
                (e.negative + usize::from(p < 0.0), e.log_det + p.abs().ln())
            }
        };
        Characteristic {
            below,
            negative: below % 2 == 1,
            log_det,
        }
    }

    /// Natural frequencies below `omega` with the hub held (J0).
    pub fn modes_below(&mut self, omega: f64) -> usize {
        self.characteristic(omega).below
    }

    /// Hub contribution at `omega` (rad/s); see [`HubContribution`]. Only a
    /// [`Bending::Lag`] branch carries the hub load; for a flap branch the
    /// stiffness is 0 (collective flap does not load the shaft here).
    pub fn hub_contribution(&mut self, omega: f64) -> HubContribution {
        self.hub_contribution_squared(omega * omega)
    }

    /// Dynamic mass of the hub contribution, -dD/d(omega^2) (kg m^2), for
    /// the M(omega)-orthonormalisation of TMM mode shapes; the rigid
    /// inertia int m (r0 + x)^2 at omega = 0 (see `dynamic_mass` in this file).
    pub fn hub_dynamic_mass(&mut self, omega: f64) -> f64 {
        let s = omega * omega;
        let reference = (1e-2 * self.blade.frequency_scale()).powi(2);
        self.ensure((s + 1e-3 * (s + reference)).sqrt());
        dynamic_mass(|x| self.hub_contribution_squared(x).stiffness, s, reference)
    }

    /// [`BladeBranch::hub_contribution`] at omega^2 = `omega2` (negative allowed).
    pub fn hub_contribution_squared(&mut self, omega2: f64) -> HubContribution {
        let e = self.eliminate_squared(omega2);
        match self.blade.root() {
            Root::Clamped => HubContribution {
                stiffness: e.hub,
                poles: e.negative,
            },
            Root::Hinged { spring } => {
                // Root slope relative to the hub is free, spring on its diagonal.
                let p = hinge_pivot(e.root[1][1] + spring);
                HubContribution {
                    stiffness: e.hub - e.coupling[1] * e.coupling[1] / p,
                    poles: e.negative + usize::from(p < 0.0),
                }
            }
        }
    }
}

/// -dD/ds of a hub dynamic stiffness `d` at s = omega^2 (kg m^2): Richardson-
/// extrapolated central differences with steps h and h/2, h = 1e-3 (s +
/// `reference`) first (relative error ~1e-10 away from the poles of D).
///
/// D has poles at the held-hub blade frequencies, and a weakly coupled blade
/// mode (flap of a pitched blade) lies close to one: there the two estimates
/// disagree, because the step reaches the pole. The step then shrinks tenfold
/// until they agree to 1e-3 (their difference is O(h^2), so the step is then
/// a few per cent of the distance to the pole and the extrapolated value is
/// good to ~1e-6), or reaches 1e-10 of the scale, where rounding of D would
/// dominate.
pub(crate) fn dynamic_mass(mut d: impl FnMut(f64) -> f64, s: f64, reference: f64) -> f64 {
    let mut h = 1e-3 * (s + reference);
    loop {
        let wide = -(d(s + h) - d(s - h)) / (2.0 * h);
        let narrow = -(d(s + 0.5 * h) - d(s - 0.5 * h)) / h;
        if (wide - narrow).abs() <= 1e-3 * narrow.abs() || h < 1e-10 * (s + reference) {
            return (4.0 * narrow - wide) / 3.0;
        }
        h *= 0.1;
    }
}

/// Perturb an exactly singular 2x2 pivot by one ulp of its scale (the
/// frequency then sits on an eigenvalue of a partial span).
fn regularise(p: &mut M2) {
    if dense::det(p) == 0.0 {
        let s = f64::EPSILON * (p[0][0].abs() + p[1][1].abs()).max(f64::MIN_POSITIVE);
        p[0][0] += s;
        p[1][1] += s;
    }
}

fn hinge_pivot(p: f64) -> f64 {
    if p == 0.0 {
        f64::MIN_POSITIVE
    } else {
        p
    }
}

/// Root reaction of `blade` at `omega` (rad/s), rotor speed `omega_rot`; see [`RootReaction`].
pub fn root_reaction(blade: &Blade, bending: Bending, omega_rot: f64, omega: f64) -> RootReaction {
    BladeBranch::new(blade, bending, omega_rot, omega).root_reaction(omega)
}

/// Torque on the hub per unit hub rotation amplitude at `omega` (rad/s),
/// one blade, collective lag at rotor speed `omega_rot`, N m/rad.
///
/// Contains the blade's own inertia: add it to the hub pivot
/// -omega^2 J_hub (hub alone) of the torsional tree.
pub fn hub_dynamic_stiffness(blade: &Blade, omega_rot: f64, omega: f64) -> f64 {
    BladeBranch::new(blade, Bending::Lag, omega_rot, omega)
        .hub_contribution(omega)
        .stiffness
}

/// J0 of a blade branch: natural frequencies below `omega` (rad/s) of the
/// blade with the hub held fixed ("clamped" at the hub: a hinged blade
/// keeps its hinge and spring); the blade analogue of
/// `elements::shaft::clamped_modes_below`.
pub fn clamped_modes_below(blade: &Blade, bending: Bending, omega_rot: f64, omega: f64) -> usize {
    BladeBranch::new(blade, bending, omega_rot, omega).modes_below(omega)
}

/// -dD/d(omega^2) of [`hub_dynamic_stiffness`], kg m^2 (see
/// [`BladeBranch::hub_dynamic_mass`]).
pub fn hub_dynamic_mass(blade: &Blade, omega_rot: f64, omega: f64) -> f64 {
    BladeBranch::new(blade, Bending::Lag, omega_rot, omega).hub_dynamic_mass(omega)
}
