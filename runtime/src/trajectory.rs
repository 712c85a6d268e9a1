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
    pub fn example() -> Self {
        Self {
            amplitude: [PI / 18.0, PI / 24.0, PI / 36.0],
            duration: 1.0,
        }
    }

    /// Euler angles and their exact derivatives at time `t` \[s\].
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
    pub fn at(&self, t: f64) -> PlatformMotion {
        let s = self.euler(t);
        PlatformMotion::from_euler(s.alpha, s.alpha_dot, s.alpha_ddot)
    }

    /// The `steps + 1` instants `t_j = j T / steps`, j = 0..=steps (both ends included).
    pub fn times(&self, steps: usize) -> Vec<f64> {
        let n = steps.max(1);
        (0..=n)
            .map(|j| self.duration * j as f64 / n as f64)
            .collect()
    }

    /// The motion sampled at [`EulerMotion::times`]: `(t, state)` pairs.
    pub fn sample(&self, steps: usize) -> Vec<(f64, PlatformMotion)> {
        self.times(steps)
            .into_iter()
            .map(|t| (t, self.at(t)))
            .collect()
    }
}
