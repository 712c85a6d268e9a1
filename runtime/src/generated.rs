//! Safe wrappers over the generated, branch-free functions for the example robot.
//!
//! Each wrapper validates its inputs exactly as the reference does ([`crate::validity`]), calls
//! the straight-line code of `agile-wrist-generated`, and turns the validity figures it
//! returns into the same typed errors as the reference ([`crate::validity::check`]). Results
//! are the shared types of [`crate::engine`], and [`GeneratedEngine`] puts these wrappers
//! behind the [`Engine`] interface, so the two engines are interchangeable. The raw row-major
//! arrays of the generated code do not leave this module (except [`row_major`], for callers
//! of `agile-wrist-generated` itself).
//!
//! The generated code is specific to the robot it was generated for:
//! [`RobotParams::agile_wrist`](crate::RobotParams::agile_wrist). For another robot, generate
//! code with `agile_wrist_codegen::generate` from a build script (see `examples/custom-robot`).

use agile_wrist_generated as gen;
use nalgebra::{Matrix3, Vector3};

use crate::engine::{
    Dynamics, Engine, JointAngles, JointKinematics, MassMatrix, Regressor, VelocityMap,
};
use crate::error::{ModelError, PARALLEL_SINGULARITY_TOLERANCE};
use crate::validity::{
    check, check_forward_inputs, check_legs, check_motion, check_reach, check_state, finite,
    RESIDUAL_TOLERANCE,
};
use crate::{DynamicModel, PlatformMotion};

/// R as the row-major array the generated code takes: `r[3 i + j] = R[i][j]`.
///
/// ```
/// use agile_wrist::generated::row_major;
/// let r = nalgebra::Matrix3::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0);
/// assert_eq!(row_major(&r), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
/// ```
pub fn row_major(r: &Matrix3<f64>) -> [f64; 9] {
    [
        r[(0, 0)],
        r[(0, 1)],
        r[(0, 2)],
        r[(1, 0)],
        r[(1, 1)],
        r[(1, 2)],
        r[(2, 0)],
        r[(2, 1)],
        r[(2, 2)],
    ]
}

fn motion_arrays(motion: &PlatformMotion) -> ([f64; 9], [f64; 3], [f64; 3]) {
    (row_major(&motion.r), motion.w.into(), motion.e.into())
}

/// Inverse kinematics of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, reference, RobotParams};
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let fast = generated::inverse_kinematics(&r)?;
/// let slow = reference::inverse_kinematics(&RobotParams::agile_wrist(), &r)?.angles();
/// for i in 0..3 {
///     approx::assert_relative_eq!(fast.phi10[i], slow.phi10[i], max_relative = 1e-12);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn inverse_kinematics(r: &Matrix3<f64>) -> Result<JointAngles, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let out = gen::inverse_kinematics(&row_major(r));
    check_reach(&out.reach, &out.rho_sq)?;
    Ok(JointAngles {
        phi10: finite(out.phi10)?,
        phi21: finite(out.phi21)?,
        phi32: finite(out.phi32)?,
    })
}

/// Angles, rates and accelerations of all nine joints of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, reference, PlatformMotion, RobotParams};
/// let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [2.0, 1.0, 0.0]);
/// let fast = generated::kinematics(&motion)?;
/// let slow = reference::kinematics(&RobotParams::agile_wrist(), &motion)?.joints();
/// for (k, leg) in (0..3).flat_map(|k| (0..3).map(move |leg| (k, leg))) {
///     approx::assert_relative_eq!(fast.epsilon[k][leg], slow.epsilon[k][leg], max_relative = 1e-12);
/// }
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn kinematics(motion: &PlatformMotion) -> Result<JointKinematics, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = gen::kinematics(&r, &w, &e);
    check(&out.validity)?;
    Ok(JointKinematics {
        angles: JointAngles {
            phi10: finite(out.phi10)?,
            phi21: finite(out.phi21)?,
            phi32: finite(out.phi32)?,
        },
        omega: [
            finite(out.omega10)?,
            finite(out.omega21)?,
            finite(out.omega32)?,
        ],
        epsilon: [
            finite(out.epsilon10)?,
            finite(out.epsilon21)?,
            finite(out.epsilon32)?,
        ],
    })
}

/// Actuator torques and powers of the example robot (generated code).
///
/// ```
/// use agile_wrist::{generated, DynamicModel, Leg, ModelError, PlatformMotion};
/// let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [2.0, 1.0, 0.0]);
/// let d = generated::inverse_dynamics(&motion, DynamicModel::Simplified)?;
/// assert!(d.tau.iter().all(|t| t.is_finite()));
/// // Bad input is a typed error, never a NaN.
/// let bad = PlatformMotion { w: nalgebra::Vector3::new(f64::NAN, 0.0, 0.0), ..motion };
/// assert_eq!(
///     generated::inverse_dynamics(&bad, DynamicModel::Complete),
///     Err(ModelError::NonFinite { input: "w" })
/// );
/// # let _ = Leg::A;
/// # Ok::<(), ModelError>(())
/// ```
pub fn inverse_dynamics(
    motion: &PlatformMotion,
    model: DynamicModel,
) -> Result<Dynamics, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = match model {
        DynamicModel::Complete => gen::inverse_dynamics_complete(&r, &w, &e),
        DynamicModel::Simplified => gen::inverse_dynamics_simplified(&r, &w, &e),
    };
    check(&out.validity)?;
    Ok(Dynamics {
        tau: Vector3::from(finite(out.tau)?),
        power: Vector3::from(finite(out.power)?),
        omega10: Vector3::from(finite(out.omega10)?),
    })
}

/// The torques tau \[N m\] (legs A, B, C) that hold the example robot still at orientation
/// `r` = a_P0 against gravity (generated `gravity_torques`: the complete model at w = e = 0
/// with those terms folded away at generation, docs/model.md section 6, "At rest"); the same
/// results and errors as [`reference::gravity_torques`](crate::reference::gravity_torques()).
///
/// ```
/// use agile_wrist::{generated, reference, RobotParams};
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let fast = generated::gravity_torques(&r)?;
/// let slow = reference::gravity_torques(&RobotParams::agile_wrist(), &r)?;
/// for i in 0..3 {
///     approx::assert_relative_eq!(fast[i], slow[i], max_relative = 1e-12);
/// }
/// assert!(generated::gravity_torques(&(r * 1.1)).is_err());
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn gravity_torques(r: &Matrix3<f64>) -> Result<Vector3<f64>, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let out = gen::gravity_torques(&row_major(r));
    check(&out.validity)?;
    Ok(Vector3::from(finite(out.tau)?))
}

/// A row-major array as a matrix: `m[(i, j)] = a[3 i + j]`.
fn from_row_major(a: [f64; 9]) -> Matrix3<f64> {
    Matrix3::from_row_slice(&a)
}

/// The velocity map K, K^-1 and the singular values of K at orientation `r` (generated
/// code); the same results and errors as [`reference::jacobian`](crate::reference::jacobian()).
///
/// The singular values come from closed forms with square roots and `atan2` only (the
/// generator's `model::velocity_map`), accurate to a few units in the last place relative to
/// each value, also where two or three of them coincide (the isotropic home pose). The
/// inverse condition number is clamped to at most 1 (rounding can exceed it by an ulp).
///
/// ```
/// use agile_wrist::generated;
/// use nalgebra::Matrix3;
/// let map = generated::jacobian(&Matrix3::identity())?;
/// // Isotropic at home: every singular value is 1.
/// assert!((map.singular_values.amax() - 1.0).abs() < 1e-15);
/// assert!((map.inverse_condition - 1.0).abs() < 1e-15);
/// assert!((map.k_matrix * map.k_inverse - Matrix3::identity()).amax() < 1e-15);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn jacobian(r: &Matrix3<f64>) -> Result<VelocityMap, ModelError> {
    PlatformMotion::at_rest(*r).validate()?;
    let out = gen::jacobian(&row_major(r));
    check(&out.validity)?;
    let [det_k] = finite([out.validity.det_k])?;
    Ok(VelocityMap {
        k_matrix: from_row_major(finite(out.k_matrix)?),
        k_inverse: from_row_major(finite(out.k_inverse)?),
        det_k,
        det_z: finite(out.validity.det_z)?,
        singular_values: Vector3::from(finite(out.singular_values)?),
        inverse_condition: finite([out.inverse_condition])?[0].min(1.0),
    })
}

/// M, h and K of `K^T tau = M e + h` at orientation `r` and angular velocity `w` \[rad/s\]
/// (T0 components) for `model` (generated code); the same results and errors as
/// [`reference::mass_matrix`](crate::reference::mass_matrix): `NonFinite`, `NotARotation`,
/// `Unreachable`, `LegSingular` ([`check_legs`]: a parallel singularity is not an error
/// here) and `Overflow`.
///
/// All nine entries of M come from the generated code, each computed on its own.
///
/// ```
/// use agile_wrist::{generated, DynamicModel, PlatformMotion};
/// let motion = PlatformMotion::from_euler([0.1, 0.2, -0.1], [0.5, -0.3, 0.2], [1.0, 2.0, -1.0]);
/// let mm = generated::mass_matrix(&motion.r, &motion.w, DynamicModel::Complete)?;
/// let tau = generated::inverse_dynamics(&motion, DynamicModel::Complete)?.tau;
/// let lhs = mm.k_matrix.transpose() * tau;
/// assert!((lhs - (mm.m * motion.e + mm.h)).amax() < 1e-12 * lhs.amax());
/// assert!((mm.m - mm.m.transpose()).amax() < 1e-15);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn mass_matrix(
    r: &Matrix3<f64>,
    w: &Vector3<f64>,
    model: DynamicModel,
) -> Result<MassMatrix, ModelError> {
    check_state(r, w)?;
    let (r, w) = (row_major(r), (*w).into());
    let out = match model {
        DynamicModel::Complete => gen::mass_matrix_complete(&r, &w),
        DynamicModel::Simplified => gen::mass_matrix_simplified(&r, &w),
    };
    check_legs(&out.validity)?;
    Ok(MassMatrix {
        m: from_row_major(finite(out.m)?),
        h: Vector3::from(finite(out.h)?),
        k_matrix: from_row_major(finite(out.k_matrix)?),
    })
}

/// The platform's angular acceleration `e = M^-1 (K^T tau - h)` \[rad/s^2\] (T0 components)
/// under the motor torques `tau` \[N m\] (legs A, B, C), from the generated [`mass_matrix`];
/// the solve is nalgebra's Cholesky factorisation, as in
/// [`reference::forward_dynamics`](crate::reference::forward_dynamics), with the same errors
/// (`NonFinite` for `"tau"` after R and w; `ParallelSingular` if M is not positive definite,
/// which validated parameters exclude).
///
/// ```
/// use agile_wrist::{generated, DynamicModel, PlatformMotion};
/// let motion = PlatformMotion::from_euler([0.1, 0.2, -0.1], [0.5, -0.3, 0.2], [1.0, 2.0, -1.0]);
/// let tau = generated::inverse_dynamics(&motion, DynamicModel::Simplified)?.tau;
/// let e = generated::forward_dynamics(&motion.r, &motion.w, &tau, DynamicModel::Simplified)?;
/// assert!((e - motion.e).amax() < 1e-11);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn forward_dynamics(
    r: &Matrix3<f64>,
    w: &Vector3<f64>,
    tau: &Vector3<f64>,
    model: DynamicModel,
) -> Result<Vector3<f64>, ModelError> {
    check_forward_inputs(r, w, tau)?;
    mass_matrix(r, w, model)?.acceleration(tau)
}

/// Largest closure residual `max_i |z2_i . z3_i - cos(gamma)|` (dimensionless) of a result
/// of [`direct_kinematics_track`] that counts as converged: the reference's acceptance
/// threshold for an assembly ([`RESIDUAL_TOLERANCE`]).
pub const TRACK_RESIDUAL_TOLERANCE: f64 = RESIDUAL_TOLERANCE;

/// Largest orientation error estimate \[rad\] (the length of the Newton correction
/// `-J^-1 f` at the result, [`Tracked::error`]) of a result of [`direct_kinematics_track`]
/// that counts as converged.
pub const TRACK_ANGLE_TOLERANCE: f64 = 1e-10;

/// A platform orientation found by [`direct_kinematics_track`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracked {
    /// R = a_P0 (orthogonal to rounding).
    pub r: Matrix3<f64>,
    /// Closure residual `max_i |z2_i . z3_i - cos(gamma)|` at R (dimensionless).
    pub residual: f64,
    /// The orientation error of R to first order \[rad\]: the length of the Newton
    /// correction `-J^-1 f` at R (the rotation-angle residual). At most
    /// [`TRACK_ANGLE_TOLERANCE`].
    pub error: f64,
    /// det J = -det K det Z_A det Z_B det Z_C at R (the Newton Jacobian of the closure
    /// equations, rows `z3_i x z2_i`): the figure of the parallel singularity.
    pub det_j: f64,
}

/// Why [`direct_kinematics_track`] gives no orientation.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// The inputs are not valid, as the model's other inputs: `NonFinite` (`input` is
    /// `"phi10"` or `"guess"`) or `NotARotation` (the guess, with the tolerance of
    /// docs/model.md section 12).
    #[error("{0}")]
    Input(ModelError),
    /// The Newton steps did not reach a residual of [`TRACK_RESIDUAL_TOLERANCE`] and an error
    /// estimate of [`TRACK_ANGLE_TOLERANCE`]: the actuated angles have no assembly (the
    /// reference's list is then empty), or none near enough to the guess. NaN when the steps
    /// broke down.
    #[error(
        "the tracker did not converge (closure residual {residual:e}, error estimate {error:e} rad)"
    )]
    NotConverged {
        /// The closure residual reached (NaN if the iteration broke down).
        residual: f64,
        /// The orientation error estimate reached \[rad\] (NaN if the iteration broke down).
        error: f64,
    },
    /// The result closes the legs but is at a parallel singularity: `|det J| <
    /// PARALLEL_SINGULARITY_TOLERANCE` (or NaN), where the assemblies merge or form a
    /// continuum (a self-motion) and the orientation is ill-determined. Reported whenever the
    /// closure residual is within [`TRACK_RESIDUAL_TOLERANCE`], whatever the error estimate
    /// (which is meaningless there: the correction divides by det J).
    #[error("the tracked orientation is at a parallel singularity (det J = {det_j:e}): the assemblies merge or form a self-motion there, so the orientation is ill-determined")]
    ParallelSingular {
        /// det J at the result.
        det_j: f64,
    },
    /// The actuated angles are too large to be reduced to one turn exactly: their Euclidean
    /// norm exceeds [`TRACK_PHI10_BOUND`] (the reduction would lose up to 1e-2 rad at 1e15).
    #[error("the actuated angles are too large to reduce exactly: |phi10| = {norm:e} rad exceeds {TRACK_PHI10_BOUND:e} rad (reduce them to one turn first)")]
    AngleOutOfRange {
        /// The Euclidean norm of phi10 \[rad\] (infinite when its square overflows).
        norm: f64,
    },
}

/// Largest Euclidean norm of the actuated angles \[rad\] that [`direct_kinematics_track`]
/// accepts: the generated code reduces them to one turn exactly (a two-constant Cody-Waite
/// reduction, to about an ulp of pi) up to this bound.
pub const TRACK_PHI10_BOUND: f64 = 1e8;

/// Direct kinematics by tracking (generated code): the platform orientation for the actuated
/// angles `phi10` \[rad\] (legs A, B, C) nearest to `guess` (R = a_P0, typically the result
/// for the previous sample), by a fixed number of Newton steps on the closure equations.
///
/// The generated code reduces `phi10` to [-pi, pi] exactly (to about an ulp of pi, for a
/// norm up to [`TRACK_PHI10_BOUND`]), so the residual is that of the given angles. Decision,
/// in this order: `NonFinite` (`"phi10"`, then `"guess"`), `NotARotation` for the guess (the
/// tolerance of model section 12), `AngleOutOfRange` when the generated validity figure says
/// the reduction is not exact (`|phi10| > TRACK_PHI10_BOUND`), `ParallelSingular` when the
/// closure residual is within [`TRACK_RESIDUAL_TOLERANCE`] and `|det J|` is below
/// `PARALLEL_SINGULARITY_TOLERANCE` (or NaN), `NotConverged` when the closure residual
/// exceeds [`TRACK_RESIDUAL_TOLERANCE`] or the error estimate exceeds
/// [`TRACK_ANGLE_TOLERANCE`] (or either is NaN).
///
/// The steps converge quadratically from a guess within a few hundredths of a radian; from a
/// far guess they may converge to another assembly mode or not at all. When the reference
/// [`direct_kinematics`](crate::reference::direct_kinematics) finds no assembly, the residual
/// cannot be small, so this returns `NotConverged`; when this returns an orientation, it is
/// one of the reference's assemblies (both tested in `runtime/tests/tracker.rs`). A caller
/// can fall back to the reference on an error.
///
/// ```
/// use agile_wrist::{generated, platform::euler_to_rotation};
/// use nalgebra::Matrix3;
/// let r = euler_to_rotation([0.1, -0.05, 0.2]);
/// let phi10 = generated::inverse_kinematics(&r)?.phi10;
/// // From a guess 0.01 rad away.
/// let guess = euler_to_rotation([0.105, -0.05, 0.195]);
/// let tracked = generated::direct_kinematics_track(phi10, &guess).expect("converges");
/// assert!((tracked.r - r).amax() < 1e-13);
/// assert!(tracked.residual < 1e-15 && tracked.error < 1e-15);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn direct_kinematics_track(
    phi10: [f64; 3],
    guess: &Matrix3<f64>,
) -> Result<Tracked, TrackError> {
    if !phi10.iter().all(|x| x.is_finite()) {
        return Err(TrackError::Input(ModelError::NonFinite { input: "phi10" }));
    }
    match PlatformMotion::at_rest(*guess).validate() {
        Ok(()) => {}
        // The guess is the only matrix: name it.
        Err(ModelError::NonFinite { .. }) => {
            return Err(TrackError::Input(ModelError::NonFinite { input: "guess" }))
        }
        Err(other) => return Err(TrackError::Input(other)),
    }
    let out = gen::direct_kinematics_track(&phi10, &row_major(guess));
    // NaN is refused too.
    if out.phi10_range.is_nan() || out.phi10_range > 1.0 {
        let norm = phi10.iter().map(|x| x * x).sum::<f64>().sqrt();
        return Err(TrackError::AngleOutOfRange { norm });
    }
    // A NaN or infinity anywhere in R or the residuals makes the residual NaN.
    let residual = if out.r.iter().all(|x| x.is_finite()) {
        out.residual.iter().fold(0.0_f64, |m, x| {
            if m.is_nan() || !x.is_finite() {
                f64::NAN
            } else {
                m.max(x.abs())
            }
        })
    } else {
        f64::NAN
    };
    let error = out.correction.iter().map(|x| x * x).sum::<f64>().sqrt();
    // The legs close at a parallel singularity (a self-motion, merging assemblies): the error
    // estimate divides by det J there, so name the singularity, not the convergence.
    let singular = out.det_j.is_nan() || out.det_j.abs() < PARALLEL_SINGULARITY_TOLERANCE;
    if residual <= TRACK_RESIDUAL_TOLERANCE && singular {
        return Err(TrackError::ParallelSingular { det_j: out.det_j });
    }
    // NaN compares false: not converged.
    let converged = residual <= TRACK_RESIDUAL_TOLERANCE && error <= TRACK_ANGLE_TOLERANCE;
    if !converged {
        return Err(TrackError::NotConverged { residual, error });
    }
    if singular {
        return Err(TrackError::ParallelSingular { det_j: out.det_j });
    }
    Ok(Tracked {
        r: from_row_major(out.r),
        residual,
        error,
        det_j: out.det_j,
    })
}

/// The generated code of the example robot
/// ([`RobotParams::agile_wrist`](crate::RobotParams::agile_wrist)) behind the [`Engine`]
/// interface: the wrappers of this module. A unit struct: the robot is compiled in.
///
/// ```
/// use agile_wrist::{Engine, GeneratedEngine, PlatformMotion};
/// let motion = PlatformMotion::at_rest(nalgebra::Matrix3::identity());
/// let held = GeneratedEngine.gravity_torques(&motion)?;
/// assert_eq!(held, agile_wrist::generated::gravity_torques(&motion.r)?);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeneratedEngine;

/// The regressor Y of the example robot's complete inverse dynamics at `motion` (generated
/// `regressor`, model section 6): `tau = Y theta` for the standard parameter vector theta
/// (`crate::params::standard`); the same results and errors as
/// [`reference::regressor`](crate::reference::regressor()).
///
/// ```
/// use agile_wrist::{generated, reference, PlatformMotion, RobotParams};
/// let params = RobotParams::agile_wrist();
/// let motion = PlatformMotion::from_euler([0.2, -0.1, 0.3], [0.5, 0.0, -0.4], [2.0, 1.0, 0.0]);
/// let y = generated::regressor(&motion)?;
/// let theta = nalgebra::DVector::from_vec(params.standard_vector());
/// let tau = reference::inverse_dynamics(&params, &motion, agile_wrist::DynamicModel::Complete)?.tau;
/// assert!((y * theta - tau).amax() < 1e-12 * tau.amax());
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn regressor(motion: &PlatformMotion) -> Result<Regressor, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = gen::regressor(&r, &w, &e);
    check(&out.validity)?;
    finite_slice(&out.y)?;
    Ok(Regressor::from_row_slice(&out.y))
}

/// The base regressor Y_b of the example robot at `motion` (generated `regressor_base`, model
/// section 6, "Base parameters"): `tau = Y_b theta_b` with theta_b the
/// [`BASE_PARAMETERS`](gen::BASE_PARAMETERS) identifiable combinations named
/// [`BASE_PARAMETER_NAMES`](gen::BASE_PARAMETER_NAMES). The errors of [`regressor`].
pub fn regressor_base(motion: &PlatformMotion) -> Result<BaseRegressor, ModelError> {
    check_motion(motion)?;
    let (r, w, e) = motion_arrays(motion);
    let out = gen::regressor_base(&r, &w, &e);
    check(&out.validity)?;
    finite_slice(&out.y)?;
    Ok(BaseRegressor::from_row_slice(&out.y))
}

/// Y_b of the example robot: 3 actuators by its base parameters.
pub type BaseRegressor = nalgebra::SMatrix<f64, 3, { gen::BASE_PARAMETERS }>;

/// `Err(Overflow)` unless every entry is finite (the validity figures passed, so a non-finite
/// entry means the rates overflowed).
fn finite_slice(values: &[f64]) -> Result<(), ModelError> {
    crate::validity::all_finite(values)
}

impl Engine for GeneratedEngine {
    fn name(&self) -> &'static str {
        "generated"
    }

    fn inverse_kinematics(&self, motion: &PlatformMotion) -> Result<JointAngles, ModelError> {
        inverse_kinematics(&motion.r)
    }

    fn kinematics(&self, motion: &PlatformMotion) -> Result<JointKinematics, ModelError> {
        kinematics(motion)
    }

    fn inverse_dynamics(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<Dynamics, ModelError> {
        inverse_dynamics(motion, model)
    }

    fn gravity_torques(&self, motion: &PlatformMotion) -> Result<Vector3<f64>, ModelError> {
        gravity_torques(&motion.r)
    }

    fn jacobian(&self, motion: &PlatformMotion) -> Result<VelocityMap, ModelError> {
        jacobian(&motion.r)
    }

    fn regressor(&self, motion: &PlatformMotion) -> Result<Regressor, ModelError> {
        regressor(motion)
    }

    fn mass_matrix(
        &self,
        motion: &PlatformMotion,
        model: DynamicModel,
    ) -> Result<MassMatrix, ModelError> {
        mass_matrix(&motion.r, &motion.w, model)
    }

    fn forward_dynamics(
        &self,
        motion: &PlatformMotion,
        tau: &Vector3<f64>,
        model: DynamicModel,
    ) -> Result<Vector3<f64>, ModelError> {
        forward_dynamics(&motion.r, &motion.w, tau, model)
    }
}
