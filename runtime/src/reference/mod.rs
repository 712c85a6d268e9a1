//! The reference implementation of docs/model.md, written to be read next to the paper, not to be
//! fast: nalgebra matrices, real trigonometry, the recursive relations as written.
//!
//! - [`positions`]: inverse kinematics (docs/model.md section 4);
//! - [`kinematics`](mod@kinematics): joint rates and accelerations, body angular velocities (docs/model.md section 5);
//! - [`dynamics`]: inverse dynamics by virtual work, complete and simplified (docs/model.md section 6);
//! - [`direct`]: direct kinematics, every assembly mode for given actuated angles (docs/model.md section 11);
//! - [`forward`]: the mass matrix and forward dynamics (docs/model.md section 11);
//! - [`jacobian`](mod@jacobian): the velocity map K, its inverse and singular values (docs/model.md sections 5, 11);
//! - [`regressor`](mod@regressor): the regressor Y of the inverse dynamics, tau = Y theta (docs/model.md section 6);
//! - [`engine`](mod@engine): all of it behind the engines' shared interface
//!   ([`ReferenceEngine`], [`crate::Engine`]).

pub mod direct;
pub mod dynamics;
pub mod engine;
pub mod forward;
pub mod jacobian;
pub mod kinematics;
pub mod positions;
pub mod regressor;

pub use crate::engine::{Dynamics, MassMatrix, VelocityMap};
pub use crate::DynamicModel;
pub use direct::{
    closure_residuals, direct_kinematics, elbow_axes, Assembly, AssemblyJoints, DirectError,
    SelfMotion,
};
pub use dynamics::{bodies, gravity_torques, inverse_dynamics, BodyKind, BodyState};
pub use engine::ReferenceEngine;
pub use forward::{forward_dynamics, mass_matrix};
pub use jacobian::jacobian;
pub use kinematics::{kinematics, Kinematics, LegMotion};
pub use positions::{inverse_kinematics, LegPosition, Positions};
pub use regressor::{regressor, Regressor};
