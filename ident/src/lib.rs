//! Identification of the dynamic parameters of a 3-RRR spherical wrist (docs/model.md
//! section 6, "Linear in the parameters", "Base parameters" and "Identification from logs").
//!
//! The inverse dynamics is linear in the 72 standard parameters (`tau = Y theta`), of which
//! the torques determine the base combinations (`tau = Y_b theta_b`). This crate turns logs of
//! what a wrist measures (actuator encoder angles and motor torques) into estimates of them:
//!
//! - [`base`]: the base parameters of a robot and their regrouping, named;
//! - [`log`]: reading a log (CSV), refusing bad ones with line and column;
//! - [`attitude`]: the platform's attitude at every sample, from the encoders;
//! - [`filter`]: zero-phase low-pass filtering and differentiation;
//! - [`samples`]: from a log to motions (R, w, e) and smoothed torques;
//! - [`regressor`]: the base regressor of a robot at one state (generated or reference);
//! - [`fit`]: weighted least squares, standard deviations, validation on another log;
//! - [`example`]: whether the generated code models a robot file;
//! - [`synthetic`]: logs of a known robot along a Fourier trajectory (tests, trying it out);
//! - [`consistent`]: physically consistent standard parameters from a base estimate;
//! - [`excite`]: periodic excitation trajectories with a well-conditioned base regressor.
//!
//! A library of its own, used by the command line (`agile-wrist identify`, `agile-wrist
//! excite`): the runtime library that controllers link stays free of the solvers.

pub mod attitude;
pub mod base;
pub mod consistent;
pub mod example;
pub mod excite;
pub mod filter;
pub mod fit;
pub mod log;
pub mod regressor;
pub mod samples;
pub mod synthetic;
