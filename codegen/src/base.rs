//! The base parameters: the combinations of standard parameters that the torques determine
//! (docs/model.md section 6, "Base parameters").
//!
//! Many columns of the regressor Y are zero (a proximal link's first moment along z1 never
//! moves anything) or combinations of others (a rotor's inertia multiplies the same
//! `epsilon10` as its proximal link's J_zz). Stacking Y over many states into W, the base
//! parameters are the largest set of columns that W keeps linearly independent, chosen in the
//! order of the standard vector (so that each is named after the earliest standard parameter
//! it contains), and every other column is a combination of them, `W_d = W_b beta`: then
//! `tau = Y theta = Y_b theta_b` with `theta_b = theta_b_std + beta theta_d`.
//!
//! The rank comes from the residual of each column against the columns chosen before it
//! (Gram-Schmidt, twice for stability): a column is independent when its residual exceeds
//! [`RANK_TOLERANCE`] of its own norm and the column itself is not negligible against the
//! largest. Rounding leaves residuals of about 1e-15; real dependencies across a thousand
//! states leave exactly that, and the smallest kept and the largest dropped ratio are reported
//! so that the gap is visible. The runtime's tests check the rank independently (the gap in
//! the singular values of W over other states).

use nalgebra::{DMatrix, DVector};

use agile_wrist_params::standard::STANDARD_PARAMETER_COUNT;

use crate::expr::graph::{Graph, NodeId};

/// A column is independent when its residual against the earlier chosen columns exceeds this
/// fraction of its own norm (and its norm exceeds this fraction of the largest column's).
pub const RANK_TOLERANCE: f64 = 1e-8;

/// Entries of beta smaller than this are exact zeros made inexact by rounding.
const BETA_ZERO: f64 = 1e-10;

/// The base parameters of a model (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// The standard parameters whose columns are the base columns, ascending.
    pub columns: Vec<usize>,
    /// Per base parameter j: `theta_b[j] = sum over (k, c) of c theta[k]`, starting with
    /// `(columns[j], 1.0)`, then the dependent parameters folded into it, ascending.
    pub combinations: Vec<Vec<(usize, f64)>>,
    /// Parameters that move nothing (zero columns): identifiable by no experiment.
    pub unidentifiable: Vec<usize>,
    /// The smallest residual ratio of a kept column (well above [`RANK_TOLERANCE`]).
    pub smallest_kept: f64,
    /// The largest residual ratio of a dropped, non-zero column (rounding level).
    pub largest_dropped: f64,
    /// Number of states stacked.
    pub states: usize,
}

impl BaseParameters {
    /// Number of base parameters (the rank of W).
    pub fn len(&self) -> usize {
        self.columns.len()
    }

    /// Whether there are none (a model that moves nothing).
    pub fn is_empty(&self) -> bool {
        self.columns.is_empty()
    }

    /// The base vector of the standard vector `theta`.
    ///
    /// # Panics
    /// If `theta` has fewer entries than the standard vector.
    pub fn base_vector(&self, theta: &[f64]) -> Vec<f64> {
        self.combinations
            .iter()
            .map(|c| {
                c.iter()
                    .map(|&(k, coefficient)| coefficient * theta[k])
                    .sum()
            })
            .collect()
    }
}

/// The base parameters of the stacked regressor `w` (rows: states times actuators, columns:
/// the standard parameters), from `states` states.
///
/// # Panics
/// If `w` does not have [`STANDARD_PARAMETER_COUNT`] columns.
pub fn base_parameters_of(w: &DMatrix<f64>, states: usize) -> BaseParameters {
    assert_eq!(
        w.ncols(),
        STANDARD_PARAMETER_COUNT,
        "one column per standard parameter"
    );
    let norms: Vec<f64> = (0..w.ncols()).map(|k| w.column(k).norm()).collect();
    let largest = norms.iter().fold(0.0_f64, |m, &x| m.max(x));
    let mut basis: Vec<DVector<f64>> = Vec::new();
    let mut columns = Vec::new();
    let mut unidentifiable = Vec::new();
    let (mut smallest_kept, mut largest_dropped) = (f64::INFINITY, 0.0_f64);
    for (k, &norm) in norms.iter().enumerate() {
        // (NaN-safe: a column that is not clearly non-zero counts as zero.)
        if norm.partial_cmp(&(RANK_TOLERANCE * largest)) != Some(core::cmp::Ordering::Greater) {
            unidentifiable.push(k);
            continue;
        }
        let mut residual: DVector<f64> = w.column(k).into_owned();
        for _ in 0..2 {
            for q in &basis {
                let along = q.dot(&residual);
                residual.axpy(-along, q, 1.0);
            }
        }
        let ratio = residual.norm() / norm;
        if ratio > RANK_TOLERANCE {
            smallest_kept = smallest_kept.min(ratio);
            basis.push(residual / (ratio * norm));
            columns.push(k);
        } else {
            largest_dropped = largest_dropped.max(ratio);
        }
    }
    let combinations = combinations(w, &columns, &unidentifiable);
    BaseParameters {
        columns,
        combinations,
        unidentifiable,
        smallest_kept,
        largest_dropped,
        states,
    }
}

/// `theta_b = theta_b_std + beta theta_d` with `W_d = W_b beta` by least squares (W_b has full
/// column rank by construction, so the solution is unique).
fn combinations(
    w: &DMatrix<f64>,
    columns: &[usize],
    unidentifiable: &[usize],
) -> Vec<Vec<(usize, f64)>> {
    let mut out: Vec<Vec<(usize, f64)>> = columns.iter().map(|&k| vec![(k, 1.0)]).collect();
    let dependent: Vec<usize> = (0..w.ncols())
        .filter(|k| !columns.contains(k) && !unidentifiable.contains(k))
        .collect();
    if columns.is_empty() || dependent.is_empty() {
        return out;
    }
    let w_b = w.select_columns(columns);
    let w_d = w.select_columns(&dependent);
    let svd = w_b.svd(true, true);
    let Ok(beta) = svd.solve(&w_d, 0.0) else {
        return out;
    };
    for (d, &k) in dependent.iter().enumerate() {
        let scale = beta.column(d).amax();
        for (j, entry) in out.iter_mut().enumerate() {
            let c = beta[(j, d)];
            if c.abs() > BETA_ZERO * scale.max(1.0) {
                entry.push((k, c));
            }
        }
    }
    out
}

/// Number of regular states the generator stacks to find the base parameters.
pub const BASE_STATES: usize = 300;

/// The regressor's nodes and the validity figures that tell a regular state.
pub(crate) struct RegressorNodes<'a> {
    /// Y, row-major (`3 x 72`).
    pub y: &'a [NodeId],
    /// Reach margins per leg.
    pub reach: [NodeId; 3],
    /// det Z per leg.
    pub det_z: [NodeId; 3],
    /// det K.
    pub det_k: NodeId,
}

/// Smallest |det Z| and |det K| of a state the analysis uses: well away from singularities,
/// where the regressor is well conditioned.
const REGULAR: f64 = 0.05;

/// The base parameters of the regressor `nodes` of `graph`, from [`BASE_STATES`] regular
/// states drawn deterministically (orientations within 1 rad of the home pose, rates within
/// 2 rad/s, accelerations within 10 rad/s^2, each kept only where every leg reaches with
/// `|det Z| > 0.05` and `|det K| > 0.05`). If no such state exists near the home pose (a robot
/// whose workspace lies elsewhere), every column that is not identically zero is kept: a
/// correct, if not minimal, base.
pub(crate) fn base_parameters(graph: &Graph, nodes: &RegressorNodes<'_>) -> BaseParameters {
    let mut rows: Vec<f64> = Vec::with_capacity(3 * BASE_STATES * STANDARD_PARAMETER_COUNT);
    let mut states = 0;
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    for _ in 0..100 * BASE_STATES {
        if states == BASE_STATES {
            break;
        }
        let (r, w, e) = random_state(&mut seed);
        // Arguments padded so that every entry point's inputs exist (the graph holds them
        // all); only the regressor's nodes are read.
        let pad = |v: &[f64]| -> Vec<f64> {
            let mut out = v.to_vec();
            out.resize(16, 0.0);
            out
        };
        let args = [pad(&r), pad(&w), pad(&e), pad(&[])];
        let Ok(values) = graph.try_eval(&args.iter().map(Vec::as_slice).collect::<Vec<_>>()) else {
            break;
        };
        let regular = nodes.reach.iter().all(|&n| values[n.index()] > 0.0)
            && nodes
                .det_z
                .iter()
                .all(|&n| values[n.index()].abs() > REGULAR)
            && values[nodes.det_k.index()].abs() > REGULAR;
        let y: Vec<f64> = nodes.y.iter().map(|&n| values[n.index()]).collect();
        if regular && y.iter().all(|x| x.is_finite()) {
            rows.extend(y);
            states += 1;
        }
    }
    if states == 0 {
        return structural(graph, nodes.y);
    }
    // Row-major 3-by-72 blocks, one per state.
    let w = DMatrix::from_row_slice(3 * states, STANDARD_PARAMETER_COUNT, &rows);
    base_parameters_of(&w, states)
}

/// Every column of Y that is not the constant 0, kept: the base when no state can be sampled.
fn structural(graph: &Graph, y: &[NodeId]) -> BaseParameters {
    let (columns, unidentifiable): (Vec<usize>, Vec<usize>) = (0..STANDARD_PARAMETER_COUNT)
        .partition(|&k| (0..3).any(|i| !graph.is_const(y[STANDARD_PARAMETER_COUNT * i + k], 0.0)));
    BaseParameters {
        combinations: columns.iter().map(|&k| vec![(k, 1.0)]).collect(),
        columns,
        unidentifiable,
        smallest_kept: f64::NAN,
        largest_dropped: f64::NAN,
        states: 0,
    }
}

/// A state (R row-major, w, e) from the generator `seed` (xorshift64*: deterministic, so the
/// generated code does not depend on the run).
fn random_state(seed: &mut u64) -> ([f64; 9], [f64; 3], [f64; 3]) {
    let mut uniform = |lo: f64, hi: f64| -> f64 {
        *seed ^= *seed >> 12;
        *seed ^= *seed << 25;
        *seed ^= *seed >> 27;
        let bits = seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        lo + (hi - lo) * (bits as f64 / (1u64 << 53) as f64)
    };
    let v = [0; 3].map(|_| uniform(-0.577, 0.577));
    let w = [0; 3].map(|_| uniform(-2.0, 2.0));
    let e = [0; 3].map(|_| uniform(-10.0, 10.0));
    (rotation(v), w, e)
}

/// `exp([v]x)`, row-major (Rodrigues), as R = a_P0 (a rotation either way).
fn rotation(v: [f64; 3]) -> [f64; 9] {
    let angle = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if angle == 0.0 {
        return [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    }
    let k = v.map(|x| x / angle);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        c + k[0] * k[0] * t,
        k[0] * k[1] * t - k[2] * s,
        k[0] * k[2] * t + k[1] * s,
        k[1] * k[0] * t + k[2] * s,
        c + k[1] * k[1] * t,
        k[1] * k[2] * t - k[0] * s,
        k[2] * k[0] * t - k[1] * s,
        k[2] * k[1] * t + k[0] * s,
        c + k[2] * k[2] * t,
    ]
}
