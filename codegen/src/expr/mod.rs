//! The symbolic expression engine: a hash-consed expression DAG with local simplification
//! rules, symbolic vectors and matrices, and exact trigonometry for constants. What becomes of
//! a graph is the business of [`crate::ir`] (functions, schedules) and [`crate::emit`]
//! (printers).
//!
//! - [`graph`]: the arena ([`Graph`], [`Node`], [`NodeId`]) and its interpreter, simplifying
//!   by the rules it is handed.
//! - [`rules`]: the named table of rewrite rules the smart constructors apply.
//! - [`derivative`]: first derivatives of expressions, forward and reverse mode, built into
//!   the same graph.
//! - [`exact`]: `cos`/`sin` exact at multiples of `pi/12`, constant 3x3 matrix helpers.
//! - [`sym`]: [`Builder`], [`Expr`], [`Vec3`], [`Mat3`] with operators, for model code.

pub mod derivative;
pub mod exact;
pub mod graph;
pub mod rules;
pub mod sym;

pub use graph::{ConstBits, Graph, Node, NodeId, TypeConstant};
pub use sym::{Builder, Expr, Mat3, Vec3};
