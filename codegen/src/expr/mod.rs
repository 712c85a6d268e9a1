//! The symbolic expression engine: a hash-consed expression DAG with local simplification
//! rules, symbolic vectors and matrices, exact trigonometry for constants, and emission of
//! flat, allocation-free Rust functions.
//!
//! - [`graph`]: the arena ([`Graph`], [`Node`], [`NodeId`]) and its interpreter.
//! - [`rules`]: the named table of rewrite rules the smart constructors apply.
//! - [`exact`]: `cos`/`sin` exact at multiples of `pi/12`, constant 3x3 matrix helpers.
//! - [`sym`]: [`Builder`], [`Expr`], [`Vec3`], [`Mat3`] with operators, for model code.
//! - [`emit`]: dead-code elimination, operation counts and emission of functions.
//! - [`emit_c`]: the same functions as C99.
//! - [`atan2`]: the branch-free `atan2` both backends emit by default.
//! - [`emit_batch`]: the batch forms of the same functions, over lanes of several states.

pub mod atan2;
pub mod emit;
pub mod emit_batch;
pub mod emit_c;
pub mod exact;
pub mod graph;
pub mod rules;
pub mod sym;

pub use atan2::Atan2;
pub use emit::{
    count_ops, emit_function, emit_function_in, format_file, math_shims, math_shims_for,
    math_shims_in, retype, try_emit_function, try_emit_function_in, Arg, EmitError, Function,
    MathBackend, OpCounts, Output, Precision,
};
pub use graph::{ConstBits, Graph, Node, NodeId};
pub use sym::{Builder, Expr, Mat3, Vec3};
