//! Derivatives of the inverse dynamics with respect to the state: `d tau / d theta`,
//! `d tau / d w`, `d tau / d e` (docs/model.md section 11, "Derivatives of the inverse
//! dynamics").
//!
//! theta is a small rotation of the platform about the T0 axes, the frame of w: the attitude
//! becomes `exp([theta]x) rot(q)`, so `R = a_P0 = rot(q)^T` becomes `R exp(-[theta]x)` and,
//! at theta = 0, `dR / d theta_k = -R [u_k]x`. By the chain rule over the nine entries of R,
//!
//! ```text
//! d tau_i / d theta_k = sum_ab (d tau_i / d R_ab) (-R [u_k]x)_ab
//! ```
//!
//! The torques are differentiated by reverse mode over the graph
//! ([`gradients`]): one backward sweep per torque gives its derivatives with respect to all 15
//! inputs (R, w, e) at once, where forward mode would need one sweep per direction (9). The
//! derivatives are taken of the entries of R as independent inputs, which is what the chain
//! rule above needs: the formulas of the model use R only through products with its entries
//! (never `R^T R = I`), so they are a smooth function of any 3x3 matrix near a rotation, and
//! the rotation's tangent `-R [u_k]x` picks the derivative along the rotation group.

use super::{inverse_dynamics, Inputs};
use crate::expr::derivative::gradients;
use crate::expr::exact::Matrix3;
use crate::expr::sym::{Builder, Expr};
use crate::{DynamicModel, RobotParams};

/// The torques and their derivatives; every matrix is `m[i][k]` = d tau_i / d x_k.
pub struct InverseDynamicsDerivativeExprs<'g> {
    /// tau_i \[N m\].
    pub tau: [Expr<'g>; 3],
    /// d tau_i / d theta_k \[N m / rad\], theta about the T0 axes.
    pub d_theta: [[Expr<'g>; 3]; 3],
    /// d tau_i / d w_k \[N m s / rad\], w in T0 components.
    pub d_w: [[Expr<'g>; 3]; 3],
    /// d tau_i / d e_k \[N m s^2 / rad\], e in T0 components.
    pub d_e: [[Expr<'g>; 3]; 3],
    /// det K.
    pub det_k: Expr<'g>,
}

/// The skew matrix `[u_k]x` of the unit vector k (`[u_k]x v = u_k x v`).
fn skew_unit(k: usize) -> Matrix3 {
    let mut u = [0.0; 3];
    u[k] = 1.0;
    [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]]
}

/// The torques of `model` at the motion `inputs` and their derivatives (module docs).
pub fn inverse_dynamics_derivatives<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
    model: DynamicModel,
) -> InverseDynamicsDerivativeExprs<'g> {
    let dynamics = inverse_dynamics(b, params, inputs, model);
    let r = inputs.r.to_array();
    let variables: Vec<Expr<'g>> = r
        .iter()
        .flatten()
        .copied()
        .chain(inputs.w.to_array())
        .chain(inputs.e.to_array())
        .collect();
    let grad = gradients(b, &dynamics.tau, &variables);
    // dR / d theta_k = -R [u_k]x, entry by entry (the constant zeros fold away).
    let tangents = [0, 1, 2].map(|k| -(inputs.r * skew_unit(k)));
    let d_theta = [0, 1, 2].map(|i| {
        tangents.map(|t| {
            let terms = (0..9).map(|n| grad[i][n] * t.get(n / 3, n % 3));
            b.sum(terms)
        })
    });
    let d_w = [0, 1, 2].map(|i| [0, 1, 2].map(|k| grad[i][9 + k]));
    let d_e = [0, 1, 2].map(|i| [0, 1, 2].map(|k| grad[i][12 + k]));
    InverseDynamicsDerivativeExprs {
        tau: dynamics.tau,
        d_theta,
        d_w,
        d_e,
        det_k: dynamics.det_k,
    }
}
