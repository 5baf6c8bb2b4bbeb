//! The drive train as a linear state-space model `x' = A x + B u + E d`,
//! `y = C x`, about a steady spin.
//!
//! Built on the physical-angle assembly [`super::constrained`]: generalized
//! coordinates q (one per gear-connected group of nodes, one per interior
//! shaft-element node, one per blade FE coordinate), with mass M, stiffness K
//! and the viscous damping D of shafts and compliant meshes assembled on the
//! same incidence rows as K, and the Coriolis matrix G of preconed blades
//! (skew; `coupled::precone`). The states are x = [q; q'] (angles, then
//! generalized speeds), so A = [[0, I], [-M^-1 K, -M^-1 (D + G)]]. A free drive
//! train keeps its rigid-body pair (a double eigenvalue 0: angle and speed);
//! the control design removes the rigid angle itself (see
//! [`crate::control::drive_train`]).
//!
//! A torque T on node i does the virtual work T d(theta_i) = T c_i dq, so its
//! column of the generalized force is c_i at q (c_i the node's coefficient in
//! the null-space map). A shaft's torque is k (theta_first - theta_second) +
//! c (theta_first' - theta_second') (docs/conventions.md signs); for a
//! continuous shaft it is that of its element at the first node.
//!
//! The speed enters as the ratio `speed` of the reference speed: the model is
//! assembled with the reference speed scaled by it, which scales the blades'
//! centrifugal stiffening (and the -Omega^2 M lag term) of elastic rotors.
//! Lumped models (rigid-blade equivalents) do not change with speed.

use super::constrained::{Combination, ConstrainedSystem};
use crate::linalg::dense;
use crate::linalg::matrix::Matrix;
use crate::model::planetary::PlanetSpin;
use crate::model::{Model, ShaftKind};

/// What to linearize and about which speed.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearParams {
    /// Rotor speed as a ratio of the model's reference speed (1 = nominal).
    pub speed: f64,
    /// Nodes that receive a control torque (one input each).
    pub inputs: Vec<String>,
    /// Nodes that receive a disturbance torque (one disturbance each).
    pub disturbances: Vec<String>,
    /// Shafts whose torque is an output.
    pub outputs: Vec<String>,
    /// Linear elements per continuous shaft.
    pub shaft_elements: usize,
    /// Cubic beam elements per blade of an elastic rotor.
    pub blade_elements: usize,
}

impl Default for LinearParams {
    fn default() -> Self {
        LinearParams {
            speed: 1.0,
            inputs: Vec::new(),
            disturbances: Vec::new(),
            outputs: Vec::new(),
            shaft_elements: 4,
            blade_elements: 10,
        }
    }
}

/// Why a linear model could not be built. Messages name the element and the fix.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LinearizeError {
    /// The speed ratio is not positive and finite.
    #[error("speed ratio {0} is not a positive finite number; give --speed > 0 (1 = the reference speed)")]
    BadSpeed(f64),
    /// No control input was named.
    #[error("no input node given; name at least one node with --input NODE")]
    NoInputs,
    /// A named node does not exist.
    #[error("{role} node `{name}` is not in the model{hint}")]
    UnknownNode {
        /// `input` or `disturbance`.
        role: &'static str,
        /// The name given.
        name: String,
        /// `; did you mean ...` or a list of nodes.
        hint: String,
    },
    /// A torque on a fixed node does no work.
    #[error("{role} node `{name}` is fixed (defined at {origin}): a torque on it does nothing; choose a free node")]
    FixedNode {
        /// `input` or `disturbance`.
        role: &'static str,
        /// Node name.
        name: String,
        /// Where it was defined.
        origin: String,
    },
    /// A node named twice among the inputs (or the disturbances): two equal
    /// columns of B (or E) that no design can tell apart.
    #[error("{role} node `{name}` is given twice (positions {first} and {second} of the list); name each node once")]
    DuplicateNode {
        /// `input` or `disturbance`.
        role: &'static str,
        /// Node name.
        name: String,
        /// 1-based position of its first mention.
        first: usize,
        /// 1-based position of the repetition.
        second: usize,
    },
    /// A named shaft does not exist.
    #[error("output shaft `{name}` is not in the model{hint}")]
    UnknownShaft {
        /// The name given.
        name: String,
        /// `; did you mean ...` or a list of shafts.
        hint: String,
    },
    /// The planet spin of a planetary with both meshes compliant has no inertia.
    #[error("the planets of planetary `{planetary}` (defined at {origin}) have no spin inertia, but with both meshes compliant their spin is a coordinate of the state-space model and needs inertia: give planet_inertia > 0 (or make one mesh ideal)")]
    MasslessPlanet {
        /// The planetary.
        planetary: String,
        /// Where it was defined.
        origin: String,
    },
    /// A degree of freedom has no inertia, so M is singular.
    #[error("node `{node}` (defined at {origin}) and every node geared rigidly to it have no inertia: the state-space model needs inertia on every degree of freedom; give one of them an inertia > 0")]
    Massless {
        /// Node name.
        node: String,
        /// Where it was defined.
        origin: String,
    },
    /// A shaft or blade count is zero.
    #[error("{what} must be at least 1")]
    BadElements {
        /// `--shaft-elements` or `--blade-elements`.
        what: &'static str,
    },
    /// The mass matrix could not be factorised or the result is not finite.
    #[error("the mass matrix of the {dofs}-DOF model could not be inverted ({detail}); check for zero or negative inertias")]
    Numerical {
        /// Degrees of freedom.
        dofs: usize,
        /// What failed.
        detail: &'static str,
    },
}

/// The linear model and the second-order matrices it was built from.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModel {
    /// State names: `<node>.angle` .. then `<node>.speed` .. (see module doc).
    pub states: Vec<String>,
    /// Input names `<node>.torque`.
    pub inputs: Vec<String>,
    /// Output names `<shaft>.torque`.
    pub outputs: Vec<String>,
    /// Disturbance names `<node>.torque`.
    pub disturbances: Vec<String>,
    /// State matrix, 2n x 2n.
    pub a: Vec<Vec<f64>>,
    /// Input matrix, 2n x m.
    pub b: Vec<Vec<f64>>,
    /// Output matrix, p x 2n.
    pub c: Vec<Vec<f64>>,
    /// Disturbance matrix, 2n x l.
    pub e: Vec<Vec<f64>>,
    /// Mass matrix on q, n x n.
    pub mass: Vec<Vec<f64>>,
    /// Stiffness matrix on q.
    pub stiffness: Vec<Vec<f64>>,
    /// Damping matrix on q.
    pub damping: Vec<Vec<f64>>,
    /// Coriolis (gyroscopic) matrix on q, skew: the blades' of a preconed
    /// rotor (zero without precone). The equations are
    /// M q'' + (D + G) q' + K q = F.
    pub gyroscopic: Vec<Vec<f64>>,
    /// Generalized force per unit input torque, n x m.
    pub input_forces: Vec<Vec<f64>>,
    /// Generalized force per unit disturbance torque, n x l.
    pub disturbance_forces: Vec<Vec<f64>>,
    /// Each model node's angle in generalized coordinates, `(q index,
    /// coefficient)` terms: theta_node = sum c q (one term on trees, several
    /// behind planetaries); empty if the node is held.
    pub node_map: Vec<Combination>,
    /// Number of rigid-body modes (0 or 1 on trees; more where planetaries leave free shafts).
    pub rigid_body_modes: usize,
    /// The speed ratio it was built at.
    pub speed: f64,
}

impl LinearModel {
    /// Number of generalized coordinates n (half the states).
    pub fn dofs(&self) -> usize {
        self.mass.len()
    }

    /// Output row (1 x 2n) of a node's own speed theta_i' (rad/s), or
    /// `None` for a fixed node.
    pub fn node_speed_row(&self, node: usize) -> Option<Vec<f64>> {
        let map = self.node_map.get(node).filter(|m| !m.is_empty())?;
        let n = self.dofs();
        let mut row = vec![0.0; 2 * n];
        for &(q, c) in map {
            row[n + q] = c;
        }
        Some(row)
    }
}

/// `; did you mean `x`?` for the closest name, else the list of names.
pub(crate) fn name_hint<'a>(given: &str, names: impl Iterator<Item = &'a str> + Clone) -> String {
    let close = names
        .clone()
        .find(|n| n.eq_ignore_ascii_case(given) || n.contains(given) || given.contains(n));
    match close {
        Some(n) => format!("; did you mean `{n}`?"),
        None => {
            let all: Vec<&str> = names.take(12).collect();
            format!("; the model has: {}", all.join(", "))
        }
    }
}

/// Linearize `model` about a steady spin at `params.speed` times the reference speed.
///
/// # Errors
/// See [`LinearizeError`]: bad speed or element counts, unknown or fixed
/// nodes, unknown shafts, massless degrees of freedom.
pub fn linearize(model: &Model, params: &LinearParams) -> Result<LinearModel, LinearizeError> {
    if !(params.speed.is_finite() && params.speed > 0.0) {
        return Err(LinearizeError::BadSpeed(params.speed));
    }
    if params.inputs.is_empty() {
        return Err(LinearizeError::NoInputs);
    }
    if params.shaft_elements == 0 {
        return Err(LinearizeError::BadElements {
            what: "--shaft-elements",
        });
    }
    if params.blade_elements == 0 {
        return Err(LinearizeError::BadElements {
            what: "--blade-elements",
        });
    }
    let mut spun = model.clone();
    spun.reference.speed *= params.speed;
    let elements: Vec<usize> = model
        .shafts
        .iter()
        .map(|s| match s.kind {
            ShaftKind::Lumped { .. } => 1,
            ShaftKind::Continuous { .. } => params.shaft_elements,
        })
        .collect();
    let sys = ConstrainedSystem::with_blade_elements(&spun, &elements, params.blade_elements);
    let n = sys.n;
    let mass = add_triplets(Matrix::zeros(n, n), &sys.mass_triplets());
    let stiffness = add_triplets(Matrix::zeros(n, n), &sys.stiffness_triplets());
    let damping = damping_matrix(model, &sys, &elements);
    let gyroscopic = add_triplets(Matrix::zeros(n, n), &sys.gyroscopic_triplets());
    check_masses(model, &sys, &mass)?;

    let node_map: Vec<Combination> = sys.physical_to_q[..model.nodes.len()].to_vec();
    let input_forces = forces(model, &node_map, n, &params.inputs, "input")?;
    let disturbance_forces = forces(model, &node_map, n, &params.disturbances, "disturbance")?;
    let c = output_rows(model, &sys, &elements, &params.outputs)?;

    let fail = |detail| LinearizeError::Numerical { dofs: n, detail };
    let m_inv_k = dense::solve(&mass, &stiffness).ok_or(fail("M^-1 K"))?;
    let velocity = Matrix::from_fn(n, n, |i, j| damping[(i, j)] + gyroscopic[(i, j)]);
    let m_inv_d = dense::solve(&mass, &velocity).ok_or(fail("M^-1 (D + G)"))?;
    let mut a = Matrix::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
    }
    a.set_block(n, 0, &m_inv_k.scale(-1.0));
    a.set_block(n, n, &m_inv_d.scale(-1.0));
    let lift = |f: &Matrix| -> Result<Matrix, LinearizeError> {
        let mut out = Matrix::zeros(2 * n, f.cols());
        if f.cols() > 0 {
            out.set_block(n, 0, &dense::solve(&mass, f).ok_or(fail("M^-1 F"))?);
        }
        Ok(out)
    };
    let b = lift(&input_forces)?;
    let e = lift(&disturbance_forces)?;

    Ok(LinearModel {
        states: state_names(model, &sys),
        inputs: params
            .inputs
            .iter()
            .map(|s| format!("{s}.torque"))
            .collect(),
        outputs: params
            .outputs
            .iter()
            .map(|s| format!("{s}.torque"))
            .collect(),
        disturbances: params
            .disturbances
            .iter()
            .map(|s| format!("{s}.torque"))
            .collect(),
        a: a.to_rows(),
        b: b.to_rows(),
        c,
        e: e.to_rows(),
        mass: mass.to_rows(),
        stiffness: stiffness.to_rows(),
        damping: damping.to_rows(),
        gyroscopic: gyroscopic.to_rows(),
        input_forces: input_forces.to_rows(),
        disturbance_forces: disturbance_forces.to_rows(),
        node_map,
        rigid_body_modes: model.rigid_body_modes(),
        speed: params.speed,
    })
}

fn add_triplets(mut m: Matrix, triplets: &[(usize, usize, f64)]) -> Matrix {
    for &(i, j, v) in triplets {
        m[(i, j)] += v;
    }
    m
}

/// Dashpots on the incidence rows: shafts (a continuous shaft's ne elements
/// each carry ne times its damping: in series they give the shaft's value,
/// as in the time-domain system) and compliant meshes.
fn damping_matrix(model: &Model, sys: &ConstrainedSystem, elements: &[usize]) -> Matrix {
    let n = sys.n;
    let mut d = Matrix::zeros(n, n);
    let mut rows: Vec<([(usize, f64); 2], f64)> = Vec::new();
    for (i, shaft) in model.shafts.iter().enumerate() {
        if shaft.damping == 0.0 {
            continue;
        }
        let ne = elements[i];
        let mut chain = vec![shaft.first];
        chain.extend(&sys.interior[i]);
        chain.push(shaft.second);
        for w in chain.windows(2) {
            rows.push(([(w[0], 1.0), (w[1], -1.0)], shaft.damping * ne as f64));
        }
    }
    for gear in &model.gears {
        if gear.mesh_stiffness.is_some() && gear.damping != 0.0 {
            rows.push((
                [(gear.first, 1.0), (gear.second, -gear.ratio)],
                gear.damping,
            ));
        }
    }
    for (terms, c) in rows {
        let t = sys.in_q(&terms);
        for &(qa, a) in &t {
            for &(qb, b) in &t {
                d[(qa, qb)] += c * a * b;
            }
        }
    }
    d
}

fn check_masses(
    model: &Model,
    sys: &ConstrainedSystem,
    mass: &Matrix,
) -> Result<(), LinearizeError> {
    for q in 0..sys.n {
        if mass[(q, q)] > 0.0 {
            continue;
        }
        if let Some((_, i)) = planet_coordinates(sys).find(|p| p.0 == q) {
            let p = &model.planetaries[i];
            return Err(LinearizeError::MasslessPlanet {
                planetary: p.name.clone(),
                origin: p.origin.to_string(),
            });
        }
        let (name, origin) = match sys.coordinate_node[q] {
            Some(i) => (
                model.nodes[i].name.clone(),
                model.nodes[i].origin.to_string(),
            ),
            None => (format!("interior coordinate {q}"), "an element mesh".into()),
        };
        return Err(LinearizeError::Massless { node: name, origin });
    }
    Ok(())
}

fn forces(
    model: &Model,
    node_map: &[Combination],
    dofs: usize,
    names: &[String],
    role: &'static str,
) -> Result<Matrix, LinearizeError> {
    let mut f = Matrix::zeros(dofs, names.len());
    for (j, name) in names.iter().enumerate() {
        if let Some(first) = names[..j].iter().position(|n| n == name) {
            return Err(LinearizeError::DuplicateNode {
                role,
                name: name.clone(),
                first: first + 1,
                second: j + 1,
            });
        }
        let id = model
            .node_id(name)
            .ok_or_else(|| LinearizeError::UnknownNode {
                role,
                name: name.clone(),
                hint: name_hint(name, model.nodes.iter().map(|n| n.name.as_str())),
            })?;
        if node_map[id].is_empty() {
            return Err(LinearizeError::FixedNode {
                role,
                name: name.clone(),
                origin: model.nodes[id].origin.to_string(),
            });
        }
        for &(q, c) in &node_map[id] {
            f[(q, j)] = c;
        }
    }
    Ok(f)
}

fn output_rows(
    model: &Model,
    sys: &ConstrainedSystem,
    elements: &[usize],
    names: &[String],
) -> Result<Vec<Vec<f64>>, LinearizeError> {
    let n = sys.n;
    let mut rows = Vec::new();
    for name in names {
        let i = model
            .shafts
            .iter()
            .position(|s| &s.name == name)
            .ok_or_else(|| LinearizeError::UnknownShaft {
                name: name.clone(),
                hint: name_hint(name, model.shafts.iter().map(|s| s.name.as_str())),
            })?;
        let shaft = &model.shafts[i];
        let ne = elements[i];
        let next = sys.interior[i].first().copied().unwrap_or(shaft.second);
        let k_element = shaft.kind.stiffness() * ne as f64;
        let c_element = shaft.damping * ne as f64;
        let mut row = vec![0.0; 2 * n];
        for (q, c) in sys.in_q(&[(shaft.first, 1.0), (next, -1.0)]) {
            row[q] += k_element * c;
            row[n + q] += c_element * c;
        }
        rows.push(row);
    }
    Ok(rows)
}

/// `<node>.angle` for each coordinate named after a node (on trees the
/// first node of its gear group; behind planetaries the node whose angle it
/// is), shaft-interior and blade coordinates; then the same with `.speed` /
/// `.rate`.
fn state_names(model: &Model, sys: &ConstrainedSystem) -> Vec<String> {
    let mut base: Vec<Option<(String, bool)>> = sys
        .coordinate_node
        .iter()
        .map(|c| c.map(|i| (model.nodes[i].name.clone(), true)))
        .collect();
    for (s, interior) in sys.interior.iter().enumerate() {
        for (k, &d) in interior.iter().enumerate() {
            if let [(q, _)] = sys.physical_to_q[d][..] {
                base[q] = Some((format!("{}.interior{}", model.shafts[s].name, k + 1), true));
            }
        }
    }
    for b in &sys.blades {
        for (k, &d) in b.dofs.iter().enumerate() {
            if let [(q, _)] = sys.physical_to_q[d][..] {
                base[q] = Some((
                    format!("{}.blade{}", model.rotors[b.rotor].name, k + 1),
                    false,
                ));
            }
        }
    }
    for (q, i) in planet_coordinates(sys) {
        base[q] = Some((format!("{}.planet", model.planetaries[i].name), true));
    }
    let base: Vec<(String, bool)> = base
        .into_iter()
        .enumerate()
        .map(|(q, b)| b.unwrap_or((format!("q{}", q + 1), true)))
        .collect();
    let mut names: Vec<String> = base
        .iter()
        .map(|(b, angle)| {
            if *angle {
                format!("{b}.angle")
            } else {
                b.clone()
            }
        })
        .collect();
    names.extend(base.iter().map(|(b, angle)| {
        if *angle {
            format!("{b}.speed")
        } else {
            format!("{b}.rate")
        }
    }));
    names
}

/// The planet-spin coordinates of planetaries with both meshes compliant:
/// `(q, planetary index)`.
fn planet_coordinates(sys: &ConstrainedSystem) -> impl Iterator<Item = (usize, usize)> + '_ {
    sys.planet_spin
        .iter()
        .enumerate()
        .filter_map(|(i, spin)| match *spin {
            PlanetSpin::Coordinate(d) => match sys.physical_to_q[d][..] {
                [(q, _)] => Some((q, i)),
                _ => None,
            },
            PlanetSpin::Kinematic => None,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::rotating_beam::coupled::{precone_collective_frequencies, HubSupport};

    /// The state matrix of the preconed Bo105 on its condensed drive train
    /// (`models/bo105_precone_condensed.toml`, 10 elements per blade) has
    /// the eigenvalues i omega of the library's own solve of the same blades
    /// (Routh elimination in twist and spin coordinates, Hermitian solve;
    /// right to 1e-12). The smallest singular value s(w) of A - i w I is
    /// |w - omega| times a constant near a simple eigenvalue, down to its
    /// rounding floor (3e-4 of s one per mille off, A's entries reach 1e9):
    /// so at omega (1 +- 1e-6) both values are 1e-3 of s(omega (1 + 1e-3))
    /// (within a factor 2: the eigenvalue lies between) and equal within 5 %
    /// (it lies within 5e-8 omega of omega; measured 1e-9 to 1e-8).
    #[test]
    fn preconed_state_matrix_has_the_gyroscopic_frequencies() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/models/bo105_precone_condensed.toml"
        );
        let model = crate::input::load_file(path).unwrap();
        let params = LinearParams {
            inputs: vec!["drive train".to_string()],
            ..LinearParams::default()
        };
        let lin = linearize(&model, &params).unwrap();
        assert!(lin.gyroscopic.iter().flatten().any(|&g| g != 0.0));
        let (rotor, n) = (&model.rotors[0], 2 * lin.dofs());
        let support = HubSupport::Condensed {
            stiffness: 4.57385022e5,
            inertia: 201.34504,
        };
        let omegas = precone_collective_frequencies(
            rotor.beams.coupled.as_ref().unwrap(),
            rotor.blades,
            model.nodes[rotor.hub].inertia,
            support,
            model.reference.speed,
            params.blade_elements,
            4,
        )
        .unwrap();
        let a = Matrix::from_rows(&lin.a, n);
        let sigma = |omega: f64| {
            let im = Matrix::from_fn(n, n, |i, j| if i == j { -omega } else { 0.0 });
            dense::complex_min_singular_value(&a, &im).unwrap()
        };
        for omega in omegas {
            let far = sigma(omega * (1.0 + 1e-3));
            let [above, below] = [1e-6, -1e-6].map(|d| sigma(omega * (1.0 + d)) / far);
            for side in [above, below] {
                assert!((5e-4..2e-3).contains(&side), "omega {omega}: {side:e}");
            }
            let asymmetry = (above - below).abs() / (above + below);
            assert!(asymmetry < 0.05, "omega {omega}: {asymmetry:e}");
        }
    }
}
