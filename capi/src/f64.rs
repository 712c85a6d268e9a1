//! The `f64` functions (header `agile_wrist.h`, C type `double`): one per entry point of
//! `agile_wrist_generated`, output types `aw_Dynamics`, ... in C.

use crate::{STATUS_NULL_POINTER, STATUS_OK};
use agile_wrist_generated as gen;
pub use agile_wrist_generated::{
    Dynamics, InverseKinematics, Kinematics, MassMatrix, Tracking, Validity, VelocityMap,
};

/// Inverse kinematics (docs/model.md section 4): the nine joint angles \[rad\] in (-pi, pi] and
/// the reach figures of every leg, from `r` (R = a_P0, row-major).
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_inverse_kinematics(
    r: Option<&[f64; 9]>,
    out: Option<&mut InverseKinematics>,
) -> i32 {
    match (r, out) {
        (Some(r), Some(out)) => {
            *out = gen::inverse_kinematics(r);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// Angles \[rad\], rates \[rad/s\] and accelerations \[rad/s^2\] of all nine joints with the
/// validity figures (docs/model.md sections 4-5).
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_kinematics(
    r: Option<&[f64; 9]>,
    w: Option<&[f64; 3]>,
    e: Option<&[f64; 3]>,
    out: Option<&mut Kinematics>,
) -> i32 {
    match (r, w, e, out) {
        (Some(r), Some(w), Some(e), Some(out)) => {
            *out = gen::kinematics(r, w, e);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// Inverse dynamics, complete model (docs/model.md section 6): actuator torques \[N m\], powers
/// \[W\] and rates \[rad/s\] with the validity figures.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_inverse_dynamics_complete(
    r: Option<&[f64; 9]>,
    w: Option<&[f64; 3]>,
    e: Option<&[f64; 3]>,
    out: Option<&mut Dynamics>,
) -> i32 {
    match (r, w, e, out) {
        (Some(r), Some(w), Some(e), Some(out)) => {
            *out = gen::inverse_dynamics_complete(r, w, e);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// Inverse dynamics, simplified model (distal links as point masses): actuator torques
/// \[N m\], powers \[W\] and rates \[rad/s\] with the validity figures.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_inverse_dynamics_simplified(
    r: Option<&[f64; 9]>,
    w: Option<&[f64; 3]>,
    e: Option<&[f64; 3]>,
    out: Option<&mut Dynamics>,
) -> i32 {
    match (r, w, e, out) {
        (Some(r), Some(w), Some(e), Some(out)) => {
            *out = gen::inverse_dynamics_simplified(r, w, e);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// The velocity map omega10 = K w (docs/model.md sections 5 and 11): K and K^-1 (row-major),
/// the singular values of K (largest first) and sigma_min / sigma_max, with the validity
/// figures.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_jacobian(r: Option<&[f64; 9]>, out: Option<&mut VelocityMap>) -> i32 {
    match (r, out) {
        (Some(r), Some(out)) => {
            *out = gen::jacobian(r);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// K^T tau = M e + h at (R, w), complete model (docs/model.md section 11): M \[kg m^2\] and
/// K (row-major), h \[N m\], with the validity figures.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_mass_matrix_complete(
    r: Option<&[f64; 9]>,
    w: Option<&[f64; 3]>,
    out: Option<&mut MassMatrix>,
) -> i32 {
    match (r, w, out) {
        (Some(r), Some(w), Some(out)) => {
            *out = gen::mass_matrix_complete(r, w);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// K^T tau = M e + h at (R, w), simplified model (distal links as point masses): M
/// \[kg m^2\] and K (row-major), h \[N m\], with the validity figures.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_mass_matrix_simplified(
    r: Option<&[f64; 9]>,
    w: Option<&[f64; 3]>,
    out: Option<&mut MassMatrix>,
) -> i32 {
    match (r, w, out) {
        (Some(r), Some(w), Some(out)) => {
            *out = gen::mass_matrix_simplified(r, w);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// Direct kinematics by tracking (docs/model.md section 11): 3 Newton steps from `r_guess`
/// (row-major, a rotation, e.g. the previous result) towards the orientation whose actuated
/// angles are `phi10` \[rad\]; the final R (row-major), the closure residuals, the Newton
/// correction \[rad\] and det J, from which the caller decides whether it converged.
/// Returns [`STATUS_OK`], or [`STATUS_NULL_POINTER`] (writing nothing) if an argument is null.
#[no_mangle]
pub extern "C" fn aw_direct_kinematics_track(
    phi10: Option<&[f64; 3]>,
    r_guess: Option<&[f64; 9]>,
    out: Option<&mut Tracking>,
) -> i32 {
    match (phi10, r_guess, out) {
        (Some(phi10), Some(r_guess), Some(out)) => {
            *out = gen::direct_kinematics_track(phi10, r_guess);
            STATUS_OK
        }
        _ => STATUS_NULL_POINTER,
    }
}

/// Four-quadrant arc tangent of `y / x` \[rad\] in \[-pi, pi\]: the generated branch-free
/// `atan2` that the entry points use (docs/model.md section 13), the same instructions for
/// every input, at most 2 ulp from the platform's; zeros, axes, infinities and the -pi/pi seam
/// as in IEEE 754, NaN in, NaN out (its sign and payload unspecified: `aw_atan2(+NaN, 1)` may
/// return -NaN). Numbers by value: no pointer, no status.
#[no_mangle]
pub extern "C" fn aw_atan2(y: f64, x: f64) -> f64 {
    gen::atan2(y, x)
}
