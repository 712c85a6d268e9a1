//! Forward simulation of the wrist under actuator torques (docs/model.md section 11).
//!
//! The state is the platform's attitude q (a unit quaternion in the active sense, platform to
//! T0 components, `R = a_P0 = rot(q)^T`) and its angular velocity w (T0 components). Given
//! the motor torques tau(t, state) of a [`Controller`], the platform's angular acceleration
//! is `e = M^-1 (K^T tau - h)` ([`Engine::forward_dynamics`]), and the attitude follows
//! `d rot(q)/dt = [w]x rot(q)`, i.e. `q' = 1/2 (0, w) ⊗ q` (w multiplies from the left
//! because it is given in the fixed frame T0).
//!
//! # The integrator
//!
//! One step of size h is the classical fourth-order Runge-Kutta method applied in the
//! Munthe-Kaas way (RKMK4): near the step's start `q0`, the attitude is written
//! `q = exp(Omega) ⊗ q0` with a rotation vector Omega (T0 components), which obeys
//! `Omega' = dexp^-1_Omega(w) = w - 1/2 Omega x w + 1/12 Omega x (Omega x w) + O(|Omega|^4)`.
//! The four stages integrate (Omega, w) from (0, w0) as a vector ODE, every stage attitude
//! being `exp(Omega_k) ⊗ q0`, and the step ends at `q1 = exp(Omega) ⊗ q0`. So:
//!
//! - the method has order 4 (global error O(h^4)); the truncation of dexp^-1 after the
//!   Omega^2 term, with |Omega| = O(h), does not lower it (order 4 needs the terms up to
//!   Omega^2; without the 1/12 term the measured order drops to 3, without the 1/2 sign
//!   right to 2). The tests measure the order on a prescribed rotation about moving axes and
//!   with the energy balance of the full model;
//! - unit norm is kept by construction: every attitude is a product of unit quaternions
//!   (`exp` of a rotation vector), renormalised after each step so that rounding does not
//!   accumulate (the norm stays within a few 1e-16 of 1).
//!
//! The work of the motors, `integral of tau . omega10 dt` with `omega10 = K w`, is integrated
//! along with the state by the same stages and weights, so it has the same order: the energy
//! balance `work = change of kinetic + potential energy` holds to O(h^4).
//!
//! # Stopping
//!
//! Every state at which the model is evaluated (each stage of each step) is first checked by
//! [`Engine::kinematics`]: when the motion leaves the workspace (`Unreachable`) or reaches
//! a leg or parallel singularity (`LegSingular`, `ParallelSingular`, with the tolerances of
//! docs/model.md section 12), [`simulate`] stops with a [`Stopped`] error that keeps every
//! state computed so far. The edge of the workspace is a leg singularity (the leg stretched or
//! folded), where the links' inertia in M grows like `1 / det Z^2`: the dynamics stiffen and a
//! fixed step diverges before the tolerance is reached, so a step that turns the platform by
//! more than [`MAX_STEP_ROTATION`] is refused too, and no diverging state is kept. A parallel singularity is not a singularity of the dynamics (M stays
//! positive definite) but the motors lose their authority there, so the simulation stops too.
//!
//! # Engines
//!
//! The model is any [`Engine`]: the reference ([`ReferenceEngine`](crate::ReferenceEngine),
//! any robot) or the generated code of the example robot
//! ([`GeneratedEngine`](crate::GeneratedEngine)). Both evaluate the same equations to 1e-12
//! relative, so their simulations agree to the integrator's sensitivity to such differences
//! (`runtime/tests/simulation.rs` compares them along the example motion).

use std::fmt;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::{DynamicModel, Engine, ModelError, PlatformMotion};

/// Default time step \[s\] (1 ms).
pub const DEFAULT_DT: f64 = 1e-3;

/// Largest rotation \[rad\] a step may make, `max(angle(q0, q1), |w1 - w0| h)`: beyond it
/// the step is refused ([`SimulationError::StepTooLarge`]). A fourth-order step of 0.1 rad
/// errs by about 1e-6 rad; near a leg singularity the dynamics stiffen (the links' rates
/// grow like 1 / det Z) and a fixed-step integrator diverges, which this bound catches
/// before a diverging state is kept.
pub const MAX_STEP_ROTATION: f64 = 0.1;

/// Largest number of steps [`simulate`] accepts (each kept state takes about 120 bytes;
/// [`simulate_each`] keeps none).
pub const MAX_STEPS: usize = 10_000_000;

/// The state of the wrist at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Time t \[s\].
    pub t: f64,
    /// Platform attitude q (active sense, platform to T0 components, `v_0 = q * v_P`).
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity w of the platform, T0 components \[rad/s\].
    pub w: Vector3<f64>,
}

impl State {
    /// The platform at rest at the home pose (R = I) at time `t` \[s\], where the example
    /// motion starts.
    ///
    /// ```
    /// use agile_wrist::simulation::State;
    /// let s = State::home(0.0);
    /// assert_eq!(s.r(), nalgebra::Matrix3::identity());
    /// assert_eq!(s.w, nalgebra::Vector3::zeros());
    /// ```
    pub fn home(t: f64) -> Self {
        Self {
            t,
            attitude: UnitQuaternion::identity(),
            w: Vector3::zeros(),
        }
    }

    /// The model's orientation R = a_P0 = rot(q)^T (T0 components to platform components).
    ///
    /// ```
    /// use agile_wrist::simulation::State;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
    /// let s = State { t: 0.0, attitude: q, w: Vector3::zeros() };
    /// assert_eq!(s.r(), q.to_rotation_matrix().matrix().transpose());
    /// ```
    pub fn r(&self) -> Matrix3<f64> {
        self.attitude.to_rotation_matrix().matrix().transpose()
    }
}

/// Where the motor torques come from: a torque law `tau(t, state)` (feed-forward table,
/// feedback controller, ...). It is called at every stage of every step, with the stage's
/// time and state (`state.t`).
pub trait Controller {
    /// Why the torques could not be given.
    type Error;

    /// The torques tau \[N m\] of motors A, B, C (about +z1 of each leg, docs/model.md
    /// section 6) at `state`.
    fn torques(&mut self, state: &State) -> Result<Vector3<f64>, Self::Error>;
}

/// Every closure `FnMut(&State) -> Result<Vector3<f64>, E>` is a controller.
impl<F, E> Controller for F
where
    F: FnMut(&State) -> Result<Vector3<f64>, E>,
{
    type Error = E;

    fn torques(&mut self, state: &State) -> Result<Vector3<f64>, E> {
        self(state)
    }
}

/// One kept state of a simulation, with what the model gives there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The state.
    pub state: State,
    /// Actuated angles phi10 of legs A, B, C \[rad\] (inverse kinematics of the attitude).
    pub phi10: [f64; 3],
    /// Actuator rates omega10 = K w \[rad/s\].
    pub omega10: Vector3<f64>,
    /// Work of the motors since the start, `integral of tau . omega10 dt` \[J\], integrated
    /// with the integrator's own stages (order 4).
    pub work: f64,
}

/// Why a simulation stopped or could not start.
#[derive(Clone, Debug, PartialEq)]
pub enum SimulationError<E> {
    /// The time step is not a positive finite number.
    BadStep {
        /// The step given \[s\].
        dt: f64,
    },
    /// The end time is not finite or not after the start.
    BadTimes {
        /// Start \[s\].
        start: f64,
        /// End \[s\].
        end: f64,
    },
    /// The time span needs more than [`MAX_STEPS`] steps of size dt.
    TooManySteps {
        /// Steps needed.
        steps: f64,
    },
    /// The model cannot be evaluated at the state of time `t`: the motion left the workspace
    /// (`Unreachable`), reached a singularity (`LegSingular`, `ParallelSingular`), or the
    /// state is not valid (non-finite, too fast).
    Model {
        /// Time of the state (a stage of the step) \[s\].
        t: f64,
        /// What the model reports (names the leg where there is one).
        source: ModelError,
    },
    /// A step turns the platform by more than [`MAX_STEP_ROTATION`] (or changes its angular
    /// velocity by more than that over the step): the step is too large for the motion, or
    /// the integration diverges as the motion nears a singularity.
    StepTooLarge {
        /// Time at the start of the refused step \[s\].
        t: f64,
        /// `max(angle(q0, q1), |w1 - w0| h)` of the step \[rad\].
        rotation: f64,
    },
    /// The numbers of a stage state overflow the model: its angular velocity exceeds
    /// [`MAX_RATE`](crate::error::MAX_RATE) or overflows in the kinematics (`tau` is `None`),
    /// or the torques give an angular acceleration that overflows (`tau` holds them). Not a
    /// singularity (those are `Model` errors): the torques or the initial state are far beyond
    /// what the robot's bodies can follow at the time step.
    Overflow {
        /// Time of the stage state \[s\].
        t: f64,
        /// Its largest angular velocity component `max_i |w_i|` \[rad/s\].
        rate: f64,
        /// The torques \[N m\] when the dynamics overflowed, `None` for the kinematics.
        tau: Option<Vector3<f64>>,
    },
    /// The step times cannot be represented: near `max(|start|, |end|)` consecutive `f64`
    /// times are `resolution` apart, more than a thousandth of the step, so the steps would be
    /// unequal (or zero) whatever `dt`.
    UnrepresentableSteps {
        /// Start \[s\].
        start: f64,
        /// End \[s\].
        end: f64,
        /// The step `(end - start) / n` \[s\].
        step: f64,
        /// The spacing of `f64` numbers at the larger time \[s\].
        resolution: f64,
    },
    /// The controller gave no torques.
    Controller {
        /// Time of the state \[s\].
        t: f64,
        /// What the controller reports.
        source: E,
    },
    /// The controller gave a NaN or infinite torque.
    NonFiniteTorques {
        /// Time of the state \[s\].
        t: f64,
        /// The torques given \[N m\].
        tau: Vector3<f64>,
    },
}

impl<E: fmt::Display> fmt::Display for SimulationError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BadStep { dt } => {
                write!(f, "the time step must be a positive number, got {dt} s")
            }
            Self::BadTimes { start, end } => write!(
                f,
                "the simulation must end after it starts: from t = {start} s to t = {end} s"
            ),
            Self::TooManySteps { steps } => write!(
                f,
                "the time span needs {steps} steps, more than the {MAX_STEPS} allowed: use a \
                 larger time step"
            ),
            Self::Model { t, source } => {
                let what = match source {
                    ModelError::Unreachable { .. } => "the motion left the workspace",
                    ModelError::LegSingular { .. } | ModelError::ParallelSingular => {
                        "the motion reached a singularity"
                    }
                    _ => "the model cannot be evaluated",
                };
                write!(f, "{what} at t = {t} s: {source}")
            }
            Self::Overflow { t, rate, tau: None } => write!(
                f,
                "the angular velocity of the platform reached {} rad/s at t = {t} s, \
                 beyond the {max:e} rad/s the model evaluates (its rates and forces \
                 overflow): the torques or the initial state are far beyond what the robot's \
                 bodies can follow",
                sci(*rate),
                max = crate::error::MAX_RATE
            ),
            Self::Overflow {
                t,
                rate,
                tau: Some(tau),
            } => write!(
                f,
                "the angular acceleration overflows at t = {t} s under the torques ({}, {}, {}) \
                 N m at an angular velocity of {} rad/s: the torques (or the rate) are far too \
                 large for the inertia of the robot's bodies",
                sci(tau.x),
                sci(tau.y),
                sci(tau.z),
                sci(*rate)
            ),
            Self::UnrepresentableSteps {
                start,
                end,
                step,
                resolution,
            } => write!(
                f,
                "the times from t = {start} s to t = {end} s are {resolution:e} s apart as \
                 f64 numbers, too coarse for steps of {step:e} s (consecutive step times \
                 would be unequal, or equal): a smaller time step cannot help; shift the \
                 times to start near 0"
            ),
            Self::Controller { t, source } => {
                write!(f, "the controller failed at t = {t} s: {source}")
            }
            Self::StepTooLarge { t, rotation } => write!(
                f,
                "the step from t = {t} s turns the platform by {rotation:.3} rad, more than the \
                 {MAX_STEP_ROTATION} rad allowed: the motion is too fast for the time step \
                 (use a smaller one), or the integration diverges near a singularity"
            ),
            Self::NonFiniteTorques { t, tau } => write!(
                f,
                "the controller gave non-finite torques ({}, {}, {}) at t = {t} s",
                tau.x, tau.y, tau.z
            ),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for SimulationError<E> {}

/// A simulation that stopped early: the states computed before the error, and the error.
#[derive(Clone, Debug, PartialEq)]
pub struct Stopped<E> {
    /// Every state kept before the error (the first is the initial state, unless the error
    /// is there), each valid.
    pub samples: Vec<Sample>,
    /// Why the simulation stopped.
    pub error: SimulationError<E>,
}

impl<E: fmt::Display> fmt::Display for Stopped<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.samples.first(), self.samples.last()) {
            (Some(first), Some(last)) => write!(
                f,
                "{} ({} states kept, from t = {} s to t = {} s)",
                self.error,
                self.samples.len(),
                first.state.t,
                last.state.t
            ),
            _ => write!(f, "{} (no state kept)", self.error),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for Stopped<E> {}

/// What the model gives at one state: the checked kinematics and the actuator rates.
fn actuator_rates<E: Engine + ?Sized>(
    engine: &E,
    state: &State,
) -> Result<([f64; 3], Vector3<f64>), ModelError> {
    let kin = engine.kinematics(&at(state))?;
    Ok((kin.angles.phi10, Vector3::from(kin.omega[0])))
}

/// The platform state of `state` for the engine, without acceleration (what the forward
/// problem finds): R = rot(q)^T and w.
fn at(state: &State) -> PlatformMotion {
    PlatformMotion {
        r: state.r(),
        w: state.w,
        e: Vector3::zeros(),
    }
}

/// The angular acceleration e \[rad/s^2\] (T0) and the motors' power tau . omega10 \[W\] at
/// `state` under the torques of `controller`, after checking the state (workspace,
/// singularities).
fn derivatives<E: Engine + ?Sized, C: Controller>(
    engine: &E,
    model: DynamicModel,
    state: &State,
    controller: &mut C,
) -> Result<(Vector3<f64>, f64), SimulationError<C::Error>> {
    let t = state.t;
    let (_, omega10) = actuator_rates(engine, state).map_err(|e| model_error(state, None, e))?;
    let tau = controller
        .torques(state)
        .map_err(|source| SimulationError::Controller { t, source })?;
    if !tau.iter().all(|x| x.is_finite()) {
        return Err(SimulationError::NonFiniteTorques { t, tau });
    }
    let e = engine
        .forward_dynamics(&at(state), &tau, model)
        .map_err(|e| model_error(state, Some(tau), e))?;
    Ok((e, tau.dot(&omega10)))
}

/// The error of the model at `state`: `Overflow` (with the rate and, in the dynamics, the
/// torques) for the model's `Overflow`, `Model` otherwise.
fn model_error<E>(
    state: &State,
    tau: Option<Vector3<f64>>,
    source: ModelError,
) -> SimulationError<E> {
    match source {
        ModelError::Overflow => SimulationError::Overflow {
            t: state.t,
            rate: state.w.amax(),
            tau,
        },
        source => SimulationError::Model { t: state.t, source },
    }
}

/// `x` in scientific notation (`1e308`, `-2.5e-3`), `0` for zero: the huge and tiny numbers
/// of the overflow messages, which `{}` would print with hundreds of digits.
fn sci(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:e}")
    }
}

/// The distance from `x` to the next larger `f64` in magnitude (0 for 0, NaN for non-finite).
fn spacing(x: f64) -> f64 {
    let x = x.abs();
    f64::from_bits(x.to_bits() + 1) - x
}

/// `dexp^-1_Omega(v)` on so(3) (rotation vectors, right trivialisation), truncated after the
/// Omega^2 term: enough for order 4 (module docs).
fn dexp_inv(omega: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let c = omega.cross(v);
    v - c * 0.5 + omega.cross(&c) / 12.0
}

/// One RKMK4 step from `state` to the time `t_next`, with `accel(state)` giving the angular
/// acceleration and the power at a stage state; returns the new state and the work increment.
fn rkmk4<E>(
    state: &State,
    t_next: f64,
    mut accel: impl FnMut(&State) -> Result<(Vector3<f64>, f64), E>,
) -> Result<(State, f64), E> {
    let h = t_next - state.t;
    let (q0, w0) = (state.attitude, state.w);
    let at = |t: f64, omega: &Vector3<f64>, w: Vector3<f64>| State {
        t,
        attitude: UnitQuaternion::from_scaled_axis(*omega) * q0,
        w,
    };
    let t_half = state.t + 0.5 * h;
    let (a1, p1) = accel(state)?;
    let k1 = w0;
    let omega2 = k1 * (0.5 * h);
    let w2 = w0 + a1 * (0.5 * h);
    let (a2, p2) = accel(&at(t_half, &omega2, w2))?;
    let k2 = dexp_inv(&omega2, &w2);
    let omega3 = k2 * (0.5 * h);
    let w3 = w0 + a2 * (0.5 * h);
    let (a3, p3) = accel(&at(t_half, &omega3, w3))?;
    let k3 = dexp_inv(&omega3, &w3);
    let omega4 = k3 * h;
    let w4 = w0 + a3 * h;
    let (a4, p4) = accel(&at(t_next, &omega4, w4))?;
    let k4 = dexp_inv(&omega4, &w4);
    let omega = (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    let attitude =
        UnitQuaternion::new_normalize((UnitQuaternion::from_scaled_axis(omega) * q0).into_inner());
    let w = w0 + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
    let work = (p1 + 2.0 * (p2 + p3) + p4) * (h / 6.0);
    Ok((
        State {
            t: t_next,
            attitude,
            w,
        },
        work,
    ))
}

/// One integrator step (RKMK4, module docs) from `state` to time `t_next` \[s\] under the
/// torques of `controller`, for the complete or the simplified model of `engine`. Returns the
/// new state and the work of the motors over the step \[J\].
///
/// Errors: a stage state outside the workspace or at a singularity (`Model`), the
/// controller's error (`Controller`) or non-finite torques (`NonFiniteTorques`), each with
/// the stage's time; a step turning by more than [`MAX_STEP_ROTATION`] (`StepTooLarge`).
///
/// ```
/// use agile_wrist::simulation::{step, State};
/// use agile_wrist::{DynamicModel, ReferenceEngine, RobotParams};
/// use std::convert::Infallible;
/// let engine = ReferenceEngine::new(RobotParams::agile_wrist());
/// // Without torques the platform starts to fall from the home pose under gravity.
/// let mut no_torques = |_: &State| Ok::<_, Infallible>(nalgebra::Vector3::zeros());
/// let (next, work) = step(&engine, DynamicModel::Complete, &State::home(0.0), 0.001, &mut no_torques)?;
/// assert_eq!((next.t, work), (0.001, 0.0));
/// assert!(next.w.norm() > 0.0);
/// # Ok::<(), agile_wrist::simulation::SimulationError<Infallible>>(())
/// ```
pub fn step<E: Engine + ?Sized, C: Controller>(
    engine: &E,
    model: DynamicModel,
    state: &State,
    t_next: f64,
    controller: &mut C,
) -> Result<(State, f64), SimulationError<C::Error>> {
    let (next, work) = rkmk4(state, t_next, |s| derivatives(engine, model, s, controller))?;
    let h = t_next - state.t;
    let rotation = state
        .attitude
        .angle_to(&next.attitude)
        .max((next.w - state.w).norm() * h);
    if rotation.is_nan() || rotation > MAX_STEP_ROTATION {
        return Err(SimulationError::StepTooLarge {
            t: state.t,
            rotation,
        });
    }
    Ok((next, work))
}

/// The number of equal steps of at most `dt` (to rounding) that cover `span`: `span / dt`
/// rounded up, a quotient within 1e-9 (relative) of a whole number counting as that number.
fn step_count<E>(span: f64, dt: f64) -> Result<usize, SimulationError<E>> {
    let ratio = span / dt;
    let nearest = ratio.round();
    let steps = if (ratio - nearest).abs() <= 1e-9 * nearest.max(1.0) {
        nearest
    } else {
        ratio.ceil()
    };
    if steps.is_nan() || steps > MAX_STEPS as f64 {
        return Err(SimulationError::TooManySteps { steps });
    }
    Ok((steps as usize).max(1))
}

/// Simulates the wrist from `initial` (at time `initial.t`) to time `end` \[s\] under the
/// torques of `controller`, with equal steps of at most `dt` \[s\] (`span / dt` rounded up,
/// [`DEFAULT_DT`] is 1 ms), for the complete or the simplified model of `engine` (module
/// docs, "Engines"). Returns every state,
/// the initial one first and one per step, each with its actuated angles and the motor work.
///
/// The step times are `t_j = t0 + (end - t0) j / n`, so the last state is at `end` exactly.
/// On error ([`SimulationError`]: bad dt or times, then model, controller or torque errors)
/// the result is a [`Stopped`] holding every state computed before (none when the initial
/// state itself cannot be evaluated).
///
/// ```
/// use agile_wrist::simulation::{simulate, State, DEFAULT_DT};
/// use agile_wrist::trajectory::EulerMotion;
/// use agile_wrist::{DynamicModel, Engine, GeneratedEngine, PlatformMotion};
/// // The generated code of the example robot; `ReferenceEngine::new(params)` for any robot.
/// let engine = GeneratedEngine;
/// let motion = EulerMotion::example();
/// // Feed-forward: the torques of the example motion at the stage's time.
/// let mut controller = |s: &State| {
///     engine.inverse_dynamics(&motion.at(s.t), DynamicModel::Complete).map(|d| d.tau)
/// };
/// let samples = simulate(&engine, DynamicModel::Complete, State::home(0.0), 0.1, DEFAULT_DT, &mut controller)?;
/// assert_eq!(samples.len(), 101);
/// let last = samples.last().unwrap().state;
/// let expected = PlatformMotion::from_euler(motion.euler(0.1).alpha, [0.0; 3], [0.0; 3]).attitude();
/// assert!(last.attitude.angle_to(&expected) < 1e-10);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn simulate<E: Engine + ?Sized, C: Controller>(
    engine: &E,
    model: DynamicModel,
    initial: State,
    end: f64,
    dt: f64,
    controller: &mut C,
) -> Result<Vec<Sample>, Stopped<C::Error>> {
    let mut samples = Vec::new();
    let keep = |sample: &Sample| {
        samples.push(*sample);
        Ok::<(), std::convert::Infallible>(())
    };
    match simulate_each(engine, model, initial, end, dt, controller, keep) {
        Ok(Ok(())) => Ok(samples),
        Ok(Err(error)) => Err(Stopped { samples, error }),
        Err(never) => match never {},
    }
}

/// [`simulate`] without keeping the states: each sample is handed to `sink` as soon as it is
/// computed, so memory does not grow with the number of steps (the command line streams a
/// simulation of [`MAX_STEPS`] steps into a file this way). The samples, their times and the
/// errors are those of [`simulate`]: the outer `Err` is the sink's own error (the simulation
/// stops at once), the inner one why the simulation stopped, after every sample before it
/// was given to `sink`.
///
/// ```
/// use agile_wrist::simulation::{simulate_each, State};
/// use agile_wrist::{DynamicModel, ReferenceEngine, RobotParams};
/// use std::convert::Infallible;
/// let engine = ReferenceEngine::new(RobotParams::agile_wrist());
/// let mut hold = |_: &State| Ok::<_, Infallible>(nalgebra::Vector3::new(0.0, 0.0, 0.0));
/// let mut count = 0;
/// let outcome = simulate_each(&engine, DynamicModel::Complete, State::home(0.0), 0.01, 1e-3,
///     &mut hold, |_| { count += 1; Ok::<(), Infallible>(()) });
/// assert_eq!(outcome, Ok(Ok(())));
/// assert_eq!(count, 11);
/// ```
pub fn simulate_each<E: Engine + ?Sized, C: Controller, S>(
    engine: &E,
    model: DynamicModel,
    initial: State,
    end: f64,
    dt: f64,
    controller: &mut C,
    mut sink: impl FnMut(&Sample) -> Result<(), S>,
) -> Result<Result<(), SimulationError<C::Error>>, S> {
    if !(dt.is_finite() && dt > 0.0) {
        return Ok(Err(SimulationError::BadStep { dt }));
    }
    let start = initial.t;
    if !(start.is_finite() && end.is_finite() && end > start) {
        return Ok(Err(SimulationError::BadTimes { start, end }));
    }
    let span = end - start;
    let n = match step_count(span, dt) {
        Ok(n) => n,
        Err(error) => return Ok(Err(error)),
    };
    let h = span / n as f64;
    let resolution = spacing(start.abs().max(end.abs()));
    if resolution > 1e-3 * h {
        return Ok(Err(SimulationError::UnrepresentableSteps {
            start,
            end,
            step: h,
            resolution,
        }));
    }
    let mut state = initial;
    let mut work = 0.0;
    for j in 0..=n {
        match actuator_rates(engine, &state) {
            Ok((phi10, omega10)) => sink(&Sample {
                state,
                phi10,
                omega10,
                work,
            })?,
            Err(source) => return Ok(Err(model_error(&state, None, source))),
        }
        if j == n {
            break;
        }
        let t_next = if j + 1 == n {
            end
        } else {
            start + span * (j + 1) as f64 / n as f64
        };
        match step(engine, model, &state, t_next, controller) {
            Ok((next, dw)) => {
                state = next;
                work += dw;
            }
            Err(error) => return Ok(Err(error)),
        }
    }
    Ok(Ok(()))
}

/// Motor torques sampled over time and interpolated linearly between the samples: a
/// [`Controller`] that ignores the state (feed-forward). Outside the sampled time range it
/// refuses to extrapolate ([`OutOfRange`]).
#[derive(Clone, Debug, PartialEq)]
pub struct TorqueTable {
    t: Vec<f64>,
    tau: Vec<Vector3<f64>>,
}

/// A time outside the range of a [`TorqueTable`].
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("no torques at t = {t} s: the table covers t = {first} s to {last} s only")]
pub struct OutOfRange {
    /// The time asked for \[s\].
    pub t: f64,
    /// First sample time \[s\].
    pub first: f64,
    /// Last sample time \[s\].
    pub last: f64,
}

/// Why a [`TorqueTable`] cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// Fewer than two samples, or not one torque per time.
    #[error("a torque table needs at least two samples and one torque per time")]
    TooFew,
    /// A time or a torque is NaN or infinite.
    #[error("sample {index} of the torque table holds a non-finite number")]
    NonFinite {
        /// Index of the sample (0-based).
        index: usize,
    },
    /// The times do not increase strictly.
    #[error("the times of the torque table do not increase at sample {index}")]
    NotIncreasing {
        /// Index of the sample (0-based) whose time is not after the previous one.
        index: usize,
    },
}

impl TorqueTable {
    /// A table of torques `tau[j]` \[N m\] (motors A, B, C) at the strictly increasing,
    /// finite times `t[j]` \[s\] (at least two).
    ///
    /// ```
    /// use agile_wrist::simulation::TorqueTable;
    /// use nalgebra::Vector3;
    /// let table = TorqueTable::new(vec![0.0, 1.0], vec![Vector3::zeros(), Vector3::new(2.0, 4.0, -2.0)])?;
    /// assert_eq!(table.at(0.25)?, Vector3::new(0.5, 1.0, -0.5));
    /// assert!(table.at(1.5).is_err());
    /// assert_eq!(table.range(), (0.0, 1.0));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(t: Vec<f64>, tau: Vec<Vector3<f64>>) -> Result<Self, TableError> {
        if t.len() < 2 || t.len() != tau.len() {
            return Err(TableError::TooFew);
        }
        for (index, (time, torque)) in t.iter().zip(&tau).enumerate() {
            if !time.is_finite() || !torque.iter().all(|x| x.is_finite()) {
                return Err(TableError::NonFinite { index });
            }
            if index > 0 && *time <= t[index - 1] {
                return Err(TableError::NotIncreasing { index });
            }
        }
        Ok(Self { t, tau })
    }

    /// The first and last sample times \[s\].
    ///
    /// ```
    /// use agile_wrist::simulation::TorqueTable;
    /// let table = TorqueTable::new(vec![0.5, 2.0], vec![nalgebra::Vector3::zeros(); 2])?;
    /// assert_eq!(table.range(), (0.5, 2.0));
    /// # Ok::<(), agile_wrist::simulation::TableError>(())
    /// ```
    pub fn range(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }

    /// The torques at time `t` \[s\], interpolated linearly between the two samples around
    /// it (the sample itself at a sample time); an error outside the sampled range.
    ///
    /// ```
    /// use agile_wrist::simulation::TorqueTable;
    /// use nalgebra::Vector3;
    /// let table = TorqueTable::new(vec![0.0, 1.0, 3.0], vec![Vector3::x(), Vector3::y(), Vector3::z()])?;
    /// assert_eq!(table.at(1.0)?, Vector3::y());
    /// assert_eq!(table.at(2.0)?, Vector3::new(0.0, 0.5, 0.5));
    /// assert!(table.at(-0.1).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn at(&self, t: f64) -> Result<Vector3<f64>, OutOfRange> {
        let (first, last) = self.range();
        if !(t >= first && t <= last) {
            return Err(OutOfRange { t, first, last });
        }
        // The first sample after t (1 ..= len - 1), so that t lies in [t[j-1], t[j]].
        let j = self
            .t
            .partition_point(|&s| s <= t)
            .clamp(1, self.t.len() - 1);
        let (t0, t1) = (self.t[j - 1], self.t[j]);
        let s = (t - t0) / (t1 - t0);
        Ok(self.tau[j - 1] * (1.0 - s) + self.tau[j] * s)
    }
}

impl Controller for TorqueTable {
    type Error = OutOfRange;

    fn torques(&mut self, state: &State) -> Result<Vector3<f64>, OutOfRange> {
        self.at(state.t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    /// Rates of the prescribed rotation `rot(q(t)) = Rz(A t) Ry(B t)` (active): w = A z +
    /// Rz(A t) (B y) in T0, whose derivative is known, so the integrator's attitude can be
    /// compared with the exact one.
    const A: f64 = 1.3;
    const B: f64 = 2.1;

    fn prescribed_q(t: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), A * t)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), B * t)
    }

    fn prescribed_w(t: f64) -> Vector3<f64> {
        let (s, c) = (A * t).sin_cos();
        Vector3::new(-B * s, B * c, A)
    }

    fn prescribed_e(t: f64) -> Vector3<f64> {
        let (s, c) = (A * t).sin_cos();
        Vector3::new(-A * B * c, -A * B * s, 0.0)
    }

    /// Largest attitude error along [0, 1] with n steps of the prescribed rotation.
    fn prescribed_error(n: usize) -> f64 {
        let mut state = State {
            t: 0.0,
            attitude: prescribed_q(0.0),
            w: prescribed_w(0.0),
        };
        let mut worst = 0.0_f64;
        for j in 0..n {
            let t_next = (j + 1) as f64 / n as f64;
            let (next, _) = rkmk4(&state, t_next, |s| {
                Ok::<_, Infallible>((prescribed_e(s.t), 0.0))
            })
            .expect("infallible");
            state = next;
            worst = worst.max(state.attitude.angle_to(&prescribed_q(state.t)));
        }
        worst
    }

    #[test]
    fn the_integrator_has_order_4_on_a_prescribed_rotation_about_moving_axes() {
        let errors: Vec<f64> = [10, 20, 40, 80]
            .iter()
            .map(|&n| prescribed_error(n))
            .collect();
        for pair in errors.windows(2) {
            let order = (pair[0] / pair[1]).log2();
            assert!((3.8..4.3).contains(&order), "order {order}: {errors:?}");
        }
    }

    #[test]
    fn the_angular_velocity_in_t0_multiplies_from_the_left() {
        // A uniform rotation about z0 of a tilted platform: exact for any step.
        let q0 = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.7);
        let w = Vector3::new(0.0, 0.0, 2.0);
        let state = State {
            t: 0.0,
            attitude: q0,
            w,
        };
        let (next, _) = rkmk4(&state, 0.1, |_| {
            Ok::<_, Infallible>((Vector3::zeros(), 0.0))
        })
        .expect("infallible");
        let left = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.2) * q0;
        let right = q0 * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.2);
        assert!(next.attitude.angle_to(&left) < 1e-15);
        assert!(next.attitude.angle_to(&right) > 0.1);
    }

    #[test]
    fn step_counts_round_up_except_for_whole_quotients() {
        assert_eq!(step_count::<()>(1.0, 1e-3), Ok(1000));
        assert_eq!(step_count::<()>(0.3, 0.1), Ok(3));
        assert_eq!(step_count::<()>(1.0, 0.3), Ok(4));
        assert_eq!(step_count::<()>(1e-6, 1.0), Ok(1));
        assert!(step_count::<()>(1e3, 1e-6).is_err());
    }
}
