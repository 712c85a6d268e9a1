//! Logs that a wrist with known parameters would record: for the tests, and for trying
//! `agile-wrist identify` without a wrist.
//!
//! The platform follows a finite Fourier series per Euler angle (the standard excitation of
//! identification; `agile-wrist excite` optimises one),
//!
//! ```text
//! alpha_k(t) = sum over l = 1..L of  a_kl sin(l w_f t) + b_kl cos(l w_f t),   w_f = 2 pi / T
//! ```
//!
//! with exact rates and accelerations, the plant's torques come from the reference inverse
//! dynamics (complete model with its actuator terms), the encoder angles from the inverse
//! kinematics, optionally quantised to a resolution and with Gaussian noise added to the
//! torques (a seeded generator of its own, so that a log is the same on every machine).

use std::f64::consts::PI;

use agile_wrist::reference::{inverse_dynamics, inverse_kinematics};
use agile_wrist::{DynamicModel, ModelError, PlatformMotion, RobotParams};

use crate::log::Log;

/// A finite Fourier series per Euler angle (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Fourier {
    /// The period T \[s\].
    pub period: f64,
    /// Per Euler angle k and harmonic l: `(a_kl, b_kl)` \[rad\].
    pub coefficients: [Vec<(f64, f64)>; 3],
}

impl Fourier {
    /// A series of `harmonics` harmonics with pseudo-random coefficients from `seed`, scaled
    /// so that each Euler angle stays within `amplitude` \[rad\] (`|a| + |b|` summed over the
    /// harmonics), higher harmonics weaker (as 1/l, so that accelerations stay moderate).
    pub fn random(seed: u64, period: f64, harmonics: usize, amplitude: f64) -> Self {
        let mut rng = SplitMix(seed);
        let coefficients = core::array::from_fn(|_| {
            let raw: Vec<(f64, f64)> = (1..=harmonics)
                .map(|l| {
                    let l = l as f64;
                    (rng.uniform() / l, rng.uniform() / l)
                })
                .collect();
            let total: f64 = raw.iter().map(|(a, b)| a.abs() + b.abs()).sum();
            raw.into_iter()
                .map(|(a, b)| (a * amplitude / total, b * amplitude / total))
                .collect()
        });
        Self {
            period,
            coefficients,
        }
    }

    /// The platform's motion at `t` \[s\] (exact rates and accelerations).
    pub fn motion(&self, t: f64) -> PlatformMotion {
        let wf = 2.0 * PI / self.period;
        let mut alpha = [0.0; 3];
        let mut rate = [0.0; 3];
        let mut acc = [0.0; 3];
        for k in 0..3 {
            for (l, &(a, b)) in self.coefficients[k].iter().enumerate() {
                let w = wf * (l + 1) as f64;
                let (s, c) = (w * t).sin_cos();
                alpha[k] += a * s + b * c;
                rate[k] += w * (a * c - b * s);
                acc[k] -= w * w * (a * s + b * c);
            }
        }
        PlatformMotion::from_euler(alpha, rate, acc)
    }
}

/// What is measured, and how badly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Sampling rate \[Hz\].
    pub rate: f64,
    /// Duration \[s\] (samples at 0, 1 / rate, ..., up to it).
    pub duration: f64,
    /// Encoder resolution \[rad\] (angles rounded to multiples of it), or 0 for exact angles.
    pub resolution: f64,
    /// Standard deviation of the torque noise of each actuator \[N m\].
    pub torque_noise: [f64; 3],
    /// Seed of the noise.
    pub seed: u64,
}

/// The log of the plant `plant` following `trajectory`, measured as `measurement` says.
///
/// # Errors
/// The model's errors along the trajectory (it leaves the workspace or meets a singularity).
pub fn log(
    plant: &RobotParams,
    trajectory: &Fourier,
    measurement: &Measurement,
) -> Result<Log, ModelError> {
    let n = (measurement.duration * measurement.rate).round() as usize + 1;
    let mut rng = SplitMix(measurement.seed);
    let quantise = |x: f64| {
        if measurement.resolution > 0.0 {
            (x / measurement.resolution).round() * measurement.resolution
        } else {
            x
        }
    };
    let mut out = Log {
        t: Vec::with_capacity(n),
        phi10: Vec::with_capacity(n),
        tau: Vec::with_capacity(n),
        attitude: None,
        lines: Vec::with_capacity(n),
    };
    for k in 0..n {
        let t = k as f64 / measurement.rate;
        let motion = trajectory.motion(t);
        let phi10 = inverse_kinematics(plant, &motion.r)?.angles().phi10;
        let tau = inverse_dynamics(plant, &motion, DynamicModel::Complete)?.tau;
        out.t.push(t);
        out.phi10.push(phi10.map(quantise));
        out.tau.push(core::array::from_fn(|i| {
            tau[i] + measurement.torque_noise[i] * rng.gaussian()
        }));
        out.lines.push(k as u64 + 2);
    }
    Ok(out)
}

/// SplitMix64 (Steele, Lea and Flood 2014): a tiny, well-mixed, seeded generator.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [-1, 1).
    fn uniform(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }

    /// Standard normal (Box-Muller).
    fn gaussian(&mut self) -> f64 {
        let u = 1.0 - self.unit();
        let v = self.unit();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
}
