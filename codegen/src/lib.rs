//! Symbolic generator of flat, allocation-free Rust for the 3-RRR Agile Wrist model.
//!
//! - [`params`]: the robot description (SPEC sections 3 and 7), TOML and validation;
//! - [`expr`]: the symbolic engine (hash-consed DAG, rewrite rules, emission);
//! - [`model`]: the model of SPEC sections 4-6 as symbolic expressions;
//! - [`generate()`]: parameters in, formatted Rust source out.
//!
//! An integrator generates code for their own robot from `build.rs`:
//!
//! ```no_run
//! let params = agile_wrist_codegen::RobotParams::load("robot.toml").expect("valid robot file");
//! let code = agile_wrist_codegen::generate(&params, &agile_wrist_codegen::Options::default());
//! let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("robot.rs");
//! std::fs::write(out, code).unwrap();
//! ```

pub mod expr;
pub mod generate;
pub mod model;
pub mod params;

pub use expr::{MathBackend, OpCounts};
pub use generate::{entry_points, generate, EntryPoint, Options};
pub use params::{Body, Leg, ParamsError, RobotParams};
