//! The one seeded random generator of the tests and benches: a thin helper over `rand`'s
//! `StdRng::seed_from_u64`, so every random state is reproducible from its seed.
//!
//! Used by the runtime's tests and benches, the custom-robot example's tests, the conformance
//! tests and the probes. It depends on `rand` and `nalgebra` only.

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// A deterministic generator: the same seed gives the same numbers on every machine.
pub struct Rng(StdRng);

impl Rng {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Self {
        Self(StdRng::seed_from_u64(seed))
    }

    /// The next 64 random bits (for seeding a derived generator).
    pub fn next_u64(&mut self) -> u64 {
        self.0.random::<u64>()
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0.random::<f64>()
    }

    /// Uniform in [lo, hi) (`lo < hi`).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.random_range(lo..hi)
    }

    /// Uniform integer in 0..n (`n > 0`).
    pub fn below(&mut self, n: u64) -> u64 {
        self.0.random_range(0..n)
    }

    /// Three values uniform in [-half_width, half_width).
    pub fn triple(&mut self, half_width: f64) -> [f64; 3] {
        [(); 3].map(|()| self.uniform(-half_width, half_width))
    }

    /// A unit vector uniformly distributed over the sphere.
    pub fn direction(&mut self) -> Vector3<f64> {
        let z = self.uniform(-1.0, 1.0);
        let t = self.uniform(0.0, std::f64::consts::TAU);
        let s = (1.0 - z * z).sqrt();
        Vector3::new(s * t.cos(), s * t.sin(), z)
    }

    /// A rotation matrix uniformly distributed over SO(3) (Shoemake's quaternion method).
    pub fn rotation(&mut self) -> Matrix3<f64> {
        let (u1, u2, u3) = (self.unit(), self.unit(), self.unit());
        let tau = std::f64::consts::TAU;
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let q = Quaternion::new(
            b * (tau * u3).cos(),
            a * (tau * u2).sin(),
            a * (tau * u2).cos(),
            b * (tau * u3).sin(),
        );
        *UnitQuaternion::from_quaternion(q)
            .to_rotation_matrix()
            .matrix()
    }
}
