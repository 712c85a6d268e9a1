//! The validity decision for C (docs/model.md section 12), `double` figures: the status of the
//! first check that fails, naming the leg, exactly as `agile_wrist::validity::check` decides in
//! Rust (`capi/tests/coexistence.rs` compares the two near every boundary). The tolerances and
//! the codes are the generated crate's constants, rendered by the generator from the one
//! definition in `agile_wrist_params::validity` (and exported to `agile_wrist.h` as
//! `aw_LEG_SINGULARITY_TOLERANCE`, `aw_STATUS_UNREACHABLE_A`, ...).

use crate::{STATUS_NULL_POINTER, STATUS_OK};
use agile_wrist_generated as gen;
use agile_wrist_generated::Validity;

/// The leg-singular status per leg A, B, C.
const LEG_SINGULAR: [i32; 3] = [
    gen::STATUS_LEG_SINGULAR_A,
    gen::STATUS_LEG_SINGULAR_B,
    gen::STATUS_LEG_SINGULAR_C,
];

/// The unreachable status per leg A, B, C.
const UNREACHABLE: [i32; 3] = [
    gen::STATUS_UNREACHABLE_A,
    gen::STATUS_UNREACHABLE_B,
    gen::STATUS_UNREACHABLE_C,
];

/// `x < threshold`, with NaN counting as below: a NaN figure means a degenerate state.
fn below(x: f64, threshold: f64) -> bool {
    x.is_nan() || x < threshold
}

/// The decision over figures in `f64`, in the order of `agile_wrist::validity::check`: per
/// leg, leg-singular when rho^2 and D^2 = rho^2 - reach are both below the squared leg
/// tolerance, then unreachable when reach < 0; then per leg leg-singular when |det Z| is below
/// the leg tolerance; then parallel-singular when |det K det Z_A det Z_B det Z_C| is below the
/// parallel tolerance.
pub(crate) fn status(reach: [f64; 3], rho_sq: [f64; 3], det_z: [f64; 3], det_k: f64) -> i32 {
    let tol = gen::LEG_SINGULARITY_TOLERANCE;
    let tol_sq = tol * tol;
    for (((&reach, &rho_sq), &singular), &unreachable) in reach
        .iter()
        .zip(&rho_sq)
        .zip(&LEG_SINGULAR)
        .zip(&UNREACHABLE)
    {
        // D^2 = rho^2 - (rho^2 - D^2).
        if below(rho_sq, tol_sq) && below(rho_sq - reach, tol_sq) {
            return singular;
        }
        if reach < 0.0 {
            return unreachable;
        }
    }
    for (&det_z, &singular) in det_z.iter().zip(&LEG_SINGULAR) {
        if below(det_z.abs(), tol) {
            return singular;
        }
    }
    let scaled = det_k * det_z[0] * det_z[1] * det_z[2];
    if below(scaled.abs(), gen::PARALLEL_SINGULARITY_TOLERANCE) {
        return gen::STATUS_PARALLEL_SINGULAR;
    }
    STATUS_OK
}

/// The validity decision of docs/model.md section 12 over the figures `v` of a result, as
/// `agile_wrist::validity::check` takes it in Rust: [`STATUS_OK`], or the status of the first
/// check that fails (leg by leg A, B, C: `aw_STATUS_LEG_SINGULAR_<leg>` when rho and |D| are
/// below `aw_LEG_SINGULARITY_TOLERANCE`, `aw_STATUS_UNREACHABLE_<leg>` when reach < 0; then
/// `aw_STATUS_LEG_SINGULAR_<leg>` when |det_z| is below it; then `aw_STATUS_PARALLEL_SINGULAR`
/// when `|det_k det_z[0] det_z[1] det_z[2]|` is below `aw_PARALLEL_SINGULARITY_TOLERANCE`); a
/// NaN figure counts as below. [`STATUS_NULL_POINTER`] when `v` is null. For the mass matrix,
/// which stays finite at a parallel singularity, `aw_STATUS_PARALLEL_SINGULAR` leaves M and h
/// meaningful.
#[no_mangle]
pub extern "C" fn aw_validity_status(v: Option<&Validity>) -> i32 {
    match v {
        Some(v) => status(v.reach, v.rho_sq, v.det_z, v.det_k),
        None => STATUS_NULL_POINTER,
    }
}
