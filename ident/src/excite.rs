//! Excitation trajectories for identification: a periodic motion whose stacked base regressor
//! is as well conditioned as the optimiser can make it, while the wrist stays well inside its
//! workspace and within its rate and acceleration limits (docs/model.md section 6, "Base
//! parameters"; `agile-wrist excite`).
//!
//! **The trajectory.** Each Euler angle of docs/model.md section 3 is a finite Fourier series
//! of period T (the duration), N harmonics, `w = 2 pi / T`:
//!
//! ```text
//! alpha_k(t) = sum_{l=1..N} a_kl sin(l w t) + b_kl (cos(l w t) - 1)
//! ```
//!
//! The offset `-sum b_kl` is chosen so that alpha(0) = 0 (the home pose), and the first
//! harmonic's coefficients are fixed by the others so that the rate and the acceleration
//! vanish at t = 0: `a_k1 = -sum_{l>=2} l a_kl`, `b_k1 = -sum_{l>=2} l^2 b_kl`. So the motion
//! starts and ends at rest at home and can be repeated period after period: 6 (N - 1) free
//! coefficients.
//!
//! **The criterion.** The condition number of the base regressor Y_b stacked over the samples
//! (3 rows per sample), its columns scaled to unit norm: `cond(W D^-1)`, D the column norms.
//! The scaling makes it independent of the units of the base parameters (kg m against N m
//! s/rad) and is the best diagonal scaling to within a factor sqrt(n) (van der Sluis); it is
//! what the least squares of identification sees after equilibration.
//!
//! **The constraints**, at every sample: each leg's reach margin `rho^2 - D^2` and `|det Z|`
//! above their minimums, the inverse condition number of K above its minimum, the tilt of the
//! platform axis (angle between z_P and z0) below its maximum, every actuator rate and
//! acceleration within its limit. During the optimisation they enter as penalties on a grid of
//! [`ExcitationSpec::grid`] samples per period with limits tightened by 5 % (the margin for
//! what happens between grid points); the final trajectory is checked at 1 kHz against the
//! limits themselves ([`ExcitationError::Violated`] otherwise).
//!
//! **The optimiser**: `argmin`'s Nelder-Mead on `ln cond + penalty`, restarted from its best
//! point with a fresh simplex [`ExcitationSpec::restarts`] times (a restart undoes a collapsed
//! simplex), deterministic.

use std::time::{Duration, Instant};

use agile_wrist::{ModelError, PlatformMotion, RobotParams};
use argmin::core::{CostFunction, Executor, State};
use argmin::solver::neldermead::NelderMead;
use nalgebra::{DMatrix, Matrix3};

/// Sampling rate of the written trajectory \[Hz\].
pub const SAMPLE_RATE: f64 = 1000.0;

/// What trajectory to design (module docs). Angles in radians.
#[derive(Clone, Debug, PartialEq)]
pub struct ExcitationSpec {
    /// Period T \[s\].
    pub duration: f64,
    /// Harmonics N per Euler angle, at least 2.
    pub harmonics: usize,
    /// Largest tilt of the platform axis from z0 \[rad\].
    pub max_tilt: f64,
    /// Largest |omega10| of every actuator \[rad/s\].
    pub max_rate: f64,
    /// Largest |epsilon10| of every actuator \[rad/s^2\].
    pub max_acceleration: f64,
    /// Smallest inverse condition number of K.
    pub min_inv_cond: f64,
    /// Smallest reach margin rho^2 - D^2 of every leg.
    pub min_reach: f64,
    /// Smallest |det Z| of every leg.
    pub min_det_z: f64,
    /// Samples per period of the optimisation grid.
    pub grid: usize,
    /// Nelder-Mead iterations per run.
    pub iterations: u64,
    /// Runs after the first, each from the best point so far.
    pub restarts: usize,
}

impl Default for ExcitationSpec {
    fn default() -> Self {
        Self {
            duration: 10.0,
            harmonics: 5,
            max_tilt: 30f64.to_radians(),
            max_rate: 3.0,
            max_acceleration: 30.0,
            min_inv_cond: 0.3,
            min_reach: 0.05,
            min_det_z: 0.1,
            grid: 200,
            iterations: 1000,
            restarts: 2,
        }
    }
}

/// Why no excitation came out.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExcitationError {
    /// A setting out of its range.
    #[error("{what} must be {allowed}, got {value}")]
    BadSpec {
        /// The setting.
        what: &'static str,
        /// Its value.
        value: f64,
        /// Its range.
        allowed: &'static str,
    },
    /// No feasible starting point (the limits leave no room to move).
    #[error("no small motion about the home pose meets the limits: {0}")]
    NoStart(String),
    /// The optimised trajectory breaks a limit between the grid points.
    #[error("the optimised trajectory breaks a limit at t = {t} s: {what}; try a finer --grid or looser limits")]
    Violated {
        /// Time \[s\].
        t: f64,
        /// What.
        what: String,
    },
    /// The model failed (unreachable, singular) on the written samples.
    #[error("the model failed at t = {t} s: {source}")]
    Model {
        /// Time \[s\].
        t: f64,
        /// Its error.
        source: ModelError,
    },
    /// The optimiser failed.
    #[error("the optimiser failed: {0}")]
    Optimiser(String),
}

/// The Fourier trajectory of the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct FourierTrajectory {
    /// Period T \[s\].
    pub period: f64,
    /// `a[k][l]`: sine coefficient of Euler angle k, harmonic l + 1 \[rad\].
    pub a: Vec<[f64; 3]>,
    /// `b[k][l]`: cosine coefficient, harmonic l + 1 \[rad\].
    pub b: Vec<[f64; 3]>,
}

impl FourierTrajectory {
    /// From the free coefficients (harmonics 2..N: per harmonic a_1..3 then b_1..3).
    pub fn from_free(period: f64, harmonics: usize, free: &[f64]) -> Self {
        let mut a = vec![[0.0; 3]; harmonics];
        let mut b = vec![[0.0; 3]; harmonics];
        for l in 1..harmonics {
            for k in 0..3 {
                a[l][k] = free[6 * (l - 1) + k];
                b[l][k] = free[6 * (l - 1) + 3 + k];
            }
        }
        for k in 0..3 {
            a[0][k] = -(1..harmonics)
                .map(|l| (l + 1) as f64 * a[l][k])
                .sum::<f64>();
            b[0][k] = -(1..harmonics)
                .map(|l| ((l + 1) * (l + 1)) as f64 * b[l][k])
                .sum::<f64>();
        }
        Self { period, a, b }
    }

    /// Euler angles \[rad\] and their first and second derivatives at t.
    pub fn euler(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let w = 2.0 * core::f64::consts::PI / self.period;
        let (mut q, mut qd, mut qdd) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for (l, (a, b)) in self.a.iter().zip(&self.b).enumerate() {
            let lw = (l + 1) as f64 * w;
            let (s, c) = (lw * t).sin_cos();
            for k in 0..3 {
                q[k] += a[k] * s + b[k] * (c - 1.0);
                qd[k] += lw * (a[k] * c - b[k] * s);
                qdd[k] -= lw * lw * (a[k] * s + b[k] * c);
            }
        }
        (q, qd, qdd)
    }

    /// The platform motion at t.
    pub fn motion(&self, t: f64) -> PlatformMotion {
        let (q, qd, qdd) = self.euler(t);
        PlatformMotion::from_euler(q, qd, qdd)
    }
}

/// What the wrist does at one state, for the criterion and the constraints.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Actuated angles phi10 \[rad\].
    pub phi10: [f64; 3],
    /// Actuator rates omega10 \[rad/s\].
    pub omega10: [f64; 3],
    /// Actuator accelerations epsilon10 \[rad/s^2\].
    pub epsilon10: [f64; 3],
    /// Reach margins rho^2 - D^2.
    pub reach: [f64; 3],
    /// det Z per leg.
    pub det_z: [f64; 3],
    /// Inverse condition number of K.
    pub inv_cond: f64,
    /// Tilt of the platform axis from z0 \[rad\].
    pub tilt: f64,
    /// The base regressor, row-major (3 rows, one column per base parameter).
    pub y_b: Vec<f64>,
}

/// Evaluates the model at a state: the generated code for the example robot, the reference
/// for any other.
#[derive(Clone, Debug)]
// (One evaluator per design: the size of the reference's robot does not matter.)
#[allow(clippy::large_enum_variant)]
pub enum Evaluator {
    /// The generated code of the example robot (`agile_wrist_generated`).
    Generated,
    /// The reference, with the base columns of the robot's regressor.
    Reference {
        /// The robot.
        params: RobotParams,
        /// The base columns (standard parameter indices).
        columns: Vec<usize>,
    },
}

/// Inverse condition number sigma_min / sigma_max of a 3x3 matrix.
fn inverse_condition(k: &Matrix3<f64>) -> f64 {
    let s = k.singular_values();
    s.min() / s.max()
}

impl Evaluator {
    /// The evaluator for `params`: generated when it is the example robot (its name aside).
    ///
    /// # Errors
    /// The robot's validation error (for its base parameters).
    pub fn for_robot(params: &RobotParams) -> Result<Self, agile_wrist_codegen::ParamsError> {
        let example = RobotParams::agile_wrist();
        let renamed = RobotParams {
            name: example.name.clone(),
            ..params.clone()
        };
        if renamed == example {
            return Ok(Evaluator::Generated);
        }
        let base = crate::base::base_parameters(params)?;
        Ok(Evaluator::Reference {
            params: params.clone(),
            columns: base.columns,
        })
    }

    /// Number of base parameters.
    pub fn base_parameters(&self) -> usize {
        match self {
            Evaluator::Generated => agile_wrist_generated::BASE_PARAMETERS,
            Evaluator::Reference { columns, .. } => columns.len(),
        }
    }

    /// The point at `motion` (the generated code does not refuse an unreachable state: its
    /// figures, or NaN, say so).
    ///
    /// # Errors
    /// The reference's refusal of an unreachable or singular state.
    pub fn point(&self, motion: &PlatformMotion) -> Result<Point, ModelError> {
        let tilt = motion.r[(2, 2)].clamp(-1.0, 1.0).acos();
        match self {
            Evaluator::Generated => {
                let r = agile_wrist::generated::row_major(&motion.r);
                let (w, e) = (motion.w.into(), motion.e.into());
                let kin = agile_wrist_generated::kinematics(&r, &w, &e);
                let jac = agile_wrist_generated::jacobian(&r);
                let y = agile_wrist_generated::regressor_base(&r, &w, &e);
                Ok(Point {
                    phi10: kin.phi10,
                    omega10: kin.omega10,
                    epsilon10: kin.epsilon10,
                    reach: kin.validity.reach,
                    det_z: kin.validity.det_z,
                    inv_cond: jac.inverse_condition,
                    tilt,
                    y_b: y.y.to_vec(),
                })
            }
            Evaluator::Reference { params, columns } => {
                let kin = agile_wrist::reference::kinematics(params, motion)?;
                let y = agile_wrist::reference::regressor(params, motion)?;
                let mut y_b = Vec::with_capacity(3 * columns.len());
                for i in 0..3 {
                    y_b.extend(columns.iter().map(|&c| y[(i, c)]));
                }
                Ok(Point {
                    phi10: kin.positions.legs.map(|l| l.phi10),
                    omega10: kin.legs.map(|l| l.omega[0]),
                    epsilon10: kin.legs.map(|l| l.epsilon[0]),
                    reach: kin.positions.legs.map(|l| l.reach),
                    det_z: kin.legs.map(|l| l.det_z),
                    inv_cond: inverse_condition(&kin.k_matrix),
                    tilt,
                    y_b,
                })
            }
        }
    }
}

/// The first limit `point` breaks (with `slack` < 1 tightening every limit), as text.
pub fn violation(spec: &ExcitationSpec, point: &Point, slack: f64) -> Option<String> {
    penalties(spec, point, slack)
        .into_iter()
        .find(|(_, excess)| *excess > 0.0)
        .map(|(what, _)| what)
}

/// Every limit at `point` with its relative excess (positive: broken).
fn penalties(spec: &ExcitationSpec, point: &Point, slack: f64) -> Vec<(String, f64)> {
    let tight = |limit: f64| limit * slack;
    let loose = |limit: f64| limit / slack;
    let mut out = Vec::with_capacity(16);
    for i in 0..3 {
        let leg = ["A", "B", "C"][i];
        out.push((
            format!(
                "leg {leg} reach margin {} below {}",
                point.reach[i], spec.min_reach
            ),
            (loose(spec.min_reach) - point.reach[i]) / spec.min_reach,
        ));
        out.push((
            format!(
                "leg {leg} |det Z| {} below {}",
                point.det_z[i].abs(),
                spec.min_det_z
            ),
            (loose(spec.min_det_z) - point.det_z[i].abs()) / spec.min_det_z,
        ));
        out.push((
            format!(
                "actuator {leg} rate {} rad/s beyond {}",
                point.omega10[i], spec.max_rate
            ),
            (point.omega10[i].abs() - tight(spec.max_rate)) / spec.max_rate,
        ));
        out.push((
            format!(
                "actuator {leg} acceleration {} rad/s^2 beyond {}",
                point.epsilon10[i], spec.max_acceleration
            ),
            (point.epsilon10[i].abs() - tight(spec.max_acceleration)) / spec.max_acceleration,
        ));
    }
    out.push((
        format!(
            "inverse condition number of K {} below {}",
            point.inv_cond, spec.min_inv_cond
        ),
        (loose(spec.min_inv_cond) - point.inv_cond) / spec.min_inv_cond,
    ));
    out.push((
        format!("tilt {} rad beyond {}", point.tilt, spec.max_tilt),
        (point.tilt - tight(spec.max_tilt)) / spec.max_tilt,
    ));
    // NaN (the generated code out of reach) counts as broken.
    for (_, excess) in &mut out {
        if excess.is_nan() {
            *excess = 1.0;
        }
    }
    out
}

/// The condition number of the stacked base regressor `w` (rows: samples times actuators),
/// its columns scaled to unit norm (module docs), from its singular values. Infinite when a
/// column is zero or the matrix is rank deficient, NaN for non-finite entries.
pub fn condition_number(w: &DMatrix<f64>) -> f64 {
    let mut scaled = w.clone();
    for mut column in scaled.column_iter_mut() {
        let norm = column.norm();
        if norm == 0.0 {
            return f64::INFINITY;
        }
        column /= norm;
    }
    let s = scaled.singular_values();
    s.max() / s.min()
}

/// The condition number from the Gram matrix of the column-scaled regressor (the
/// optimisation's fast form: its eigenvalues are the squared singular values).
fn condition_from_gram(gram: &DMatrix<f64>) -> f64 {
    let n = gram.nrows();
    let d: Vec<f64> = (0..n).map(|j| gram[(j, j)].sqrt()).collect();
    if d.iter()
        .any(|x| x.partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater))
    {
        return f64::INFINITY;
    }
    let scaled = DMatrix::from_fn(n, n, |i, j| gram[(i, j)] / (d[i] * d[j]));
    let eig = scaled.symmetric_eigenvalues();
    let (lo, hi) = (eig.min(), eig.max());
    if lo <= 0.0 {
        return f64::INFINITY;
    }
    (hi / lo).sqrt()
}

/// The optimisation problem: the cost of free coefficients.
struct Problem<'a> {
    spec: &'a ExcitationSpec,
    evaluator: &'a Evaluator,
    /// Evaluations so far (shared by the runs).
    count: &'a std::cell::Cell<u64>,
}

/// Penalty weight per unit of squared relative excess, summed over the grid.
const PENALTY: f64 = 1000.0;

impl Problem<'_> {
    /// `ln cond + penalty` (and the penalty alone).
    fn evaluate(&self, free: &[f64]) -> (f64, f64) {
        self.count.set(self.count.get() + 1);
        let spec = self.spec;
        let trajectory = FourierTrajectory::from_free(spec.duration, spec.harmonics, free);
        let nb = self.evaluator.base_parameters();
        let mut gram = DMatrix::<f64>::zeros(nb, nb);
        let mut penalty = 0.0;
        for s in 0..spec.grid {
            let t = spec.duration * s as f64 / spec.grid as f64;
            let Ok(point) = self.evaluator.point(&trajectory.motion(t)) else {
                penalty += PENALTY;
                continue;
            };
            for (_, excess) in penalties(spec, &point, 0.95) {
                if excess > 0.0 {
                    penalty += PENALTY * (excess + excess * excess);
                }
            }
            if point.y_b.iter().all(|x| x.is_finite()) {
                accumulate_gram(&mut gram, &point.y_b, nb);
            }
        }
        let cond = condition_from_gram(&gram);
        let cost = if cond.is_finite() { cond.ln() } else { 50.0 };
        (cost + penalty, penalty)
    }
}

/// Adds `Y^T Y` of one sample's base regressor (3 rows, row-major) to `gram`.
fn accumulate_gram(gram: &mut DMatrix<f64>, y: &[f64], nb: usize) {
    for row in y.chunks_exact(nb) {
        for j in 0..nb {
            let yj = row[j];
            if yj == 0.0 {
                continue;
            }
            for k in 0..nb {
                gram[(j, k)] += yj * row[k];
            }
        }
    }
}

impl CostFunction for Problem<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, free: &Self::Param) -> Result<f64, argmin::core::Error> {
        Ok(self.evaluate(free).0)
    }
}

/// One sample of the written trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct ExcitationSample {
    /// Time \[s\].
    pub t: f64,
    /// The platform motion.
    pub motion: PlatformMotion,
    /// What the wrist does.
    pub point: Point,
}

/// The designed excitation.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// The trajectory.
    pub trajectory: FourierTrajectory,
    /// Its samples at [`SAMPLE_RATE`], both ends included.
    pub samples: Vec<ExcitationSample>,
    /// Condition number of the column-scaled stacked base regressor over `samples`.
    pub condition_number: f64,
    /// The same for the starting point of the optimisation (over its grid).
    pub start_condition_number: f64,
    /// Cost evaluations made.
    pub evaluations: u64,
    /// Wall time of the optimisation.
    pub elapsed: Duration,
}

fn check_spec(spec: &ExcitationSpec) -> Result<(), ExcitationError> {
    let positive = "positive and finite";
    for (what, value) in [
        ("duration", spec.duration),
        ("max_rate", spec.max_rate),
        ("max_acceleration", spec.max_acceleration),
        ("min_reach", spec.min_reach),
        ("min_det_z", spec.min_det_z),
    ] {
        if !(value.is_finite() && value > 0.0) {
            return Err(ExcitationError::BadSpec {
                what,
                value,
                allowed: positive,
            });
        }
    }
    let checks = [
        (
            "max_tilt",
            spec.max_tilt,
            spec.max_tilt > 0.0 && spec.max_tilt < core::f64::consts::PI,
            "in (0, pi) rad",
        ),
        (
            "min_inv_cond",
            spec.min_inv_cond,
            spec.min_inv_cond > 0.0 && spec.min_inv_cond < 1.0,
            "in (0, 1)",
        ),
        (
            "harmonics",
            spec.harmonics as f64,
            (2..=20).contains(&spec.harmonics),
            "2 to 20",
        ),
        (
            "grid",
            spec.grid as f64,
            spec.grid >= 4 * spec.harmonics && spec.grid <= 100_000,
            "at least 4 per harmonic and at most 100000",
        ),
        (
            "duration (samples)",
            spec.duration,
            spec.duration * SAMPLE_RATE <= 1e7 && spec.duration * SAMPLE_RATE >= 10.0,
            "10 ms to 10^4 s",
        ),
    ];
    for (what, value, ok, allowed) in checks {
        if !ok {
            return Err(ExcitationError::BadSpec {
                what,
                value,
                allowed,
            });
        }
    }
    Ok(())
}

/// The deterministic starting coefficients: harmonic l gets `scale / l^2` with signs and
/// phases that differ per angle, halved until the grid meets every limit.
fn start(problem: &Problem<'_>) -> Result<Vec<f64>, ExcitationError> {
    let n = 6 * (problem.spec.harmonics - 1);
    let pattern: Vec<f64> = (0..n)
        .map(|i| {
            let l = (i / 6 + 2) as f64;
            ((i as f64 + 1.0) * 2.399_963).sin() / (l * l)
        })
        .collect();
    let mut scale = problem.spec.max_tilt;
    for _ in 0..40 {
        let free: Vec<f64> = pattern.iter().map(|p| scale * p).collect();
        if problem.evaluate(&free).1 == 0.0 {
            return Ok(free);
        }
        scale *= 0.5;
    }
    let free: Vec<f64> = pattern.iter().map(|p| scale * p).collect();
    let trajectory =
        FourierTrajectory::from_free(problem.spec.duration, problem.spec.harmonics, &free);
    let what = (0..problem.spec.grid)
        .filter_map(|s| {
            let t = problem.spec.duration * s as f64 / problem.spec.grid as f64;
            problem
                .evaluator
                .point(&trajectory.motion(t))
                .ok()
                .and_then(|p| violation(problem.spec, &p, 0.95))
        })
        .next()
        .unwrap_or_else(|| "the model fails near home".to_string());
    Err(ExcitationError::NoStart(what))
}

/// `free` itself when the grid meets every limit, else `free` scaled down (by 1 % at a time,
/// at most to a half) until it does: the optimiser's best point may lie just outside the
/// limits, where the penalty is small. Returns the cost and the point.
fn repair(problem: &Problem<'_>, free: &[f64]) -> Option<(f64, Vec<f64>)> {
    let mut x = free.to_vec();
    for _ in 0..70 {
        let (cost, penalty) = problem.evaluate(&x);
        if penalty == 0.0 {
            return Some((cost, x));
        }
        x.iter_mut().for_each(|v| *v *= 0.99);
    }
    None
}

/// A simplex about `x`: x and x plus `step` along each coordinate.
fn simplex(x: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut out = vec![x.to_vec()];
    for i in 0..x.len() {
        let mut v = x.to_vec();
        v[i] += step;
        out.push(v);
    }
    out
}

/// Designs the excitation of `spec` for the robot of `evaluator` (module docs).
///
/// # Errors
/// A bad spec, no feasible start, a limit broken between the grid points, a model failure on
/// the written samples.
pub fn design(spec: &ExcitationSpec, evaluator: &Evaluator) -> Result<Excitation, ExcitationError> {
    check_spec(spec)?;
    let began = Instant::now();
    let count = std::cell::Cell::new(0);
    let problem = Problem {
        spec,
        evaluator,
        count: &count,
    };
    let mut best = start(&problem)?;
    let (start_cost, _) = problem.evaluate(&best);
    let mut best_cost = start_cost;
    let mut step = 0.25 * spec.max_tilt / 4.0;
    for _ in 0..=spec.restarts {
        let solver = NelderMead::new(simplex(&best, step))
            .with_sd_tolerance(1e-10)
            .map_err(|e| ExcitationError::Optimiser(e.to_string()))?;
        let run = Problem {
            spec,
            evaluator,
            count: &count,
        };
        let result = Executor::new(run, solver)
            .configure(|state| state.max_iters(spec.iterations))
            .run()
            .map_err(|e| ExcitationError::Optimiser(e.to_string()))?;
        let state = result.state();
        if let Some(p) = state.get_best_param() {
            if let Some((cost, repaired)) = repair(&problem, p) {
                if cost < best_cost {
                    best_cost = cost;
                    best = repaired;
                }
            }
        }
        step *= 0.5;
    }
    let elapsed = began.elapsed();
    let trajectory = FourierTrajectory::from_free(spec.duration, spec.harmonics, &best);
    let samples = sample(spec, evaluator, &trajectory)?;
    let nb = evaluator.base_parameters();
    let condition_number = condition_number(&stacked(&samples, nb));
    Ok(Excitation {
        trajectory,
        samples,
        condition_number,
        start_condition_number: start_cost.exp(),
        evaluations: count.get(),
        elapsed,
    })
}

/// The trajectory at [`SAMPLE_RATE`] (both ends), each sample checked against the limits.
fn sample(
    spec: &ExcitationSpec,
    evaluator: &Evaluator,
    trajectory: &FourierTrajectory,
) -> Result<Vec<ExcitationSample>, ExcitationError> {
    let n = (spec.duration * SAMPLE_RATE).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    for s in 0..=n {
        let t = spec.duration * s as f64 / n as f64;
        let motion = trajectory.motion(t);
        let point = evaluator
            .point(&motion)
            .map_err(|source| ExcitationError::Model { t, source })?;
        if let Some(what) = violation(spec, &point, 1.0) {
            return Err(ExcitationError::Violated { t, what });
        }
        out.push(ExcitationSample { t, motion, point });
    }
    Ok(out)
}

/// The base regressor stacked over `samples` (3 rows each, `nb` columns).
pub fn stacked(samples: &[ExcitationSample], nb: usize) -> DMatrix<f64> {
    let mut w = DMatrix::zeros(3 * samples.len(), nb);
    for (s, sample) in samples.iter().enumerate() {
        for i in 0..3 {
            for j in 0..nb {
                w[(3 * s + i, j)] = sample.point.y_b[nb * i + j];
            }
        }
    }
    w
}
