//! The regressor of the inverse dynamics: `tau = Y(R, w, e) theta` for the standard parameter
//! vector theta of `agile_wrist_params::standard` (docs/model.md section 6, "Linear in the
//! parameters").
//!
//! Column k of Y is the torque the mechanism needs when only standard parameter k is 1 and
//! every other is 0: the required moments are linear in each body's `m c` and J (about O), the
//! virtual-work projection is linear in the moments, and the actuator terms are linear in
//! `I_a`, `f_v`, `f_c`. The projection of [`inverse_dynamics`](super::inverse_dynamics),
//! `tau_j = s_j + p_j . u` with `p_j = |det Z_j| c_j / det N`, is applied per kind of body
//! with its factors computed once:
//!
//! - a proximal link of leg i moves tau_i alone: `s_i = z1 . M_1` (its axial moment);
//! - a distal link of leg i: `s_i = zeta . M_2` and `u = n2_i (M_2z / |det Z_i|)`, so column
//!   entry j is `delta_ij s_i + q_ij M_2z` with `q_ij = (p_j . n2_i) / |det Z_i|`;
//! - the platform: `u = R^T M_P` (M_P in T_P), so entry j is `(R p_j) . M_P`;
//! - actuator i: tau_i alone, `epsilon10_i`, `omega10_i`, `s(omega10_i)`.
//!
//! Each body moment is built by the model's `body_moment` for a body with one unit parameter
//! ([`unit_body`]): the graph folds the zero parameters away, so a column costs only what its
//! parameter touches.

use agile_wrist_params::standard::{unit_body, BODY_QUANTITIES, STANDARD_PARAMETER_COUNT};

use super::{
    body_moment, gravity_in, proximal_axial_moment, DistalFrame, Inputs, LinkTrig, Mechanism,
};
use crate::expr::sym::{Builder, Expr, Vec3};
use crate::{Leg, RobotParams};

/// Y and the validity figures' inputs.
pub struct RegressorExprs<'g> {
    /// `y[i][k]` = d tau_i / d theta_k, i over the actuators A, B, C.
    pub y: [Vec<Expr<'g>>; 3],
    /// Positions and rates of the three legs.
    pub mech: Mechanism<'g>,
    /// det K.
    pub det_k: Expr<'g>,
}

/// The regressor of the complete model at the motion `inputs` (module docs).
pub fn regressor<'g>(
    b: &'g Builder,
    params: &RobotParams,
    inputs: &Inputs<'g>,
) -> RegressorExprs<'g> {
    let t = LinkTrig::new(params);
    let mech = Mechanism::new(b, params, inputs);
    let (det_n, c, det_k) = mech.k_solve();
    let inv_det_n = 1.0 / det_n;
    let p = [0, 1, 2].map(|j| c[j] * (mech.pos[j].abs_det_z * inv_det_n));
    let zero = b.constant(0.0);
    let mut columns: Vec<[Expr<'g>; 3]> = Vec::with_capacity(STANDARD_PARAMETER_COUNT);

    // Proximal links A, B, C.
    for leg in Leg::ALL {
        let i = leg.index();
        let pos = &mech.pos[i];
        let e10 = mech.rates[i].epsilon[0];
        let g1 = gravity_in(b, params, [pos.x1, pos.y1, pos.z1]);
        for q in BODY_QUANTITIES {
            let mut column = [zero; 3];
            column[i] = proximal_axial_moment(&unit_body(q), e10, g1);
            columns.push(column);
        }
    }
    // Distal links A, B, C.
    for leg in Leg::ALL {
        let i = leg.index();
        let (pos, rates) = (&mech.pos[i], &mech.rates[i]);
        let f = DistalFrame::new(b, params, &t, pos, rates);
        let q = [0, 1, 2].map(|j| p[j].dot(rates.n2) * pos.inv_abs_det_z);
        for quantity in BODY_QUANTITIES {
            let m2 = body_moment(b, &unit_body(quantity), f.w2, f.e2, f.g2);
            let s = f.zeta.dot(m2);
            let column = [0, 1, 2].map(|j| {
                let through_u = q[j] * m2.z();
                if j == i {
                    s + through_u
                } else {
                    through_u
                }
            });
            columns.push(column);
        }
    }
    // The platform, in T_P.
    let w_p = inputs.r * inputs.w;
    let e_p = inputs.r * inputs.e;
    let g_p = inputs.r * Vec3::from_const(b, params.gravity);
    let rp = p.map(|p_j| inputs.r * p_j);
    for quantity in BODY_QUANTITIES {
        let m_p = body_moment(b, &unit_body(quantity), w_p, e_p, g_p);
        columns.push(rp.map(|rp_j| rp_j.dot(m_p)));
    }
    // Actuators A, B, C: I_a, f_v, f_c.
    for leg in Leg::ALL {
        let i = leg.index();
        let [w10, _, _] = mech.rates[i].omega;
        let e10 = mech.rates[i].epsilon[0];
        let v_s = params.actuators[i].sign_rate;
        let sign = w10 / (w10.square() + v_s * v_s).sqrt();
        for value in [e10, w10, sign] {
            let mut column = [zero; 3];
            column[i] = value;
            columns.push(column);
        }
    }
    debug_assert_eq!(columns.len(), STANDARD_PARAMETER_COUNT);
    let y = [0, 1, 2].map(|i| columns.iter().map(|column| column[i]).collect());
    RegressorExprs { y, mech, det_k }
}
