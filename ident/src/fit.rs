//! Weighted least squares on the base parameters, their standard deviations, and the
//! validation of an identified model on another log.
//!
//! Stacking the base regressor over the N kept samples gives `y = W theta_b + noise` with 3N
//! rows (sample k, actuator i in row 3k + i). The actuators' torque noise differs (other
//! motors, other loads), so each row is divided by its actuator's noise level sigma_i,
//! estimated from the residuals of the previous solve: `sigma_i^2 = |r_i|^2 / (N - p / 3)`
//! (p base parameters, a third of the degrees of freedom per actuator). The first solve is
//! unweighted, then [`REWEIGHTINGS`] weighted ones follow (the estimate of sigma settles after
//! one; the second changes nothing visible).
//!
//! The weighted system `A theta_b = b` is solved by a QR decomposition of A and a singular
//! value decomposition of its R factor (never the normal equations, which square the
//! condition number). With `s^2 = |A theta_b - b|^2 / (3N - p)` (about 1 after weighting) the
//! covariance is `s^2 (A^T A)^-1 = s^2 V S^-2 V^T`: standard deviations are the roots of its
//! diagonal, relative ones are divided by |estimate|. The condition number reported is
//! `sigma_max(A) / sigma_min(A)`, of the weighted stacked base regressor as it stands (base
//! parameters in their SI units, not scaled).

use nalgebra::{DMatrix, DVector, Vector3};

use agile_wrist::{ModelError, RobotParams};

use crate::base::{base_parameters, named, BaseParameters};
use crate::log::Log;
use crate::regressor::BaseRegressor;
use crate::samples::{samples, Samples, SamplesError};

/// Weighted solves after the first, unweighted one.
pub const REWEIGHTINGS: usize = 2;

/// Largest condition number of the weighted stacked regressor that counts as full rank (1e-12
/// of the largest singular value: far below it, the log does not excite some base
/// parameter and its estimate would be noise).
pub const MAX_CONDITION: f64 = 1e12;

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The base parameters' names (`ident::base::named`), in the order of the estimate.
    pub names: Vec<String>,
    /// The estimate of each base parameter (SI units: kg m for first moments, kg m^2, N m s/rad, N m).
    pub estimate: Vec<f64>,
    /// Its standard deviation (same units).
    pub std_dev: Vec<f64>,
    /// The standard deviation over |estimate| (infinite for an estimate of 0).
    pub relative_std_dev: Vec<f64>,
    /// sigma_max / sigma_min of the weighted stacked base regressor.
    pub condition: f64,
    /// Root mean square of each actuator's residual torque \[N m\] (unweighted).
    pub residual_rms: [f64; 3],
    /// The noise level sigma_i of each actuator the final weights came from \[N m\].
    pub sigma: [f64; 3],
    /// Number of samples fitted (3 rows each).
    pub samples: usize,
}

/// Why a fit failed.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// The log gives no samples.
    #[error(transparent)]
    Samples(#[from] SamplesError),
    /// The robot file is not valid (its base parameters cannot be computed).
    #[error("invalid robot parameters: {0}")]
    Params(#[from] agile_wrist_codegen::ParamsError),
    /// The model failed at a sample.
    #[error("line {line}: {source}")]
    Model {
        /// Line of the log.
        line: u64,
        /// The model's error.
        source: ModelError,
    },
    /// Fewer rows than parameters.
    #[error("{rows} torque values cannot determine {parameters} base parameters")]
    TooFew {
        /// Rows (3 per sample).
        rows: usize,
        /// Base parameters.
        parameters: usize,
    },
    /// The log does not excite every base parameter.
    #[error("the log does not excite every base parameter: the condition number of the weighted regressor is {condition:e} (at most {MAX_CONDITION:e}); use a richer motion (agile-wrist excite)")]
    NotExcited {
        /// The condition number.
        condition: f64,
    },
    /// A noise level is zero or not finite (a torque that the model predicts exactly, e.g. an
    /// actuator that never moved).
    #[error("the residual of actuator {actuator} is {sigma:e} N m: the weights cannot be formed")]
    Weights {
        /// `"A"`, `"B"` or `"C"`.
        actuator: &'static str,
        /// Its noise level \[N m\].
        sigma: f64,
    },
}

const ACTUATORS: [&str; 3] = ["A", "B", "C"];

/// The stacked base regressor and torques of the kept samples of `samples`, both filtered
/// (parallel filtering: the filter of `samples` on the measured torques and on every column
/// of the base regressor, sample by sample, before the edges are dropped; see
/// [`crate::samples`]). Rows: sample k of the kept ones, actuator i in row 3k + i.
///
/// # Errors
/// [`FitError::Model`] at the first sample where the regressor fails.
pub fn stack(
    regressor: &BaseRegressor,
    samples: &Samples,
) -> Result<(DMatrix<f64>, DVector<f64>), FitError> {
    let n = samples.motions.len();
    // series[i * p + j][k] = Y_b(k)[(i, j)].
    let mut series: Vec<Vec<f64>> = Vec::new();
    for (k, motion) in samples.motions.iter().enumerate() {
        let yb = regressor.at(motion).map_err(|source| FitError::Model {
            line: samples.lines[k],
            source,
        })?;
        let p = yb.ncols();
        if series.is_empty() {
            series = vec![Vec::with_capacity(n); 3 * p];
        }
        for i in 0..3 {
            for j in 0..p {
                series[i * p + j].push(yb[(i, j)]);
            }
        }
    }
    let p = series.len() / 3;
    let filter = &samples.filter;
    let smoothed: Vec<Vec<f64>> = series.iter().map(|x| filter.smooth(x)).collect();
    let tau: [Vec<f64>; 3] = core::array::from_fn(|i| {
        filter.smooth(&samples.tau.iter().map(|t| t[i]).collect::<Vec<f64>>())
    });
    let kept = &samples.kept;
    let m = kept.len();
    let w = DMatrix::from_fn(3 * m, p, |row, j| {
        smoothed[(row % 3) * p + j][kept[row / 3]]
    });
    let y = DVector::from_fn(3 * m, |row, _| tau[row % 3][kept[row / 3]]);
    Ok((w, y))
}

/// The solution of one (weighted) solve.
struct Solve {
    theta: DVector<f64>,
    covariance: DMatrix<f64>,
    condition: f64,
}

fn solve(a: DMatrix<f64>, mut b: DVector<f64>) -> Result<Solve, FitError> {
    let (rows, p) = a.shape();
    if rows <= p {
        return Err(FitError::TooFew {
            rows,
            parameters: p,
        });
    }
    let (a_copy, b_copy) = (a.clone(), b.clone());
    let qr = a.qr();
    qr.q_tr_mul(&mut b);
    let r = qr.r();
    let svd = r.svd(true, true);
    let s = &svd.singular_values;
    let (max, min) = (s.max(), s.min());
    let condition = max / min;
    // NaN counts as not excited.
    if condition.partial_cmp(&MAX_CONDITION) != Some(std::cmp::Ordering::Less) {
        return Err(FitError::NotExcited { condition });
    }
    let (Some(u), Some(v_t)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
        return Err(FitError::NotExcited { condition });
    };
    let qtb = b.rows(0, p).into_owned();
    let coeff = DVector::from_fn(p, |j, _| u.column(j).dot(&qtb) / s[j]);
    let theta = v_t.transpose() * coeff;
    let residual = &a_copy * &theta - b_copy;
    let dof = (rows - p) as f64;
    let s2 = residual.norm_squared() / dof;
    let v = v_t.transpose();
    let inv_s2 = DMatrix::from_diagonal(&s.map(|x| 1.0 / (x * x)));
    let covariance = &v * inv_s2 * v.transpose() * s2;
    Ok(Solve {
        theta,
        covariance,
        condition,
    })
}

/// Solves for the base parameters by weighted least squares (module documentation); `names`
/// are the base parameters' names.
///
/// # Errors
/// [`FitError`]: too few samples, a log that does not excite every base parameter, a model
/// error at a sample.
pub fn fit(
    regressor: &BaseRegressor,
    names: Vec<String>,
    samples: &Samples,
) -> Result<(Fit, Fitted), FitError> {
    let (w, y) = stack(regressor, samples)?;
    let n = y.len() / 3;
    let p = w.ncols();
    let mut sigma = [1.0; 3];
    let mut last = None;
    for _ in 0..=REWEIGHTINGS {
        let scale = DVector::from_fn(3 * n, |row, _| 1.0 / sigma[row % 3]);
        let a = DMatrix::from_fn(3 * n, p, |row, j| w[(row, j)] * scale[row]);
        let b = y.component_mul(&scale);
        let solution = solve(a, b)?;
        let residual = &y - &w * &solution.theta;
        let dof = n as f64 - p as f64 / 3.0;
        let mut next = [0.0; 3];
        for (i, s) in next.iter_mut().enumerate() {
            let sum: f64 = (0..n).map(|k| residual[3 * k + i].powi(2)).sum();
            *s = (sum / dof).sqrt();
        }
        last = Some((solution, residual, sigma));
        for (i, s) in next.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(FitError::Weights {
                    actuator: ACTUATORS[i],
                    sigma: *s,
                });
            }
        }
        sigma = next;
    }
    let Some((solution, residual, used)) = last else {
        unreachable!("at least one solve");
    };
    let estimate: Vec<f64> = solution.theta.iter().copied().collect();
    let std_dev: Vec<f64> = (0..p)
        .map(|j| solution.covariance[(j, j)].max(0.0).sqrt())
        .collect();
    let relative_std_dev = estimate
        .iter()
        .zip(&std_dev)
        .map(|(e, s)| s / e.abs())
        .collect();
    let residual_rms = core::array::from_fn(|i| {
        ((0..n).map(|k| residual[3 * k + i].powi(2)).sum::<f64>() / n as f64).sqrt()
    });
    let measured: Vec<Vector3<f64>> = (0..n)
        .map(|k| y.fixed_rows::<3>(3 * k).into_owned())
        .collect();
    let predicted = (0..n)
        .map(|k| measured[k] - residual.fixed_rows::<3>(3 * k))
        .collect();
    let fitted = Fitted {
        t: samples.kept.iter().map(|&k| samples.t[k]).collect(),
        measured,
        predicted,
    };
    Ok((
        Fit {
            names,
            estimate,
            std_dev,
            relative_std_dev,
            condition: solution.condition,
            residual_rms,
            sigma: used,
            samples: n,
        },
        fitted,
    ))
}

/// Measured and predicted torques at the kept samples, both filtered.
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// The measured torques, filtered \[N m\].
    pub measured: Vec<Vector3<f64>>,
    /// The torques the estimate predicts, filtered \[N m\].
    pub predicted: Vec<Vector3<f64>>,
}

/// An identified model: the robot file, its base parameters and regressor, the filter's
/// cut-off, and the fit (what `ident::consistent` turns into a robot file, and what
/// [`validate`] predicts with).
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// The robot file (geometry, and the prior of the inertial parameters).
    pub params: RobotParams,
    /// Its base parameters.
    pub base: BaseParameters,
    /// The regressor used.
    pub regressor: BaseRegressor,
    /// The fit.
    pub fit: Fit,
    /// The filter's cut-off \[Hz\] (also used by [`validate`]).
    pub cutoff: f64,
    /// Measured and predicted torques at the samples fitted.
    pub fitted: Fitted,
}

/// Identifies the base parameters of the robot `params` from `log` (filter cut-off `cutoff`
/// \[Hz\], or the default of [`crate::filter`]).
///
/// # Errors
/// [`FitError`]: a bad log (with its line), parameters that are not valid, a fit that fails.
pub fn identify(
    params: &RobotParams,
    log: &Log,
    cutoff: Option<f64>,
) -> Result<Identified, FitError> {
    let base = base_parameters(params)?;
    let regressor = BaseRegressor::new(params, &base);
    let samples = samples(params, log, cutoff)?;
    let names = named(&base).into_iter().map(|b| b.name).collect();
    let (fit, fitted) = fit(&regressor, names, &samples)?;
    Ok(Identified {
        params: params.clone(),
        base,
        regressor,
        fit,
        cutoff: samples.filter.cutoff,
        fitted,
    })
}

/// How well an identified model predicts the torques of another log.
#[derive(Clone, Debug, PartialEq)]
pub struct Validation {
    /// `sqrt(sum |tau - tau_predicted|^2 / sum |tau|^2)` over every kept sample and actuator
    /// (both filtered, as in the fit).
    pub relative_rms: f64,
    /// The same per actuator: rms(tau_i - tau_predicted_i) / rms(tau_i).
    pub per_actuator: [f64; 3],
    /// Measured and predicted torques at the kept samples.
    pub fitted: Fitted,
}

/// The relative RMS torque error of `model`'s prediction on `log` (filtered as the fit was,
/// with the same cut-off in Hz).
///
/// # Errors
/// [`FitError`]: a bad log, a model error at a sample.
pub fn validate(model: &Identified, log: &Log) -> Result<Validation, FitError> {
    let samples = samples(&model.params, log, Some(model.cutoff))?;
    let (w, y) = stack(&model.regressor, &samples)?;
    let predicted = w * DVector::from_column_slice(&model.fit.estimate);
    let n = y.len() / 3;
    let mut err = [0.0; 3];
    let mut norm = [0.0; 3];
    for row in 0..3 * n {
        err[row % 3] += (y[row] - predicted[row]).powi(2);
        norm[row % 3] += y[row].powi(2);
    }
    Ok(Validation {
        relative_rms: (err.iter().sum::<f64>() / norm.iter().sum::<f64>()).sqrt(),
        per_actuator: core::array::from_fn(|i| (err[i] / norm[i]).sqrt()),
        fitted: Fitted {
            t: samples.kept.iter().map(|&k| samples.t[k]).collect(),
            measured: (0..n)
                .map(|k| y.fixed_rows::<3>(3 * k).into_owned())
                .collect(),
            predicted: (0..n)
                .map(|k| predicted.fixed_rows::<3>(3 * k).into_owned())
                .collect(),
        },
    })
}
