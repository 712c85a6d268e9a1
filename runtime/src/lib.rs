//! Kinematics and inverse dynamics of the 3-RRR Agile Wrist spherical parallel robot.
//!
//! The model is described in the repository's `docs/model.md` (cited below as "model
//! section N"): conventions, equations, the example robot and motion, and the checks.
//!
//! - [`engine`]: the one interface of both engines, the [`Engine`] trait and the result types
//!   it returns ([`ReferenceEngine`] for any robot, [`GeneratedEngine`] for the example robot;
//!   interchangeable, also as `&dyn Engine`);
//! - [`reference`](mod@reference): the plain nalgebra implementation of the model, written to
//!   be read next to the paper, and the yardstick for everything else (with richer results of
//!   its own: per-leg geometry, body states, every assembly mode);
//! - [`generated`](mod@generated): safe wrappers over the generated straight-line code of the
//!   example robot (`agile-wrist-generated`), with the same results and errors as the
//!   reference;
//! - [`batch`]: the generated code over slices of states, several per instruction (256-bit AVX
//!   when the CPU has it, chosen at run time, SSE2 otherwise), bit-identical to the scalar
//!   functions (NaN signs and payloads excepted); `batch::f32` with the feature `f32`,
//!   `par_*` with the feature `rayon`;
//! - [`platform`]: the platform motion (orientation, angular velocity and acceleration) and
//!   its construction from Euler angles, a nalgebra `UnitQuaternion` or `Rotation3`;
//! - [`simulation`]: forward simulation under motor torques (a Lie-group Runge-Kutta
//!   integrator of order 4 over the forward dynamics of either engine);
//! - [`trajectory`]: the example motion (model section 8) and motions sampled over time;
//! - [`validity`]: the decision shared by both engines: input checks and their bounds,
//!   validity figures into [`ModelError`]s, the finiteness of results.
//!
//! This crate depends on nalgebra, the robot parameters and the generated code only: the
//! command line, plots, reports and the generator live in crates of their own. Optional
//! features: `f32` (the single-precision batch forms; about 20,000 more generated lines to
//! compile), `rayon` (parallel batches), `toml` (robot files: `RobotParams::load`, `save`,
//! `from_toml_str`, `to_toml_string`).
//!
//! ```
//! use agile_wrist::{DynamicModel, Engine, GeneratedEngine, PlatformMotion, ReferenceEngine, RobotParams};
//! let motion = PlatformMotion::from_euler([0.1, 0.05, 0.02], [0.3, 0.1, 0.0], [0.0, 0.0, 1.0]);
//! let fast = GeneratedEngine.inverse_dynamics(&motion, DynamicModel::Complete)?;
//! let slow = ReferenceEngine::new(RobotParams::agile_wrist())
//!     .inverse_dynamics(&motion, DynamicModel::Complete)?;
//! for i in 0..3 {
//!     approx::assert_relative_eq!(fast.tau[i], slow.tau[i], max_relative = 1e-12);
//! }
//! # Ok::<(), agile_wrist::ModelError>(())
//! ```

pub mod batch;
pub mod engine;
pub mod error;
pub mod generated;
pub mod platform;
pub mod reference;
pub mod simulation;
pub mod trajectory;
pub mod validity;

pub use agile_wrist_params as params;
pub use agile_wrist_params::{Body, DynamicModel, Leg, RobotParams};
pub use engine::Engine;
pub use error::ModelError;
pub use generated::GeneratedEngine;
pub use platform::PlatformMotion;
pub use reference::ReferenceEngine;
