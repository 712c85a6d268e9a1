//! Robot parameters of the 3-RRR Agile Wrist model (docs/model.md sections 3 and 7): geometry,
//! working modes, bodies, gravity.
//!
//! A crate of its own because both the generator (`agile-wrist-codegen`) and the runtime
//! library (`agile-wrist`) need them, and neither may depend on the other. Angles are in
//! radians, lengths in metres, masses in kilograms, inertia tensors in kg m^2 about the centre
//! of rotation O.
//!
//! Bodies are built with [`Body::thin_arc`], [`Body::disc_platform`] and
//! [`Body::with_point_mass`]; parameters are checked by [`RobotParams::validate`] and read and
//! written as TOML by [`RobotParams::load`], [`RobotParams::save`],
//! [`RobotParams::from_toml_str`] and [`RobotParams::to_toml_string`] (files in `robots/`).

use core::f64::consts::{FRAC_PI_2, PI};

#[cfg(feature = "toml")]
use serde::{Deserialize, Serialize};

use crate::trig::{cos_exact, sin_exact};

mod actuator;
mod body;
mod error;
#[cfg(feature = "toml")]
mod io;
pub mod standard;
pub mod trig;
mod validate;
pub mod validity;

pub use actuator::{Actuator, DEFAULT_SIGN_RATE};
pub use error::ParamsError;
#[cfg(feature = "toml")]
pub use io::MAX_ROBOT_FILE_BYTES;
pub use validate::limits;

/// One of the three legs of the wrist, in the order A, B, C used by every array in the project.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "toml", derive(Serialize, Deserialize))]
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

/// Which dynamic model to evaluate (docs/model.md section 6); every part of the project (the
/// generator, the engines, the command line) names the models through this one type.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "toml", derive(Serialize, Deserialize))]
pub enum DynamicModel {
    /// All seven bodies (three proximal links, three distal links, the platform) as rigid
    /// bodies with full inertia tensors.
    Complete,
    /// Every distal link replaced by two point masses m2/2 at its joint centres.
    Simplified,
}

impl DynamicModel {
    /// Both models, in the order of every table and file: complete, then simplified.
    pub const ALL: [DynamicModel; 2] = [DynamicModel::Complete, DynamicModel::Simplified];

    /// The name in files, reports and on the command line: `"complete"` or `"simplified"`.
    ///
    /// ```
    /// use agile_wrist_params::DynamicModel;
    /// assert_eq!(DynamicModel::Simplified.name(), "simplified");
    /// assert_eq!(DynamicModel::Complete.to_string(), "complete");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            DynamicModel::Complete => "complete",
            DynamicModel::Simplified => "simplified",
        }
    }
}

impl core::fmt::Display for DynamicModel {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A rigid body: mass \[kg\], centre of mass \[m\] and inertia tensor about O \[kg m^2\], both in
/// the body's own frame (T1 for a proximal link, T2 for a distal link, T_P for the platform).
///
/// `inertia` is stored row-major: `inertia[row][column]`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "toml",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Body {
    /// Mass m_b \[kg\].
    pub mass: f64,
    /// Centre of mass c_b in the body frame \[m\].
    #[cfg_attr(feature = "toml", serde(deserialize_with = "io::three"))]
    pub com: [f64; 3],
    /// Inertia tensor J_b about O in the body frame \[kg m^2\], row-major.
    #[cfg_attr(feature = "toml", serde(deserialize_with = "io::three_by_three"))]
    pub inertia: [[f64; 3]; 3],
}

/// Every parameter of the model (docs/model.md sections 3 and 7).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(
    feature = "toml",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct RobotParams {
    /// Human-readable name, written into the header of generated code.
    pub name: String,
    /// Azimuths alpha_A, alpha_B, alpha_C of the legs about z0 \[rad\].
    #[cfg_attr(feature = "toml", serde(deserialize_with = "io::three"))]
    pub leg_azimuths: [f64; 3],
    /// Angle theta_b between z0 and every actuator axis \[rad\].
    pub theta_b: f64,
    /// Angle beta of the proximal link \[rad\], at least 0.001 from 0 and pi
    /// ([`limits::LINK_ANGLE_MARGIN`]).
    pub beta: f64,
    /// Angle gamma of the distal link \[rad\], at least 0.001 from 0 and pi.
    pub gamma: f64,
    /// Angle theta_p between z_P and every platform joint axis \[rad\].
    pub theta_p: f64,
    /// Azimuth offset delta_p of the platform joints \[rad\].
    pub delta_p: f64,
    /// Radius r of the links \[m\].
    pub r: f64,
    /// Working mode (elbow branch) of each leg, +1 or -1.
    #[cfg_attr(feature = "toml", serde(deserialize_with = "io::three"))]
    pub modes: [i8; 3],
    /// Gravitational acceleration in T0 components \[m/s^2\]; (0, 0, -9.81) for the examples.
    #[cfg_attr(feature = "toml", serde(deserialize_with = "io::three"))]
    pub gravity: [f64; 3],
    /// The proximal link T1 of every leg without one of its own ([`RobotParams::legs`]), in
    /// frame T1.
    pub proximal: Body,
    /// The distal link T2 of every leg without one of its own, in frame T2.
    pub distal: Body,
    /// The moving platform, in frame T_P.
    pub platform: Body,
    /// Per leg A, B, C, links that differ from the shared [`proximal`](RobotParams::proximal)
    /// and [`distal`](RobotParams::distal) (default: none, every leg uses the shared ones).
    /// Read the link of a leg through [`RobotParams::proximal_of`] and
    /// [`RobotParams::distal_of`].
    #[cfg_attr(
        feature = "toml",
        serde(
            default,
            skip_serializing_if = "all_shared",
            deserialize_with = "io::three"
        )
    )]
    pub legs: [LegBodies; 3],
    /// Rotor inertia and friction of the actuators A, B, C (default: [`Actuator::NONE`]).
    #[cfg_attr(
        feature = "toml",
        serde(
            default = "ideal_actuators",
            skip_serializing_if = "all_ideal",
            deserialize_with = "io::three"
        )
    )]
    pub actuators: [Actuator; 3],
}

/// The links of one leg where they differ from the shared ones (`None`: the shared link).
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "toml",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct LegBodies {
    /// This leg's proximal link, in its frame T1.
    #[cfg_attr(
        feature = "toml",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub proximal: Option<Body>,
    /// This leg's distal link, in its frame T2.
    #[cfg_attr(
        feature = "toml",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub distal: Option<Body>,
}

impl LegBodies {
    /// Both links shared.
    pub const SHARED: LegBodies = LegBodies {
        proximal: None,
        distal: None,
    };
}

#[cfg(feature = "toml")]
fn all_shared(legs: &[LegBodies; 3]) -> bool {
    legs.iter().all(|l| *l == LegBodies::SHARED)
}

#[cfg(feature = "toml")]
fn ideal_actuators() -> [Actuator; 3] {
    [Actuator::NONE; 3]
}

#[cfg(feature = "toml")]
fn all_ideal(actuators: &[Actuator; 3]) -> bool {
    actuators.iter().all(|a| *a == Actuator::NONE)
}

impl RobotParams {
    /// The Agile Wrist example robot of docs/model.md sections 3 and 7: mutually orthogonal actuator
    /// axes, right-angle links of radius r = 0.15 m, arc links m1 = 1.2 kg and m2 = 0.9 kg, a
    /// disc platform of 1.5 kg with its centre of mass 0.03 m above O on z_P.
    pub fn agile_wrist() -> Self {
        let r = 0.15;
        // libm's acos: the same bits on every machine, so generated code is too.
        let theta = libm::acos(1.0 / 3.0_f64.sqrt());
        let (beta, gamma) = (FRAC_PI_2, FRAC_PI_2);
        RobotParams {
            name: "Agile Wrist".to_owned(),
            leg_azimuths: LEG_AZIMUTHS,
            theta_b: theta,
            beta,
            gamma,
            theta_p: theta,
            delta_p: -2.0 * PI / 3.0,
            r,
            modes: [1, 1, 1],
            gravity: GRAVITY,
            proximal: Body::thin_arc(1.2, r, beta),
            distal: Body::thin_arc(0.9, r, gamma),
            platform: Body::disc_platform(1.5, r, [0.0, 0.0, 0.03]),
            legs: [LegBodies::SHARED; 3],
            actuators: [Actuator::NONE; 3],
        }
    }

    /// The non-orthogonal wrist of docs/model.md section 10, whose constants do not simplify:
    /// theta_b = theta_p = 40 deg, beta = gamma = 75 deg, r = 0.12 m, arc links m1 = 0.8 kg and
    /// m2 = 0.6 kg, a disc platform of 2.0 kg with its centre of mass at (0.01, -0.005, 0.04) m.
    pub fn non_orthogonal_wrist() -> Self {
        let r = 0.12;
        let theta = 40.0_f64.to_radians();
        let (beta, gamma) = (75.0_f64.to_radians(), 75.0_f64.to_radians());
        RobotParams {
            name: "Non-orthogonal wrist".to_owned(),
            leg_azimuths: LEG_AZIMUTHS,
            theta_b: theta,
            beta,
            gamma,
            theta_p: theta,
            delta_p: -2.0 * PI / 3.0,
            r,
            modes: [1, 1, 1],
            gravity: GRAVITY,
            proximal: Body::thin_arc(0.8, r, beta),
            distal: Body::thin_arc(0.6, r, gamma),
            platform: Body::disc_platform(2.0, r, [0.01, -0.005, 0.04]),
            legs: [LegBodies::SHARED; 3],
            actuators: [Actuator::NONE; 3],
        }
    }

    /// The proximal link of `leg`: its own ([`RobotParams::legs`]) or the shared one.
    pub fn proximal_of(&self, leg: Leg) -> &Body {
        self.legs[leg.index()]
            .proximal
            .as_ref()
            .unwrap_or(&self.proximal)
    }

    /// The distal link of `leg`: its own ([`RobotParams::legs`]) or the shared one.
    pub fn distal_of(&self, leg: Leg) -> &Body {
        self.legs[leg.index()]
            .distal
            .as_ref()
            .unwrap_or(&self.distal)
    }

    /// Whether every leg has the same links (no leg has one of its own that differs).
    pub fn legs_alike(&self) -> bool {
        Leg::ALL.iter().all(|&leg| {
            self.proximal_of(leg) == &self.proximal && self.distal_of(leg) == &self.distal
        })
    }

    /// Proximal link of `leg` augmented with the point mass m2/2 of its distal link at the
    /// elbow A2 (simplified model, docs/model.md section 6), in frame T1.
    ///
    /// A2 = r (sin beta, 0, cos beta) in T1 \[m\]; m2 is the mass of [`RobotParams::distal_of`].
    pub fn simplified_proximal(&self, leg: Leg) -> Body {
        let elbow = [
            self.r * sin_exact(self.beta),
            0.0,
            self.r * cos_exact(self.beta),
        ];
        self.proximal_of(leg)
            .with_point_mass(0.5 * self.distal_of(leg).mass, elbow)
    }

    /// Platform augmented with the three point masses m2/2 at the platform joints A3 of the
    /// legs (simplified model, docs/model.md section 6), in frame T_P, m2 the mass of each
    /// leg's distal link.
    ///
    /// A3 of leg i is r z3_i with z3_i = (sin theta_p cos psi_i, sin theta_p sin psi_i,
    /// cos theta_p) in T_P \[m\], psi_i = alpha_i + delta_p: row 3 of
    /// a_3P = ry(theta_p) rz(psi_i). The masses are added in the order A, B, C.
    pub fn simplified_platform(&self) -> Body {
        // Exact trigonometry where the angles allow, so that the contributions of symmetric
        // legs cancel exactly instead of leaving 1e-18 products of inertia.
        let (sin_p, cos_p) = (sin_exact(self.theta_p), cos_exact(self.theta_p));
        Leg::ALL.iter().fold(self.platform.clone(), |body, &leg| {
            let psi = self.leg_azimuths[leg.index()] + self.delta_p;
            let (sin_psi, cos_psi) = (sin_exact(psi), cos_exact(psi));
            let joint = [
                self.r * sin_p * cos_psi,
                self.r * sin_p * sin_psi,
                self.r * cos_p,
            ];
            body.with_point_mass(0.5 * self.distal_of(leg).mass, joint)
        })
    }
}

/// Leg azimuths alpha_A, alpha_B, alpha_C of both example robots \[rad\] (docs/model.md section 3).
const LEG_AZIMUTHS: [f64; 3] = [0.0, 2.0 * PI / 3.0, -2.0 * PI / 3.0];

/// Gravitational acceleration of both example robots in T0 components \[m/s^2\].
const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];
