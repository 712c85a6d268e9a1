//! Kinematics and inverse dynamics of the 3-RRR Agile Wrist spherical parallel robot.
//!
//! - [`reference`](mod@reference): the plain nalgebra implementation of `SPEC.md`, written to be read next to
//!   the paper, and the yardstick for everything else;
//! - [`platform`]: the platform motion (orientation, angular velocity and acceleration) and
//!   its construction from Euler angles;
//! - [`trajectory`]: the example motion of SPEC section 8.
//!
//! Robot parameters come from [`agile_wrist_codegen`] and are re-exported here.

pub mod cli;
pub mod error;
pub mod example;
pub mod generated;
pub mod joints;
pub mod platform;
pub mod plot;
pub mod reference;
pub mod report;
pub mod trajectory;
pub mod validity;

pub use agile_wrist_codegen as codegen;
pub use agile_wrist_codegen::{Body, Leg, RobotParams};
pub use error::ModelError;
pub use platform::PlatformMotion;
