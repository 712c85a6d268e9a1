//! The printers of the IR ([`crate::ir`]): each spells [`crate::ir::Schedule`]s through the
//! [`crate::ir::Printer`] interface, and none redoes the live sweep, the numbering, the use
//! of arguments, the counting or the validation.
//!
//! - [`rust`]: scalar Rust functions, the output structs of a schema, file formatting;
//! - [`rust_constants`]: constants as Rust literals and `core::*::consts` paths;
//! - [`shims`]: the Rust math shims (`sqrt`, `atan2`) over the math backend;
//! - [`lanes`]: the batch forms over lanes of several states (portable, SSE2, AVX);
//! - [`manifest`]: the list of entry points as a macro, for the code around the generated code;
//! - [`c`]: C99 functions;
//! - [`capi`]: the C ABI shell (`extern "C"` Rust functions over the generated code);
//! - [`atan2`]: the branch-free `atan2`, one description spelled in Rust and in C.

pub mod atan2;
pub mod c;
pub mod capi;
pub mod lanes;
pub mod manifest;
pub mod rust;
pub mod rust_constants;
pub mod shims;
