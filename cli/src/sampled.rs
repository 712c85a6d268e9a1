//! Angular velocity and acceleration of a platform known only by its attitude at sampled
//! instants (the `torques` command when the motion file gives no `wx,wy,wz` or `ex,ey,ez`).
//!
//! **Method.** At sample j, every neighbouring attitude q_k used by the stencil is taken
//! relative to q_j and log-mapped to a rotation vector in T0 components,
//!
//! ```text
//! theta_k = log(q_k q_j^-1)          (theta_j = 0)
//! ```
//!
//! so that `q(t) = exp(theta(t)) q_j` near t_j. With theta(t_j) = 0, the T0 angular velocity
//! and acceleration at t_j are exactly `w = theta'(t_j)` and `e = theta''(t_j)` (the
//! derivative of the exponential map is `I + [theta]x / 2 + O(theta^2)`, whose correction
//! terms vanish at theta = 0, and their first derivative too for e). The derivatives of
//! theta are then polynomial-interpolation (finite-difference) formulas on the actual,
//! possibly non-uniform sample times ([`fd_weights`]):
//!
//! - w: three consecutive samples (j-1, j, j+1; one-sided 0, 1, 2 and n-3, n-2, n-1 at the
//!   ends), error `O(h^2)`;
//! - e: four consecutive samples (j-1 .. j+2 where possible, one-sided at the ends), error
//!   `O(h^2)` also for irregular spacing (three points would give only `O(h)` there); on a
//!   uniform grid the interior formula is the usual second difference.
//!
//! Here h is the largest time step in the stencil. Both are **exact for a uniform rotation
//! about a fixed axis**, at any spacing: then `q(t) = exp((t - t_j) w) q_j` exactly, so
//! `theta_k = (t_k - t_j) w` is linear in time, and interpolation formulas of degree >= 1
//! reproduce a linear function and its derivatives (w, and e = 0) exactly, up to rounding.
//!
//! When the rates are given but not the accelerations, e is the three-point derivative of the
//! given w (`e = dw/dt` in the fixed frame T0), also `O(h^2)`.
//!
//! Each log map needs the relative rotation to be well below pi (q and -q are the same
//! attitude and the shorter rotation is taken); a stencil spanning more than
//! [`MAX_STENCIL_ANGLE`] is refused as undersampled.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{UnitQuaternion, Vector3};

/// Samples needed to derive the angular velocity (three-point formulas).
pub const SAMPLES_FOR_RATES: usize = 3;
/// Samples needed to derive the angular acceleration from attitudes (four-point formulas).
pub const SAMPLES_FOR_ACCELERATIONS: usize = 4;
/// Largest rotation `[rad]` between two attitudes of one stencil: beyond it the motion is
/// too coarsely sampled for the formulas (and the log map nears its ambiguity at pi).
pub const MAX_STENCIL_ANGLE: f64 = FRAC_PI_2;

/// Why rates or accelerations cannot be derived from the samples. Samples are numbered from 0.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SampledError {
    /// Fewer samples than the formulas need.
    #[error("{given} samples are too few: at least {needed} are needed to derive the {what}")]
    TooFewSamples {
        /// Samples given.
        given: usize,
        /// Samples needed.
        needed: usize,
        /// `"angular velocity"` or `"angular acceleration"`.
        what: &'static str,
    },
    /// The sample times do not increase.
    #[error("the time of sample {index} does not increase")]
    NotIncreasing {
        /// The sample whose time is not larger than the one before.
        index: usize,
    },
    /// A derived rate or acceleration is not finite or beyond what the model evaluates
    /// (`agile_wrist::error::MAX_RATE`, `MAX_ACCELERATION`): the samples are too close in
    /// time for the rotation between them to be divided by their time step.
    #[error(
        "the {what} derived at sample {index} is {magnitude:e}, not a number the model \
         evaluates: the samples around it are only {step:e} s apart"
    )]
    TooClose {
        /// The sample.
        index: usize,
        /// `"angular velocity"` or `"angular acceleration"`.
        what: &'static str,
        /// The largest component of the derived vector (infinite or NaN, or beyond the limit).
        magnitude: f64,
        /// The smallest time step between the sample and its neighbours `[s]`.
        step: f64,
    },
    /// Two attitudes of one stencil are too far apart.
    #[error(
        "the attitude turns by {angle:.3} rad between samples {first} and {second}, more than \
         the {max:.3} rad allowed between samples used together: sample the motion more densely",
        max = MAX_STENCIL_ANGLE
    )]
    Undersampled {
        /// The stencil's centre sample.
        first: usize,
        /// The sample too far from it.
        second: usize,
        /// The rotation angle between them `[rad]`.
        angle: f64,
    },
}

/// The rotation vector (axis times angle `[rad]`, angle in [0, pi]) of `q`, taking the shorter
/// of the two rotations q and -q. Uses `atan2`, accurate for small angles (nalgebra's
/// `scaled_axis` goes through `acos(w)`, which loses half the digits there).
pub fn log_map(q: &UnitQuaternion<f64>) -> Vector3<f64> {
    let (mut w, mut v) = (q.scalar(), q.vector().into_owned());
    if w < 0.0 {
        w = -w;
        v = -v;
    }
    let s = v.norm();
    if s == 0.0 {
        return Vector3::zeros();
    }
    v * (2.0 * s.atan2(w) / s)
}

/// Finite-difference weights at `x0` on the `nodes` (distinct, any order and spacing): entry k
/// holds the weights of node k for the value, the first and the second derivative, so that
/// `f^(d)(x0) ~ sum_k weights[k][d] f(x_k)`, exact for polynomials of degree below
/// `nodes.len()`. Fornberg's recursion (Math. Comp. 51 (1988) 699-706).
pub fn fd_weights(x0: f64, nodes: &[f64]) -> Vec<[f64; 3]> {
    let n = nodes.len();
    let mut c = vec![[0.0; 3]; n];
    if n == 0 {
        return c;
    }
    c[0][0] = 1.0;
    let mut c1 = 1.0;
    let mut c4 = nodes[0] - x0;
    for i in 1..n {
        let mn = i.min(2);
        let mut c2 = 1.0;
        let c5 = c4;
        c4 = nodes[i] - x0;
        for j in 0..i {
            let c3 = nodes[i] - nodes[j];
            c2 *= c3;
            if j == i - 1 {
                for k in (1..=mn).rev() {
                    c[i][k] = c1 * (k as f64 * c[i - 1][k - 1] - c5 * c[i - 1][k]) / c2;
                }
                c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
            }
            for k in (1..=mn).rev() {
                c[j][k] = (c4 * c[j][k] - k as f64 * c[j][k - 1]) / c3;
            }
            c[j][0] = c4 * c[j][0] / c3;
        }
        c1 = c2;
    }
    c
}

/// The `len` consecutive sample indices used at sample `j` of `n`: centred as far as the ends
/// allow, starting one before j (`j-1 .. j-1+len`).
fn stencil(j: usize, n: usize, len: usize) -> std::ops::Range<usize> {
    let start = j.saturating_sub(1).min(n - len);
    start..start + len
}

fn check(t: &[f64], needed: usize, what: &'static str) -> Result<(), SampledError> {
    if t.len() < needed {
        return Err(SampledError::TooFewSamples {
            given: t.len(),
            needed,
            what,
        });
    }
    // NaN times count as not increasing.
    match t.windows(2).position(|w| !increases(w[0], w[1])) {
        Some(i) => Err(SampledError::NotIncreasing { index: i + 1 }),
        None => Ok(()),
    }
}

/// `after > before` (NaN counts as not increasing).
fn increases(before: f64, after: f64) -> bool {
    after.partial_cmp(&before) == Some(std::cmp::Ordering::Greater)
}

/// Derivative of order `order` (1 or 2) of the attitude at sample `j` from the samples of
/// `nodes`, given by `t(k)` and `q(k)` (see the module documentation).
fn attitude_derivative_at<'a>(
    j: usize,
    nodes: std::ops::Range<usize>,
    t: impl Fn(usize) -> f64,
    q: impl Fn(usize) -> &'a UnitQuaternion<f64>,
    order: usize,
) -> Result<Vector3<f64>, SampledError> {
    let s: Vec<f64> = nodes.clone().map(|k| t(k) - t(j)).collect();
    let weights = fd_weights(0.0, &s);
    let inverse = q(j).inverse();
    let mut sum = Vector3::zeros();
    for (k, weight) in nodes.zip(&weights) {
        if k == j {
            continue; // theta_j = 0
        }
        let theta = log_map(&(q(k) * inverse));
        let angle = theta.norm();
        if angle > MAX_STENCIL_ANGLE {
            return Err(SampledError::Undersampled {
                first: j,
                second: k,
                angle,
            });
        }
        sum += theta * weight[order];
    }
    Ok(sum)
}

/// Time derivative at sample `j` of the vectors `v(k)` of `nodes` (three-point formulas).
fn vector_derivative_at<'a>(
    j: usize,
    nodes: std::ops::Range<usize>,
    t: impl Fn(usize) -> f64,
    v: impl Fn(usize) -> &'a Vector3<f64>,
) -> Vector3<f64> {
    let s: Vec<f64> = nodes.clone().map(|k| t(k) - t(j)).collect();
    nodes
        .zip(fd_weights(0.0, &s))
        .map(|(k, weight)| v(k) * weight[1])
        .sum()
}

/// Derivative of order `order` (1 or 2) of the attitude at every sample, from `len`-point
/// stencils of log-mapped relative rotations (see the module documentation).
fn attitude_derivative(
    t: &[f64],
    q: &[UnitQuaternion<f64>],
    order: usize,
    len: usize,
) -> Result<Vec<Vector3<f64>>, SampledError> {
    let n = t.len().min(q.len());
    (0..n)
        .map(|j| attitude_derivative_at(j, stencil(j, n, len), |k| t[k], |k| &q[k], order))
        .collect()
}

/// Angular velocity w `[rad/s]` (T0 components) at every sample of the attitudes `q` (active
/// sense, platform to T0) at the increasing times `t` `[s]`; three-point formulas, `O(h^2)`.
pub fn angular_velocities(
    t: &[f64],
    q: &[UnitQuaternion<f64>],
) -> Result<Vec<Vector3<f64>>, SampledError> {
    check(t, SAMPLES_FOR_RATES, "angular velocity")?;
    attitude_derivative(t, q, 1, SAMPLES_FOR_RATES)
}

/// Angular acceleration e `[rad/s^2]` (T0 components) at every sample of the attitudes `q`
/// at the increasing times `t` `[s]`; four-point formulas, `O(h^2)`.
pub fn angular_accelerations(
    t: &[f64],
    q: &[UnitQuaternion<f64>],
) -> Result<Vec<Vector3<f64>>, SampledError> {
    check(t, SAMPLES_FOR_ACCELERATIONS, "angular acceleration")?;
    attitude_derivative(t, q, 2, SAMPLES_FOR_ACCELERATIONS)
}

/// Time derivative of sampled vectors `v` at the increasing times `t` `[s]` (three-point
/// formulas, `O(h^2)`): the angular acceleration from given angular velocities.
pub fn derivative(t: &[f64], v: &[Vector3<f64>]) -> Result<Vec<Vector3<f64>>, SampledError> {
    check(t, SAMPLES_FOR_RATES, "angular acceleration")?;
    let n = t.len().min(v.len());
    Ok((0..n)
        .map(|j| vector_derivative_at(j, stencil(j, n, SAMPLES_FOR_RATES), |k| t[k], |k| &v[k]))
        .collect())
}

/// One sample as the streaming derivation takes it: time `[s]`, attitude, and the angular
/// velocity and acceleration when they are given.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Given {
    /// Time `[s]`.
    pub t: f64,
    /// Attitude (platform to T0 components).
    pub q: UnitQuaternion<f64>,
    /// Angular velocity `[rad/s]` (T0), when given.
    pub w: Option<Vector3<f64>>,
    /// Angular acceleration `[rad/s^2]` (T0), when given.
    pub e: Option<Vector3<f64>>,
}

/// A sample whose rates are known: its index (from 0), the sample, and its angular velocity
/// `[rad/s]` and acceleration `[rad/s^2]` (T0), given or derived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Completed {
    /// Index of the sample in the stream (from 0).
    pub index: usize,
    /// The sample as pushed.
    pub sample: Given,
    /// Angular velocity w `[rad/s]`.
    pub w: Vector3<f64>,
    /// Angular acceleration e `[rad/s^2]`.
    pub e: Vector3<f64>,
}

/// The derivation of [`angular_velocities`], [`angular_accelerations`] and [`derivative`]
/// over a stream of samples, with the same stencils and the same numbers, but holding only a
/// few samples at a time: sample j is complete as soon as the samples its stencils need have
/// arrived (two more at most), or at [`Differentiator::finish`] for the last ones. So a motion
/// of any length is derived in constant memory.
#[derive(Clone, Debug)]
pub struct Differentiator {
    derive_w: bool,
    derive_e: bool,
    /// Samples from index `first` on.
    window: std::collections::VecDeque<Given>,
    first: usize,
    /// Samples pushed.
    count: usize,
    /// The next sample to complete.
    next: usize,
}

impl Differentiator {
    /// A derivation of w when `w_given` is false, of e when `e_given` is false (from the
    /// attitudes when w is derived too, from the given w otherwise).
    pub fn new(w_given: bool, e_given: bool) -> Self {
        Self {
            derive_w: !w_given,
            derive_e: !e_given,
            window: std::collections::VecDeque::new(),
            first: 0,
            count: 0,
            next: 0,
        }
    }

    /// The longest stencil in use (0 when nothing is derived).
    fn longest(&self) -> usize {
        match (self.derive_w, self.derive_e) {
            (_, true) if self.derive_w => SAMPLES_FOR_ACCELERATIONS,
            (true, _) | (_, true) => SAMPLES_FOR_RATES,
            (false, false) => 0,
        }
    }

    fn at(&self, k: usize) -> &Given {
        &self.window[k - self.first]
    }

    /// w and e of sample `j` of the `n` known so far.
    fn complete(&self, j: usize, n: usize) -> Result<(Vector3<f64>, Vector3<f64>), SampledError> {
        let t = |k: usize| self.at(k).t;
        let q = |k: usize| &self.at(k).q;
        let given = self.at(j);
        let w = match given.w {
            Some(w) if !self.derive_w => w,
            _ => attitude_derivative_at(j, stencil(j, n, SAMPLES_FOR_RATES), t, q, 1)?,
        };
        let e = match given.e {
            Some(e) if !self.derive_e => e,
            _ if self.derive_w => {
                attitude_derivative_at(j, stencil(j, n, SAMPLES_FOR_ACCELERATIONS), t, q, 2)?
            }
            _ => vector_derivative_at(j, stencil(j, n, SAMPLES_FOR_RATES), t, |k| {
                self.at(k).w.as_ref().unwrap_or(&ZERO)
            }),
        };
        let step = [j.wrapping_sub(1), j + 1]
            .iter()
            .filter(|k| (self.first..self.first + self.window.len()).contains(k))
            .map(|k| (t(*k) - t(j)).abs())
            .fold(f64::INFINITY, f64::min);
        for (value, limit, what, derived) in [
            (
                w,
                agile_wrist::error::MAX_RATE,
                "angular velocity",
                self.derive_w,
            ),
            (
                e,
                agile_wrist::error::MAX_ACCELERATION,
                "angular acceleration",
                self.derive_e,
            ),
        ] {
            let nan = value.iter().any(|x| x.is_nan());
            let magnitude = if nan { f64::NAN } else { value.amax() };
            if derived && (nan || magnitude > limit) {
                return Err(SampledError::TooClose {
                    index: j,
                    what,
                    magnitude,
                    step,
                });
            }
        }
        Ok((w, e))
    }

    /// Samples `self.next ..= last` completed.
    fn drain(&mut self, last: usize, n: usize) -> Result<Vec<Completed>, SampledError> {
        let mut done = Vec::new();
        while self.next <= last && self.next < n {
            let j = self.next;
            let (w, e) = self.complete(j, n)?;
            done.push(Completed {
                index: j,
                sample: *self.at(j),
                w,
                e,
            });
            self.next += 1;
        }
        // Keep what later stencils can still reach (they start at next - 3 at the earliest).
        while self.first + 4 < self.next {
            self.window.pop_front();
            self.first += 1;
        }
        Ok(done)
    }

    /// Adds the next sample; returns the samples completed by it, in order.
    pub fn push(&mut self, sample: Given) -> Result<Vec<Completed>, SampledError> {
        if let Some(previous) = self.window.back() {
            if !increases(previous.t, sample.t) {
                return Err(SampledError::NotIncreasing { index: self.count });
            }
        }
        self.window.push_back(sample);
        self.count += 1;
        let len = self.longest();
        if self.count < len {
            return Ok(Vec::new());
        }
        // Sample j >= 1 needs j - 1 + len samples, sample 0 needs len.
        let last = if len == 0 {
            self.count - 1
        } else {
            self.count + 1 - len
        };
        let n = self.count;
        self.drain(last, n)
    }

    /// The samples not completed yet, now that every sample has been pushed; the error when
    /// there are too few samples to derive what is derived.
    pub fn finish(mut self) -> Result<Vec<Completed>, SampledError> {
        let (needed, what) = if self.derive_w {
            (SAMPLES_FOR_RATES, "angular velocity")
        } else {
            (SAMPLES_FOR_RATES, "angular acceleration")
        };
        if (self.derive_w || self.derive_e) && self.count < needed {
            return Err(SampledError::TooFewSamples {
                given: self.count,
                needed,
                what,
            });
        }
        if self.derive_w && self.derive_e && self.count < SAMPLES_FOR_ACCELERATIONS {
            return Err(SampledError::TooFewSamples {
                given: self.count,
                needed: SAMPLES_FOR_ACCELERATIONS,
                what: "angular acceleration",
            });
        }
        let n = self.count;
        self.drain(n.saturating_sub(1), n)
    }
}

/// Stands in for a missing given w (never read: e is derived from w only when w is given).
const ZERO: Vector3<f64> = Vector3::new(0.0, 0.0, 0.0);

#[cfg(test)]
mod tests {
    use super::*;

    use agile_wrist::PlatformMotion;

    #[test]
    fn weights_differentiate_polynomials_exactly() {
        let nodes = [-0.3, 0.0, 0.5, 1.25];
        let weights = fd_weights(0.2, &nodes);
        // f = 1 - 2x + 3x^2 - x^3 at 0.2: f = 0.712, f' = -0.92, f'' = 4.8.
        let f = |x: f64| 1.0 - 2.0 * x + 3.0 * x * x - x * x * x;
        let approx =
            |d: usize| -> f64 { nodes.iter().zip(&weights).map(|(x, w)| w[d] * f(*x)).sum() };
        assert!((approx(0) - 0.712).abs() < 1e-14, "{}", approx(0));
        assert!((approx(1) + 0.92).abs() < 1e-13, "{}", approx(1));
        assert!((approx(2) - 4.8).abs() < 1e-12, "{}", approx(2));
    }

    #[test]
    fn weights_on_a_uniform_grid_are_the_central_differences() {
        let w = fd_weights(0.0, &[-0.5, 0.0, 0.5]);
        assert_eq!([w[0][1], w[1][1], w[2][1]], [-1.0, 0.0, 1.0]);
        assert_eq!([w[0][2], w[1][2], w[2][2]], [4.0, -8.0, 4.0]);
        // The fourth point of the four-point stencil gets no weight for e.
        let w = fd_weights(0.0, &[-1.0, 0.0, 1.0, 2.0]);
        assert_eq!([w[0][2], w[1][2], w[2][2], w[3][2]], [1.0, -2.0, 1.0, 0.0]);
    }

    #[test]
    fn log_map_is_accurate_for_tiny_angles_and_takes_the_short_way() {
        let axis = Vector3::new(0.48, -0.6, 0.64);
        for angle in [1e-12, 1e-6, 0.3, 3.0] {
            let q = UnitQuaternion::from_scaled_axis(axis * angle);
            let back = log_map(&q);
            assert!(
                (back - axis * angle).norm() <= 1e-15 * angle.max(1e-3),
                "angle {angle}: {back:?}"
            );
            // -q is the same attitude.
            let minus = UnitQuaternion::new_unchecked(-q.into_inner());
            assert!((log_map(&minus) - axis * angle).norm() <= 1e-15 * angle.max(1e-3));
        }
        assert_eq!(log_map(&UnitQuaternion::identity()), Vector3::zeros());
    }

    /// Irregular but increasing times: steps of h times 0.7 .. 1.3, in a pseudo-random order.
    fn jittered_times(n: usize, duration: f64) -> Vec<f64> {
        let h = duration / n as f64;
        (0..=n)
            .map(|j| {
                let jitter = if j == 0 || j == n {
                    0.0
                } else {
                    ((j * 7919) % 13) as f64 / 13.0 - 0.5
                };
                (j as f64 + 0.6 * jitter) * h
            })
            .collect()
    }

    /// A uniform rotation about a fixed axis: q(t) = exp(t w) q0.
    fn uniform_rotation(t: &[f64], w: Vector3<f64>) -> Vec<UnitQuaternion<f64>> {
        let q0 = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.5);
        t.iter()
            .map(|t| UnitQuaternion::from_scaled_axis(w * *t) * q0)
            .collect()
    }

    #[test]
    fn uniform_rotation_about_a_fixed_axis_is_derived_exactly_even_with_irregular_steps() {
        let w = Vector3::new(0.3, -1.2, 0.7);
        for t in [
            (0..=50).map(|j| j as f64 * 0.02).collect::<Vec<f64>>(),
            jittered_times(50, 1.0),
        ] {
            let q = uniform_rotation(&t, w);
            let rates = angular_velocities(&t, &q).expect("rates");
            let accelerations = angular_accelerations(&t, &q).expect("accelerations");
            for (j, (rate, acceleration)) in rates.iter().zip(&accelerations).enumerate() {
                // Rounding only: theta ~ 0.03 rad known to ~1e-17, divided by h (w) and h^2 (e).
                assert!((rate - w).norm() < 1e-13, "w at sample {j}: {rate:?}");
                assert!(
                    acceleration.norm() < 1e-10,
                    "e at sample {j}: {acceleration:?}"
                );
            }
            let from_w = derivative(&t, &vec![w; t.len()]).expect("e from w");
            assert!(from_w.iter().all(|e| e.norm() < 1e-12), "{from_w:?}");
        }
    }

    /// A motion whose rate changes in size and direction: Euler angles of docs/model.md
    /// section 3 with exact rates, through the runtime's exact w and e.
    fn varying_motion(t: f64) -> PlatformMotion {
        let alpha = [0.4 * (2.0 * t).sin(), 0.3 * t * t, 0.5 * (3.0 * t).cos()];
        let alpha_dot = [0.8 * (2.0 * t).cos(), 0.6 * t, -1.5 * (3.0 * t).sin()];
        let alpha_ddot = [-1.6 * (2.0 * t).sin(), 0.6, -4.5 * (3.0 * t).cos()];
        PlatformMotion::from_euler(alpha, alpha_dot, alpha_ddot)
    }

    /// Largest error of the derived w and e against the exact ones over all samples.
    fn errors(n: usize) -> (f64, f64) {
        let t = jittered_times(n, 1.0);
        let exact: Vec<PlatformMotion> = t.iter().map(|t| varying_motion(*t)).collect();
        let q: Vec<UnitQuaternion<f64>> = exact.iter().map(PlatformMotion::attitude).collect();
        let w = angular_velocities(&t, &q).expect("rates");
        let e = angular_accelerations(&t, &q).expect("accelerations");
        let max = |derived: &[Vector3<f64>], pick: fn(&PlatformMotion) -> Vector3<f64>| {
            derived
                .iter()
                .zip(&exact)
                .map(|(d, m)| (d - pick(m)).norm())
                .fold(0.0, f64::max)
        };
        (max(&w, |m| m.w), max(&e, |m| m.e))
    }

    #[test]
    fn derived_rates_and_accelerations_converge_with_second_order_on_irregular_steps() {
        let (w40, e40) = errors(40);
        let (w80, e80) = errors(80);
        let (w160, e160) = errors(160);
        let order = |coarse: f64, fine: f64| (coarse / fine).log2();
        let report = format!(
            "w errors {w40:.3e} {w80:.3e} {w160:.3e}, e errors {e40:.3e} {e80:.3e} {e160:.3e}"
        );
        eprintln!("{report}");
        for (coarse, fine) in [(w40, w80), (w80, w160), (e40, e80), (e80, e160)] {
            let p = order(coarse, fine);
            assert!((1.8..2.6).contains(&p), "order {p:.2}: {report}");
        }
    }

    /// Every sample of the stream, completed by `push` or `finish`.
    type Rates = Vec<(Vector3<f64>, Vector3<f64>)>;

    fn streamed(given: &[Given], w_given: bool, e_given: bool) -> Result<Rates, SampledError> {
        let mut differentiator = Differentiator::new(w_given, e_given);
        let mut out = Vec::new();
        for g in given {
            for c in differentiator.push(*g)? {
                assert_eq!(c.index, out.len(), "samples complete in order");
                out.push((c.w, c.e));
            }
            // Only a few samples are held, however long the stream.
            assert!(
                differentiator.window.len() <= 8,
                "{}",
                differentiator.window.len()
            );
        }
        for c in differentiator.finish()? {
            assert_eq!(c.index, out.len(), "samples complete in order");
            out.push((c.w, c.e));
        }
        Ok(out)
    }

    #[test]
    fn the_streamed_derivation_gives_the_numbers_of_the_whole_arrays() {
        for n in [3, 4, 5, 6, 41] {
            let t = jittered_times(n - 1, 1.0);
            let motions: Vec<PlatformMotion> = t.iter().map(|t| varying_motion(*t)).collect();
            let q: Vec<UnitQuaternion<f64>> = motions.iter().map(|m| m.attitude()).collect();
            let given_w: Vec<Vector3<f64>> = motions.iter().map(|m| m.w).collect();
            let stream = |w: bool, e: bool| -> Vec<Given> {
                motions
                    .iter()
                    .zip(&t)
                    .map(|(m, t)| Given {
                        t: *t,
                        q: m.attitude(),
                        w: w.then_some(m.w),
                        e: e.then_some(m.e),
                    })
                    .collect()
            };
            // Both derived from the attitudes.
            let both = streamed(&stream(false, false), false, false);
            if n < SAMPLES_FOR_ACCELERATIONS {
                assert!(matches!(
                    both,
                    Err(SampledError::TooFewSamples { needed: 4, .. })
                ));
            } else {
                let w = angular_velocities(&t, &q).expect("w");
                let e = angular_accelerations(&t, &q).expect("e");
                let both = both.expect("streamed");
                assert_eq!(both.len(), n);
                for (j, (sw, se)) in both.iter().enumerate() {
                    assert_eq!((*sw, *se), (w[j], e[j]), "sample {j} of {n}");
                }
            }
            // e from the given w.
            let from_w = streamed(&stream(true, false), true, false).expect("e from w");
            let e = derivative(&t, &given_w).expect("e");
            for (j, (sw, se)) in from_w.iter().enumerate() {
                assert_eq!((*sw, *se), (given_w[j], e[j]), "sample {j} of {n}");
            }
            // w derived, e given; nothing derived.
            let w = angular_velocities(&t, &q).expect("w");
            let only_w = streamed(&stream(false, true), false, true).expect("w only");
            let none = streamed(&stream(true, true), true, true).expect("nothing derived");
            for j in 0..n {
                assert_eq!(only_w[j], (w[j], motions[j].e), "sample {j} of {n}");
                assert_eq!(none[j], (motions[j].w, motions[j].e), "sample {j} of {n}");
            }
        }
    }

    #[test]
    fn the_streamed_derivation_refuses_what_the_arrays_refuse() {
        let t: Vec<f64> = (0..6).map(|j| j as f64).collect();
        let q = uniform_rotation(&t, Vector3::new(0.0, 0.0, 1.2));
        let given: Vec<Given> = t
            .iter()
            .zip(&q)
            .map(|(t, q)| Given {
                t: *t,
                q: *q,
                w: None,
                e: None,
            })
            .collect();
        let err = streamed(&given, false, false).expect_err("1.2 rad per sample");
        assert!(matches!(err, SampledError::Undersampled { .. }), "{err}");
        let mut repeated = given.clone();
        repeated[2].t = 1.0;
        assert_eq!(
            streamed(&repeated, false, false).expect_err("repeated t"),
            SampledError::NotIncreasing { index: 2 }
        );
        assert_eq!(
            streamed(&given[..2], false, true).expect_err("two samples"),
            SampledError::TooFewSamples {
                given: 2,
                needed: 3,
                what: "angular velocity"
            }
        );
    }

    #[test]
    fn too_few_samples_name_how_many_are_needed() {
        let t = [0.0, 0.1];
        let q = [UnitQuaternion::identity(); 2];
        let err = angular_velocities(&t, &q).expect_err("two samples");
        assert_eq!(
            err,
            SampledError::TooFewSamples {
                given: 2,
                needed: 3,
                what: "angular velocity"
            }
        );
        let t = [0.0, 0.1, 0.2];
        let q = [UnitQuaternion::identity(); 3];
        assert!(angular_velocities(&t, &q).is_ok());
        let err = angular_accelerations(&t, &q).expect_err("three samples");
        assert!(err.to_string().contains("at least 4"), "{err}");
    }

    #[test]
    fn undersampled_and_non_increasing_motions_are_refused() {
        let t: Vec<f64> = (0..5).map(|j| j as f64).collect();
        let q = uniform_rotation(&t, Vector3::new(0.0, 0.0, 1.2));
        let err = angular_velocities(&t, &q).expect_err("1.2 rad per sample");
        assert!(matches!(err, SampledError::Undersampled { .. }), "{err}");
        let q = uniform_rotation(&t, Vector3::new(0.0, 0.0, 0.5));
        assert!(angular_velocities(&t, &q).is_ok());
        let err = angular_velocities(&[0.0, 1.0, 1.0], &q[..3]).expect_err("repeated t");
        assert_eq!(err, SampledError::NotIncreasing { index: 2 });
    }
}
