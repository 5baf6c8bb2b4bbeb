//! Parameters, results and errors of a torsional modal analysis, shared by
//! the TMM and FEM solvers.

use crate::model::{Model, Rotor, ShaftKind};

/// Which solver computes the modes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Transfer Matrix Method in Riccati (leaf-to-root elimination) form with
    /// Wittrick-Williams root counting; exact for continuous shafts.
    Tmm,
    /// Lumped finite elements, dense symmetric-definite eigenproblem.
    Fem,
}

impl Method {
    /// Lower-case name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Method::Tmm => "tmm",
            Method::Fem => "fem",
        }
    }
}

/// Which modes to compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Selection {
    /// The rigid-body modes plus the first N elastic modes.
    Count(usize),
    /// Every mode with a frequency below this limit, Hz.
    MaxFrequency(f64),
}

/// Options of a modal analysis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalParams {
    /// Modes wanted.
    pub selection: Selection,
    /// FEM: fixed number of elements per continuous shaft (no refinement).
    pub fem_elements: Option<usize>,
    /// FEM: relative frequency accuracy the refinement aims for.
    pub fem_tolerance: f64,
}

impl Default for ModalParams {
    fn default() -> Self {
        ModalParams {
            selection: Selection::Count(10),
            fem_elements: None,
            fem_tolerance: 1e-4,
        }
    }
}

/// One natural mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency, Hz (exactly 0 for rigid-body modes).
    pub frequency_hz: f64,
    /// Rigid-body (zero-frequency) mode.
    pub rigid: bool,
    /// Node angles referred to the reference speed (phi = theta / s), by node index;
    /// normalised to max |phi| = 1 with the largest component positive.
    pub shape: Vec<f64>,
    /// Node angles at each node's own speed (theta = s phi), same scaling.
    pub shape_own_speed: Vec<f64>,
    /// Internal torque of each shaft at its first and second end, N m per
    /// unit of the normalised shape (positive when the first node leads).
    pub shaft_torque: Vec<[f64; 2]>,
    /// Torque of each compliant gear mesh referred to its first wheel, N m
    /// (`None` for ideal gears).
    pub gear_torque: Vec<Option<f64>>,
    /// Generalised inertia phi^T M phi of the normalised shape, kg m^2
    /// (referred to the reference speed).
    pub modal_inertia: f64,
    /// Absolute spin angle of each planetary's planets (by planetary index),
    /// same scaling as `shape_own_speed` (empty for the TMM, which has no planetaries).
    pub planet_spin: Vec<f64>,
    /// Part of `modal_inertia` that is each rotor's blades (by rotor index):
    /// their total motion, rigid rotation with the hub included.
    pub rotor_inertia: Vec<f64>,
    /// What the mode is, for rotor models (filled in by [`super::rotor`]).
    pub kind: ModeKind,
    /// The shape the fan plot and sweeps follow the mode by, where its
    /// blades' shapes are known (coupled rotors: `rotor_coupled`); `None`
    /// to follow it by its drive-train shape and label.
    pub(crate) tracking_shape: Option<Vec<f64>>,
}

/// Which way the blades move in a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BladeMotion {
    /// In-plane bending.
    Lag,
    /// Out-of-plane bending.
    Flap,
    /// Torsion about the blade axis.
    Torsion,
}

impl BladeMotion {
    /// Lower-case name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            BladeMotion::Lag => "lag",
            BladeMotion::Flap => "flap",
            BladeMotion::Torsion => "torsion",
        }
    }
}

/// How the blades of a rotor move relative to each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotorSymmetry {
    /// All blades alike: the only pattern that loads the shaft.
    Collective,
    /// Any other pattern (progressive, regressive, differential): the root
    /// loads cancel at the hub, the drive train does not take part.
    Cyclic,
}

impl RotorSymmetry {
    /// Lower-case name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            RotorSymmetry::Collective => "collective",
            RotorSymmetry::Cyclic => "cyclic",
        }
    }
}

/// Classification of a mode.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModeKind {
    /// Rotor whose blades move (index into `model.rotors`), if any.
    pub rotor: Option<usize>,
    /// Blade motion, `None` for drive-train modes.
    pub blade_motion: Option<BladeMotion>,
    /// Blade pattern, `None` for drive-train modes.
    pub symmetry: Option<RotorSymmetry>,
    /// Name in the style of seed 001: L1, F2, T1, RD_L1, RD_TR, RD_E, DT3 ...
    pub label: String,
}

/// What a solver did, for reports.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct SolverInfo {
    /// Degrees of freedom of the solved system.
    pub dofs: usize,
    /// TMM: evaluations of the root count.
    pub count_evaluations: usize,
    /// FEM: elements per continuous shaft (by shaft index; 0 for lumped shafts).
    pub elements_per_shaft: Vec<usize>,
    /// FEM: refinement passes.
    pub refinements: usize,
}

/// Result of a modal analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalResult {
    /// Solver used.
    pub method: Method,
    /// Modes in ascending frequency, repeated frequencies listed once per mode.
    pub modes: Vec<Mode>,
    /// Things the user should know (e.g. fewer modes exist than requested).
    pub warnings: Vec<String>,
    /// Solver statistics.
    pub info: SolverInfo,
}

/// Highest frequency limit the solvers accept, Hz. Near 1e154 Hz the squared
/// angular frequency times an inertia of 1 kg m^2 overflows and the root count
/// silently stops seeing modes; 1e12 Hz keeps a margin for inertias up to
/// 1e280 kg m^2 and lies far above any torsional mode of a drive train.
pub const MAX_FREQUENCY_LIMIT_HZ: f64 = 1e12;

/// A `--max-frequency` limit the solvers can work with: positive, finite and
/// at most [`MAX_FREQUENCY_LIMIT_HZ`].
pub fn check_frequency_limit(f: f64) -> Result<(), AnalysisError> {
    if !(f.is_finite() && f > 0.0) {
        return Err(AnalysisError::BadFrequencyLimit(f));
    }
    if f > MAX_FREQUENCY_LIMIT_HZ {
        return Err(AnalysisError::FrequencyLimitTooHigh(f));
    }
    Ok(())
}

/// Why a modal analysis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The requested limit is not a positive finite frequency.
    #[error(
        "the frequency limit {0} Hz is not a positive finite number; give --max-frequency > 0"
    )]
    BadFrequencyLimit(f64),
    /// The requested limit is beyond what the solvers can square.
    #[error("the frequency limit {0:e} Hz is above the {MAX_FREQUENCY_LIMIT_HZ:e} Hz the solvers accept (the squared angular frequency times the inertias leaves the floating-point range); give --max-frequency at most {MAX_FREQUENCY_LIMIT_HZ:e}")]
    FrequencyLimitTooHigh(f64),
    /// A rotor speed ratio that is not a positive finite number.
    #[error("speed ratio {0} is not a positive finite number; give speeds as ratios of the reference speed, e.g. --speed 0.75:1.10:0.005")]
    BadSpeedRatio(f64),
    /// A rotor speed ratio outside 1e-6..1e6 of the reference speed.
    #[error("speed ratio {0:.4e} is outside 1e-6..1e6 of the reference speed; give speeds as ratios of the reference speed, e.g. --speed 0.75:1.10:0.005")]
    SpeedRatioOutOfRange(f64),
    /// A node group has no inertia and no spring to anything with inertia.
    #[error("node `{node}` carries no inertia and is not held by any spring: the FEM mass matrix is singular; give it an inertia")]
    MasslessNode {
        /// Node name.
        node: String,
    },
    /// An FEM eigenpair fails the backward-error check: the solver answered
    /// a problem other than the model's.
    #[error("FEM mode {mode} ({frequency_hz:.4e} Hz) fails the eigen-residual check: {detail}; the model's stiffness/inertia ratios span more than double precision resolves: use --method tmm or rescale the model")]
    InaccurateMode {
        /// 1-based mode number, rigid modes included.
        mode: usize,
        /// The frequency the solver gave.
        frequency_hz: f64,
        /// Which test failed, with its number and tolerance.
        detail: String,
    },
    /// The dense eigen solver failed.
    #[error("the symmetric eigen solver did not converge on the {dofs}-DOF FEM problem; use --method tmm")]
    EigenSolver {
        /// Problem size.
        dofs: usize,
    },
    /// The preconed system without its rigid-body motions has a
    /// stiffness that is not positive definite.
    #[error("the stiffness of the preconed model ({dofs} DOFs), its rigid-body motion taken out, is not positive definite: a free hinge without spring on the axis, a mechanism other than the drive train's rotation, or a rotor speed beyond a static instability; give the hinges springs or offsets")]
    GyroscopicNotDefinite {
        /// Problem size.
        dofs: usize,
    },
    /// The mass matrix is not positive definite.
    #[error("the FEM mass matrix is not positive definite ({dofs} DOFs); check for nodes with zero inertia")]
    MassNotPositive {
        /// Problem size.
        dofs: usize,
    },
    /// A computed value was not finite.
    #[error("a non-finite value appeared in {what}; check the model for extreme values (stiffness or inertia ratios beyond 1e15)")]
    NonFinite {
        /// Where.
        what: &'static str,
    },
    /// A preconed rotor in an analysis that does not take its Coriolis terms.
    #[error("rotor `{rotor}` ({origin}) has precone, which {analysis} does not take (the Coriolis coupling of lag, flap and the hub that precone brings is solved by the FEM of `modes`, `campbell` and `sweep`, and `linearize` carries it): use `rotordrive modes FILE --method fem`, or remove `precone` for this analysis")]
    Precone {
        /// The first preconed rotor.
        rotor: String,
        /// Where it was defined.
        origin: String,
        /// The analysis that refuses it.
        analysis: &'static str,
    },
    /// A rotor turns so fast that its blades leave the solvers' range.
    #[error("rotor `{rotor}` ({origin}) turns at {speed:.4e} rad/s, where its blades' rotation parameter (bending Omega L^2 sqrt(m_max / EI_min), torsion Omega L sqrt(I_p,max / GJ_min), the larger) is {parameter:.3e}, beyond the {MAX_ROTATION_PARAMETER:e} the blade solvers take (helicopter blades run at 10 to 15 in bending, about 0.5 in torsion): check the reference `speed`, the speed ratios asked for and the rotor's section data (mass, ei_lag, ei_flap, gj, polar_inertia)")]
    RotorTooFast {
        /// The rotor.
        rotor: String,
        /// Where it was defined.
        origin: String,
        /// Its speed, rad/s.
        speed: f64,
        /// Its blades' largest rotation parameter.
        parameter: f64,
    },
    /// The TMM was asked to solve a model with planetary gear sets.
    #[error("{origin}: the model has a planetary gear (`{planetary}`); the transfer-matrix method needs a tree: use --method fem")]
    NeedsTree {
        /// The first planetary.
        planetary: String,
        /// Where it was defined.
        origin: String,
    },
    /// The sparse solver deflates at most one rigid-body mode.
    #[error("the model has {rigid} rigid-body modes and {dofs} DOFs; the sparse FEM path deflates only one: hold the free shafts (fixed node or a spring to ground) or use fewer elements")]
    SparseRigidModes {
        /// Rigid-body modes.
        rigid: usize,
        /// Problem size.
        dofs: usize,
    },
    /// No natural frequency could be bracketed.
    #[error("the TMM counted fewer than the {requested} requested modes at every trial frequency up to {limit_hz:.6e} Hz: the model may have fewer modes, or stiffness or inertia ratios far beyond 1e15 spoil the count; check the model for extreme values or ask for fewer modes")]
    NotBracketed {
        /// Highest trial frequency, Hz.
        limit_hz: f64,
        /// Modes requested.
        requested: usize,
    },
}

/// Deterministic start vectors for inverse iteration and Lanczos
/// (xorshift64, entries uniform in [-0.5, 0.5)): `count` vectors of length `n`.
pub fn start_vectors(seed: u64, count: usize, n: usize) -> Vec<Vec<f64>> {
    let mut state = seed | 1;
    (0..count)
        .map(|_| {
            (0..n)
                .map(|_| {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
                })
                .collect()
        })
        .collect()
}

/// Normalise a reduced shape in place: max |phi| = 1, largest component positive.
/// Returns the scale factor applied.
pub fn normalise(shape: &mut [f64]) -> f64 {
    let vmax = shape.iter().fold(
        0.0_f64,
        |best, &v| if v.abs() > best.abs() { v } else { best },
    );
    if vmax == 0.0 {
        return 1.0;
    }
    let scale = 1.0 / vmax;
    for v in shape.iter_mut() {
        *v *= scale;
    }
    scale
}

/// Physical torques of shafts and compliant meshes from node angles, for
/// massless elements (continuous shafts are filled in by the solver).
pub fn lumped_torques(model: &Model, own: &[f64]) -> (Vec<[f64; 2]>, Vec<Option<f64>>) {
    let shaft = model
        .shafts
        .iter()
        .map(|s| match s.kind {
            ShaftKind::Lumped { stiffness } => {
                let t = stiffness * (own[s.first] - own[s.second]);
                [t, t]
            }
            ShaftKind::Continuous { .. } => [f64::NAN, f64::NAN],
        })
        .collect();
    let gear = model
        .gears
        .iter()
        .map(|g| {
            g.mesh_stiffness
                .map(|k| k * (own[g.first] - g.ratio * own[g.second]))
        })
        .collect();
    (shaft, gear)
}

/// Largest rotation parameter Omega L^2 sqrt(m_max / EI_min) of a blade the
/// solvers take, and of its torsion, Omega L sqrt(I_p,max / GJ_min): 1e4,
/// 800 times a helicopter blade's in bending, 2e4 times in torsion. The blade transfer
/// mesh grows with it (1.9 s for eight Bo105 modes at 1e4, and unbounded
/// time beyond), and no physical rotor comes near it.
pub const MAX_ROTATION_PARAMETER: f64 = 1e4;

/// Rotation parameter above which the FEM warns that its fixed blade mesh
/// ([`crate::assembly::constrained::BLADE_ELEMENTS`] cubic elements) loses
/// accuracy: against the TMM, the Bo105 blade's first twelve modes are
/// within 6e-7 at 43, 2.4e-5 at 127 and 2.7e-4 at 290, the UH-60A models'
/// (78 by this bound, whose m_max and EI_min lie at different stations)
/// within 6.6e-6 (measured with `rotordrive modes --method fem` and
/// `--method tmm`).
pub const FEM_ROTATION_PARAMETER: f64 = 200.0;

/// The rotation parameters of `rotor`'s blades at `speed` (rad/s): the
/// larger of lag and flap bending, Omega L^2 sqrt(m_max / EI_min), and of
/// torsion, Omega L sqrt(I_p,max / GJ_min) (0 without torsion data).
fn rotation_parameter(rotor: &Rotor, speed: f64) -> [f64; 2] {
    let beams = &rotor.beams;
    let bending = beams
        .lag
        .rotation_parameter(speed)
        .max(beams.flap.rotation_parameter(speed));
    let torsion = beams
        .torsion
        .as_ref()
        .map_or(0.0, |t| t.rotation_parameter(speed));
    [bending, torsion]
}

/// The rotors of `model` with their speeds and rotation parameters when the
/// reference speed is scaled by `speed_ratio`.
fn rotation_parameters(
    model: &Model,
    speed_ratio: f64,
) -> impl Iterator<Item = (&Rotor, f64, [f64; 2])> {
    model.rotors.iter().map(move |r| {
        let speed = (model.speed_ratio[r.hub] * model.reference.speed * speed_ratio).abs();
        (r, speed, rotation_parameter(r, speed))
    })
}

/// `Err` naming the first rotor of `model` whose blades, at the reference
/// speed scaled by `speed_ratio`, turn beyond [`MAX_ROTATION_PARAMETER`].
pub fn check_rotor_speeds(model: &Model, speed_ratio: f64) -> Result<(), AnalysisError> {
    let larger = |p: [f64; 2]| p[0].max(p[1]);
    match rotation_parameters(model, speed_ratio)
        .find(|t| larger(t.2).is_nan() || larger(t.2) > MAX_ROTATION_PARAMETER)
    {
        Some((r, speed, parameter)) => Err(AnalysisError::RotorTooFast {
            rotor: r.name.clone(),
            origin: r.origin.to_string(),
            speed,
            parameter: larger(parameter),
        }),
        None => Ok(()),
    }
}

/// A warning for each rotor of `model` whose blades turn beyond
/// [`FEM_ROTATION_PARAMETER`] at the reference speed scaled by `speed_ratio`.
pub fn fem_rotor_warnings(model: &Model, speed_ratio: f64) -> Vec<String> {
    rotation_parameters(model, speed_ratio)
        .filter(|t| t.2[0] > FEM_ROTATION_PARAMETER)
        .map(|(r, speed, [parameter, _])| {
            format!(
                "rotor `{}` turns at {speed:.4e} rad/s, rotation parameter Omega L^2 sqrt(m/EI) = {parameter:.0}: above {FEM_ROTATION_PARAMETER} the FEM's {} cubic elements per blade lose accuracy (on the Bo105 blade 2.4e-5 at 127, 2.7e-4 at 290, 5e-3 at 1270); use --method tmm",
                r.name,
                crate::assembly::constrained::BLADE_ELEMENTS
            )
        })
        .collect()
}

/// `Err` naming the first preconed rotor of `model`, for an `analysis`
/// (in words, e.g. "the TMM") that does not take precone.
pub fn refuse_precone(model: &Model, analysis: &'static str) -> Result<(), AnalysisError> {
    match model.preconed_rotor() {
        Some(r) => Err(AnalysisError::Precone {
            rotor: r.name.clone(),
            origin: r.origin.to_string(),
            analysis,
        }),
        None => Ok(()),
    }
}
