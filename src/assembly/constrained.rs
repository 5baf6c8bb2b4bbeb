//! The model in physical coordinates (each node's own angle theta), with
//! ideal gears as constraints eliminated by a null-space basis.
//!
//! This is the lumped-FEM view of seed 000 eqs. 18-19: springs are rows of
//! an incidence matrix S (strain = S theta), K = S^T K_hat S, M holds the
//! disk inertias and consistent shaft-element masses. An ideal gear is the
//! constraint theta_first - ratio * theta_second = 0; the constraints of
//! each gear-connected group are solved exactly by theta_i = c_i q_group
//! (c_master = 1, c propagated mesh by mesh), so theta = T q and the reduced
//! matrices are T^T K T and T^T M T. It deliberately does not reuse the
//! speed-ratio reduction of [`super::reduced`]: the two solvers meet only
//! in the answers.
//!
//! Models with planetary gear sets (loops) use the general constraint set of
//! [`super::kinematic`] instead: Willis rows, ideal gears and fixed nodes
//! eliminated exactly, each node angle a combination of several q. The
//! planets' spin adds the rank-one inertia rows `N J_p (w_p)^2` with
//! `w_p = (r_c w_c - r_s w_s) / r_p`, the orbit `N m_p r_c^2` on the carrier.
//! A compliant planetary mesh is a spring row on the mesh deflection
//! ([`crate::model::Planetary::mesh_springs`]); with both meshes compliant
//! the planet spin is a physical DOF of its own (after the blade DOFs).

use crate::elements::rotating_beam::coupled::fem::assemble_coupled_collective;
use crate::elements::rotating_beam::coupled::precone::assemble_coupled_gyroscopic;
use crate::elements::rotating_beam::{assemble_collective, BeamMatrices};
use crate::elements::shaft::linear_element;
use crate::model::planetary::PlanetSpin;
use crate::model::{Model, ShaftKind};

/// Default number of cubic beam elements per blade: with h^4 convergence,
/// 80 elements put the first lag modes of the benchmark blades within
/// 1e-8 of the exact transfer-matrix values.
pub const BLADE_ELEMENTS: usize = 80;

/// The collective lag of one rotor in physical coordinates: N blades
/// standing in for each other, coupled to the hub angle through the mass.
#[derive(Clone, Debug)]
pub struct BladeBlock {
    /// Index into `model.rotors`.
    pub rotor: usize,
    /// Physical DOF of the hub node.
    pub hub: usize,
    /// Physical DOFs of the blade (deflections and slopes, hub excluded).
    pub dofs: Vec<usize>,
    /// N K_blade (bending, centrifugal, -Omega^2 M for lag).
    pub stiffness: Vec<Vec<f64>>,
    /// N M_blade.
    pub mass: Vec<Vec<f64>>,
    /// N int m (r0 + x) N_i: mass coupling of each blade DOF with the hub angle.
    pub coupling: Vec<f64>,
    /// Blade stations of the element mesh, m from the blade root.
    pub stations: Vec<f64>,
    /// N (I0 + I_inboard): the blades' inertia about the axis, lumped on the hub.
    pub rigid_inertia: f64,
    /// Columns of row i of `stiffness` and `mass` outside `band[i]` are
    /// zero (the element matrices are banded): quadratic forms skip them.
    pub band: Vec<std::ops::Range<usize>>,
    /// Which blade DOFs are flap (w, w'); the others move in the rotor plane.
    pub flap: Vec<bool>,
    /// The Coriolis terms of a preconed blade (`None` without precone).
    pub gyroscopic: Option<BladeGyroscopic>,
}

/// The Coriolis terms of N preconed blades in collective motion
/// (`coupled::precone`): M q_tt + G q_t + K q = 0 with the skew G.
#[derive(Clone, Debug)]
pub struct BladeGyroscopic {
    /// N G_blade on the blade DOFs (lag-flap), kg/s.
    pub matrix: Vec<Vec<f64>>,
    /// N `G[i][hub]` per blade DOF (flap DOFs only; `G[hub][i]` is its
    /// negative), kg m/s.
    pub hub: Vec<f64>,
}

/// One row of the incidence matrix: strain = sum coeff * `theta[dof]`, stiffness k.
#[derive(Clone, Debug)]
pub struct SpringRow {
    /// Physical DOFs and their coefficients in the strain (two for shafts
    /// and gears, three for a planetary mesh).
    pub terms: Vec<(usize, f64)>,
    /// Spring stiffness, N m/rad.
    pub stiffness: f64,
}

/// A rank-one inertia: kinetic energy `inertia (sum coeff theta'[dof])^2 / 2`.
#[derive(Clone, Copy, Debug)]
pub struct InertiaRow {
    /// Physical DOFs and their coefficients in the velocity.
    pub terms: [(usize, f64); 2],
    /// Inertia, kg m^2.
    pub inertia: f64,
}

/// A physical DOF in generalized coordinates: `(q index, coefficient)`
/// terms, empty when the DOF is held.
pub type Combination = Vec<(usize, f64)>;

/// Consistent mass of a two-node shaft element on physical DOFs.
#[derive(Clone, Copy, Debug)]
pub struct MassBlock {
    /// The two DOFs.
    pub dofs: [usize; 2],
    /// Diagonal entry, kg m^2.
    pub diagonal: f64,
    /// Off-diagonal entry, kg m^2.
    pub coupling: f64,
}

/// Assembled FEM system in generalized coordinates q.
#[derive(Clone, Debug)]
pub struct ConstrainedSystem {
    /// Number of generalized coordinates.
    pub n: usize,
    /// Physical DOF -> its combination of generalized coordinates (one
    /// term on trees; several behind planetaries; empty when clamped).
    pub physical_to_q: Vec<Combination>,
    /// The node whose angle each generalized coordinate is (`None` for
    /// shaft-interior and blade coordinates).
    pub coordinate_node: Vec<Option<usize>>,
    /// Incidence rows (springs and element stiffnesses).
    pub springs: Vec<SpringRow>,
    /// Lumped inertias on physical DOFs.
    pub lumped: Vec<f64>,
    /// Consistent element masses.
    pub mass_blocks: Vec<MassBlock>,
    /// Planet spins (rank-one inertias coupling sun and carrier).
    pub inertia_rows: Vec<InertiaRow>,
    /// For each continuous shaft (by shaft index): its interior physical DOFs in order.
    pub interior: Vec<Vec<usize>>,
    /// Rotors' blades (collective lag).
    pub blades: Vec<BladeBlock>,
    /// For each planetary: its planet spin, a physical DOF of its own (both
    /// meshes compliant) or kinematic.
    pub planet_spin: Vec<PlanetSpin>,
}

impl ConstrainedSystem {
    /// Assemble with `elements[i]` linear elements for shaft i (ignored for
    /// lumped shafts) and [`BLADE_ELEMENTS`] beam elements per blade.
    pub fn new(model: &Model, elements: &[usize]) -> Self {
        Self::with_blade_elements(model, elements, BLADE_ELEMENTS)
    }

    /// [`Self::new`] with `blade_elements` beam elements per blade.
    pub fn with_blade_elements(model: &Model, elements: &[usize], blade_elements: usize) -> Self {
        let n_nodes = model.nodes.len();
        let mut lumped: Vec<f64> = model.nodes.iter().map(|n| n.inertia).collect();
        let mut springs = Vec::new();
        let mut mass_blocks = Vec::new();
        let mut interior = vec![Vec::new(); model.shafts.len()];
        let mut next = n_nodes;
        for (i, shaft) in model.shafts.iter().enumerate() {
            match shaft.kind {
                ShaftKind::Lumped { stiffness } => springs.push(SpringRow {
                    terms: vec![(shaft.first, 1.0), (shaft.second, -1.0)],
                    stiffness,
                }),
                ShaftKind::Continuous {
                    stiffness, inertia, ..
                } => {
                    let ne = elements.get(i).copied().unwrap_or(1).max(1);
                    let (k_e, m_d, m_o) = linear_element(stiffness, inertia, ne);
                    let mut chain = vec![shaft.first];
                    for _ in 1..ne {
                        chain.push(next);
                        interior[i].push(next);
                        lumped.push(0.0);
                        next += 1;
                    }
                    chain.push(shaft.second);
                    for w in chain.windows(2) {
                        springs.push(SpringRow {
                            terms: vec![(w[0], 1.0), (w[1], -1.0)],
                            stiffness: k_e,
                        });
                        mass_blocks.push(MassBlock {
                            dofs: [w[0], w[1]],
                            diagonal: m_d,
                            coupling: m_o,
                        });
                    }
                }
            }
        }
        let mut blades = Vec::new();
        for (index, rotor) in model.rotors.iter().enumerate() {
            let speed = (model.speed_ratio[rotor.hub] * model.reference.speed).abs();
            let nb = rotor.blades as f64;
            let c = collective_matrices(rotor, speed, blade_elements);
            let hub_q = c.hub.unwrap_or(c.mass.len() - 1);
            let dofs: Vec<usize> = (0..hub_q).map(|k| next + k).collect();
            next += hub_q;
            lumped.resize(lumped.len() + hub_q, 0.0);
            // Blade inertia about the axis (N I0) and the rigid inboard part.
            let rigid_inertia = c.mass[hub_q][hub_q] + nb * rotor.beams.inboard_inertia;
            lumped[rotor.hub] += rigid_inertia;
            let stiffness: Vec<Vec<f64>> = (0..hub_q)
                .map(|i| c.stiffness[i][..hub_q].to_vec())
                .collect();
            let mass: Vec<Vec<f64>> = (0..hub_q).map(|i| c.mass[i][..hub_q].to_vec()).collect();
            let band = stiffness
                .iter()
                .zip(&mass)
                .map(|(k, m)| {
                    let nonzero = |j: &usize| k[*j] != 0.0 || m[*j] != 0.0;
                    let first = (0..hub_q).find(nonzero).unwrap_or(0);
                    let last = (0..hub_q).rev().find(nonzero).map_or(0, |j| j + 1);
                    first..last.max(first)
                })
                .collect();
            blades.push(BladeBlock {
                rotor: index,
                hub: rotor.hub,
                dofs,
                stiffness,
                mass,
                band,
                coupling: (0..hub_q).map(|i| c.mass[i][hub_q]).collect(),
                stations: c.nodes.clone(),
                rigid_inertia,
                flap: c.flap,
                gyroscopic: c.gyroscopic,
            });
        }
        for gear in &model.gears {
            if let Some(k) = gear.mesh_stiffness {
                // Mesh deflection referred to the first wheel: theta_first - ratio theta_second.
                springs.push(SpringRow {
                    terms: vec![(gear.first, 1.0), (gear.second, -gear.ratio)],
                    stiffness: k,
                });
            }
        }
        let mut inertia_rows = Vec::new();
        let mut planet_spin = Vec::with_capacity(model.planetaries.len());
        for p in &model.planetaries {
            lumped[p.carrier] += p.orbit_inertia();
            let spin_inertia = p.planets as f64 * p.planet_inertia;
            let spin = if p.needs_planet_coordinate() {
                lumped.push(spin_inertia);
                next += 1;
                PlanetSpin::Coordinate(next - 1)
            } else {
                if spin_inertia > 0.0 {
                    let t = p.planet_spin_terms(PlanetSpin::Kinematic);
                    inertia_rows.push(InertiaRow {
                        terms: [t[0], t[1]],
                        inertia: spin_inertia,
                    });
                }
                PlanetSpin::Kinematic
            };
            for mesh in p.mesh_springs(spin) {
                springs.push(SpringRow {
                    terms: mesh.terms,
                    stiffness: mesh.stiffness,
                });
            }
            planet_spin.push(spin);
        }
        let (physical_to_q, coordinate_node) = if model.planetaries.is_empty() {
            group_map(model, next)
        } else {
            general_map(model, next)
        };
        ConstrainedSystem {
            n: coordinate_node.len(),
            physical_to_q,
            coordinate_node,
            springs,
            lumped,
            mass_blocks,
            inertia_rows,
            interior,
            blades,
            planet_spin,
        }
    }

    /// The planets' absolute spin angle of planetary `i` from physical angles.
    pub fn planet_angle(&self, model: &Model, i: usize, theta: &[f64]) -> f64 {
        model.planetaries[i]
            .planet_spin_terms(self.planet_spin[i])
            .iter()
            .map(|&(d, c)| c * theta[d])
            .sum()
    }

    /// The map of a physical DOF when it is a single term `theta = c q`
    /// (always so on trees); `None` when the DOF is held or combines several
    /// coordinates (behind a planetary).
    pub fn single_term(&self, dof: usize) -> Option<(usize, f64)> {
        match self.physical_to_q[dof][..] {
            [t] => Some(t),
            _ => None,
        }
    }

    /// A combination of physical DOFs in generalized coordinates.
    pub fn in_q(&self, terms: &[(usize, f64)]) -> Combination {
        super::elimination::substitute(terms, &self.physical_to_q)
    }

    /// Physical angles of every physical DOF from generalized coordinates.
    pub fn physical(&self, q: &[f64]) -> Vec<f64> {
        self.physical_to_q
            .iter()
            .map(|c| super::elimination::evaluate(c, q))
            .collect()
    }

    /// Reduced stiffness T^T S^T K_hat S T as symmetric triplets (both triangles).
    pub fn stiffness_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::with_capacity(4 * self.springs.len());
        for row in &self.springs {
            rank_one(&self.in_q(&row.terms), row.stiffness, &mut out);
        }
        for b in &self.blades {
            self.block(&b.dofs, &b.stiffness, &mut out);
        }
        out
    }

    /// A symmetric block on physical DOFs, mapped to q.
    fn block(&self, dofs: &[usize], a: &[Vec<f64>], out: &mut Vec<(usize, usize, f64)>) {
        for (i, &di) in dofs.iter().enumerate() {
            for (j, &dj) in dofs.iter().enumerate() {
                // A blade's block is held dense but banded: its zeros would
                // make every triplet list (and what is built from it) dense.
                if a[i][j] == 0.0 {
                    continue;
                }
                for &(qi, ci) in &self.physical_to_q[di] {
                    for &(qj, cj) in &self.physical_to_q[dj] {
                        out.push((qi, qj, a[i][j] * ci * cj));
                    }
                }
            }
        }
    }

    /// The column `column` (per blade DOF) of blade block `b` against its
    /// hub, mapped to q, and its row times `row_sign` (1 for a symmetric
    /// matrix, -1 for a skew one).
    fn hub_column(
        &self,
        b: &BladeBlock,
        column: &[f64],
        row_sign: f64,
        out: &mut Vec<(usize, usize, f64)>,
    ) {
        for (&di, &v) in b.dofs.iter().zip(column) {
            for &(qi, ci) in &self.physical_to_q[di] {
                for &(qh, ch) in &self.physical_to_q[b.hub] {
                    out.push((qi, qh, v * ci * ch));
                    out.push((qh, qi, row_sign * v * ci * ch));
                }
            }
        }
    }

    /// Whether the model has Coriolis terms (a preconed rotor).
    pub fn is_gyroscopic(&self) -> bool {
        self.blades.iter().any(|b| b.gyroscopic.is_some())
    }

    /// Reduced Coriolis matrix T^T G T as skew triplets (both triangles;
    /// empty without precone).
    pub fn gyroscopic_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for b in &self.blades {
            let Some(g) = &b.gyroscopic else { continue };
            self.block(&b.dofs, &g.matrix, &mut out);
            self.hub_column(b, &g.hub, -1.0, &mut out);
        }
        out
    }

    /// Per generalized coordinate: whether it is a blade's flap DOF.
    pub fn flap_coordinates(&self) -> Vec<bool> {
        let mut out = vec![false; self.n];
        for b in &self.blades {
            for (&d, &flap) in b.dofs.iter().zip(&b.flap) {
                for &(q, _) in &self.physical_to_q[d] {
                    out[q] |= flap;
                }
            }
        }
        out
    }

    /// Reduced mass T^T M T as symmetric triplets (both triangles).
    pub fn mass_triplets(&self) -> Vec<(usize, usize, f64)> {
        let mut out = Vec::new();
        for (dof, &j) in self.lumped.iter().enumerate() {
            if j != 0.0 {
                rank_one(&self.physical_to_q[dof], j, &mut out);
            }
        }
        for b in &self.mass_blocks {
            let m = [[b.diagonal, b.coupling], [b.coupling, b.diagonal]];
            let m: Vec<Vec<f64>> = m.iter().map(|r| r.to_vec()).collect();
            self.block(&b.dofs, &m, &mut out);
        }
        for row in &self.inertia_rows {
            rank_one(&self.in_q(&row.terms), row.inertia, &mut out);
        }
        for b in &self.blades {
            self.block(&b.dofs, &b.mass, &mut out);
            self.hub_column(b, &b.coupling, 1.0, &mut out);
        }
        out
    }

    /// Strain energy times two, theta^T K theta, from element strains (a sum
    /// of squares for springs, the blades' quadratic forms added).
    pub fn strain_energy2(&self, theta: &[f64]) -> f64 {
        let mut e: f64 = self
            .springs
            .iter()
            .map(|r| {
                let s: f64 = r.terms.iter().map(|&(d, c)| c * theta[d]).sum();
                r.stiffness * s * s
            })
            .sum();
        for b in &self.blades {
            e += quadratic(&b.stiffness, &b.band, &b.dofs, theta);
        }
        e
    }

    /// theta^T M theta over physical angles (twice the kinetic energy per w^2).
    pub fn kinetic_energy2(&self, theta: &[f64]) -> f64 {
        let mut t: f64 = self.lumped.iter().zip(theta).map(|(j, x)| j * x * x).sum();
        for b in &self.mass_blocks {
            let (a, c) = (theta[b.dofs[0]], theta[b.dofs[1]]);
            t += b.diagonal * (a * a + c * c) + 2.0 * b.coupling * a * c;
        }
        for row in &self.inertia_rows {
            let w: f64 = row.terms.iter().map(|&(d, c)| c * theta[d]).sum();
            t += row.inertia * w * w;
        }
        for b in &self.blades {
            // The rigid part N I0 theta_h^2 is already in `lumped`.
            t += self.blade_kinetic_energy2(b, theta) - b.rigid_inertia * theta[b.hub].powi(2);
        }
        t
    }

    /// The blades' share of [`Self::kinetic_energy2`]: their total motion
    /// (deflection plus rigid rotation with the hub, inboard part included).
    pub fn blade_kinetic_energy2(&self, b: &BladeBlock, theta: &[f64]) -> f64 {
        let h = theta[b.hub];
        let coupling: f64 = b
            .dofs
            .iter()
            .zip(&b.coupling)
            .map(|(&d, c)| c * theta[d])
            .sum();
        quadratic(&b.mass, &b.band, &b.dofs, theta) + 2.0 * h * coupling + b.rigid_inertia * h * h
    }
}

/// x^T A x over the entries `dofs` of `theta`; row i of A is zero outside `band[i]`.
fn quadratic(
    a: &[Vec<f64>],
    band: &[std::ops::Range<usize>],
    dofs: &[usize],
    theta: &[f64],
) -> f64 {
    // Gathered once: the inner products then run on contiguous slices.
    let x: Vec<f64> = dofs.iter().map(|&d| theta[d]).collect();
    a.iter()
        .zip(band)
        .zip(&x)
        .map(|((row, cols), xi)| {
            xi * row[cols.clone()]
                .iter()
                .zip(&x[cols.clone()])
                .map(|(aij, xj)| aij * xj)
                .sum::<f64>()
        })
        .sum()
}

/// `w (sum c q)^2` as symmetric triplets.
fn rank_one(t: &[(usize, f64)], w: f64, out: &mut Vec<(usize, usize, f64)>) {
    for &(qa, a) in t {
        for &(qb, b) in t {
            out.push((qa, qb, w * a * b));
        }
    }
}

/// The general null-space map of a model with planetaries: node angles from
/// [`super::kinematic::angle_map`], then one coordinate per further DOF.
fn general_map(model: &Model, n_physical: usize) -> (Vec<Combination>, Vec<Option<usize>>) {
    let map = super::kinematic::angle_map(model);
    let mut coordinate_node: Vec<Option<usize>> =
        map.coordinates.iter().map(|&i| Some(i)).collect();
    let mut physical = map.columns;
    for _ in model.nodes.len()..n_physical {
        physical.push(vec![(coordinate_node.len(), 1.0)]);
        coordinate_node.push(None);
    }
    (physical, coordinate_node)
}

/// The tree map of [`null_space_map`] as combinations, each coordinate named
/// after the first node of its group.
fn group_map(model: &Model, n_physical: usize) -> (Vec<Combination>, Vec<Option<usize>>) {
    let map = null_space_map(model, n_physical);
    let n = map.iter().flatten().map(|&(q, _)| q + 1).max().unwrap_or(0);
    let mut coordinate_node = vec![None; n];
    for (i, m) in map.iter().enumerate().take(model.nodes.len()) {
        if let Some((q, _)) = m {
            coordinate_node[*q].get_or_insert(i);
        }
    }
    let physical = map.into_iter().map(|m| m.into_iter().collect()).collect();
    (physical, coordinate_node)
}

/// Solve the ideal-gear constraints group by group: theta_i = c_i q_group.
fn null_space_map(model: &Model, n_physical: usize) -> Vec<Option<(usize, f64)>> {
    let n_nodes = model.nodes.len();
    let mut adjacency: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_nodes];
    for gear in model.gears.iter().filter(|g| g.mesh_stiffness.is_none()) {
        // theta_first = ratio theta_second.
        adjacency[gear.first].push((gear.second, 1.0 / gear.ratio));
        adjacency[gear.second].push((gear.first, gear.ratio));
    }
    let mut coeff = vec![f64::NAN; n_nodes];
    let mut group = vec![usize::MAX; n_nodes];
    let mut groups: Vec<bool> = Vec::new(); // fixed flag per group
    for start in 0..n_nodes {
        if group[start] != usize::MAX {
            continue;
        }
        let g = groups.len();
        groups.push(false);
        coeff[start] = 1.0;
        group[start] = g;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            groups[g] |= model.nodes[i].fixed;
            for &(j, f) in &adjacency[i] {
                if group[j] == usize::MAX {
                    group[j] = g;
                    coeff[j] = coeff[i] * f;
                    stack.push(j);
                }
            }
        }
    }
    let mut q_of_group = vec![None; groups.len()];
    let mut nq = 0;
    for (g, &fixed) in groups.iter().enumerate() {
        if !fixed {
            q_of_group[g] = Some(nq);
            nq += 1;
        }
    }
    let mut map: Vec<Option<(usize, f64)>> = (0..n_nodes)
        .map(|i| q_of_group[group[i]].map(|q| (q, coeff[i])))
        .collect();
    for _ in n_nodes..n_physical {
        map.push(Some((nq, 1.0)));
        nq += 1;
    }
    map
}

/// One rotor's collective blade matrices, the hub rotation last.
struct Collective {
    mass: Vec<Vec<f64>>,
    stiffness: Vec<Vec<f64>>,
    nodes: Vec<f64>,
    hub: Option<usize>,
    flap: Vec<bool>,
    gyroscopic: Option<BladeGyroscopic>,
}

/// The collective blade matrices of `rotor` on a hub of zero own inertia:
/// lag alone, or lag and flap coupled when the pitch or the precone couples
/// them (the blade DOFs differ only in number).
fn collective_matrices(rotor: &crate::model::Rotor, speed: f64, elements: usize) -> Collective {
    match &rotor.beams.coupled {
        None => assemble_collective(&rotor.beams.lag, rotor.blades, 0.0, speed, elements).into(),
        Some(blade) => {
            let c = assemble_coupled_collective(blade, rotor.blades, 0.0, speed, elements);
            let flap = c.flap_dofs();
            let gyroscopic = (blade.precone() != 0.0).then(|| {
                let nb = rotor.blades as f64;
                let g = assemble_coupled_gyroscopic(blade, speed, elements);
                BladeGyroscopic {
                    matrix: g
                        .matrix
                        .iter()
                        .map(|row| row.iter().map(|v| nb * v).collect())
                        .collect(),
                    hub: g.hub.iter().map(|v| nb * v).collect(),
                }
            });
            Collective {
                flap,
                gyroscopic,
                ..c.into()
            }
        }
    }
}

impl<const D: usize> From<BeamMatrices<D>> for Collective {
    fn from(c: BeamMatrices<D>) -> Self {
        let blade_dofs = c.hub.unwrap_or(c.mass.len());
        Collective {
            mass: c.mass,
            stiffness: c.stiffness,
            nodes: c.nodes,
            hub: c.hub,
            flap: vec![false; blade_dofs],
            gyroscopic: None,
        }
    }
}
