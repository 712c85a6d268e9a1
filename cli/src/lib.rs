//! The `agile-wrist` command line: the example motion of the paper, your own motions, code
//! generation and operation counts. A library target only so that its tests can share the
//! file formats; nothing else depends on it.
//!
//! - [`cli`]: argument parsing and the subcommands;
//! - [`args`]: parsers of the values made of several numbers;
//! - [`fk`]: the direct kinematics, every assembly mode for given actuated angles;
//! - [`excite`]: an excitation trajectory for identification;
//! - [`example`]: the example motion (docs/model.md section 8), its table, summary and plots;
//! - [`torques`]: torques and powers along your own motion, read by [`motion_file`];
//! - [`output`]: the output folder, checked first and replaced all at once;
//! - [`plot`]: the SVG plots;
//! - [`simulate`]: the forward simulation under torques given over time, read by
//!   [`torque_file`];
//! - [`workspace`]: workspace maps in tilt-and-torsion coordinates;
//! - [`sampled`]: angular velocity and acceleration derived from sampled attitudes.

pub mod args;
pub mod cli;
pub mod example;
pub mod excite;
pub mod fk;
pub mod motion_file;
pub mod output;
pub mod plot;
pub mod sampled;
pub mod simulate;
pub mod torque_file;
pub mod torques;
pub mod workspace;
