//! The validity decision for C over `float` figures (header `agile_wrist_f32.h`): the figures
//! widened to `double` (exactly), then decided as `aw_validity_status` does.

use crate::decision::status;
use crate::STATUS_NULL_POINTER;
use agile_wrist_generated::f32::Validity;

/// The validity decision of docs/model.md section 12 over the `float` figures `v`: each figure
/// widened to `double` (exact), then the status of `aw_validity_status` (the same codes and
/// tolerances, `aw_STATUS_*` and `aw_*_TOLERANCE` of `agile_wrist.h`); [`STATUS_NULL_POINTER`]
/// when `v` is null.
#[no_mangle]
pub extern "C" fn aw_f32_validity_status(v: Option<&Validity>) -> i32 {
    let wide = |x: [f32; 3]| x.map(f64::from);
    match v {
        Some(v) => status(
            wide(v.reach),
            wide(v.rho_sq),
            wide(v.det_z),
            f64::from(v.det_k),
        ),
        None => STATUS_NULL_POINTER,
    }
}
