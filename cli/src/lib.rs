//! The `agile-wrist` command line: the example motion of the paper, your own motions, code
//! generation and operation counts. A library target only so that its tests can share the
//! file formats; nothing else depends on it.
//!
//! One module per command, each owning its arguments, its run and its report:
//! - [`example`]: the example motion (docs/model.md section 8), its table, summary and plots;
//! - [`torques`]: torques and powers along your own motion, read by [`motion_file`];
//! - [`fk`]: the direct kinematics, every assembly mode for given actuated angles;
//! - [`identify`]: the base parameters from a log of encoders and torques;
//! - [`simulate`]: the forward simulation under torques given over time, read by
//!   [`torque_file`];
//! - [`workspace`]: workspace maps in tilt-and-torsion coordinates;
//! - [`excite`]: an excitation trajectory for identification;
//! - [`codegen`]: generated Rust or C for a robot;
//! - [`ops`]: operation counts of the generated entry points.
//!
//! [`cli`] holds the top-level parser and the dispatch only. Shared by several commands:
//! - [`common`]: robot loading, the report on stdout, the error of a command;
//! - [`engine`]: the `--engine` argument and its refusal of other robots;
//! - [`output`]: the staged output folder, replaced all at once, and the `wrote` lines;
//! - [`recorder`]: a motion evaluated and recorded row by row (`example`, `torques`), with
//!   its [`summary`];
//! - [`args`]: parsers of the values made of several numbers;
//! - [`plot`]: the SVG plots and the one render-and-viewBox step;
//! - [`csv_table`]: the CSV reader of the motion and torque files (the `csv` crate);
//! - [`sampled`]: angular velocity and acceleration derived from sampled attitudes.

pub mod args;
pub mod cli;
pub mod codegen;
pub mod common;
pub mod csv_table;
pub mod engine;
pub mod example;
pub mod excite;
pub mod fk;
pub mod identify;
pub mod motion_file;
pub mod ops;
pub mod output;
pub mod plot;
pub mod recorder;
pub mod sampled;
pub mod simulate;
pub mod summary;
pub mod torque_file;
pub mod torques;
pub mod workspace;
