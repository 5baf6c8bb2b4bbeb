//! LQR on the drive train: modal weighting, equal machine torques, the
//! reference pre-gain and the disturbance feed-forward.
//!
//! **Design coordinates.** With the mass-normalized modes Phi of (K, M),
//! eta = Phi^T M q. A free drive train's rigid-body angle eta_0 enters no
//! equation (w_0 = 0 and D phi_0 = 0: every dashpot sits on a spring row),
//! and no quadratic weight can make it detectable without holding the spin
//! angle, so it is left out: z = [w_e eta_e; eta'_kept] (the elastic
//! coordinates scaled by their frequency, so each mode's block of A_z is
//! [[0, w], [-w, 0]] and z^T z is twice the modal energy), kept = the rigid speed
//! and the elastic modes the inputs reach. A mode with no input participation
//! (|phi_j^T F_u| below 1e-9 of the largest, e.g. the antisymmetric engine
//! mode for a torque on the combining gearbox) cannot be moved by any
//! feedback; undamped it would make the CARE unsolvable, so it is left out of
//! the design model too and keeps its open-loop dynamics (the feedback has no
//! component on it). The modal equations give
//! eta_j'' = -w_j^2 eta_j - sum_k (Phi^T D Phi)_jk eta_k' + phi_j^T (F_u u + F_d d).
//!
//! Modes above `max_frequency_ratio` times the targeted frequency are left
//! out the same way (a reduced-order design: high blade modes are nearly
//! uncontrollable and would make the CARE ill-posed). Because the gain has
//! no component on a left-out mode, the closed loop is block-triangular in
//! modal coordinates of an undamped model and those modes keep their
//! open-loop poles exactly; with damping the full closed-loop poles are
//! computed and reported, so any spill-over shows.
//!
//! **Modal weighting.** Q = Phi^T W Phi in the sense of twice each mode's
//! energy: x^T Q x = sum_j w_j (w_j^2 eta_j^2 + eta_j'^2) with w_j = the
//! targeted mode's weight, a small weight on every other kept elastic mode
//! (an undamped mode with zero weight is undetectable on the imaginary axis:
//! the CARE would have no stabilizing solution) and a weight on the rigid
//! spin's kinetic energy eta_0'^2 (speed regulation).
//!
//! **Equal machine torques.** u = 1 v (one torque v on every input node,
//! exactly equal): B_v = B 1, and u^T R u = v^2 (1^T R 1) = m r v^2 for
//! R = r I. (The alternative, R + rho (u_1 - u_2)^2 with rho -> inf, tends
//! to the same gains; the tests check that limit.)
//!
//! **Steady state.** With u = -K z + N r - F d, x' = A x + B u + E d and
//! the tracked speeds y = C z, a steady state has
//! z = -A_cl^-1 [B N r + (E - B F) d], A_cl = A - B K, so
//! y = -C A_cl^-1 B N r - C A_cl^-1 (E - B F) d. Zero error for every r and d:
//! N = -(C A_cl^-1 B)^-1 and F = (C A_cl^-1 B)^-1 C A_cl^-1 E (a right
//! inverse when fewer speeds are tracked than there are inputs).

use super::modal::{modal_basis, ModalBasis};
use crate::assembly::linear::LinearModel;
use crate::control::{lqr, ControlError, Eigenvalue};
use crate::linalg::dense;
use crate::linalg::matrix::Matrix;

/// Relative input participation below which a mode counts as uncontrollable.
const UNCONTROLLABLE: f64 = 1e-9;

/// Weights and structure of the design.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignSpec {
    /// Targeted elastic mode: 1 = the lowest elastic mode of (K, M).
    pub target_mode: usize,
    /// Weight on twice the targeted mode's energy, 1/s (per J).
    pub target_weight: f64,
    /// Weight on twice every other kept elastic mode's energy.
    pub other_weight: f64,
    /// Weight on twice the rigid spin's kinetic energy.
    pub speed_weight: f64,
    /// R = r I on the input torques, 1/(N^2 m^2 s) per J.
    pub input_weight: f64,
    /// One torque shared equally by all input nodes.
    pub equal_inputs: bool,
    /// Nodes whose own speed is tracked (1 up to the number of independent inputs;
    /// none for a model with a fixed node: a pure regulator without pre-gain).
    pub tracked: Vec<usize>,
    /// Elastic modes above this multiple of the targeted mode's frequency are
    /// left out of the design model (reduced-order design; they keep their
    /// open-loop poles because the feedback does not observe them).
    pub max_frequency_ratio: f64,
}

/// Why a design was refused or failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// The linear model could not be built.
    #[error(transparent)]
    Linearize(#[from] crate::assembly::linear::LinearizeError),
    /// The Riccati equation or the pre-gain failed.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The linear model has Coriolis terms (a preconed rotor).
    #[error("the linear model has Coriolis terms (a rotor with precone): the modal-weighted design weights the modes of K and M, which are not the modes of a gyroscopic model; remove `precone` for the design, or design on the state-space model of `rotordrive linearize` (it carries them)")]
    Gyroscopic,
    /// A weight is not a finite number of the required sign.
    #[error("{name} = {value} must be {rule}")]
    BadWeight {
        /// Option name.
        name: &'static str,
        /// Value given.
        value: f64,
        /// `> 0` or `>= 0`.
        rule: &'static str,
    },
    /// The targeted mode does not exist.
    #[error("target mode {mode} does not exist: the model has {available} elastic modes; give --target-mode 1..{available}")]
    NoSuchMode {
        /// Requested.
        mode: usize,
        /// Elastic modes available.
        available: usize,
    },
    /// The inputs do not reach the targeted mode.
    #[error("target mode {mode} ({hz:.4} Hz) has no participation of the input torques: no feedback can damp it; put an input on a node that moves in it")]
    TargetUncontrollable {
        /// Requested.
        mode: usize,
        /// Its frequency.
        hz: f64,
    },
    /// The tracked speeds do not match the inputs.
    #[error("{tracked} tracked speeds for {inputs} independent inputs: the pre-gain needs between 1 and as many as inputs")]
    TrackCount {
        /// Tracked.
        tracked: usize,
        /// Independent inputs.
        inputs: usize,
    },
    /// A tracked node is fixed or unknown.
    #[error("tracked node {0} is fixed: its speed cannot follow a reference")]
    TrackFixed(usize),
    /// A fixed drive train (no rigid spin) has no speed to regulate.
    #[error("the model has a fixed node, so it has no rigid spin and its speeds cannot track a steady reference; remove `fixed`")]
    NoRigidSpin,
    /// Dense linear algebra failed.
    #[error("the modal basis or closed loop could not be computed ({0}); check the inertias")]
    Numerical(&'static str),
}

/// A design at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// Feedback on the full state of the [`LinearModel`]: u = -K x + N r - F d (m x 2n).
    pub k: Vec<Vec<f64>>,
    /// Pre-gain N (m x tracked).
    pub pre_gain: Vec<Vec<f64>>,
    /// Feed-forward F (m x disturbances).
    pub feed_forward: Vec<Vec<f64>>,
    /// Eigenvalues of A - B K on the full state (the rigid angle's 0
    /// included); empty from the crate's gain-only design of `simulate`.
    pub closed_poles: Vec<Eigenvalue>,
    /// Eigenvalues of A (both in modal coordinates, see [`design`]); empty
    /// like `closed_poles`.
    pub open_poles: Vec<Eigenvalue>,
    /// Targeted mode: open-loop pole (upper half plane).
    pub open_target: Eigenvalue,
    /// Targeted mode: the closed-loop pole whose eigenvector has the largest
    /// share of its modal energy in the targeted mode.
    pub closed_target: Eigenvalue,
    /// Elastic modes left out as uncontrollable (1-based, like `target_mode`).
    pub uncontrollable_modes: Vec<usize>,
    /// Elastic modes above the frequency limit, left out (1-based).
    pub residual_modes: Vec<usize>,
    /// Undamped natural frequencies of the elastic modes, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Relative CARE residual.
    pub residual: f64,
    /// The reduced design model (for checks): A_z, B_z, E_z, C_z, K_z, and z = P x.
    pub reduced: ReducedModel,
}

/// The design model in modal coordinates z = P x.
#[derive(Clone, Debug, PartialEq)]
pub struct ReducedModel {
    /// A_z.
    pub a: Vec<Vec<f64>>,
    /// B_z (effective inputs: one column when the torques are equal).
    pub b: Vec<Vec<f64>>,
    /// E_z.
    pub e: Vec<Vec<f64>>,
    /// C_z: tracked speeds.
    pub c: Vec<Vec<f64>>,
    /// Q_z (diagonal: the modal weights).
    pub q: Vec<Vec<f64>>,
    /// R_z.
    pub r: Vec<Vec<f64>>,
    /// K_z.
    pub k: Vec<Vec<f64>>,
    /// P (z = P x): z = [w_j eta_j for the kept elastic modes; eta_j' for the rigid and kept modes].
    pub p: Vec<Vec<f64>>,
}

/// Damping ratio -re / |lambda| (1 for a real negative pole, 0 at the origin).
pub fn damping_ratio(p: Eigenvalue) -> f64 {
    let r = p.re.hypot(p.im);
    if r == 0.0 {
        0.0
    } else {
        -p.re / r
    }
}

fn check_weight(name: &'static str, value: f64, positive: bool) -> Result<(), DesignError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(DesignError::BadWeight {
            name,
            value,
            rule: if positive {
                "a finite number > 0"
            } else {
                "a finite number >= 0"
            },
        })
    }
}

/// Eigenvalues of a square matrix given by rows, sorted by real then
/// imaginary part (the poles of a [`LinearModel`]'s `a`). For a fine blade
/// mesh the raw state matrix is ill-conditioned (RD_L1 of the UH-60A 0.8 %
/// off at 80 elements): [`design`] computes its poles in modal coordinates.
///
/// # Errors
/// [`DesignError::Numerical`] if the eigen solver fails or `a` is not square.
pub fn poles(a: &[Vec<f64>]) -> Result<Vec<Eigenvalue>, DesignError> {
    if a.iter().any(|r| r.len() != a.len()) {
        return Err(DesignError::Numerical("a non-square matrix"));
    }
    eig(&Matrix::from_rows(a, a.len()))
}

fn eig(m: &Matrix) -> Result<Vec<Eigenvalue>, DesignError> {
    let mut v: Vec<Eigenvalue> = dense::eigenvalues(m)
        .ok_or(DesignError::Numerical("eigenvalues"))?
        .into_iter()
        .map(|(re, im)| Eigenvalue { re, im })
        .collect();
    v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Ok(v)
}

/// Design the regulator for `lin` (see the module doc), with every pole of
/// the full linear model open and closed loop.
///
/// # Errors
/// [`DesignError`]: bad weights, missing or uncontrollable target, tracked
/// speeds that do not match the inputs, CARE failures, a model with
/// Coriolis terms.
pub fn design(lin: &LinearModel, spec: &DesignSpec) -> Result<Design, DesignError> {
    if lin.gyroscopic.iter().flatten().any(|&g| g != 0.0) {
        return Err(DesignError::Gyroscopic);
    }
    check_spec(lin, spec)?;
    let modal = ModalModel::of(lin)?;
    let mut d = design_on(lin, spec, &modal)?;
    let (open, closed) = full_poles(lin, &modal, &Matrix::from_rows(&d.k, 2 * lin.dofs()))?;
    d.open_poles = open;
    d.closed_poles = closed;
    Ok(d)
}

/// The modes of (K, M) and the damping in their coordinates, Phi^T D Phi: what the
/// design and the full poles both work in.
struct ModalModel {
    basis: ModalBasis,
    damping: Matrix,
}

impl ModalModel {
    fn of(lin: &LinearModel) -> Result<Self, DesignError> {
        let n = lin.dofs();
        let mass = Matrix::from_rows(&lin.mass, n);
        let stiffness = Matrix::from_rows(&lin.stiffness, n);
        let basis = modal_basis(&mass, &stiffness, lin.rigid_body_modes)
            .ok_or(DesignError::Numerical("modes"))?;
        let damping = basis
            .phi
            .t()
            .mul(&Matrix::from_rows(&lin.damping, n))
            .mul(&basis.phi);
        Ok(ModalModel { basis, damping })
    }
}

/// Every pole of the linear model, open loop and under u = -K x, computed in
/// the modal coordinates y = [S eta; eta'] (eta = Phi^T M q, S = w_j for an
/// elastic mode and 1 for a rigid one), where A_y = [[0, S], [-S', -Phi^T D
/// Phi]] (S' = S with the rigid entries 0) is skew up to the damping. The
/// poles are those of `lin.a`; there, M^-1 K of a fine blade mesh (w up to
/// 4e6 rad/s) made faer's general eigenvalues put open-loop poles of a
/// dissipative model at Re = +2e4 /s (the UH-60A elastic model on 80 blade
/// elements), which these coordinates bring to rounding of |A_y| ~ w_max.
fn full_poles(
    lin: &LinearModel,
    modal: &ModalModel,
    k: &Matrix,
) -> Result<(Vec<Eigenvalue>, Vec<Eigenvalue>), DesignError> {
    let n = lin.dofs();
    let rigid = lin.rigid_body_modes;
    let ModalBasis { omega2, phi, .. } = &modal.basis;
    let dtilde = &modal.damping;
    let scale: Vec<f64> = (0..n)
        .map(|j| {
            if j < rigid {
                1.0
            } else {
                omega2[j].max(0.0).sqrt()
            }
        })
        .collect();
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        a[(j, n + j)] = scale[j];
        if j >= rigid {
            a[(n + j, j)] = -scale[j];
        }
        for c in 0..n {
            a[(n + j, n + c)] = -dtilde[(j, c)];
        }
    }
    // B_y = [0; Phi^T F_u] and x = T y with T = diag(Phi S^-1, Phi).
    let inputs = lin.input_forces.first().map_or(0, Vec::len);
    let modal_inputs = phi.t().mul(&Matrix::from_rows(&lin.input_forces, inputs));
    let t = Matrix::from_fn(2 * n, 2 * n, |i, c| match (i < n, c < n) {
        (true, true) => phi[(i, c)] / scale[c],
        (false, false) => phi[(i - n, c - n)],
        _ => 0.0,
    });
    let kt = k.mul(&t);
    let mut closed = a.clone();
    for r in 0..n {
        for c in 0..2 * n {
            closed[(n + r, c)] -= (0..inputs)
                .map(|i| modal_inputs[(r, i)] * kt[(i, c)])
                .sum::<f64>();
        }
    }
    Ok((eig(&a)?, eig(&closed)?))
}

/// [`design`] without the full model's poles (`open_poles` and
/// `closed_poles` are left empty): the gains, the targeted mode's poles (from
/// the reduced model) and the left-out modes. For `simulate`, which reads
/// none of those poles: its design model carries every DOF of the
/// simulation's blade mesh (766 states on the pitched UH-60A), where the two
/// full eigenvalue solves per scheduled speed were most of the set-up (on raw
/// A, 4 s per speed, and at 85 % speed faer's blocked QR did not finish in
/// 10 minutes).
///
/// # Errors
/// As [`design`].
pub(crate) fn design_gains(lin: &LinearModel, spec: &DesignSpec) -> Result<Design, DesignError> {
    check_spec(lin, spec)?;
    design_on(lin, spec, &ModalModel::of(lin)?)
}

/// The checks of `spec` against `lin` that need no modes: weights, the frequency
/// limit, and the tracked speeds against the inputs and the rigid spin.
fn check_spec(lin: &LinearModel, spec: &DesignSpec) -> Result<(), DesignError> {
    check_weight("--target-weight", spec.target_weight, true)?;
    check_weight("--other-weight", spec.other_weight, true)?;
    check_weight("--speed-weight", spec.speed_weight, true)?;
    check_weight("--input-weight", spec.input_weight, true)?;
    if !(spec.max_frequency_ratio.is_finite() && spec.max_frequency_ratio >= 1.0) {
        return Err(DesignError::BadWeight {
            name: "--max-frequency-ratio",
            value: spec.max_frequency_ratio,
            rule: "a finite number >= 1",
        });
    }
    // No tracked speed: a pure regulator (no pre-gain), which a clamped model allows.
    if lin.rigid_body_modes == 0 && !spec.tracked.is_empty() {
        return Err(DesignError::NoRigidSpin);
    }
    let rigid = lin.rigid_body_modes;
    let m_inputs = lin.input_forces.first().map_or(0, Vec::len);
    let effective = if spec.equal_inputs { 1 } else { m_inputs };
    if (spec.tracked.is_empty() && rigid > 0) || spec.tracked.len() > effective {
        return Err(DesignError::TrackCount {
            tracked: spec.tracked.len(),
            inputs: effective,
        });
    }
    Ok(())
}

/// [`design_gains`] in the modal model of `lin`, `spec` checked.
fn design_on(
    lin: &LinearModel,
    spec: &DesignSpec,
    modal: &ModalModel,
) -> Result<Design, DesignError> {
    let n = lin.dofs();
    let rigid = lin.rigid_body_modes;
    let m_inputs = lin.input_forces.first().map_or(0, Vec::len);
    let effective = if spec.equal_inputs { 1 } else { m_inputs };
    let ModalBasis {
        omega2,
        phi,
        projector,
    } = &modal.basis;
    let elastic = n - rigid;
    let frequencies_hz: Vec<f64> = omega2[rigid..]
        .iter()
        .map(|w| w.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    if spec.target_mode == 0 || spec.target_mode > elastic {
        return Err(DesignError::NoSuchMode {
            mode: spec.target_mode,
            available: elastic,
        });
    }
    let mut fu = Matrix::from_rows(&lin.input_forces, m_inputs);
    if spec.equal_inputs {
        fu = fu.mul(&Matrix::from_fn(m_inputs, 1, |_, _| 1.0));
    }
    let n_dist = lin.disturbance_forces.first().map_or(0, Vec::len);
    let fd = Matrix::from_fn(n, n_dist, |i, j| lin.disturbance_forces[i][j]);
    let gu = phi.t().mul(&fu); // modal input participation, n x m_eff
    let gd = phi.t().mul(&fd);
    let part: Vec<f64> = (0..n)
        .map(|j| {
            (0..effective)
                .map(|i| gu[(j, i)].powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let largest = part.iter().copied().fold(0.0, f64::max);
    let target = rigid + spec.target_mode - 1;
    let cutoff = omega2[target] * spec.max_frequency_ratio.powi(2);
    let mut kept_elastic = Vec::new();
    let mut uncontrollable_modes = Vec::new();
    let mut residual_modes = Vec::new();
    for j in rigid..n {
        if part[j] <= UNCONTROLLABLE * largest {
            uncontrollable_modes.push(j - rigid + 1);
        } else if omega2[j] > cutoff {
            residual_modes.push(j - rigid + 1);
        } else {
            kept_elastic.push(j);
        }
    }
    if !kept_elastic.contains(&target) {
        return Err(DesignError::TargetUncontrollable {
            mode: spec.target_mode,
            hz: frequencies_hz[spec.target_mode - 1],
        });
    }
    let kept: Vec<usize> = (0..rigid).chain(kept_elastic.iter().copied()).collect();
    let (ne, nk) = (kept_elastic.len(), kept.len());
    let nz = ne + nk;
    // z = [w eta_e (kept elastic); eta' (kept)].
    let dtilde = &modal.damping;
    let mut az = Matrix::zeros(nz, nz);
    let mut bz = Matrix::zeros(nz, effective);
    let mut ez = Matrix::zeros(nz, n_dist);
    let mut pz = Matrix::zeros(nz, 2 * n);
    let mut qz = Matrix::zeros(nz, nz);
    for (r, &j) in kept_elastic.iter().enumerate() {
        let v = ne + kept.iter().position(|&k| k == j).unwrap_or(0);
        let w_j = omega2[j].sqrt();
        az[(r, v)] = w_j;
        for c in 0..n {
            pz[(r, c)] = w_j * projector[(j, c)];
        }
        let w = if j == target {
            spec.target_weight
        } else {
            spec.other_weight
        };
        qz[(r, r)] = w;
    }
    for (r, &j) in kept.iter().enumerate() {
        let row = ne + r;
        if j >= rigid {
            let e = kept_elastic.iter().position(|&k| k == j).unwrap_or(0);
            az[(row, e)] = -omega2[j].sqrt();
        }
        for (c, &k) in kept.iter().enumerate() {
            az[(row, ne + c)] = -dtilde[(j, k)];
        }
        for i in 0..effective {
            bz[(row, i)] = gu[(j, i)];
        }
        for i in 0..n_dist {
            ez[(row, i)] = gd[(j, i)];
        }
        for c in 0..n {
            pz[(row, n + c)] = projector[(j, c)];
        }
        qz[(row, row)] = if j < rigid {
            spec.speed_weight
        } else if j == target {
            spec.target_weight
        } else {
            spec.other_weight
        };
    }
    // Tracked speeds: theta_i' = sum_q c_iq q' = sum_q c_iq sum_j phi_(q, j) eta_j'.
    let mut cz = Matrix::zeros(spec.tracked.len(), nz);
    for (t, &node) in spec.tracked.iter().enumerate() {
        let map = lin
            .node_map
            .get(node)
            .filter(|m| !m.is_empty())
            .ok_or(DesignError::TrackFixed(node))?;
        for (r, &j) in kept.iter().enumerate() {
            cz[(t, ne + r)] = map.iter().map(|&(q, c)| c * phi[(q, j)]).sum();
        }
    }
    let r_eff = spec.input_weight
        * if spec.equal_inputs {
            m_inputs as f64
        } else {
            1.0
        };
    let rz = Matrix::identity(effective).scale(r_eff);
    let lq = lqr(&az.to_rows(), &bz.to_rows(), &qz.to_rows(), &rz.to_rows())?;
    let kz = Matrix::from_rows(&lq.k, nz);
    let acl = az.sub(&bz.mul(&kz));
    let (pre_gain, feed_forward) = if spec.tracked.is_empty() {
        (
            Matrix::zeros(effective, 0),
            Matrix::zeros(effective, n_dist),
        )
    } else {
        steady_gains(&acl, &bz, &cz, &ez)?
    };
    let expand = |m: &Matrix| -> Matrix {
        if spec.equal_inputs {
            Matrix::from_fn(m_inputs, m.cols(), |_, j| m[(0, j)])
        } else {
            m.clone()
        }
    };
    let k_full = expand(&kz.mul(&pz));
    // The targeted mode's pole: the eigenvector of the reduced model whose
    // modal energy lies most in the targeted mode (the full matrices' poles
    // carry rounding of order eps |A|, which the stiff blade modes make large).
    let t_row = kept_elastic.iter().position(|&k| k == target).unwrap_or(0);
    let t_vel = ne + kept.iter().position(|&k| k == target).unwrap_or(0);
    let target_pole = |m: &Matrix| -> Result<Eigenvalue, DesignError> {
        let (values, vectors) = dense::eigen(m).ok_or(DesignError::Numerical("eigenvectors"))?;
        let share = |v: &[(f64, f64)]| -> f64 {
            let e = |i: usize| v[i].0 * v[i].0 + v[i].1 * v[i].1;
            let total: f64 = (0..nz).map(e).sum();
            if total > 0.0 {
                (e(t_row) + e(t_vel)) / total
            } else {
                0.0
            }
        };
        values
            .iter()
            .zip(&vectors)
            .filter(|(l, _)| l.1 >= 0.0)
            .max_by(|a, b| share(a.1).total_cmp(&share(b.1)))
            .map(|(l, _)| Eigenvalue { re: l.0, im: l.1 })
            .ok_or(DesignError::Numerical("eigenvectors"))
    };
    let open_target = target_pole(&az)?;
    let closed_target = target_pole(&acl)?;
    Ok(Design {
        k: k_full.to_rows(),
        pre_gain: expand(&pre_gain).to_rows(),
        feed_forward: expand(&feed_forward).to_rows(),
        closed_poles: Vec::new(),
        open_poles: Vec::new(),
        open_target,
        closed_target,
        uncontrollable_modes,
        residual_modes,
        frequencies_hz,
        residual: lq.residual,
        reduced: ReducedModel {
            a: az.to_rows(),
            b: bz.to_rows(),
            e: ez.to_rows(),
            c: cz.to_rows(),
            q: qz.to_rows(),
            r: rz.to_rows(),
            k: kz.to_rows(),
            p: pz.to_rows(),
        },
    })
}

/// N = -G^+ and F = G^+ C A_cl^-1 E with G = C A_cl^-1 B (module doc);
/// G^+ = G^-1 when square, else the minimum-norm right inverse
/// G^T (G G^T)^-1 (fewer tracked speeds than inputs: G N = -I and G F = G_d
/// still hold exactly, so the steady-state error is still zero).
fn steady_gains(
    acl: &Matrix,
    b: &Matrix,
    c: &Matrix,
    e: &Matrix,
) -> Result<(Matrix, Matrix), DesignError> {
    let singular = DesignError::Control(ControlError::ClosedLoopSingular { rcond: 0.0 });
    let x_b = dense::solve(acl, b).ok_or(singular.clone())?;
    let g = c.mul(&x_b);
    let dc_singular = DesignError::Control(ControlError::SingularDcGain { rcond: 0.0 });
    let gram = g.mul(&g.t());
    let g_plus = g
        .t()
        .mul(&dense::solve(&gram, &Matrix::identity(g.rows())).ok_or(dc_singular)?);
    let feed_forward = if e.cols() == 0 {
        Matrix::zeros(b.cols(), 0)
    } else {
        let x_e = dense::solve(acl, e).ok_or(singular)?;
        g_plus.mul(&c.mul(&x_e))
    };
    Ok((g_plus.scale(-1.0), feed_forward))
}
