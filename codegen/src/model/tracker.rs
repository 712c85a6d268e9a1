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
//!
//! # Reduction of the actuated angles
//!
//! The polynomial cosines and sines hold for `|x| <= 2 pi`, so each phi10 is first reduced to
//! `[-pi, pi]` by a two-constant Cody-Waite reduction, branch-free (near a half turn the
//! rounding of `x / 2 pi` may leave the result beyond pi by up to 2e-8 rad at the bound,
//! which the polynomials do not mind):
//!
//! ```text
//! k = (x / (2 pi) + 1.5 2^52) - 1.5 2^52          (round to nearest, exact for |k| < 2^51)
//! x' = (x - k C1) - k C2,        C1 + C2 = 2 pi to 2^-85 (C1 with 27 significant bits)
//! ```
//!
//! For `|x| <= PHI10_BOUND = 1e8` rad, `|k| < 2^24`, so `k C1` is exact (24 + 27 bits), `x -
//! k C1` is exact (a difference of nearby multiples of ulp(x)), and the rest adds at most
//! `|k| (2^-85 + ulp(k C2) / 2) < 2e-17` to the rounding of the result: x' is the exact
//! reduced angle to about 1.1 ulp of pi (2.4e-16 rad). The residual and the correction are
//! computed from these cosines and sines, so they are those of the given angles. Beyond the
//! bound `k C1` rounds and the reduction loses the angle (at 1e15 rad by about 1e-2 rad), so
//! the tracker returns the validity figure `phi10_range = |phi10|^2 / PHI10_BOUND^2`
//! (Euclidean norm of the three angles), at most 1 when every angle is reduced exactly; the
//! safe wrapper refuses larger ones.
//!
//! In `f32` the constants round to single precision: `1.5 2^52` makes k = 0, so the `f32`
//! tracker reduces nothing below 2^28 turns and its angles must already lie in
//! `[-2 pi, 2 pi]` (where its cosines and sines hold), as before this reduction existed.

use super::series::sin_cos;
use super::{leg_constants, LinkTrig};
use crate::expr::exact::Vector3;
use crate::expr::sym::{Builder, Expr, Mat3, Vec3};
use crate::{Leg, RobotParams};

/// Argument number of the actuated angles phi10 (legs A, B, C) \[rad\].
pub const ARG_PHI10: u16 = 0;
/// Argument number of the guess of R = a_P0 (9 numbers, row-major).
pub const ARG_GUESS: u16 = 1;

/// Newton steps of the generated tracker, chosen by measurement (the test
/// `three_steps_track_the_example_motion_at_1_khz` below): along the example motion sampled
/// at 1 kHz (rates up to 0.55 rad/s, the guess within 6e-4 rad), the worst orientation errors
/// after 1, 2, 3 steps are 1.0e-7, 2.8e-15 and 6.8e-16 rad; ten times faster 1.0e-5, 2.5e-11
/// and 5.1e-16 rad. Two steps would meet 1e-12 rad for the example motion only; three keep it
/// up to rates of about 50 rad/s at 1 kHz, for a quarter more operations.
pub const TRACK_STEPS: usize = 3;

/// Largest Euclidean norm of the actuated angles \[rad\] for which the tracker reduces them
/// exactly (module documentation): `|phi10_i| <= 1e8` gives `|k| < 2^24` turns, far inside
/// the 2^26 for which `k C1` is exact.
pub const PHI10_BOUND: f64 = 1e8;

/// The high part of 2 pi for the reduction: 2 pi rounded to 27 significant bits
/// (`0x1.921fb54p+2`), so that `k C1` is exact for `|k| < 2^26`.
const TWO_PI_HI: f64 = 6.283_185_303_211_212;

/// The low part: `2 pi - TWO_PI_HI` rounded to `f64` (`0x1.10b4611a62633p-28`); `C1 + C2`
/// differs from 2 pi by 6.6e-26.
const TWO_PI_LO: f64 = 3.968_374_318_722_162e-9;

/// `1.5 2^52`: adding and subtracting it rounds a double of magnitude below 2^51 to the
/// nearest integer (ties to even), without a branch or a rounding instruction.
const ROUND_TO_INTEGER: f64 = 6_755_399_441_055_744.0;

/// The tracker's results.
pub struct TrackerExprs<'g> {
    /// The final R = a_P0.
    pub r: Mat3<'g>,
    /// Closure residuals `f_i = z2_i . z3_i - cos(gamma)` at the final R.
    pub residual: Vec3<'g>,
    /// The Newton step a further iteration would take from the final R, `d = -J^-1 f` \[rad\]
    /// (T0 components): the orientation error of R to first order (the rotation-angle
    /// residual), since the steps converge quadratically.
    pub correction: Vec3<'g>,
    /// det J at the final R: `-det K det Z_A det Z_B det Z_C`.
    pub det_j: Expr<'g>,
    /// `|phi10|^2 / PHI10_BOUND^2`: at most 1 when the reduction of the actuated angles is
    /// exact (module documentation).
    pub phi10_range: Expr<'g>,
}

/// `x` reduced to about `[-pi, pi]` by the two-constant Cody-Waite reduction of the module
/// documentation: `x - 2 pi k` for an integer k, to 1.1 ulp of pi for `|x| <= PHI10_BOUND`.
pub fn reduce_angle(x: Expr<'_>) -> Expr<'_> {
    let turns = (x * (0.5 / core::f64::consts::PI) + ROUND_TO_INTEGER) - ROUND_TO_INTEGER;
    (x - turns * TWO_PI_HI) - turns * TWO_PI_LO
}

/// Elbow axes z2 of legs A, B, C (T0 components) for the actuated angles `phi10`: row 3 of
/// `ry(beta) rz(phi10) ry(theta_b) rz(alpha_i)`.
pub fn elbow_axes<'g>(b: &'g Builder, params: &RobotParams, phi10: [Expr<'g>; 3]) -> [Vec3<'g>; 3] {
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

/// The Newton step `d = -J^-1 f` of a closure (Cramer's rule) and det J.
fn newton_correction<'g>(closure: &Closure<'g>) -> (Vec3<'g>, Expr<'g>) {
    let Closure { f, j } = closure;
    let adj = [j[1].cross(j[2]), j[2].cross(j[0]), j[0].cross(j[1])];
    let det = j[0].dot(adj[0]);
    let d = (adj[0] * f[0] + adj[1] * f[1] + adj[2] * f[2]) * (-(1.0 / det));
    (d, det)
}

/// `R exp(-~d)` by the Cayley rotation of `c = d / 2` (module documentation).
fn rotate<'g>(b: &'g Builder, r: Mat3<'g>, d: Vec3<'g>) -> Mat3<'g> {
    let c = d * 0.5;
    let [c0, c1, c2] = c.to_array();
    let (s0, s1, s2) = (c0.square(), c1.square(), c2.square());
    let k = 2.0 / (1.0 + (s0 + s1 + s2));
    let one = b.one();
    let q = Mat3::from_array([
        [one - k * (s1 + s2), k * (c0 * c1 + c2), k * (c0 * c2 - c1)],
        [k * (c0 * c1 - c2), one - k * (s0 + s2), k * (c1 * c2 + c0)],
        [k * (c0 * c2 + c1), k * (c1 * c2 - c0), one - k * (s0 + s1)],
    ]);
    r * q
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
    let phi10_range = (phi10[0].square() + phi10[1].square() + phi10[2].square())
        * (1.0 / (PHI10_BOUND * PHI10_BOUND));
    let z2 = elbow_axes(b, params, phi10.map(reduce_angle));
    let v = Leg::ALL.map(|leg| leg_constants(params, leg).1[2]);
    // One Newton-Schulz step towards the nearest rotation.
    let gtg = g.transpose() * g;
    let half = Mat3::from_const(b, [[1.5, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, 1.5]]) - gtg * 0.5;
    let mut r = g * half;
    for _ in 0..steps {
        let (d, _) = newton_correction(&closure(&z2, &v, t.cg, r));
        r = rotate(b, r, d);
    }
    let last = closure(&z2, &v, t.cg, r);
    let (correction, det_j) = newton_correction(&last);
    TrackerExprs {
        r,
        residual: Vec3::from_array(last.f),
        correction,
        det_j,
        phi10_range,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::exact::{matmul, rx, ry, rz, transpose, Matrix3};
    use crate::model::{leg_angles, Inputs, Mechanism};
    use core::f64::consts::PI;

    /// R of the example motion (docs/model.md section 8) of duration `duration` at time `t`.
    fn example_r(t: f64, duration: f64) -> Matrix3 {
        let a = [PI / 18.0, PI / 24.0, PI / 36.0].map(|s| s * (1.0 - (PI * t / duration).cos()));
        matmul(&matmul(&rz(a[2]), &ry(a[1])), &rx(a[0]))
    }

    fn flat(m: &Matrix3) -> [f64; 9] {
        [0, 1, 2, 3, 4, 5, 6, 7, 8].map(|k| m[k / 3][k % 3])
    }

    /// Rotation angle between two rotations, accurate for small angles: |vee(skew(A B^T))|.
    fn angle_between(a: &Matrix3, b: &Matrix3) -> f64 {
        let e = matmul(a, &transpose(b));
        let v = [e[2][1] - e[1][2], e[0][2] - e[2][0], e[1][0] - e[0][1]];
        0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
    }

    /// The reduction and the polynomial cosines and sines against the standard library's
    /// (which reduces exactly) for angles of every size up to the bound: log-uniform in
    /// [1e-3, 1e8] with both signs, and the multiples of pi up to the bound (where `x / 2 pi`
    /// is a tie or an integer). The naive `x - 2 pi round(x / 2 pi)` is 2e-8 off at 1e8.
    #[test]
    fn reduction_is_exact_up_to_the_bound() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let reduced = reduce_angle(x);
        let (c, s) = sin_cos(reduced);
        let g = b.graph();
        let mut state = 0x7AC4_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut angles: Vec<f64> = (0..20_000)
            .map(|k| {
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                sign * 10f64.powf(-3.0 + 11.0 * next())
            })
            .collect();
        let turns = (PHI10_BOUND / PI) as u64;
        angles.extend((0..2_000).map(|k| PI * (turns - k * 7919) as f64));
        angles.extend([PHI10_BOUND, -PHI10_BOUND, PI, -PI, 3.0 * PI]);
        let (mut worst, mut worst_at) = (0.0_f64, 0.0);
        for &t in &angles {
            let v = g.eval(&[&[t]]);
            let r = v[reduced.id().index()];
            // Beyond pi only by the rounding of x / 2 pi near a half turn (1e-8 rad at 1e8).
            assert!(r.abs() <= PI + 2e-8, "reduce({t}) = {r}");
            let err = (v[s.id().index()] - t.sin())
                .abs()
                .max((v[c.id().index()] - t.cos()).abs());
            if err > worst {
                (worst, worst_at) = (err, t);
            }
        }
        // The polynomials alone reach 1.3e-15 (at small angles, unreduced).
        assert!(worst < 2e-15, "worst error {worst:e} at {worst_at}");
    }

    /// Chooses the number of steps: the worst orientation error along the example motion
    /// sampled at 1 kHz (warm start from the previous result, R = I at t = 0) for 1 to 4 steps,
    /// at its own pace (T = 1 s, rates up to 0.55 rad/s) and 10 and 100 times faster.
    ///
    /// Measured: T = 1 s: 1.0e-7, 2.8e-15, 6.8e-16, 6.2e-16 rad; T = 0.1 s: 1.0e-5, 2.5e-11,
    /// 5.1e-16, 6.0e-16; T = 0.01 s (rates up to 55 rad/s): 1.0e-3, 2.6e-7, 8.3e-15, 3.7e-16.
    /// Two steps would do for the example motion itself; three keep 1e-12 rad at 1 kHz up to
    /// rates of about 50 rad/s.
    #[test]
    fn three_steps_track_the_example_motion_at_1_khz() {
        let params = RobotParams::agile_wrist();
        let ik = Builder::new();
        let inputs = Inputs::new(&ik);
        let mech = Mechanism::new(&ik, &params, &inputs);
        let phi10 =
            Leg::ALL.map(|leg| leg_angles(&params, &inputs, leg, &mech.pos[leg.index()])[0]);
        let ik_graph = ik.graph();
        let b = Builder::new();
        let trackers: Vec<TrackerExprs<'_>> = (1..=4)
            .map(|n| direct_kinematics_track(&b, &params, n))
            .collect();
        let g = b.graph();
        let worst_for = |duration: f64| {
            let mut worst = [0.0_f64; 4];
            let samples = (1000.0 * duration).round() as u32;
            for (n, tracker) in trackers.iter().enumerate() {
                let mut r = flat(&crate::expr::exact::identity());
                for k in 0..=samples {
                    let truth = example_r(f64::from(k) / 1000.0, duration);
                    let v = ik_graph.eval(&[&flat(&truth), &[0.0; 3], &[0.0; 3]]);
                    let angles = phi10.map(|p| v[p.id().index()]);
                    let out = g.eval(&[&angles, &r]);
                    r = core::array::from_fn(|k| out[tracker.r.ids()[k / 3][k % 3].index()]);
                    let m = [0, 1, 2].map(|i| [0, 1, 2].map(|j| r[3 * i + j]));
                    worst[n] = worst[n].max(angle_between(&m, &truth));
                }
            }
            println!(
                "T = {duration} s: worst orientation error at 1 kHz after 1..4 steps {worst:?}"
            );
            worst
        };
        let (slow, fast) = (worst_for(1.0), worst_for(0.1));
        let _ = worst_for(0.01);
        assert!(slow[TRACK_STEPS - 1] < 1e-14, "{slow:?}");
        assert!(fast[TRACK_STEPS - 1] < 1e-14, "{fast:?}");
        assert!(
            fast[TRACK_STEPS - 2] > 1e-12,
            "fewer steps would do: {fast:?}"
        );
    }
}
