//! From a log to what the fit needs: per sample the platform's motion (R, w, e) and the
//! measured torques, and which samples the fit keeps.
//!
//! R comes from the encoders by [`crate::attitude`]. The rates come from the actuators, not
//! from R: each unwrapped encoder angle is low-passed and differentiated
//! ([`crate::filter`]), giving omega10 and epsilon10, and then, with K at R (model section 5,
//! `omega10 = K w`),
//!
//! ```text
//! w = K^-1 omega10
//! e = K^-1 (epsilon10 - epsilon10(R, w, e = 0))
//! ```
//!
//! since epsilon10 is affine in e with the matrix K (the engine's kinematics at e = 0 gives
//! the velocity-product part). Scalar signals are what a Butterworth filter is made for, and
//! this needs no running reference for a rotation vector.
//!
//! The torques are not smoothed here: [`crate::fit`] passes them and every column of the base
//! regressor through the same filter (parallel filtering, as in Gautier's IDIM), so that the
//! fit compares `filter(tau)` with `filter(Y_b) theta_b`, equal by linearity whatever the
//! torque's shape. Filtering the torques alone would not do: the Coulomb friction steps at
//! every reversal of an actuator (its smooth sign turns within `v_s` = 0.01 rad/s, about a
//! millisecond), the filter spreads the step over tens of milliseconds, and `Y_b` at the
//! filtered state does not; measured, that alone left a residual of 0.011 N m and a validation
//! error of 0.8 % without any noise, against 2e-8 with parallel filtering.

use nalgebra::{Matrix3, Vector3};

use agile_wrist::{
    Engine, GeneratedEngine, ModelError, PlatformMotion, ReferenceEngine, RobotParams,
};

use crate::attitude::{attitudes, AttitudeError};
use crate::example::generated_models;
use crate::filter::{derivatives, unwrap, Filter, FilterError};
use crate::log::{Log, LogError};

/// The samples of a log, ready for the regressor.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// The platform's motion (R = a_P0, w and e in T0 components) per sample (within 4
    /// samples of an end, the rates of the nearest sample where the difference stencil fits:
    /// those samples only start the filter, the fit does not use them).
    pub motions: Vec<PlatformMotion>,
    /// The measured torques \[N m\] per sample.
    pub tau: Vec<Vector3<f64>>,
    /// The line of the log of each sample.
    pub lines: Vec<u64>,
    /// The filter used.
    pub filter: Filter,
    /// The samples the fit uses ([`Filter::kept`]), ascending.
    pub kept: Vec<usize>,
}

/// Why a log gives no samples.
#[derive(Debug, thiserror::Error)]
pub enum SamplesError {
    /// The log itself (too short for the filter).
    #[error(transparent)]
    Log(#[from] LogError),
    /// The filter's cut-off.
    #[error(transparent)]
    Filter(#[from] FilterError),
    /// A sample has no attitude.
    #[error(transparent)]
    Attitude(#[from] AttitudeError),
    /// The model failed at a sample (a singularity along the log).
    #[error("line {line}: {source}")]
    Model {
        /// Line of the log.
        line: u64,
        /// The model's error.
        source: ModelError,
    },
}

/// The engine for the kinematics of `params`.
fn engine(params: &RobotParams) -> Box<dyn Engine> {
    if generated_models(params) {
        Box::new(GeneratedEngine)
    } else {
        Box::new(ReferenceEngine::new(params.clone()))
    }
}

/// The samples of `log` for the robot `params`, its encoders filtered with the cut-off `cutoff`
/// \[Hz\] (default: [`crate::filter::DEFAULT_CUTOFF_FRACTION`] of the sampling rate).
///
/// # Errors
/// [`SamplesError`]: a log too short for the filter's edges, a bad cut-off, a sample without
/// an attitude or where the model fails (with its line).
pub fn samples(
    params: &RobotParams,
    log: &Log,
    cutoff: Option<f64>,
) -> Result<Samples, SamplesError> {
    let h = log.period();
    let filter = Filter::new(1.0 / h, cutoff)?;
    if log.len() < filter.min_samples() {
        return Err(LogError::TooShort {
            samples: log.len(),
            needed: filter.min_samples(),
            reason: format!(
                " ({} at each end settle the {} Hz filter, and the fit needs {} samples one in {})",
                filter.edge(),
                filter.cutoff,
                crate::filter::MIN_KEPT,
                filter.decimation()
            ),
        }
        .into());
    }
    let r = attitudes(params, log)?;
    let column = |f: &dyn Fn(usize) -> f64| (0..log.len()).map(f).collect::<Vec<f64>>();
    let phi: [Vec<f64>; 3] =
        core::array::from_fn(|i| filter.smooth(&unwrap(&column(&|k| log.phi10[k][i]))));
    let engine = engine(params);
    let n = log.len();
    let mut out = Samples {
        t: log.t.clone(),
        motions: Vec::with_capacity(n),
        tau: log.tau.iter().map(|t| Vector3::from(*t)).collect(),
        lines: log.lines.clone(),
        filter: filter.clone(),
        kept: filter.kept(n).collect(),
    };
    for (k, r_k) in r.iter().enumerate() {
        // n >= min_samples > 9, so the stencil fits at 4..n-4.
        let at = k.clamp(4, n - 5);
        let d: [(f64, f64); 3] = core::array::from_fn(|i| derivatives(&phi[i], at, h));
        let omega10 = Vector3::new(d[0].0, d[1].0, d[2].0);
        let epsilon10 = Vector3::new(d[0].1, d[1].1, d[2].1);
        let motion = motion(engine.as_ref(), r_k, &omega10, &epsilon10).map_err(|source| {
            SamplesError::Model {
                line: log.lines[k],
                source,
            }
        })?;
        out.motions.push(motion);
    }
    Ok(out)
}

/// The platform's motion at R from the actuator rates and accelerations (module
/// documentation).
///
/// # Errors
/// The engine's errors at R (a singularity, which has no K^-1).
pub fn motion(
    engine: &dyn Engine,
    r: &Matrix3<f64>,
    omega10: &Vector3<f64>,
    epsilon10: &Vector3<f64>,
) -> Result<PlatformMotion, ModelError> {
    let map = engine.jacobian(&PlatformMotion::at_rest(*r))?;
    let w = map.k_inverse * omega10;
    let at_e0 = engine.kinematics(&PlatformMotion {
        r: *r,
        w,
        e: Vector3::zeros(),
    })?;
    let e = map.k_inverse * (epsilon10 - Vector3::from(at_e0.epsilon[0]));
    Ok(PlatformMotion { r: *r, w, e })
}
