//! The validated model: names resolved, units converted to SI, the graph
//! checked to be connected (a tree unless it has planetary gear sets), and
//! every node's own speed known.
//!
//! Nothing here refers to the file any more except through [`Origin`],
//! which analyses use only to name an element in a message.

use crate::elements::rotor::RotorBeams;

/// Index of a node in [`Model::nodes`].
pub type NodeId = usize;

/// Where an element was written: file, line and column (1-based).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Origin {
    /// Path of the model file as given.
    pub file: String,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// A rigid disk: a lumped polar inertia at its own speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Unique name.
    pub name: String,
    /// Polar inertia about its own axis, kg m^2, at its own speed (may be 0).
    pub inertia: f64,
    /// Clamped to ground (angle held at zero).
    pub fixed: bool,
    /// Free-form tags such as `engine`, `rotor`, `gearbox`.
    pub tags: Vec<String>,
    /// Where the node was defined.
    pub origin: Origin,
}

/// How a shaft's torsional flexibility (and inertia) is described.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShaftKind {
    /// Massless torsional spring, N m/rad.
    Lumped {
        /// Torsional stiffness k, N m/rad.
        stiffness: f64,
    },
    /// Uniform continuous shaft with distributed polar inertia.
    ///
    /// Described by its static stiffness k = G I_p / L and its total polar
    /// inertia J_s = rho I_p L, which fix the wave number
    /// beta L = omega sqrt(J_s / k).
    Continuous {
        /// Static torsional stiffness G I_p / L, N m/rad.
        stiffness: f64,
        /// Total polar inertia rho I_p L, kg m^2.
        inertia: f64,
        /// Length, m (informational; the dynamics depend on k and J_s only).
        length: f64,
    },
}

impl ShaftKind {
    /// Static torsional stiffness, N m/rad.
    pub fn stiffness(&self) -> f64 {
        match *self {
            ShaftKind::Lumped { stiffness } | ShaftKind::Continuous { stiffness, .. } => stiffness,
        }
    }

    /// Distributed polar inertia, kg m^2 (0 for a massless spring).
    pub fn distributed_inertia(&self) -> f64 {
        match *self {
            ShaftKind::Lumped { .. } => 0.0,
            ShaftKind::Continuous { inertia, .. } => inertia,
        }
    }
}

/// A torsional shaft between two nodes turning at the same speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Shaft {
    /// Unique name (defaults to `"<first>-<second>"`).
    pub name: String,
    /// First node of `between`.
    pub first: NodeId,
    /// Second node of `between`.
    pub second: NodeId,
    /// Flexibility and inertia.
    pub kind: ShaftKind,
    /// Viscous torsional damping across the shaft, N m s/rad (0 if not given).
    pub damping: f64,
    /// Where the shaft was defined.
    pub origin: Origin,
}

/// A gear mesh: `speed(first) / speed(second) = ratio`.
#[derive(Clone, Debug, PartialEq)]
pub struct Gear {
    /// Unique name (defaults to `"<first>-<second>"`).
    pub name: String,
    /// First node of `between` (the input wheel for mesh stiffness).
    pub first: NodeId,
    /// Second node of `between`.
    pub second: NodeId,
    /// Speed ratio first/second; negative when the rotation reverses.
    pub ratio: f64,
    /// Mesh stiffness referred to the first node's rotation, N m/rad;
    /// `None` for an ideal (rigid) mesh, which is a kinematic constraint.
    pub mesh_stiffness: Option<f64>,
    /// Mesh damping referred to the first node, N m s/rad.
    pub damping: f64,
    /// Where the gear was defined.
    pub origin: Origin,
}

/// An engine driving a node: its power turbine's shaft is that node.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineMount {
    /// Engine name (the node's name unless given).
    pub name: String,
    /// The node the power turbine drives (through its freewheel).
    pub node: NodeId,
    /// Engine data file (read by `engine::load_engine_file`).
    pub file: std::path::PathBuf,
    /// Offset of its governor's speed reference (fraction; an ECU's tolerance or rigging).
    pub speed_reference_offset: f64,
}

/// A rotor of identical elastic blades on a hub node; it turns at the hub's speed.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotor {
    /// Unique name.
    pub name: String,
    /// Hub node (its inertia is the hub without blades).
    pub hub: NodeId,
    /// Number of blades.
    pub blades: usize,
    /// Radius where the blade leaves the hub, m.
    pub root: f64,
    /// Rotor radius, m.
    pub tip: f64,
    /// Sections from `root` to `tip` as given (cut and interpolated to that span).
    pub sections: Vec<BladeSection>,
    /// Lag hinge (`None`: hingeless in lag, clamped at `root`).
    pub lag_hinge: Option<Hinge>,
    /// Flap hinge (`None`: hingeless in flap).
    pub flap_hinge: Option<Hinge>,
    /// Torsional spring of the pitch link at the root, N m/rad (`None`: clamped).
    pub pitch_link_stiffness: Option<f64>,
    /// Collective pitch angle, rad (propeller moment only).
    pub pitch: f64,
    /// Precone, rad: the blade axis turned up out of the rotor plane
    /// (`coupled::precone`; `beams.coupled` is then the coned blade).
    pub precone: f64,
    /// The blade's lag, flap and torsion beams, built from the above.
    pub beams: RotorBeams,
    /// Tags such as `main rotor`, `tail rotor`.
    pub tags: Vec<String>,
    /// Where the rotor was defined.
    pub origin: Origin,
}

/// The node whose speed all reduced quantities refer to.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Reference node.
    pub node: NodeId,
    /// Its speed, rad/s.
    pub speed: f64,
}

/// A complete, validated drive-train model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Model name (file stem if not given).
    pub name: String,
    /// Reference node and speed.
    pub reference: Reference,
    /// Disks.
    pub nodes: Vec<Node>,
    /// Shafts.
    pub shafts: Vec<Shaft>,
    /// Gear meshes.
    pub gears: Vec<Gear>,
    /// Rotors with elastic blades, each on a hub node.
    pub rotors: Vec<Rotor>,
    /// Speed of each node divided by the reference speed (signed).
    pub speed_ratio: Vec<f64>,
    /// Engines (`[[engine]]`), each driving one node.
    pub engines: Vec<EngineMount>,
    /// Planetary gear sets (`[[planetary]]`); with any, the graph may hold loops.
    pub planetaries: Vec<Planetary>,
}

impl Model {
    /// Index of the node called `name`.
    pub fn node_id(&self, name: &str) -> Option<NodeId> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// The first rotor with precone, if any (the analyses without Coriolis
    /// terms refuse it).
    pub fn preconed_rotor(&self) -> Option<&Rotor> {
        self.rotors.iter().find(|r| r.precone != 0.0)
    }

    /// Own speed of a node, rad/s.
    pub fn node_speed(&self, node: NodeId) -> f64 {
        self.speed_ratio[node] * self.reference.speed
    }

    /// Reference speed as a rotational frequency, Hz (the 1/rev frequency).
    pub fn reference_frequency_hz(&self) -> f64 {
        self.reference.speed / (2.0 * std::f64::consts::PI)
    }
}

pub mod blade;
pub mod drive_shaft;
pub mod planetary;

pub use blade::{BladeSection, Hinge};
pub use planetary::Planetary;
