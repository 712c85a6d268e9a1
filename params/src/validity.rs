//! The thresholds of the validity decision and its status codes (docs/model.md section 12):
//! defined once here and read by every side of the project. The runtime's
//! `agile_wrist::validity::check` compares the figures with these constants; the generator
//! renders them into the generated Rust crate (whose constants the C ABI `agile-wrist-capi`
//! decides with and exports to `agile_wrist.h`) and into the decision function of the C
//! backend (`<prefix>validity_status` in `<prefix>model.h`); docs/model.md names this module.
//!
//! The status codes are those of the C decision functions (`aw_validity_status` of the C ABI,
//! `<prefix>validity_status` of the generated C): 0 for valid figures, then one code per
//! failing check and leg, in the order in which `check` tests them. Code 1 is the C ABI's
//! null-pointer status, so that one `int32_t` space holds every status of the C ABI.

/// Largest deviation `max |R^T R - I|` (entry-wise) for a matrix to count as a rotation.
pub const ROTATION_TOLERANCE: f64 = 1e-9;

/// A leg is singular when `|det Z| < LEG_SINGULARITY_TOLERANCE` (det Z of unit axes lies in
/// [-1, 1]; the rates scale like `1 / det Z`), or when `rho < LEG_SINGULARITY_TOLERANCE`
/// (platform axis on the actuator axis, phi10 undetermined).
pub const LEG_SINGULARITY_TOLERANCE: f64 = 1e-7;

/// The mechanism is in a parallel (type-2) singularity when
/// `|det K * det Z_A * det Z_B * det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`.
///
/// The product is `det [z2_i x z3_i]` (rows), the determinant of the unnormalised actuator
/// directions, which stays bounded near leg singularities where det K itself blows up.
pub const PARALLEL_SINGULARITY_TOLERANCE: f64 = 1e-7;

/// Largest angular velocity component `|w_i|` \[rad/s\] the engines accept; beyond it they
/// report `Overflow`, decided on the input so that both engines agree. Within it and the
/// singularity tolerances no intermediate result of either engine overflows for robots with
/// masses and inertias of everyday size (powers grow at most like `1e42 |w|^3` near the
/// thresholds, 1e192 at the bound).
pub const MAX_RATE: f64 = 1e50;

/// Largest angular acceleration component `|e_i|` \[rad/s^2\] the engines accept (see
/// [`MAX_RATE`]; torques grow at most like `1e21 |e|`, powers like `1e28 |e| |w|`).
pub const MAX_ACCELERATION: f64 = 1e100;

/// Status: the figures are valid.
pub const STATUS_OK: i32 = 0;

/// Status per leg A, B, C: the leg cannot reach (`rho^2 - D^2 < 0`).
pub const STATUS_UNREACHABLE: [i32; 3] = [2, 3, 4];

/// Status per leg A, B, C: the leg is singular (rho and |D| below
/// [`LEG_SINGULARITY_TOLERANCE`], or `|det Z|` below it, or a NaN figure).
pub const STATUS_LEG_SINGULAR: [i32; 3] = [5, 6, 7];

/// Status: the mechanism is in a parallel singularity
/// (`|det K det Z_A det Z_B det Z_C| < PARALLEL_SINGULARITY_TOLERANCE`, or NaN).
pub const STATUS_PARALLEL_SINGULAR: i32 = 8;
