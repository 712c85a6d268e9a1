//! The drive of an actuated joint beyond the proximal link: rotor and gearbox inertia and
//! friction (docs/model.md section 6, "Actuator terms").
//!
//! A motor's torque does not all reach its proximal link: part accelerates the rotor and the
//! gearbox, part is lost to friction. The model adds, per actuator,
//!
//! ```text
//! tau_i = (torque the mechanism needs)_i + I_a epsilon10_i + f_v omega10_i + f_c s(omega10_i)
//! s(x) = x / sqrt(x^2 + v_s^2)
//! ```
//!
//! `s` is a smooth sign: odd, within `(-1, 1)`, `s(v_s) = 1/sqrt(2)`, `s(10 v_s) = 0.995`.
//! Smooth so that the generated code stays branch-free and the identification regressor stays
//! linear in `f_c`; algebraic (a square root, no exponential) so that it costs what the rest of
//! the generated code costs per operation.

#[cfg(feature = "toml")]
use serde::{Deserialize, Serialize};

/// Default rate v_s of the smooth sign \[rad/s\]: 0.01 rad/s, so that the Coulomb term reaches
/// 99.5 % of `f_c` at 0.1 rad/s (about 6 deg/s), well below the rates of a moving wrist.
pub const DEFAULT_SIGN_RATE: f64 = 0.01;

/// Rotor and gearbox inertia and friction of one actuator, all reflected to its joint.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "toml",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct Actuator {
    /// Rotor and gearbox inertia I_a about the actuator axis \[kg m^2\], at least 0.
    pub inertia: f64,
    /// Viscous friction coefficient f_v \[N m s/rad\], at least 0.
    pub viscous: f64,
    /// Coulomb friction torque f_c \[N m\], at least 0.
    pub coulomb: f64,
    /// Rate v_s of the smooth sign `s(x) = x / sqrt(x^2 + v_s^2)` \[rad/s\], positive.
    pub sign_rate: f64,
}

impl Actuator {
    /// No rotor inertia and no friction: the model of docs/model.md section 6 as the paper
    /// writes it.
    pub const NONE: Actuator = Actuator {
        inertia: 0.0,
        viscous: 0.0,
        coulomb: 0.0,
        sign_rate: DEFAULT_SIGN_RATE,
    };

    /// Whether this actuator adds nothing to the torques (its sign rate then does not matter).
    ///
    /// ```
    /// use agile_wrist_params::Actuator;
    /// assert!(Actuator::NONE.is_ideal());
    /// assert!(!Actuator { viscous: 0.1, ..Actuator::NONE }.is_ideal());
    /// ```
    pub fn is_ideal(&self) -> bool {
        self.inertia == 0.0 && self.viscous == 0.0 && self.coulomb == 0.0
    }

    /// The smooth sign `s(x) = x / sqrt(x^2 + v_s^2)`.
    ///
    /// ```
    /// use agile_wrist_params::Actuator;
    /// let a = Actuator::NONE;
    /// assert_eq!(a.smooth_sign(0.0), 0.0);
    /// assert!((a.smooth_sign(a.sign_rate) - 0.5f64.sqrt()).abs() < 1e-15);
    /// assert_eq!(a.smooth_sign(-3.0), -a.smooth_sign(3.0));
    /// ```
    pub fn smooth_sign(&self, x: f64) -> f64 {
        x / (x * x + self.sign_rate * self.sign_rate).sqrt()
    }

    /// The torque this actuator adds at joint rate `omega10` \[rad/s\] and acceleration
    /// `epsilon10` \[rad/s^2\]: `I_a epsilon10 + f_v omega10 + f_c s(omega10)` \[N m\].
    pub fn torque(&self, omega10: f64, epsilon10: f64) -> f64 {
        self.inertia * epsilon10 + self.viscous * omega10 + self.coulomb * self.smooth_sign(omega10)
    }
}

impl Default for Actuator {
    fn default() -> Self {
        Actuator::NONE
    }
}
