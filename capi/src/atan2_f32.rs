//! The branch-free `atan2` of the `f32` entry points, for C (feature `f32`, header
//! `agile_wrist_f32.h`); see `atan2.rs`.

use agile_wrist_generated::f32 as gen;

/// Four-quadrant arc tangent of `y / x` \[rad\] in \[-pi, pi\]: the generated branch-free
/// `atan2` that the entry points use (docs/model.md section 13), the same instructions for
/// every input, at most 2 ulp from the platform's; zeros, axes, infinities and the -pi/pi seam
/// as in IEEE 754, NaN in, NaN out (its sign and payload unspecified:
/// `aw_f32_atan2(+NaN, 1)` may return -NaN). Numbers by value: no pointer, no status.
#[no_mangle]
pub extern "C" fn aw_f32_atan2(y: f32, x: f32) -> f32 {
    gen::atan2(y, x)
}
