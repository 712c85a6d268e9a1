//! Robot parameters of SPEC sections 3 and 7: geometry, working modes, bodies, gravity.
//!
//! They live in the generator crate because both the generator and the runtime need them and
//! the generator must not depend on the runtime. Angles are in radians, lengths in metres,
//! masses in kilograms, inertia tensors in kg m^2 about the centre of rotation O.

use serde::{Deserialize, Serialize};

/// One of the three legs of the wrist, in the order A, B, C used by every array in the project.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Leg {
    /// Leg A (index 0).
    A,
    /// Leg B (index 1).
    B,
    /// Leg C (index 2).
    C,
}

impl Leg {
    /// The three legs in array order.
    pub const ALL: [Leg; 3] = [Leg::A, Leg::B, Leg::C];

    /// Index of the leg in per-leg arrays (A = 0, B = 1, C = 2).
    pub fn index(self) -> usize {
        self as usize
    }
}

impl core::fmt::Display for Leg {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let name = match self {
            Leg::A => "A",
            Leg::B => "B",
            Leg::C => "C",
        };
        f.write_str(name)
    }
}

/// A rigid body: mass [kg], centre of mass [m] and inertia tensor about O [kg m^2], both in
/// the body's own frame (T1 for a proximal link, T2 for a distal link, T_P for the platform).
///
/// `inertia` is stored row-major: `inertia[row][column]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Mass m_b [kg].
    pub mass: f64,
    /// Centre of mass c_b in the body frame [m].
    pub com: [f64; 3],
    /// Inertia tensor J_b about O in the body frame [kg m^2], row-major.
    pub inertia: [[f64; 3]; 3],
}

/// Every parameter of the model (SPEC sections 3 and 7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotParams {
    /// Human-readable name, written into the header of generated code.
    pub name: String,
    /// Azimuths alpha_A, alpha_B, alpha_C of the legs about z0 [rad].
    pub leg_azimuths: [f64; 3],
    /// Angle theta_b between z0 and every actuator axis [rad].
    pub theta_b: f64,
    /// Angle beta of the proximal link [rad], in (0, pi).
    pub beta: f64,
    /// Angle gamma of the distal link [rad], in (0, pi).
    pub gamma: f64,
    /// Angle theta_p between z_P and every platform joint axis [rad].
    pub theta_p: f64,
    /// Azimuth offset delta_p of the platform joints [rad].
    pub delta_p: f64,
    /// Radius r of the links [m].
    pub r: f64,
    /// Working mode (elbow branch) of each leg, +1 or -1.
    pub modes: [i8; 3],
    /// Gravitational acceleration in T0 components [m/s^2]; (0, 0, -9.81) for the examples.
    pub gravity: [f64; 3],
    /// The proximal link T1 of every leg, in frame T1.
    pub proximal: Body,
    /// The distal link T2 of every leg, in frame T2.
    pub distal: Body,
    /// The moving platform, in frame T_P.
    pub platform: Body,
}

impl RobotParams {
    /// The Agile Wrist example robot of SPEC sections 3 and 7.
    pub fn agile_wrist() -> Self {
        todo!()
    }

    /// The non-orthogonal wrist of SPEC section 10, whose constants do not simplify.
    pub fn non_orthogonal_wrist() -> Self {
        todo!()
    }

    /// Proximal link augmented with the point mass m2/2 at the elbow A2 (simplified model,
    /// SPEC section 6), in frame T1.
    pub fn simplified_proximal(&self) -> Body {
        todo!()
    }

    /// Platform augmented with the three point masses m2/2 at the platform joints A3 of the
    /// legs (simplified model, SPEC section 6), in frame T_P.
    pub fn simplified_platform(&self) -> Body {
        todo!()
    }
}
