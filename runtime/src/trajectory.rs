//! Trajectories of the platform: the Euler-angle motion of docs/model.md section 8.

use std::f64::consts::PI;

use crate::PlatformMotion;

/// `alpha_k(t) = alpha_k* (1 - cos(pi t / T))`, k = 1, 2, 3, for 0 <= t <= T, with exact
/// derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerMotion {
    /// Amplitudes alpha_k* \[rad\] (the angles reach 2 alpha_k* at t = T).
    pub amplitude: [f64; 3],
    /// Duration T \[s\].
    pub duration: f64,
}

/// Euler angles \[rad\] and their first \[rad/s\] and second \[rad/s^2\] derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerState {
    /// (alpha1, alpha2, alpha3).
    pub alpha: [f64; 3],
    /// Time derivatives of alpha.
    pub alpha_dot: [f64; 3],
    /// Second time derivatives of alpha.
    pub alpha_ddot: [f64; 3],
}

impl EulerMotion {
    /// The example motion: alpha* = (pi/18, pi/24, pi/36), T = 1 s.
    ///
    /// ```
    /// use agile_wrist::trajectory::EulerMotion;
    /// let m = EulerMotion::example();
    /// assert_eq!(m.duration, 1.0);
    /// // At the end the angles reach twice their amplitudes, at rest.
    /// let end = m.euler(1.0);
    /// approx::assert_relative_eq!(end.alpha[0], 2.0 * std::f64::consts::PI / 18.0, max_relative = 1e-15);
    /// assert!(end.alpha_dot.iter().all(|x| x.abs() < 1e-15));
    /// ```
    pub fn example() -> Self {
        Self {
            amplitude: [PI / 18.0, PI / 24.0, PI / 36.0],
            duration: 1.0,
        }
    }

    /// Euler angles and their exact derivatives at time `t` \[s\].
    ///
    /// ```
    /// use agile_wrist::trajectory::EulerMotion;
    /// let m = EulerMotion { amplitude: [1.0, 0.0, 0.0], duration: 2.0 };
    /// // Half way, alpha1 = 1 (1 - cos(pi/2)) = 1 with rate pi/2 and no acceleration.
    /// let s = m.euler(1.0);
    /// approx::assert_relative_eq!(s.alpha[0], 1.0, max_relative = 1e-15);
    /// approx::assert_relative_eq!(s.alpha_dot[0], std::f64::consts::FRAC_PI_2, max_relative = 1e-15);
    /// assert!(s.alpha_ddot[0].abs() < 1e-15);
    /// ```
    pub fn euler(&self, t: f64) -> EulerState {
        let k = PI / self.duration;
        let (s, c) = (k * t).sin_cos();
        let a = self.amplitude;
        EulerState {
            alpha: a.map(|ak| ak * (1.0 - c)),
            alpha_dot: a.map(|ak| ak * k * s),
            alpha_ddot: a.map(|ak| ak * k * k * c),
        }
    }

    /// Platform orientation, angular velocity and acceleration at time `t` \[s\].
    ///
    /// ```
    /// use agile_wrist::trajectory::EulerMotion;
    /// // The example motion starts at the home pose, at rest.
    /// let start = EulerMotion::example().at(0.0);
    /// assert_eq!(start.r, nalgebra::Matrix3::identity());
    /// assert_eq!(start.w, nalgebra::Vector3::zeros());
    /// ```
    pub fn at(&self, t: f64) -> PlatformMotion {
        let s = self.euler(t);
        PlatformMotion::from_euler(s.alpha, s.alpha_dot, s.alpha_ddot)
    }

    /// The `steps + 1` instants `t_j = j T / steps`, j = 0..=steps (both ends included); zero
    /// steps count as one.
    ///
    /// ```
    /// use agile_wrist::trajectory::EulerMotion;
    /// assert_eq!(EulerMotion::example().times(4), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    /// ```
    pub fn times(&self, steps: usize) -> Vec<f64> {
        let n = steps.max(1);
        (0..=n)
            .map(|j| self.duration * j as f64 / n as f64)
            .collect()
    }

    /// The motion sampled at [`EulerMotion::times`]: `(t, state)` pairs.
    ///
    /// ```
    /// use agile_wrist::trajectory::EulerMotion;
    /// let m = EulerMotion::example();
    /// let samples = m.sample(10);
    /// assert_eq!(samples.len(), 11);
    /// assert_eq!(samples[5], (0.5, m.at(0.5)));
    /// ```
    pub fn sample(&self, steps: usize) -> Vec<(f64, PlatformMotion)> {
        self.times(steps)
            .into_iter()
            .map(|t| (t, self.at(t)))
            .collect()
    }
}
