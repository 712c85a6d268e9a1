//! Generated kinematics and inverse dynamics of the Agile Wrist example robot
//! (`robots/agile-wrist.toml`): straight-line functions of fixed cost, no heap, no loops, no
//! panics, no `unsafe`.
//!
//! The code in `agile_wrist.rs` is written by `agile-wrist-codegen`; never edit it by hand.
//! Regenerate it with `UPDATE_EXPECT=1 cargo test -p xtask --test freshness`.
//!
//! Inputs: the platform orientation `r` = a_P0 as 9 numbers in row-major order
//! (`r[3 i + j] = R[i][j]`, row n of R is axis n of the platform frame in T0 components), and
//! the angular velocity `w` and acceleration `e` of the platform in T0 components. Every
//! result carries the validity figures (reach margins, det Z, det K) from which a caller
//! decides whether it is meaningful: the functions themselves never branch.
//!
//! `sqrt` comes from `std` with the `std` feature and from `libm` without it; `atan2` is the
//! generated branch-free function [`atan2`] (docs/model.md section 13), the same instructions
//! for every input.
//!
//! Batch forms: every entry point also has `name_batch(args: &[[f64; N]], ..., out: &mut [T])`,
//! `out[k]` from state `k` of every argument, in three modules with the same operations in the
//! same order over several states at once, so every state gets the scalar function's bits:
//! [`batch`] (portable safe Rust over arrays of 4 `f64` or 8 `f32`), and on x86-64
//! `batch_sse2` (128-bit `core::arch` vectors) and `batch_avx` (256-bit). The vector functions
//! are `#[target_feature]` functions (safe code; a caller without the feature calls them in
//! `unsafe` after checking the CPU): the runtime crate's `agile_wrist::batch` does that and
//! checks the slice lengths. The batch functions loop over chunks of states (the last chunk is
//! padded by repeating its last state); their bodies are straight-line like the scalar ones.
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

// The generated file is formatted by prettyplease and compared byte for byte: rustfmt keeps off.
// As `cfg_attr(rustfmt, ..)`, which only rustfmt sees: rustc counts a module under an attribute
// such as `#[rustfmt::skip]` as macro-expanded, and its exported manifest
// (`for_each_entry_point`) could then not be re-exported by path (hence the allowance of
// clippy's advice to write the tool attribute).
#[allow(clippy::deprecated_cfg_attr)]
#[cfg_attr(rustfmt, rustfmt::skip)]
mod agile_wrist;

pub use agile_wrist::*;

/// The same functions and types in `f32` (feature `f32`): every constant rounded once from its
/// `f64` value at generation, `f32` arithmetic throughout (nothing promoted to `f64`), and
/// `f32::sqrt` with `std`, `libm::sqrtf` without, and the f32 branch-free `atan2`. Accuracy against
/// the `f64` reference: BENCHMARKS.md, "f32 accuracy".
#[cfg(feature = "f32")]
#[allow(clippy::deprecated_cfg_attr)]
#[cfg_attr(rustfmt, rustfmt::skip)]
#[path = "agile_wrist_f32.rs"]
pub mod f32;
