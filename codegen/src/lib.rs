//! Symbolic generator of flat, allocation-free Rust for the 3-RRR Agile Wrist model.
//!
//! - [`expr`]: the symbolic engine (hash-consed DAG, rewrite rules, exact trigonometry);
//! - [`ir`]: the backend-neutral functions, their validated schedules, the printer interface
//!   and the output schema;
//! - [`emit`]: the printers (Rust scalar, Rust lanes, C) and their auxiliaries;
//! - [`model`]: the model of docs/model.md sections 4-6 as symbolic expressions;
//! - [`outputs`]: the output structs of the entry points, one schema for every printer;
//! - [`generate()`]: parameters in, formatted Rust source out (pure, no IO);
//! - [`generate_c()`]: the same model as a C99 header and source (pure, no IO);
//! - [`files`]: [`ensure_file_contents`], the one place that writes generated files.
//!
//! The robot description comes from `agile-wrist-params` (re-exported here). An integrator
//! generates code for their own robot from `build.rs`:
//!
//! ```no_run
//! use agile_wrist_codegen::{ensure_file_contents, generate, Options, RobotParams, Update};
//! let params = RobotParams::load("robot.toml").expect("valid robot file");
//! let code = generate(&params, &Options::default()).expect("the loader validated the robot");
//! let out = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("robot.rs");
//! ensure_file_contents(&out, &code, Update::Write).expect("OUT_DIR is writable");
//! ```

pub mod base;
mod decision;
pub mod emit;
pub mod expr;
pub mod files;
pub mod generate;
pub mod generate_c;
pub mod ir;
pub mod model;
pub mod outputs;
mod validate;

pub use agile_wrist_params::{Actuator, Body, DynamicModel, Leg, ParamsError, RobotParams};
pub use emit::capi::generate_capi;
pub use files::{ensure_file_contents, FileError, FileStatus, Update, UPDATE_ENV};
pub use generate::{
    entry_points, generate, generate_manifest, model_for, EntryPoint, Model, Options,
};
pub use generate_c::{generate_c, COptions, CPrefix, PrefixError};
pub use ir::{Atan2, IrError, MathBackend, OpCounts, Precision};
pub use outputs::OUTPUT_SCHEMA;
