//! Symbolic generator of flat, allocation-free Rust for the 3-RRR Agile Wrist model.

pub mod params;

pub use params::{Body, Leg, RobotParams};
