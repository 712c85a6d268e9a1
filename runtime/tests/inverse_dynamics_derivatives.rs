//! The generated derivatives of the inverse dynamics (`inverse_dynamics_{complete,simplified}_
//! derivatives`, docs/model.md section 11) against two checks that share none of the
//! generator's formulas.
//!
//! - **Dual numbers.** The independent implementation of the inverse dynamics in
//!   `high_precision/model.rs` (the reference's formulas over a small `Real` trait, written for
//!   the double-double check) is evaluated with `num_dual::Dual64`: one evaluation per
//!   direction gives the exact first derivative along it, with no step size. This is the route
//!   taken instead of making the nalgebra reference generic over `RealField` (what issue 18
//!   names): that would be a large refactor of `reference/` (every function, its error types
//!   and its use of `f64` constants), and `high_precision/model.rs` already is an independent,
//!   generic implementation of the same model (it does not share the generator's rearranged
//!   formulas either: it inverts Z and K^T, rebuilds every rotation matrix and computes the
//!   moments in T0). Making the reference generic is left for later (a note in the report).
//! - **Finite differences**: central differences of the generated torques, Richardson
//!   extrapolated, with the platform turned by `R exp(-[h u_k]x)` and w, e moved along u_k.
//!
//! Measured (Agile Wrist, largest error of each 3x3 matrix relative to its largest entry):
//! against dual numbers 2.9e-15 over 10^4 regular states (Euler angles within 0.5 rad, every
//! |det Z| above 0.05), 2.1e-13 over 1000 states with the smallest |det Z| in [0.04, 0.06]
//! (bound 1e-12 for both); against finite differences 6.6e-11 (bound 1e-7, the differences'
//! own error).
//!
//! The direction theta_k is the rotation of the platform about T0 axis k: R becomes
//! `R exp(-[theta]x)`, so the dual R is `R + eps (-R [u_k]x)`.

// Entries of three 3x3 matrices by index read like the formulas.
#![allow(clippy::needless_range_loop)]

// Shared with the double-double check, which uses parts this test does not.
#[allow(dead_code)]
#[path = "high_precision/model.rs"]
mod model;

use agile_wrist::generated::row_major;
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::{DynamicModel, RobotParams};
use agile_wrist_conformance::random::Rng;
use agile_wrist_generated as gen;
use nalgebra::{Matrix3, Rotation3, Vector3};
use num_dual::Dual64;

impl model::Real for Dual64 {
    fn of(x: f64) -> Self {
        Dual64::from_re(x)
    }
    fn sqrt(self) -> Self {
        num_dual::DualNum::sqrt(&self)
    }
    fn to_f64(self) -> f64 {
        self.re
    }
}

/// One state: R (a_P0), w and e (T0 components).
#[derive(Clone, Copy, Debug)]
struct State {
    r: Matrix3<f64>,
    w: Vector3<f64>,
    e: Vector3<f64>,
}

/// The generated result of `model` at `s`: tau and the three 3x3 derivatives, `[i][k]`.
struct Generated {
    tau: [f64; 3],
    d: [[[f64; 3]; 3]; 3],
    min_abs_det_z: f64,
}

fn generated(s: &State, model: DynamicModel) -> Generated {
    let (r, w, e) = (row_major(&s.r), s.w.into(), s.e.into());
    let out = match model {
        DynamicModel::Complete => gen::inverse_dynamics_complete_derivatives(&r, &w, &e),
        DynamicModel::Simplified => gen::inverse_dynamics_simplified_derivatives(&r, &w, &e),
    };
    let m = |a: [f64; 9]| [0, 1, 2].map(|i| [0, 1, 2].map(|k| a[3 * i + k]));
    Generated {
        tau: out.tau,
        d: [m(out.d_tau_d_theta), m(out.d_tau_d_w), m(out.d_tau_d_e)],
        min_abs_det_z: out
            .validity
            .det_z
            .iter()
            .fold(f64::MAX, |a, d| a.min(d.abs())),
    }
}

/// The tangent of R along theta_k: `-R [u_k]x`.
fn rotation_tangent(r: &Matrix3<f64>, k: usize) -> Matrix3<f64> {
    -r * Vector3::ith(k, 1.0).cross_matrix()
}

/// The derivatives by dual numbers through the independent model, `[x][i][k]` with x over
/// (theta, w, e), and the torques.
fn dual(params: &RobotParams, s: &State, model: DynamicModel) -> ([f64; 3], [[[f64; 3]; 3]; 3]) {
    let mut d = [[[0.0; 3]; 3]; 3];
    let mut tau = [0.0; 3];
    for x in 0..3 {
        for k in 0..3 {
            let zero = Matrix3::zeros();
            let dr = if x == 0 {
                rotation_tangent(&s.r, k)
            } else {
                zero
            };
            let unit = Vector3::ith(k, 1.0);
            let (dw, de) = match x {
                1 => (unit, Vector3::zeros()),
                2 => (Vector3::zeros(), unit),
                _ => (Vector3::zeros(), Vector3::zeros()),
            };
            let r = [0, 1, 2].map(|i| [0, 1, 2].map(|j| Dual64::new(s.r[(i, j)], dr[(i, j)])));
            let w = [0, 1, 2].map(|i| Dual64::new(s.w[i], dw[i]));
            let e = [0, 1, 2].map(|i| Dual64::new(s.e[i], de[i]));
            let out = model::inverse_dynamics_of(params, r, w, e, model);
            for i in 0..3 {
                d[x][i][k] = out.tau[i].eps;
                tau[i] = out.tau[i].re;
            }
        }
    }
    (tau, d)
}

/// `max_ik |got - want| / max_ik |want|` for each of the three matrices.
fn matrix_errors(got: &[[[f64; 3]; 3]; 3], want: &[[[f64; 3]; 3]; 3]) -> [f64; 3] {
    [0, 1, 2].map(|x| {
        let scale = want[x]
            .iter()
            .flatten()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        let err = (0..9).fold(0.0_f64, |m, n| {
            m.max((got[x][n / 3][n % 3] - want[x][n / 3][n % 3]).abs())
        });
        err / scale
    })
}

/// A state with Euler angles within `angle` rad, rates within 2 rad/s and accelerations
/// within 10 rad/s^2 (per component).
fn random_state(rng: &mut Rng, angle: f64) -> State {
    State {
        r: euler_to_rotation(rng.triple(angle)),
        w: Vector3::from(rng.triple(2.0)),
        e: Vector3::from(rng.triple(10.0)),
    }
}

const NAMES: [&str; 3] = ["d tau / d theta", "d tau / d w", "d tau / d e"];
const MODELS: [DynamicModel; 2] = [DynamicModel::Complete, DynamicModel::Simplified];

/// Worst error of each matrix over `states`, against the dual numbers, with the state.
fn worst_against_dual(
    params: &RobotParams,
    states: &[State],
    model: DynamicModel,
) -> [(f64, Option<State>); 3] {
    let mut worst = [(0.0, None); 3];
    for s in states {
        let g = generated(s, model);
        let (tau, d) = dual(params, s, model);
        for i in 0..3 {
            assert!(
                (g.tau[i] - tau[i]).abs()
                    <= 1e-12 * tau.iter().fold(0.0_f64, |m, t| m.max(t.abs())),
                "{model:?}: tau {:?} vs {tau:?} at {s:?}",
                g.tau
            );
        }
        let errors = matrix_errors(&g.d, &d);
        for x in 0..3 {
            if errors[x].is_nan() || errors[x] > worst[x].0 {
                worst[x] = (errors[x], Some(*s));
            }
        }
    }
    worst
}

fn assert_within(what: &str, worst: &[(f64, Option<State>); 3], tol: f64) {
    for x in 0..3 {
        let (err, state) = worst[x];
        println!("{what}: {}: largest relative error {err:.2e}", NAMES[x]);
        assert!(
            err <= tol,
            "{what}: {} off by {err:e} (bound {tol:e}) at {state:?}",
            NAMES[x]
        );
    }
}

#[test]
fn derivatives_match_dual_numbers_at_regular_states() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x1d_de71);
    let states: Vec<State> = (0..10_000).map(|_| random_state(&mut rng, 0.5)).collect();
    for model in MODELS {
        for s in &states {
            assert!(
                generated(s, model).min_abs_det_z > 0.05,
                "not regular: {s:?}"
            );
        }
        let worst = worst_against_dual(&params, &states, model);
        assert_within(&format!("{model:?}, 10^4 regular states"), &worst, 1e-12);
    }
}

/// States with the smallest |det Z| of the three legs between 0.04 and 0.06: Euler angles drawn
/// wider and kept when they fall there.
fn near_singular_states(count: usize) -> Vec<State> {
    let mut rng = Rng::new(0x5_1a9);
    let mut out = Vec::new();
    while out.len() < count {
        let s = random_state(&mut rng, 1.2);
        let g = generated(&s, DynamicModel::Complete);
        if (0.04..0.06).contains(&g.min_abs_det_z) {
            out.push(s);
        }
    }
    out
}

#[test]
fn derivatives_match_dual_numbers_near_leg_singularities() {
    let params = RobotParams::agile_wrist();
    let states = near_singular_states(1_000);
    for model in MODELS {
        let worst = worst_against_dual(&params, &states, model);
        assert_within(
            &format!("{model:?}, |det Z| in [0.04, 0.06]"),
            &worst,
            1e-12,
        );
    }
}

/// Richardson-extrapolated central difference `(4 D(h/2) - D(h)) / 3` of `f` at 0.
fn richardson(f: impl Fn(f64) -> [f64; 3], h: f64) -> [f64; 3] {
    let central = |h: f64| {
        let (p, m) = (f(h), f(-h));
        [0, 1, 2].map(|i| (p[i] - m[i]) / (2.0 * h))
    };
    let (d1, d2) = (central(h), central(h / 2.0));
    [0, 1, 2].map(|i| (4.0 * d2[i] - d1[i]) / 3.0)
}

#[test]
fn derivatives_match_finite_differences_of_the_generated_torques() {
    let mut rng = Rng::new(0xfd);
    let states: Vec<State> = (0..500).map(|_| random_state(&mut rng, 0.5)).collect();
    for model in MODELS {
        let mut worst = [(0.0, None); 3];
        for s in &states {
            let g = generated(s, model);
            let tau_at = |t: &State| generated(t, model).tau;
            let mut fd = [[[0.0; 3]; 3]; 3];
            for k in 0..3 {
                let u = Vector3::ith(k, 1.0);
                let turned = |h: f64| {
                    let turn = Rotation3::new(-h * u);
                    tau_at(&State {
                        r: s.r * turn.matrix(),
                        ..*s
                    })
                };
                let columns = [
                    richardson(turned, 1e-3),
                    richardson(
                        |h| {
                            tau_at(&State {
                                w: s.w + h * u,
                                ..*s
                            })
                        },
                        1e-3,
                    ),
                    richardson(
                        |h| {
                            tau_at(&State {
                                e: s.e + h * u,
                                ..*s
                            })
                        },
                        1e-2,
                    ),
                ];
                for x in 0..3 {
                    for i in 0..3 {
                        fd[x][i][k] = columns[x][i];
                    }
                }
            }
            let errors = matrix_errors(&g.d, &fd);
            for x in 0..3 {
                if errors[x].is_nan() || errors[x] > worst[x].0 {
                    worst[x] = (errors[x], Some(*s));
                }
            }
        }
        assert_within(&format!("{model:?}, finite differences"), &worst, 1e-7);
    }
}

#[test]
fn the_rotation_direction_is_about_the_t0_axes() {
    // Turning the platform about T0 axis k by exp([theta]x) on the attitude (active) is
    // R exp(-[theta]x) on R = a_P0; its derivative is -R [u_k]x.
    let r = euler_to_rotation([0.3, -0.2, 0.4]);
    for k in 0..3 {
        let h = 1e-6;
        let turned = r * Rotation3::new(-h * Vector3::ith(k, 1.0)).matrix();
        let attitude: Matrix3<f64> =
            Rotation3::new(h * Vector3::ith(k, 1.0)).matrix() * r.transpose();
        assert!((turned - attitude.transpose()).amax() < 1e-15);
        let slope = (turned - r) / h;
        assert!((slope - rotation_tangent(&r, k)).amax() < 1e-5);
    }
}

#[test]
fn the_safe_wrapper_refuses_what_the_inverse_dynamics_refuses() {
    use agile_wrist::{generated, PlatformMotion};
    let ok = PlatformMotion {
        r: euler_to_rotation([0.2, -0.1, 0.3]),
        w: Vector3::new(0.5, -1.0, 0.3),
        e: Vector3::new(2.0, 1.0, -3.0),
    };
    let bad = [
        PlatformMotion {
            w: Vector3::new(f64::NAN, 0.0, 0.0),
            ..ok
        },
        PlatformMotion {
            r: ok.r * 1.1,
            ..ok
        },
        PlatformMotion {
            e: Vector3::new(0.0, f64::INFINITY, 0.0),
            ..ok
        },
    ];
    for model in MODELS {
        let d = generated::inverse_dynamics_derivatives(&ok, model).expect("a regular state");
        let g = generated(
            &State {
                r: ok.r,
                w: ok.w,
                e: ok.e,
            },
            model,
        );
        assert_eq!(d.tau, Vector3::from(g.tau));
        assert_eq!(d.d_tau_d_w[(1, 2)], g.d[1][1][2], "row i, column k");
        for m in &bad {
            let want = generated::inverse_dynamics(m, model).map(|_| ());
            assert!(want.is_err(), "{m:?} should be refused");
            let got = generated::inverse_dynamics_derivatives(m, model).map(|_| ());
            assert_eq!(got, want, "{m:?}");
        }
    }
}
