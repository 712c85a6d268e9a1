//! Physically consistent parameters: from an estimate of the base parameters and the robot
//! file as a prior, the standard parameters nearest the prior whose base combinations match
//! the estimate, with every body physically possible and every actuator term non-negative
//! (docs/model.md section 6, "Physically consistent parameters").
//!
//! **The constraint.** Every body turns about O, so its parameters are the first moment
//! `h = m c` and the inertia J about O (9 numbers); its mass m never appears alone, so it is a
//! free variable of its own, positive. A mass distribution rho over the body exists with these
//! moments iff the pseudo-inertia (Wensing, Kim, Slotine, RA-L 2017), the matrix of second
//! moments `integral [p; 1] [p; 1]^T rho dV` about O,
//!
//! ```text
//! P = [ S    h ]      S = (trace J / 2) I - J  (second moment about O, kg m^2)
//!     [ h^T  m ]
//! ```
//!
//! is positive semidefinite. (It gives J >= 0, the triangle inequality of the principal
//! moments, m > 0 and the parallel-axis bound `S - h h^T / m >= 0` at once: the checks of
//! `RobotParams::validate`.) Here P is compared in the normalised form `N = D P D`,
//! `D = diag(1/r, 1/r, 1/r, 1)` with r the link radius, so that all its entries are in kg, and
//! required to satisfy `N >= margin m_prior I`: strictly inside the cone, so that the result
//! passes `validate` (which wants J positive definite) with room for rounding.
//!
//! **The programme.** Variables x: the 72 standard parameters and the 7 masses. Objective:
//! `sum_k ((x_k - prior_k) / s_k)^2` with per-parameter scales s_k (a body of prior mass m:
//! `m` for its mass, `m r` for a first moment, `m r^2` for an inertia entry; an actuator:
//! its leg's proximal `m r^2` for I_a, `m_total |g| r` for f_c and the same per rad/s for f_v;
//! all times [`ConsistentOptions::prior_scale`]), plus, for a weighted match,
//! `sum_j ((theta_b(x)_j - estimate_j) / sigma_j)^2`; or, for an exact match, the equality
//! `theta_b(x) = estimate`. Constraints: `N_b(x) >= margin m_b I` for the 7 bodies (linear
//! matrix inequalities), `I_a, f_v, f_c >= 0`. A semidefinite programme.
//!
//! **How it is solved.** With `clarabel`, by outer approximation (Kelley's cutting planes):
//! each linear matrix inequality `N >= mu I` is the intersection of the half-spaces
//! `v^T N(x) v >= mu` over unit v, all linear in x. Clarabel solves the quadratic programme
//! with the cuts found so far (in variables scaled by s_k), then every body whose smallest
//! eigenvalue is below mu gets the cuts of its offending eigenvectors, until every smallest
//! eigenvalue is at least mu / 2 (the bodies are strictly positive definite). Why not
//! clarabel's own PSD cone: it needs the `sdp` feature, which links BLAS and LAPACK (a system
//! library or a Fortran build) into every binary of the workspace; 4x4 blocks converge in a few
//! dozen rounds of a small quadratic programme without them. The result is the SDP's optimum
//! to within the stopping tolerance.

use agile_wrist::params::standard::{
    body_from_parameters, Part, ACTUATOR_PARAMETER_COUNT, BODY_PARAMETER_COUNT,
    STANDARD_PARAMETER_COUNT,
};
use agile_wrist::{Leg, RobotParams};
use agile_wrist_codegen::ParamsError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use nalgebra::{DMatrix, Matrix4, SymmetricEigen, Vector4};

use crate::base::BaseParameters;

/// Number of bodies (proximal A-C, distal A-C, platform).
pub const BODIES: usize = 7;

/// Number of variables: the standard parameters and one mass per body.
const VARIABLES: usize = STANDARD_PARAMETER_COUNT + BODIES;

/// First actuator parameter in the standard vector.
const FIRST_ACTUATOR: usize = BODY_PARAMETER_COUNT * BODIES;

/// How the base combinations of the result must match the estimate.
#[derive(Clone, Debug, PartialEq)]
pub enum BaseMatch {
    /// Exactly: `theta_b(theta) = estimate` (fails if no consistent robot has them).
    Exact,
    /// In the least-squares sense, each base parameter weighted by the inverse of its standard
    /// deviation (the estimate's, e.g. from the weighted least squares of identification).
    Weighted(Vec<f64>),
}

/// The choices of [`consistent_parameters`].
#[derive(Clone, Debug, PartialEq)]
pub struct ConsistentOptions {
    /// The base match.
    pub base_match: BaseMatch,
    /// Prior standard deviation of every parameter, relative to its scale (module docs):
    /// 1 means "within the order of magnitude of the robot file".
    pub prior_scale: f64,
    /// Smallest eigenvalue of each normalised pseudo-inertia, relative to the body's prior
    /// mass (module docs).
    pub margin: f64,
    /// Most rounds of cuts.
    pub max_rounds: usize,
}

impl Default for ConsistentOptions {
    fn default() -> Self {
        Self {
            base_match: BaseMatch::Exact,
            prior_scale: 1.0,
            margin: 1e-6,
            max_rounds: 500,
        }
    }
}

/// The physically consistent parameters and how they were found.
#[derive(Clone, Debug, PartialEq)]
pub struct Consistent {
    /// The robot: the prior's geometry, per-leg links for every leg, the actuator terms.
    pub params: RobotParams,
    /// Its standard parameter vector.
    pub theta: Vec<f64>,
    /// The mass of each body \[kg\] (order of [`Part::BODIES`]).
    pub masses: [f64; BODIES],
    /// Its base vector (compare with the estimate).
    pub base: Vec<f64>,
    /// Smallest eigenvalue of each body's normalised pseudo-inertia N, over the body's prior
    /// mass: `margin` (or a little less) where the constraint is active.
    pub min_eigenvalues: [f64; BODIES],
    /// Rounds of cuts (quadratic programmes solved).
    pub rounds: usize,
    /// Cuts in the last programme.
    pub cuts: usize,
}

impl Consistent {
    /// The bodies whose pseudo-inertia constraint is active (smallest eigenvalue within a
    /// factor 10 of the margin).
    pub fn active(&self, margin: f64) -> Vec<Part> {
        Part::BODIES
            .into_iter()
            .zip(self.min_eigenvalues)
            .filter(|(_, l)| *l < 10.0 * margin)
            .map(|(p, _)| p)
            .collect()
    }
}

/// Why no consistent parameters came out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConsistentError {
    /// The prior robot is not valid.
    #[error("the prior robot is not valid: {0}")]
    Prior(ParamsError),
    /// The estimate (or its standard deviations) has the wrong length.
    #[error("{what} has {got} entries, the robot has {expected} base parameters")]
    Length {
        /// Which vector.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The number of base parameters.
        expected: usize,
    },
    /// An entry of the estimate is not finite, or a standard deviation not positive.
    #[error(
        "{what}[{index}] = {value} is not allowed (finite, and positive for a standard deviation)"
    )]
    BadEntry {
        /// Which vector.
        what: &'static str,
        /// The entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A prior scale or margin that is not positive and finite.
    #[error("{what} must be positive and finite, got {value}")]
    BadOption {
        /// The option.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// No consistent robot matches the estimate exactly.
    #[error("no physically consistent robot has exactly these base parameters (solver: {status}); match them weighted instead")]
    Infeasible {
        /// The solver's status.
        status: String,
    },
    /// The solver failed.
    #[error("the conic solver stopped with {status} in round {round}")]
    Solver {
        /// Its status.
        status: String,
        /// The round of cuts.
        round: usize,
    },
    /// The cuts did not reach the margin.
    #[error("the cutting planes did not converge in {rounds} rounds (smallest relative eigenvalue {worst:e})")]
    NotConverged {
        /// Rounds made.
        rounds: usize,
        /// The worst smallest eigenvalue, relative to its prior mass.
        worst: f64,
    },
    /// The result does not validate (a bug: the constraints imply validity).
    #[error("the consistent parameters do not validate: {0}")]
    Invalid(ParamsError),
}

/// The normalised pseudo-inertia N = D P D of a body with standard parameters `p` (9) and mass
/// `m`, D = diag(1/r, 1/r, 1/r, 1) (module docs). Linear in (p, m).
pub fn normalised_pseudo_inertia(p: &[f64], m: f64, r: f64) -> Matrix4<f64> {
    let (hx, hy, hz) = (p[0], p[1], p[2]);
    let (jxx, jxy, jxz, jyy, jyz, jzz) = (p[3], p[4], p[5], p[6], p[7], p[8]);
    let half = 0.5 * (jxx + jyy + jzz);
    let r2 = r * r;
    Matrix4::new(
        (half - jxx) / r2,
        -jxy / r2,
        -jxz / r2,
        hx / r,
        -jxy / r2,
        (half - jyy) / r2,
        -jyz / r2,
        hy / r,
        -jxz / r2,
        -jyz / r2,
        (half - jzz) / r2,
        hz / r,
        hx / r,
        hy / r,
        hz / r,
        m,
    )
}

/// The normalised pseudo-inertia of body `b` at the variables `x`.
fn body_matrix(x: &[f64], b: usize, r: f64) -> Matrix4<f64> {
    let k = BODY_PARAMETER_COUNT * b;
    normalised_pseudo_inertia(
        &x[k..k + BODY_PARAMETER_COUNT],
        x[STANDARD_PARAMETER_COUNT + b],
        r,
    )
}

/// The cut `v^T N_b(x) v >= bound` as a row of coefficients over the variables.
fn cut(b: usize, v: &Vector4<f64>, r: f64) -> Vec<(usize, f64)> {
    let mut row = Vec::with_capacity(BODY_PARAMETER_COUNT + 1);
    let mut unit = [0.0; BODY_PARAMETER_COUNT];
    for i in 0..BODY_PARAMETER_COUNT {
        unit[i] = 1.0;
        let n = normalised_pseudo_inertia(&unit, 0.0, r);
        unit[i] = 0.0;
        row.push((BODY_PARAMETER_COUNT * b + i, (v.transpose() * n * v)[0]));
    }
    row.push((STANDARD_PARAMETER_COUNT + b, v[3] * v[3]));
    row
}

/// Smallest eigenvalue and eigenvectors below `bound` of a symmetric 4x4 matrix.
fn offending(n: Matrix4<f64>, bound: f64) -> (f64, Vec<Vector4<f64>>) {
    let eig = SymmetricEigen::new(n);
    let smallest = eig.eigenvalues.min();
    let vectors = (0..4)
        .filter(|&i| eig.eigenvalues[i] < bound)
        .map(|i| eig.eigenvectors.column(i).into_owned())
        .collect();
    (smallest, vectors)
}

/// The body masses of `params` in the order of [`Part::BODIES`].
fn prior_masses(params: &RobotParams) -> [f64; BODIES] {
    Part::BODIES.map(|p| params.body(p).mass)
}

/// The per-variable scales s_k of the prior distance (module docs), before `prior_scale`.
fn scales(params: &RobotParams) -> Vec<f64> {
    let r = params.r;
    let masses = prior_masses(params);
    let mut s = Vec::with_capacity(VARIABLES);
    for m in masses {
        s.extend([m * r; 3]);
        s.extend([m * r * r; 6]);
    }
    let total: f64 = masses.iter().sum();
    let g = params.gravity.iter().map(|x| x * x).sum::<f64>().sqrt();
    let g = if g > 0.0 { g } else { 9.81 };
    for leg in Leg::ALL {
        let m = params.proximal_of(leg).mass;
        s.extend([m * r * r, total * g * r, total * g * r]);
    }
    s.extend(masses);
    s
}

/// The combination matrix A (base parameters by standard parameters): `theta_b = A theta`.
fn combination_matrix(base: &BaseParameters) -> DMatrix<f64> {
    let mut a = DMatrix::zeros(base.len(), STANDARD_PARAMETER_COUNT);
    for (j, terms) in base.combinations.iter().enumerate() {
        for &(k, c) in terms {
            a[(j, k)] += c;
        }
    }
    a
}

fn check_inputs(
    base: &BaseParameters,
    estimate: &[f64],
    options: &ConsistentOptions,
) -> Result<(), ConsistentError> {
    let expected = base.len();
    let mut vectors = vec![("the base estimate", estimate, false)];
    if let BaseMatch::Weighted(sd) = &options.base_match {
        vectors.push(("the standard deviations", sd.as_slice(), true));
    }
    for (what, v, positive) in vectors {
        if v.len() != expected {
            return Err(ConsistentError::Length {
                what,
                got: v.len(),
                expected,
            });
        }
        if let Some((index, &value)) = v
            .iter()
            .enumerate()
            .find(|(_, x)| !x.is_finite() || (positive && **x <= 0.0))
        {
            return Err(ConsistentError::BadEntry { what, index, value });
        }
    }
    for (what, value) in [
        ("prior_scale", options.prior_scale),
        ("margin", options.margin),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ConsistentError::BadOption { what, value });
        }
    }
    Ok(())
}

/// The physically consistent parameters nearest `prior` whose base combinations (`base`, the
/// base parameters of `prior`'s geometry) match `estimate` (module docs).
///
/// # Errors
/// Bad inputs; [`ConsistentError::Infeasible`] for an exact match that no consistent robot
/// has; a solver failure or no convergence.
pub fn consistent_parameters(
    prior: &RobotParams,
    base: &BaseParameters,
    estimate: &[f64],
    options: &ConsistentOptions,
) -> Result<Consistent, ConsistentError> {
    prior.validate().map_err(ConsistentError::Prior)?;
    check_inputs(base, estimate, options)?;
    let r = prior.r;
    let masses = prior_masses(prior);
    let mut p0 = prior.standard_vector();
    p0.extend(masses);
    let s: Vec<f64> = scales(prior)
        .into_iter()
        .map(|x| x * options.prior_scale)
        .collect();
    let a = combination_matrix(base);
    let bounds: Vec<f64> = masses.iter().map(|m| options.margin * m).collect();

    // Initial cuts: every eigenvector of every body's pseudo-inertia at the prior.
    let mut cuts: Vec<(Vec<(usize, f64)>, f64)> = Vec::new();
    for (b, &bound) in bounds.iter().enumerate() {
        let eig = SymmetricEigen::new(body_matrix(&p0, b, r));
        for i in 0..4 {
            cuts.push((cut(b, &eig.eigenvectors.column(i).into_owned(), r), bound));
        }
    }
    for round in 1..=options.max_rounds {
        let x = solve_round(&p0, &s, &a, estimate, &options.base_match, &cuts, round)?;
        let mut worst = f64::INFINITY;
        let mut smallest = [0.0; BODIES];
        let mut converged = true;
        for (b, &bound) in bounds.iter().enumerate() {
            let (lambda, vectors) = offending(body_matrix(&x, b, r), bound);
            smallest[b] = lambda / masses[b];
            worst = worst.min(smallest[b]);
            if lambda < 0.5 * bound {
                converged = false;
            }
            if lambda < bound {
                for v in vectors {
                    cuts.push((cut(b, &v, r), bound));
                }
            }
        }
        if converged {
            return finish(prior, base, &x, smallest, round, cuts.len());
        }
        if round == options.max_rounds {
            return Err(ConsistentError::NotConverged {
                rounds: round,
                worst,
            });
        }
    }
    Err(ConsistentError::NotConverged {
        rounds: 0,
        worst: f64::NAN,
    })
}

/// One quadratic programme with the cuts so far, in the scaled variables
/// `y = (x - prior) / s`; returns x.
fn solve_round(
    p0: &[f64],
    s: &[f64],
    a: &DMatrix<f64>,
    estimate: &[f64],
    base_match: &BaseMatch,
    cuts: &[(Vec<(usize, f64)>, f64)],
    round: usize,
) -> Result<Vec<f64>, ConsistentError> {
    let n = VARIABLES;
    let nb = a.nrows();
    // A S (base rows, over the standard parameters only) and e - A p.
    let mut a_s = DMatrix::zeros(nb, n);
    for j in 0..nb {
        for k in 0..STANDARD_PARAMETER_COUNT {
            a_s[(j, k)] = a[(j, k)] * s[k];
        }
    }
    let residual: Vec<f64> = (0..nb)
        .map(|j| {
            estimate[j]
                - (0..STANDARD_PARAMETER_COUNT)
                    .map(|k| a[(j, k)] * p0[k])
                    .sum::<f64>()
        })
        .collect();
    // Objective: |y|^2 (+ |W (A S y - residual)|^2), times 1/2 in clarabel's form.
    let mut hessian = DMatrix::<f64>::identity(n, n) * 2.0;
    let mut q = vec![0.0; n];
    if let BaseMatch::Weighted(sd) = base_match {
        for j in 0..nb {
            let w = 1.0 / (sd[j] * sd[j]);
            for k in 0..n {
                q[k] -= 2.0 * w * a_s[(j, k)] * residual[j];
                for l in 0..n {
                    hessian[(k, l)] += 2.0 * w * a_s[(j, k)] * a_s[(j, l)];
                }
            }
        }
    }
    let upper: Vec<Vec<f64>> = (0..n)
        .map(|k| {
            (0..n)
                .map(|l| if l >= k { hessian[(k, l)] } else { 0.0 })
                .collect()
        })
        .collect();
    // Constraints A_c y + slack = b_c: equalities first, then the inequalities.
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rhs: Vec<f64> = Vec::new();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
    if *base_match == BaseMatch::Exact {
        for (j, &value) in residual.iter().enumerate() {
            rows.push(a_s.row(j).iter().copied().collect());
            rhs.push(value);
        }
        cones.push(ZeroConeT(nb));
    }
    let first_inequality = rows.len();
    // Actuator terms >= 0: -s_k y_k <= p_k.
    for k in FIRST_ACTUATOR..FIRST_ACTUATOR + 3 * ACTUATOR_PARAMETER_COUNT {
        let mut row = vec![0.0; n];
        row[k] = -s[k];
        rows.push(row);
        rhs.push(p0[k]);
    }
    // Cuts c^T x >= bound: -c^T S y <= c^T p - bound.
    for (coefficients, bound) in cuts {
        let mut row = vec![0.0; n];
        let mut at_prior = 0.0;
        for &(k, c) in coefficients {
            row[k] = -c * s[k];
            at_prior += c * p0[k];
        }
        rows.push(row);
        rhs.push(at_prior - bound);
    }
    cones.push(NonnegativeConeT(rows.len() - first_inequality));
    let p = CscMatrix::from(upper.iter());
    let a_c = CscMatrix::from(rows.iter());
    let settings = DefaultSettings {
        verbose: false,
        // The variables are scaled to about 1: 1e-11 leaves the parameters exact to about
        // 1e-10 of their scales.
        tol_gap_abs: 1e-11,
        tol_gap_rel: 1e-11,
        tol_feas: 1e-11,
        max_iter: 400,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a_c, &rhs, &cones, settings).map_err(|e| {
        ConsistentError::Solver {
            status: format!("{e:?}"),
            round,
        }
    })?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(ConsistentError::Infeasible {
                status: format!("{:?}", solver.solution.status),
            })
        }
        // Equalities that the cuts leave (nearly) no room for: the interior-point method
        // stalls instead of certifying infeasibility (seen: InsufficientProgress).
        status if *base_match == BaseMatch::Exact && round > 1 => {
            return Err(ConsistentError::Infeasible {
                status: format!("{status:?}, with the equalities nearly infeasible"),
            })
        }
        status => {
            return Err(ConsistentError::Solver {
                status: format!("{status:?}"),
                round,
            })
        }
    }
    Ok(solver
        .solution
        .x
        .iter()
        .zip(p0.iter().zip(s))
        .map(|(y, (p, s))| p + s * y)
        .collect())
}

/// The robot of the variables `x`: every leg gets links of its own.
fn finish(
    prior: &RobotParams,
    base: &BaseParameters,
    x: &[f64],
    min_eigenvalues: [f64; BODIES],
    rounds: usize,
    cuts: usize,
) -> Result<Consistent, ConsistentError> {
    let mut theta = x[..STANDARD_PARAMETER_COUNT].to_vec();
    // The solver meets `>= 0` to its tolerance: a friction of -1e-15 is a zero.
    for value in &mut theta[FIRST_ACTUATOR..] {
        *value = value.max(0.0);
    }
    let masses: [f64; BODIES] = core::array::from_fn(|b| x[STANDARD_PARAMETER_COUNT + b]);
    let mut params = prior.with_standard_vector(&theta);
    for (b, part) in Part::BODIES.into_iter().enumerate() {
        let k = BODY_PARAMETER_COUNT * b;
        let chunk: [f64; BODY_PARAMETER_COUNT] = core::array::from_fn(|i| theta[k + i]);
        let body = body_from_parameters(&chunk, masses[b]);
        match part {
            Part::Proximal(leg) => params.legs[leg.index()].proximal = Some(body),
            Part::Distal(leg) => params.legs[leg.index()].distal = Some(body),
            Part::Platform => params.platform = body,
            Part::Actuator(_) => unreachable!("not a body"),
        }
    }
    params.name = format!("{} (identified)", prior.name);
    params.validate().map_err(ConsistentError::Invalid)?;
    let theta = params.standard_vector();
    Ok(Consistent {
        base: base.base_vector(&theta),
        params,
        theta,
        masses,
        min_eigenvalues,
        rounds,
        cuts,
    })
}

/// What the consistency step costs in fit: the RMS over the rows of `y_b` (a stacked base
/// regressor, one row per sample and actuator) of the torque difference
/// `Y_b (theta_b_consistent - theta_b_estimate)` \[N m\].
///
/// # Panics
/// If the lengths do not match the columns of `y_b`.
pub fn fit_cost(y_b: &DMatrix<f64>, consistent: &[f64], estimate: &[f64]) -> f64 {
    assert_eq!(consistent.len(), y_b.ncols(), "one value per column");
    assert_eq!(estimate.len(), y_b.ncols(), "one value per column");
    if y_b.nrows() == 0 {
        return 0.0;
    }
    let d = nalgebra::DVector::from_iterator(
        consistent.len(),
        consistent.iter().zip(estimate).map(|(c, e)| c - e),
    );
    (y_b * d).norm() / (y_b.nrows() as f64).sqrt()
}
