//! The mass matrix form of the virtual-work equation, `K^T tau = M e + h` (docs/model.md
//! section 11), derived from the inverse-dynamics expressions.
//!
//! [`virtual_work`] gives `s_i` and `u` with `tau_i = s_i + |det Z_i| (u . c_i) / det N`
//! ([`inverse_dynamics`](super::inverse_dynamics)). Since `sum_i n_i c_i^T = det N I` (the c_i
//! are the cofactor rows of N), `K^T tau = u + sum_i K_i s_i` with `K_i = n_i / |det Z_i|`:
//! the right-hand side needs neither det N nor the torques. It is affine in e, so
//!
//! - column j of M is its derivative with respect to `e_j` ([`linear_coefficients`]), which
//!   contains no e;
//! - h is the same expression built again with `e = 0`, where every acceleration term folds
//!   away and the rest is shared with the first build through hash-consing.
//!
//! All nine entries of M are computed, each from its own derivative: M is symmetric by the
//! physics, not by construction, and the tests check it.

use super::linear::linear_coefficients;
use super::{virtual_work, Inputs, VirtualWork};
use crate::expr::sym::{Builder, Expr, Mat3, Vec3};
use crate::{DynamicModel, RobotParams};

/// M, h, K and det K at one state (R, w).
pub struct MassMatrixExprs<'g> {
    /// M \[kg m^2\], `m[i][j]` = d(K^T tau)_i / d e_j.
    pub m: [[Expr<'g>; 3]; 3],
    /// h \[N m\]: `K^T tau` at `e = 0`, T0 components.
    pub h: Vec3<'g>,
    /// K: row i is K_i.
    pub k_matrix: Mat3<'g>,
    /// det K.
    pub det_k: Expr<'g>,
}

/// `K^T tau = u + sum_i K_i s_i` for the motion `inputs`, and K.
fn virtual_work_rhs<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    model: DynamicModel,
) -> (Vec3<'g>, Mat3<'g>, Expr<'g>) {
    let VirtualWork { mech, s, u } = virtual_work(b, params, inputs, model);
    let k = [0, 1, 2].map(|i| mech.rates[i].n1 * mech.pos[i].inv_abs_det_z);
    let rhs = (0..3).fold(u, |acc, i| acc + k[i] * s[i]);
    let (_, _, det_k) = mech.k_solve();
    (rhs, Mat3::from_rows(k), det_k)
}

/// M, h and K of `model` at the orientation and angular velocity of `inputs` (its e is the
/// variable of the derivatives).
pub fn mass_matrix<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    model: DynamicModel,
) -> MassMatrixExprs<'g> {
    let (rhs, k_matrix, det_k) = virtual_work_rhs(b, params, inputs, model);
    let coefficients = linear_coefficients(b, &rhs.to_array(), &inputs.e.to_array());
    let at_rest = Inputs {
        e: Vec3::zero(b),
        ..*inputs
    };
    let (h, _, _) = virtual_work_rhs(b, params, &at_rest, model);
    MassMatrixExprs {
        m: [0, 1, 2].map(|i| [0, 1, 2].map(|j| coefficients[i][j])),
        h,
        k_matrix,
        det_k,
    }
}
