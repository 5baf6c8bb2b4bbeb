//! The model referred to the reference speed, as a tree of degrees of
//! freedom ordered for elimination (children before parents).
//!
//! With s_i = Omega_i / Omega_ref and the reduced angle phi_i = theta_i / s_i,
//! an ideal gear (theta_a = r theta_b, s_a = r s_b) gives phi_a = phi_b: the
//! meshing nodes share one degree of freedom. Kinetic and potential energy
//! then give the reduced values J_red = s^2 J and k_red = s^2 k (seed 001,
//! footnotes to Table 2 and Fig. 3); a compliant mesh of stiffness k referred
//! to its first wheel becomes a spring s_first^2 k.

use crate::elements::rotating_beam::coupled::CoupledBlade;
use crate::elements::rotating_beam::Blade;
use crate::model::{Model, ShaftKind};

/// The collective lag of a rotor's blades, attached to a tree degree of freedom.
#[derive(Clone, Debug, PartialEq)]
pub struct HubLink {
    /// Index into `model.rotors`.
    pub rotor: usize,
    /// Degree of freedom of the hub.
    pub dof: usize,
    /// Blades times the squared speed ratio of the hub: the reduced
    /// dynamic stiffness is `factor` times one blade's.
    pub factor: f64,
    /// The rotor's own speed, rad/s (it sets the centrifugal stiffening).
    pub speed: f64,
    /// The lag bending blade.
    pub blade: Blade,
    /// The coupled lag-flap blade, when the pitch couples them (it then
    /// replaces `blade` in the hub's dynamic stiffness).
    pub coupled: Option<CoupledBlade>,
}

/// Which model element a link of the tree stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ElementRef {
    /// `model.shafts[i]`.
    Shaft(usize),
    /// `model.gears[i]` (a compliant mesh).
    Gear(usize),
}

/// A reduced spring (massless when `inertia == 0`) or uniform continuous shaft.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Reduced static stiffness, N m/rad.
    pub stiffness: f64,
    /// Reduced distributed inertia, kg m^2.
    pub inertia: f64,
    /// The element it came from.
    pub element: ElementRef,
}

/// Sentinel parent of the root.
pub const NO_PARENT: usize = usize::MAX;

/// The reduced tree. Degree of freedom `i` has parent `parent[i] > i`,
/// except the root, which is the last one.
#[derive(Clone, Debug)]
pub struct ReducedTree {
    /// Degree of freedom of every model node.
    pub dof_of_node: Vec<usize>,
    /// Reduced lumped inertia of each degree of freedom, kg m^2.
    pub inertia: Vec<f64>,
    /// Clamped degrees of freedom.
    pub fixed: Vec<bool>,
    /// Parent of each degree of freedom ([`NO_PARENT`] for the root).
    pub parent: Vec<usize>,
    /// Link to the parent (meaningless for the root).
    pub link: Vec<Link>,
    /// Rotors' collective lag branches at their hubs.
    pub hubs: Vec<HubLink>,
}

impl ReducedTree {
    /// Number of degrees of freedom.
    pub fn len(&self) -> usize {
        self.inertia.len()
    }

    /// True if there are no degrees of freedom.
    pub fn is_empty(&self) -> bool {
        self.inertia.is_empty()
    }

    /// Whether any link has distributed inertia.
    pub fn has_continuous(&self) -> bool {
        self.link
            .iter()
            .zip(&self.parent)
            .any(|(l, &p)| p != NO_PARENT && l.inertia > 0.0)
    }

    /// Build the reduced tree of a validated model.
    pub fn new(model: &Model) -> Self {
        let n = model.nodes.len();
        // Group nodes joined by ideal gears.
        let mut group: Vec<usize> = (0..n).collect();
        fn find(g: &mut [usize], mut i: usize) -> usize {
            while g[i] != i {
                g[i] = g[g[i]];
                i = g[i];
            }
            i
        }
        for gear in model.gears.iter().filter(|g| g.mesh_stiffness.is_none()) {
            let (a, b) = (find(&mut group, gear.first), find(&mut group, gear.second));
            group[a] = b;
        }
        let roots: Vec<usize> = (0..n).map(|i| find(&mut group, i)).collect();
        let mut super_of_root = vec![usize::MAX; n];
        let mut count = 0;
        let mut super_of_node = vec![0; n];
        for i in 0..n {
            let r = roots[i];
            if super_of_root[r] == usize::MAX {
                super_of_root[r] = count;
                count += 1;
            }
            super_of_node[i] = super_of_root[r];
        }
        let mut inertia = vec![0.0; count];
        let mut fixed = vec![false; count];
        for (i, node) in model.nodes.iter().enumerate() {
            let s = model.speed_ratio[i];
            inertia[super_of_node[i]] += s * s * node.inertia;
            fixed[super_of_node[i]] |= node.fixed;
        }
        for rotor in &model.rotors {
            // The rigid inboard part of articulated blades turns with the hub.
            let s = model.speed_ratio[rotor.hub];
            inertia[super_of_node[rotor.hub]] +=
                s * s * rotor.blades as f64 * rotor.beams.inboard_inertia;
        }
        // Links between groups.
        let mut adjacency: Vec<Vec<(usize, Link)>> = vec![Vec::new(); count];
        let mut add = |a: usize, b: usize, link: Link| {
            adjacency[a].push((b, link));
            adjacency[b].push((a, link));
        };
        for (i, shaft) in model.shafts.iter().enumerate() {
            let s2 = model.speed_ratio[shaft.first].powi(2);
            let (k, j) = match shaft.kind {
                ShaftKind::Lumped { stiffness } => (stiffness, 0.0),
                ShaftKind::Continuous {
                    stiffness, inertia, ..
                } => (stiffness, inertia),
            };
            add(
                super_of_node[shaft.first],
                super_of_node[shaft.second],
                Link {
                    stiffness: s2 * k,
                    inertia: s2 * j,
                    element: ElementRef::Shaft(i),
                },
            );
        }
        for (i, gear) in model.gears.iter().enumerate() {
            if let Some(k) = gear.mesh_stiffness {
                let s2 = model.speed_ratio[gear.first].powi(2);
                add(
                    super_of_node[gear.first],
                    super_of_node[gear.second],
                    Link {
                        stiffness: s2 * k,
                        inertia: 0.0,
                        element: ElementRef::Gear(i),
                    },
                );
            }
        }
        // Post-order from the reference node's group (iterative DFS).
        let root = super_of_node[model.reference.node];
        let mut order = Vec::with_capacity(count);
        let mut parent_old = vec![NO_PARENT; count];
        let mut link_old: Vec<Option<Link>> = vec![None; count];
        let mut visited = vec![false; count];
        let mut stack = vec![(root, 0usize)];
        visited[root] = true;
        while let Some(&mut (v, ref mut next)) = stack.last_mut() {
            if *next < adjacency[v].len() {
                let (w, link) = adjacency[v][*next];
                *next += 1;
                if !visited[w] {
                    visited[w] = true;
                    parent_old[w] = v;
                    link_old[w] = Some(link);
                    stack.push((w, 0));
                }
            } else {
                order.push(v);
                stack.pop();
            }
        }
        let mut new_index = vec![0; count];
        for (k, &v) in order.iter().enumerate() {
            new_index[v] = k;
        }
        let placeholder = Link {
            stiffness: 0.0,
            inertia: 0.0,
            element: ElementRef::Shaft(usize::MAX),
        };
        let dof_of_node: Vec<usize> = super_of_node.iter().map(|&g| new_index[g]).collect();
        let hubs = model
            .rotors
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let s = model.speed_ratio[r.hub];
                HubLink {
                    rotor: i,
                    dof: dof_of_node[r.hub],
                    factor: r.blades as f64 * s * s,
                    speed: (s * model.reference.speed).abs(),
                    blade: r.beams.lag.clone(),
                    coupled: r.beams.coupled.clone(),
                }
            })
            .collect();
        ReducedTree {
            dof_of_node,
            inertia: order.iter().map(|&v| inertia[v]).collect(),
            fixed: order.iter().map(|&v| fixed[v]).collect(),
            parent: order
                .iter()
                .map(|&v| {
                    let p = parent_old[v];
                    if p == NO_PARENT {
                        NO_PARENT
                    } else {
                        new_index[p]
                    }
                })
                .collect(),
            link: order
                .iter()
                .map(|&v| link_old[v].unwrap_or(placeholder))
                .collect(),
            hubs,
        }
    }
}
