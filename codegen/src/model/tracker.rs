//! Direct kinematics by tracking (docs/model.md section 11): a fixed number of Newton steps on
//! the closure equations from a guess, for use at a high rate along a motion where the
//! previous result is the guess.
//!
//! The actuated angles fix the elbow axes `z2_i = sin(beta) x1_i + cos(beta) z1_i` (their
//! cosines and sines by [`series::sin_cos`](super::series::sin_cos)), and with the platform
//! joint axes `v_i` (row 3 of `a_3P`, platform components) the legs close when
//!
//! ```text
//! f_i(R) = z2_i . z3_i - cos(gamma) = 0,      z3_i = R^T v_i        (i = A, B, C)
//! ```
//!
//! A rotation of the platform by a small `d` (T0 components), `R <- R exp(-~d)`, turns
//! `z3_i` into `z3_i + d x z3_i`, so `df_i = (z3_i x z2_i) . d`: the Newton Jacobian J has the
//! rows `j_i = z3_i x z2_i`, and `det J = -det [z2_i x z3_i] = -det K det Z_A det Z_B det Z_C`
//! is the figure of the parallel singularity (docs/model.md section 12). Each step solves
//! `J d = -f` by Cramer's rule (`J^-1` has the columns `j_B x j_C`, `j_C x j_A`, `j_A x j_B`
//! over det J) and applies `exp(-~d)` as the Cayley rotation of `c = d / 2`,
//!
//! ```text
//! Q = I + k (c c^T - |c|^2 I - ~c),      k = 2 / (1 + |c|^2)
//! ```
//!
//! an exact rotation (by `2 atan(|d| / 2)` about -d) that agrees with `exp(-~d)` to first
//! order, so the steps converge quadratically and keep R orthogonal. The guess is first made
//! orthonormal by one Newton-Schulz step `R <- R (3 I - R^T R) / 2`, which takes a deviation
//! `max |R^T R - I| = eps` to about `1.5 eps^2`.

use super::series::sin_cos;
use super::{leg_constants, LinkTrig};
use crate::expr::exact::Vector3;
use crate::expr::sym::{Builder, Expr, Mat3, Vec3};
use crate::{Leg, RobotParams};

/// Argument number of the actuated angles phi10 (legs A, B, C) \[rad\].
pub const ARG_PHI10: u16 = 0;
/// Argument number of the guess of R = a_P0 (9 numbers, row-major).
pub const ARG_GUESS: u16 = 1;

/// Newton steps of the generated tracker. Along the example motion sampled at 1 kHz the
/// guess is within 6e-4 rad of the solution; the errors after 1, 2, 3 steps are about
/// 2e-7, 3e-14 and the rounding level (see the measurement in `runtime/tests/tracker.rs`).
pub const TRACK_STEPS: usize = 3;

/// The tracker's results.
pub struct TrackerExprs<'g> {
    /// The final R = a_P0.
    pub r: Mat3<'g>,
    /// Closure residuals `f_i = z2_i . z3_i - cos(gamma)` at the final R.
    pub residual: Vec3<'g>,
    /// The last Newton step d \[rad\] (T0 components): about the error of the iterate it was
    /// applied to; the final error is of the order of its square.
    pub step: Vec3<'g>,
    /// det J at the final R: `-det K det Z_A det Z_B det Z_C`.
    pub det_j: Expr<'g>,
}

/// Elbow axes z2 of legs A, B, C (T0 components) for the actuated angles `phi10`: row 3 of
/// `ry(beta) rz(phi10) ry(theta_b) rz(alpha_i)`.
pub fn elbow_axes<'g>(
    b: &'g Builder,
    params: &RobotParams,
    phi10: [Expr<'g>; 3],
) -> [Vec3<'g>; 3] {
    let t = LinkTrig::new(params);
    Leg::ALL.map(|leg| {
        let (base, _) = leg_constants(params, leg);
        let (c, s) = sin_cos(phi10[leg.index()]);
        let row = |k: usize, scale: f64| Vec3::from_const(b, base[k].map(|x| x * scale));
        row(0, t.sb) * c + row(1, t.sb) * s + row(2, t.cb)
    })
}

/// The closure residuals and the Newton Jacobian rows at `r`.
struct Closure<'g> {
    f: [Expr<'g>; 3],
    j: [Vec3<'g>; 3],
}

fn closure<'g>(z2: &[Vec3<'g>; 3], v: &[Vector3; 3], cos_gamma: f64, r: Mat3<'g>) -> Closure<'g> {
    let rt = r.transpose();
    let z3 = v.map(|vi| rt * vi);
    Closure {
        f: [0, 1, 2].map(|i| z2[i].dot(z3[i]) - cos_gamma),
        j: [0, 1, 2].map(|i| z3[i].cross(z2[i])),
    }
}

/// One Newton step from `r`: the new R and the step d.
fn newton_step<'g>(
    b: &'g Builder,
    z2: &[Vec3<'g>; 3],
    v: &[Vector3; 3],
    cos_gamma: f64,
    r: Mat3<'g>,
) -> (Mat3<'g>, Vec3<'g>) {
    let Closure { f, j } = closure(z2, v, cos_gamma, r);
    let adj = [j[1].cross(j[2]), j[2].cross(j[0]), j[0].cross(j[1])];
    let det = j[0].dot(adj[0]);
    let d = (adj[0] * f[0] + adj[1] * f[1] + adj[2] * f[2]) * (-(1.0 / det));
    let c = d * 0.5;
    let [c0, c1, c2] = c.to_array();
    let (s0, s1, s2) = (c0.square(), c1.square(), c2.square());
    let k = 2.0 / (1.0 + (s0 + s1 + s2));
    let one = b.one();
    let q = Mat3::from_array([
        [
            one - k * (s1 + s2),
            k * (c0 * c1 + c2),
            k * (c0 * c2 - c1),
        ],
        [
            k * (c0 * c1 - c2),
            one - k * (s0 + s2),
            k * (c1 * c2 + c0),
        ],
        [
            k * (c0 * c2 + c1),
            k * (c1 * c2 - c0),
            one - k * (s0 + s1),
        ],
    ]);
    (r * q, d)
}

/// The tracker with `steps` Newton steps, over the inputs `phi10` (argument [`ARG_PHI10`])
/// and the guess (argument [`ARG_GUESS`]).
///
/// # Panics
/// If `steps` is 0.
pub fn direct_kinematics_track<'g>(
    b: &'g Builder,
    params: &RobotParams,
    steps: usize,
) -> TrackerExprs<'g> {
    assert!(steps > 0, "direct_kinematics_track: at least one step");
    let phi10 = b.inputs::<3>(ARG_PHI10);
    let g = {
        let r = |i: u16, j: u16| b.input(ARG_GUESS, 3 * i + j);
        Mat3::from_array([
            [r(0, 0), r(0, 1), r(0, 2)],
            [r(1, 0), r(1, 1), r(1, 2)],
            [r(2, 0), r(2, 1), r(2, 2)],
        ])
    };
    let t = LinkTrig::new(params);
    let z2 = elbow_axes(b, params, phi10);
    let v = Leg::ALL.map(|leg| leg_constants(params, leg).1[2]);
    // One Newton-Schulz step towards the nearest rotation.
    let gtg = g.transpose() * g;
    let half = Mat3::from_const(b, [[1.5, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, 1.5]]) - gtg * 0.5;
    let mut r = g * half;
    let mut step = Vec3::zero(b);
    for _ in 0..steps {
        (r, step) = newton_step(b, &z2, &v, t.cg, r);
    }
    let Closure { f, j } = closure(&z2, &v, t.cg, r);
    TrackerExprs {
        r,
        residual: Vec3::from_array(f),
        step,
        det_j: j[0].dot(j[1].cross(j[2])),
    }
}
