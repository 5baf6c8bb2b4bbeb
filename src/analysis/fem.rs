//! Lumped finite-element modal analysis (seed 000 eqs. 18-19), the
//! independent cross-check of the TMM.
//!
//! Continuous shafts are split into linear elements with consistent mass.
//! Refinement rule (elements per wavelength, see
//! [`crate::elements::shaft::elements_for`]): every continuous shaft gets
//! n >= mu_max / sqrt(12 tol) elements, mu_max = w_max sqrt(J_s / k) at the
//! highest requested frequency, so that each requested mode is resolved to
//! the relative tolerance (default 1e-4). With `--count N` the highest
//! frequency is not known in advance: solve, apply the rule at the highest
//! requested frequency found, and re-solve until the mesh satisfies it.
//! Degrees of freedom without inertia are condensed statically (exact for
//! massless nodes).

use super::fem_gyroscopic;
use super::fem_residual::{GyroscopicPencil, Pencil, RESIDUAL_TOLERANCE};
use super::gyroscopic_count::GyroscopicCount;
use super::lanczos::lowest_eigenpairs;
use super::modes::{
    check_frequency_limit, lumped_torques, normalise, start_vectors, AnalysisError, Method,
    ModalParams, ModalResult, Mode, ModeKind, Selection, SolverInfo,
};
use crate::assembly::constrained::ConstrainedSystem;
use crate::elements::shaft::{elements_for, linear_element};
use crate::linalg::symmetric::{
    solve_spd, symmetric_definite_eigenvalues, Dense, LinalgError, SparseLu, SparseSymmetric,
};
use crate::model::planetary::PlanetSpin;
use crate::model::{Model, ShaftKind};

/// Largest problem solved densely; larger ones go to sparse Lanczos
/// (shift-invert with the rigid mode deflated, see `analysis/lanczos.rs`).
pub const DENSE_LIMIT: usize = 1500;

/// How many eigenpairs a solve must deliver (the dense path gives all).
#[derive(Clone, Copy)]
enum Want {
    /// The rigid modes and this many elastic modes.
    Lowest(usize),
    /// Every mode below this eigenvalue (rad/s)^2.
    Below(f64),
}

/// Eigen solution on generalized coordinates.
struct Solution {
    system: ConstrainedSystem,
    values: Vec<f64>,
    /// Eigenvectors when the solver produced them (sparse path); the dense
    /// path computes only the wanted ones, by inverse iteration.
    vectors: Option<Vec<Vec<f64>>>,
    /// The real-form Coriolis triplets S of a preconed model
    /// (`fem_gyroscopic`): its dynamic stiffness is K - w^2 M + w S.
    coriolis: Option<Vec<(usize, usize, f64)>>,
}

/// Natural modes of `model` by the FEM.
pub fn modes(model: &Model, params: &ModalParams) -> Result<ModalResult, AnalysisError> {
    let rigid = model.rigid_body_modes();
    let continuous: Vec<Option<(f64, f64)>> = model
        .shafts
        .iter()
        .map(|s| match s.kind {
            ShaftKind::Continuous {
                stiffness, inertia, ..
            } => Some((stiffness, inertia)),
            ShaftKind::Lumped { .. } => None,
        })
        .collect();
    let rule = |omega: f64| -> Vec<usize> {
        continuous
            .iter()
            .map(|c| match (c, params.fem_elements) {
                (None, _) => 0,
                (Some(_), Some(n)) => n.max(1),
                (Some((k, j)), None) => elements_for(*k, *j, omega, params.fem_tolerance).max(4),
            })
            .collect()
    };
    let mut warnings = Vec::new();
    let (elements, solution, refinements) = match params.selection {
        Selection::MaxFrequency(f) => {
            check_frequency_limit(f)?;
            let elements = rule(2.0 * std::f64::consts::PI * f);
            let sol = solve(
                model,
                &elements,
                Want::Below((2.0 * std::f64::consts::PI * f).powi(2)),
            )?;
            (elements, sol, 1)
        }
        Selection::Count(n) => {
            let mut elements = rule(0.0);
            let mut passes = 0;
            loop {
                passes += 1;
                let sol = solve(model, &elements, Want::Lowest(n))?;
                let top = (rigid + n).min(sol.values.len());
                let omega_top = sol.values[..top].last().map_or(0.0, |&l| l.max(0.0).sqrt());
                let needed = rule(omega_top * 1.01);
                let enough = needed.iter().zip(&elements).all(|(a, b)| a <= b);
                if enough || params.fem_elements.is_some() || passes >= 8 {
                    if !enough {
                        warnings.push("FEM refinement stopped after 8 passes".to_string());
                    }
                    break (elements, sol, passes);
                }
                elements = needed
                    .iter()
                    .zip(&elements)
                    .map(|(a, b)| (*a).max(*b))
                    .collect();
            }
        }
    };
    let wanted: Vec<usize> = match params.selection {
        Selection::Count(n) => {
            let total = rigid + n;
            if total > solution.values.len() {
                warnings.push(format!(
                    "{n} elastic modes were requested but the FEM model has only {}",
                    solution.values.len().saturating_sub(rigid)
                ));
            }
            (0..total.min(solution.values.len())).collect()
        }
        Selection::MaxFrequency(f) => {
            let limit = (2.0 * std::f64::consts::PI * f).powi(2);
            (0..solution.values.len())
                .filter(|&i| i < rigid || solution.values[i] < limit)
                .collect()
        }
    };
    let vectors = match &solution.vectors {
        Some(v) => wanted.iter().map(|&i| v[i].clone()).collect(),
        None => inverse_iteration(model, &solution, &wanted)?,
    };
    let modes = wanted
        .iter()
        .zip(&vectors)
        .map(|(&i, x)| {
            make_mode(
                model,
                &solution.system,
                solution.coriolis.as_deref(),
                x,
                i < rigid,
            )
        })
        .collect::<Vec<_>>();
    if modes
        .iter()
        .any(|m| !m.frequency_hz.is_finite() || m.shape.iter().any(|x| !x.is_finite()))
    {
        return Err(AnalysisError::NonFinite {
            what: "an FEM mode",
        });
    }
    // The solver's pairs are checked before they are reported: on extreme
    // ratios it answers a different problem without failing.
    match &solution.coriolis {
        Some(coriolis) => check_gyroscopic(&solution.system, coriolis, &modes, &vectors)?,
        None => check_pairs(&solution.system, &modes, &vectors)?,
    }
    Ok(ModalResult {
        method: Method::Fem,
        modes,
        warnings,
        info: SolverInfo {
            dofs: solution.system.n,
            count_evaluations: 0,
            elements_per_shaft: elements,
            refinements,
        },
    })
}

/// Assemble with the given mesh and solve, densely up to [`DENSE_LIMIT`]
/// (a preconed model by Sturm counts at any size).
fn solve(model: &Model, elements: &[usize], want: Want) -> Result<Solution, AnalysisError> {
    let system = ConstrainedSystem::new(model, elements);
    if system.is_gyroscopic() {
        let coriolis = fem_gyroscopic::real_coriolis(&system);
        let values = gyroscopic_values(model, &system, &coriolis, want)?;
        return Ok(Solution {
            system,
            values,
            vectors: None,
            coriolis: Some(coriolis),
        });
    }
    if system.n > DENSE_LIMIT {
        return solve_sparse(model, system, want);
    }
    solve_dense(model, system)
}

/// The squared frequencies of a preconed `system` (`fem_gyroscopic`), the
/// rigid-body motions first (as zeros), by Sturm counts on its real-form
/// dynamic stiffness with the real-form Coriolis triplets `coriolis`
/// (`gyroscopic_count`): every one below the limit, or the lowest.
fn gyroscopic_values(
    model: &Model,
    system: &ConstrainedSystem,
    coriolis: &[(usize, usize, f64)],
    want: Want,
) -> Result<Vec<f64>, AnalysisError> {
    let n = system.n;
    let rigid = rigid_vectors(model, system);
    let (k, m) = (system.stiffness_triplets(), system.mass_triplets());
    let mut count = GyroscopicCount::new(n, [&k, &m, coriolis], &rigid);
    let omegas = match want {
        Want::Below(lambda) => count.below(lambda.max(0.0).sqrt()),
        Want::Lowest(c) => {
            let elastic = mass_split(system).0.len().saturating_sub(rigid.len());
            count.lowest(c.min(elastic))
        }
    }
    .map_err(|e| e.in_system(n))?;
    let mut values = vec![0.0; rigid.len()];
    values.extend(omegas.iter().map(|w| w * w));
    Ok(values)
}

/// Lowest modes of a large system by Lanczos; the rigid mode is prepended exactly.
fn solve_sparse(
    model: &Model,
    system: ConstrainedSystem,
    want: Want,
) -> Result<Solution, AnalysisError> {
    let n = system.n;
    if model.rigid_body_modes() > 1 {
        return Err(AnalysisError::SparseRigidModes {
            rigid: model.rigid_body_modes(),
            dofs: n,
        });
    }
    let rigid = (model.rigid_body_modes() == 1).then(|| rigid_mode(model, &system));
    let k = system.stiffness_triplets();
    let m = system.mass_triplets();
    let fail = |_| AnalysisError::EigenSolver { dofs: n };
    let (values, vectors) = match want {
        Want::Lowest(count) => {
            lowest_eigenpairs(n, &k, &m, rigid.as_deref(), count).map_err(fail)?
        }
        Want::Below(limit) => {
            let mut count = 20;
            loop {
                let (v, x) = lowest_eigenpairs(n, &k, &m, rigid.as_deref(), count).map_err(fail)?;
                if v.len() < count || v.last().is_some_and(|&l| l >= limit) {
                    break (v, x);
                }
                count *= 2;
            }
        }
    };
    let (mut all_values, mut all_vectors) = (Vec::new(), Vec::new());
    if let Some(r) = rigid {
        all_values.push(0.0);
        all_vectors.push(r);
    }
    all_values.extend(values);
    all_vectors.extend(vectors);
    Ok(Solution {
        system,
        values: all_values,
        vectors: Some(all_vectors),
        coriolis: None,
    })
}

/// The rigid-body motion in generalized coordinates: every physical angle
/// proportional to its own speed ratio, theta = c q, so q = s / c.
pub(crate) fn rigid_mode(model: &Model, system: &ConstrainedSystem) -> Vec<f64> {
    if !model.planetaries.is_empty() {
        return rigid_modes(model, system).swap_remove(0);
    }
    let mut speed: Vec<f64> = model.speed_ratio.clone();
    speed.resize(system.physical_to_q.len(), 0.0);
    for (shaft, interior) in model.shafts.iter().zip(&system.interior) {
        for &d in interior {
            speed[d] = model.speed_ratio[shaft.first];
        }
    }
    let mut q = vec![0.0; system.n];
    for (d, map) in system.physical_to_q.iter().enumerate() {
        if let [(i, c)] = map[..] {
            q[i] = speed[d] / c;
        }
    }
    q
}

/// Every rigid-body motion of `model` in generalized coordinates (the
/// speed-ratio vector when there is one).
fn rigid_vectors(model: &Model, system: &ConstrainedSystem) -> Vec<Vec<f64>> {
    match model.rigid_body_modes() {
        0 => Vec::new(),
        1 => vec![rigid_mode(model, system)],
        _ => rigid_modes(model, system),
    }
}

/// The rigid-body motions of a model with planetaries in generalized
/// coordinates: each coordinate is a node angle (or a shaft-interior angle,
/// which follows the shaft's first node; blade deflections are zero; a
/// planet-spin coordinate turns as the ideal meshes say, both being unstrained).
pub(crate) fn rigid_modes(model: &Model, system: &ConstrainedSystem) -> Vec<Vec<f64>> {
    let mut owner: Vec<Option<usize>> = system.coordinate_node.clone();
    for (shaft, interior) in model.shafts.iter().zip(&system.interior) {
        for &d in interior {
            if let [(q, _)] = system.physical_to_q[d][..] {
                owner[q] = Some(shaft.first);
            }
        }
    }
    let mut planet_of: Vec<Option<usize>> = vec![None; system.n];
    for (i, spin) in system.planet_spin.iter().enumerate() {
        if let PlanetSpin::Coordinate(d) = *spin {
            if let [(q, _)] = system.physical_to_q[d][..] {
                planet_of[q] = Some(i);
            }
        }
    }
    crate::assembly::kinematic::rigid_motions(model)
        .iter()
        .map(|v| {
            owner
                .iter()
                .zip(&planet_of)
                .map(|(o, p)| match (o, p) {
                    (Some(i), _) => v[*i],
                    (None, Some(p)) => model.planetaries[*p]
                        .planet_spin()
                        .iter()
                        .map(|&(node, c)| c * v[node])
                        .sum(),
                    (None, None) => 0.0,
                })
                .collect()
        })
        .collect()
}

/// Dense solution with massless DOFs condensed.
fn solve_dense(model: &Model, system: ConstrainedSystem) -> Result<Solution, AnalysisError> {
    let n = system.n;
    let k = Dense::from_triplets(n, &system.stiffness_triplets());
    let m = Dense::from_triplets(n, &system.mass_triplets());
    let (massive, massless) = mass_split(&system);
    let fail = |e: LinalgError| match e {
        LinalgError::NotPositiveDefinite => AnalysisError::MassNotPositive { dofs: n },
        LinalgError::NoConvergence => AnalysisError::EigenSolver { dofs: n },
    };
    let values = if massless.is_empty() {
        symmetric_definite_eigenvalues(&k, &m).map_err(fail)?
    } else {
        condensed_eigenvalues(model, &system, &k, &m, &massive, &massless)?
    };
    if values.iter().any(|v| !v.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "the FEM eigenvalues",
        });
    }
    Ok(Solution {
        system,
        values,
        vectors: None,
        coriolis: None,
    })
}

/// Eigenvectors of the wanted modes by shifted inverse iteration on the
/// sparse matrices, (K - sigma M) x_{k+1} = M x_k, one start vector per
/// member of a cluster of equal eigenvalues, M-orthonormalised; the rigid
/// mode is exact. Three steps with sigma a relative 1e-10 below lambda give
/// vectors to rounding.
fn inverse_iteration(
    model: &Model,
    sol: &Solution,
    wanted: &[usize],
) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let system = &sol.system;
    let n = system.n;
    let rigid = model.rigid_body_modes();
    let k = system.stiffness_triplets();
    let m = SparseSymmetric::new(n, &system.mass_triplets());
    let scale = sol
        .values
        .last()
        .map_or(1.0, |v| v.abs())
        .max(f64::MIN_POSITIVE);
    // A gyroscopic mode is a null vector of K + w S - w^2 M (`fem_gyroscopic`),
    // solved in the envelope storage of its Sturm count.
    let mut dynamic = sol
        .coriolis
        .as_ref()
        .map(|s| GyroscopicCount::new(n, [&k, &system.mass_triplets(), s], &[]));
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(wanted.len());
    let mut start = 0;
    let rigid_vectors = rigid_vectors(model, system);
    while start < wanted.len() {
        let i = wanted[start];
        if i < rigid {
            out.push(
                rigid_vectors
                    .get(i)
                    .cloned()
                    .unwrap_or_else(|| rigid_mode(model, system)),
            );
            start += 1;
            continue;
        }
        let lambda = sol.values[i];
        let mut end = start + 1;
        while end < wanted.len()
            && (sol.values[wanted[end]] - lambda).abs() <= 1e-8 * lambda.abs().max(1e-12 * scale)
        {
            end += 1;
        }
        // The shift sits a relative 1e-10 below lambda. Where the stiffness is far
        // stiffer than lambda M (a drive train with 1e9 N m/rad next to a 0.36 Hz
        // mode), that gap is below the rounding of the factorization, a pivot can come
        // out exactly zero and the solve infinite: the gap then grows by 1e3 (each
        // growth keeps the convergence factor gap / (distance to the next mode) small).
        let mut offset = 1e-10 * lambda.abs().max(1e-12 * scale);
        let block = loop {
            let sigma = lambda - offset;
            let block = match dynamic.as_mut() {
                Some(d) => gyroscopic_iterations(d, (&m, n), lambda, sigma, end - start),
                None => shifted_iterations((&k, &m), n, lambda, sigma, end - start)?,
            };
            if block.iter().flatten().all(|v| v.is_finite()) || offset > 1e-4 * scale {
                break block;
            }
            offset *= 1e3;
        };
        out.extend(block);
        start = end;
    }
    Ok(out)
}

/// As [`shifted_iterations`] for a gyroscopic system: the solves are with
/// its dynamic stiffness D(w) = K + w S - w^2 M at w = sqrt(sigma), held by
/// `dynamic` (`gyroscopic_count`, no rigid rows) and factored once.
fn gyroscopic_iterations(
    dynamic: &mut GyroscopicCount,
    (m, n): (&SparseSymmetric, usize),
    lambda: f64,
    sigma: f64,
    count: usize,
) -> Vec<Vec<f64>> {
    dynamic.factor_at(sigma.max(0.0).sqrt());
    iterate((m, n), lambda, count, |y| dynamic.solve(y))
}

/// `count` M-orthonormal vectors of the cluster at `lambda` (K, M of `n` DOFs) by
/// three steps of inverse iteration shifted to `sigma`.
fn shifted_iterations(
    (k, m): (&[(usize, usize, f64)], &SparseSymmetric),
    n: usize,
    lambda: f64,
    sigma: f64,
    count: usize,
) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let mut shifted = k.to_vec();
    shifted.extend(m.triplets().map(|(r, c, v)| (r, c, -sigma * v)));
    let lu = SparseLu::new(n, &shifted).map_err(|_| AnalysisError::EigenSolver { dofs: n })?;
    Ok(iterate((m, n), lambda, count, |y| lu.solve_in_place(y)))
}

/// Three steps of inverse iteration on `count` start vectors (seeded by
/// `lambda`) with the shifted solve `solve` (in place), M-orthonormalised
/// after each; a solve that is not finite leaves the block not finite.
fn iterate(
    (m, n): (&SparseSymmetric, usize),
    lambda: f64,
    count: usize,
    mut solve: impl FnMut(&mut [f64]),
) -> Vec<Vec<f64>> {
    let mut block = start_vectors(0x853c_49e6_748f_ea9b_u64 ^ lambda.to_bits(), count, n);
    for _ in 0..3 {
        for x in block.iter_mut() {
            let mut y = m.apply(x);
            solve(&mut y);
            *x = y;
        }
        m_orthonormalise(m, &mut block);
    }
    block
}

/// Modified Gram-Schmidt in the M inner product, twice.
fn m_orthonormalise(m: &SparseSymmetric, block: &mut [Vec<f64>]) {
    for _ in 0..2 {
        for j in 0..block.len() {
            let (done, rest) = block.split_at_mut(j);
            let x = &mut rest[0];
            for u in done.iter() {
                let mu = m.apply(u);
                let c: f64 = mu.iter().zip(x.iter()).map(|(a, b)| a * b).sum();
                x.iter_mut().zip(u).for_each(|(xi, ui)| *xi -= c * ui);
            }
            let mx = m.apply(x);
            let norm: f64 = mx
                .iter()
                .zip(x.iter())
                .map(|(a, b)| a * b)
                .sum::<f64>()
                .abs()
                .sqrt();
            if norm > 0.0 && norm.is_finite() {
                x.iter_mut().for_each(|xi| *xi /= norm);
            }
        }
    }
}

/// The generalized coordinates with inertia and those without.
fn mass_split(system: &ConstrainedSystem) -> (Vec<usize>, Vec<usize>) {
    let n = system.n;
    let mut has_mass = vec![false; n];
    for (i, j, v) in system.mass_triplets() {
        if v != 0.0 {
            has_mass[i] = true;
            has_mass[j] = true;
        }
    }
    (0..n).partition(|&i| has_mass[i])
}

/// Eigenvalues with the massless DOFs condensed statically.
fn condensed_eigenvalues(
    model: &Model,
    system: &ConstrainedSystem,
    k: &Dense,
    m: &Dense,
    massive: &[usize],
    massless: &[usize],
) -> Result<Vec<f64>, AnalysisError> {
    let n = system.n;
    let kc = condensed_stiffness(model, system, k, massive, massless)?;
    let nm = massive.len();
    let kc = Dense::from_fn(nm, |a, b| kc[a][b]);
    let mc = Dense::from_fn(nm, |a, b| m.get(massive[a], massive[b]));
    symmetric_definite_eigenvalues(&kc, &mc).map_err(|e| match e {
        LinalgError::NotPositiveDefinite => AnalysisError::MassNotPositive { dofs: n },
        LinalgError::NoConvergence => AnalysisError::EigenSolver { dofs: n },
    })
}

/// The stiffness on the `massive` DOFs with the `massless` ones condensed
/// statically: K_c = K_mm - K_m0 K_00^-1 K_0m (exact for DOFs without
/// inertia).
fn condensed_stiffness(
    model: &Model,
    system: &ConstrainedSystem,
    k: &Dense,
    massive: &[usize],
    massless: &[usize],
) -> Result<Vec<Vec<f64>>, AnalysisError> {
    let k00 = k.select(massless, massless);
    let k0m_cols: Vec<Vec<f64>> = massive
        .iter()
        .map(|&c| massless.iter().map(|&r| k.get(r, c)).collect())
        .collect();
    let massless_node = || {
        let q = massless[0];
        let node = system.coordinate_node[q].map_or_else(
            || "(shaft interior)".to_string(),
            |i| model.nodes[i].name.clone(),
        );
        AnalysisError::MasslessNode { node }
    };
    // X = K_00^-1 K_0m, column by column.
    let x = solve_spd(&k00, &k0m_cols).map_err(|_| massless_node())?;
    Ok(massive
        .iter()
        .map(|&ia| {
            massive
                .iter()
                .enumerate()
                .map(|(b, &ib)| {
                    let coupling: f64 = massless
                        .iter()
                        .enumerate()
                        .map(|(r, &ir)| k.get(ia, ir) * x[b][r])
                        .sum();
                    k.get(ia, ib) - coupling
                })
                .collect()
        })
        .collect())
}

/// lambda = 2U / (2T/w^2) = sum k (S theta)^2 / theta^T M theta.
///
/// Evaluated from element strains (a sum of squares, no cancellation) it
/// recovers low eigenvalues to high relative accuracy from the dense
/// solver's eigenvector: the error is quadratic in the vector's error.
fn rayleigh_quotient(system: &ConstrainedSystem, theta: &[f64]) -> Option<f64> {
    let kinetic = system.kinetic_energy2(theta);
    let lambda = system.strain_energy2(theta) / kinetic;
    (lambda.is_finite() && kinetic > 0.0).then_some(lambda)
}

/// The mode of the eigenvector `q`, its frequency from the vector (the
/// gyroscopic quotient with the real-form Coriolis triplets `coriolis`).
fn make_mode(
    model: &Model,
    system: &ConstrainedSystem,
    coriolis: Option<&[(usize, usize, f64)]>,
    q: &[f64],
    rigid: bool,
) -> Mode {
    let theta = system.physical(q);
    let omega = match (rigid, coriolis) {
        (true, _) => 0.0,
        (false, None) => rayleigh_quotient(system, &theta)
            .unwrap_or(0.0)
            .max(0.0)
            .sqrt(),
        (false, Some(s)) => fem_gyroscopic::frequency_of(
            system.strain_energy2(&theta),
            system.kinetic_energy2(&theta),
            s,
            q,
        )
        .unwrap_or(0.0),
    };
    mode_at(model, system, q, rigid, omega)
}

/// The backward-error check of the symmetric pairs ([`Pencil::check`]).
fn check_pairs(
    system: &ConstrainedSystem,
    modes: &[Mode],
    vectors: &[Vec<f64>],
) -> Result<(), AnalysisError> {
    let pencil = Pencil::new(
        system.n,
        &system.stiffness_triplets(),
        &system.mass_triplets(),
    );
    let pairs: Vec<(f64, &[f64], bool)> = modes
        .iter()
        .zip(vectors)
        .map(|(mode, x)| {
            (
                (2.0 * std::f64::consts::PI * mode.frequency_hz).powi(2),
                &x[..],
                mode.rigid,
            )
        })
        .collect();
    pencil.check(&pairs)
}

/// The backward-error check of the gyroscopic pairs: each elastic mode's
/// relative residual in K + w S - w^2 M ([`GyroscopicPencil`]; the modes
/// are not M-orthogonal, so the cosine tests of [`Pencil::check`] do not
/// apply).
fn check_gyroscopic(
    system: &ConstrainedSystem,
    coriolis: &[(usize, usize, f64)],
    modes: &[Mode],
    vectors: &[Vec<f64>],
) -> Result<(), AnalysisError> {
    let pencil = GyroscopicPencil::new(
        system.n,
        &system.stiffness_triplets(),
        &system.mass_triplets(),
        coriolis,
    );
    for (index, (mode, x)) in modes.iter().zip(vectors).enumerate() {
        if mode.rigid {
            continue;
        }
        let w = 2.0 * std::f64::consts::PI * mode.frequency_hz;
        let residual = pencil.relative_residual(w, x);
        if residual.is_nan() || residual > RESIDUAL_TOLERANCE {
            return Err(AnalysisError::InaccurateMode {
                mode: index + 1,
                frequency_hz: mode.frequency_hz,
                detail: format!(
                    "relative residual {residual:.2e} in K + w S - w^2 M (tolerance {RESIDUAL_TOLERANCE:e})"
                ),
            });
        }
    }
    Ok(())
}

/// The mode of generalized vector `q` at natural frequency `omega` (rad/s).
/// Uses only the speed-independent parts of `system` (mass, mapping,
/// shaft elements), so a system assembled at any rotor speed serves.
pub(crate) fn mode_at(
    model: &Model,
    system: &ConstrainedSystem,
    q: &[f64],
    rigid: bool,
    omega: f64,
) -> Mode {
    let theta = system.physical(q);
    let n_nodes = model.nodes.len();
    // A node at standstill (a planetary's housing or a variator at its
    // mechanical point) has no reference-speed view: its own angle stands in.
    let mut shape: Vec<f64> = (0..n_nodes)
        .map(|i| {
            let s = model.speed_ratio[i];
            if s == 0.0 {
                theta[i]
            } else {
                theta[i] / s
            }
        })
        .collect();
    let scale = normalise(&mut shape);
    let theta: Vec<f64> = theta.iter().map(|t| t * scale).collect();
    let own: Vec<f64> = theta[..n_nodes].to_vec();
    let (mut shaft_torque, gear_torque) = lumped_torques(model, &own);
    let w2 = omega * omega;
    for (i, shaft) in model.shafts.iter().enumerate() {
        if let ShaftKind::Continuous {
            stiffness, inertia, ..
        } = shaft.kind
        {
            let inner = &system.interior[i];
            let ne = inner.len() + 1;
            let (k_e, m_d, m_o) = linear_element(stiffness, inertia, ne);
            let chain: Vec<f64> = std::iter::once(theta[shaft.first])
                .chain(inner.iter().map(|&d| theta[d]))
                .chain(std::iter::once(theta[shaft.second]))
                .collect();
            let (u0, v0) = (chain[0], chain[1]);
            let (u1, v1) = (chain[ne - 1], chain[ne]);
            shaft_torque[i] = [
                k_e * (u0 - v0) - w2 * (m_d * u0 + m_o * v0),
                k_e * (u1 - v1) + w2 * (m_o * u1 + m_d * v1),
            ];
        }
    }
    // Kinetic-energy inertia theta^T M theta (coordinate independent).
    let modal_inertia = system.kinetic_energy2(&theta);
    let planet_spin = (0..model.planetaries.len())
        .map(|i| system.planet_angle(model, i, &theta))
        .collect();
    Mode {
        frequency_hz: omega / (2.0 * std::f64::consts::PI),
        rigid,
        shape,
        shape_own_speed: own,
        shaft_torque,
        gear_torque,
        modal_inertia,
        planet_spin,
        rotor_inertia: system
            .blades
            .iter()
            .map(|b| system.blade_kinetic_energy2(b, &theta))
            .collect(),
        kind: ModeKind::default(),
        tracking_shape: None,
    }
}
