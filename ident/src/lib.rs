//! Identification of the dynamic parameters of a 3-RRR spherical wrist (docs/model.md
//! section 6, "Linear in the parameters" and "Base parameters"; section 14,
//! "Identification").
//!
//! The inverse dynamics is linear in the 72 standard parameters (`tau = Y theta`), of which
//! the torques determine the base combinations (`tau = Y_b theta_b`). This crate turns logs of
//! what a wrist measures (actuator encoder angles and motor torques) into estimates of them:
//!
//! - [`base`]: the base parameters of a robot and their regrouping, named;
//! - [`consistent`]: physically consistent standard parameters from a base estimate;
//! - [`excite`]: periodic excitation trajectories with a well-conditioned base regressor;
//!
//! A library of its own, used by the command line (`agile-wrist identify`, `agile-wrist
//! excite`): the runtime library that controllers link stays free of the solvers.

pub mod base;
pub mod consistent;
pub mod excite;
