//! The branch-free `atan2` of the `f64` entry points, for C (header `agile_wrist.h`): numbers
//! by value, so it is written here rather than printed with the entry points (`f64.rs`).

use agile_wrist_generated as gen;

/// Four-quadrant arc tangent of `y / x` \[rad\] in \[-pi, pi\]: the generated branch-free
/// `atan2` that the entry points use (docs/model.md section 13), the same instructions for
/// every input, at most 2 ulp from the platform's; zeros, axes, infinities and the -pi/pi seam
/// as in IEEE 754, NaN in, NaN out (its sign and payload unspecified: `aw_atan2(+NaN, 1)` may
/// return -NaN). Numbers by value: no pointer, no status.
#[no_mangle]
pub extern "C" fn aw_atan2(y: f64, x: f64) -> f64 {
    gen::atan2(y, x)
}
