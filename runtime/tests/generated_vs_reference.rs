//! The generated code (through its safe wrappers) against the reference implementation
//! (docs/model.md section 9).
//!
//! - Regular states, drawn well inside the workspace, must give `Ok` on both engines and the
//!   same numbers within 1e-12 relative: an engine that rejects a regular state fails here.
//! - Error agreement has strategies of its own: states near the leg singularities, found by
//!   bisection along rays towards them, where both engines must give the same verdict except
//!   at a rounding tie of a validity figure with its threshold (`common::ties`, tested
//!   below); bad inputs; rates so large that results overflow.

mod common;

use std::f64::consts::PI;

use agile_wrist::generated::{self, row_major};
use agile_wrist::platform::{ry, rz};
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::validity::Validity;
use agile_wrist::{Leg, ModelError, PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use common::ties::{agree_up_to_ties, tie_verdicts, Agreement, TIE};
use common::{robots, Rng};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;
use proptest::test_runner::Config;

/// Relative tolerance of the model document's "generated vs reference" check.
const TOL: f64 = 1e-12;

/// Random regular states per entry point.
const CASES: u32 = 10_000;

/// Random states near the singularities (each one bisected).
const EDGE_CASES: u32 = 1_000;

/// Largest |Euler angle| \[rad\], |Euler rate| \[rad/s\] and |Euler acceleration| \[rad/s^2\]
/// of a regular state. Within this box both robots are reachable with min |det Z| > 0.3 and
/// min |det K prod det Z| > 0.3, far above the 1e-7 thresholds
/// (`regular_box_is_well_inside_the_workspace`).
const MAX_ANGLE: f64 = 0.5;
/// See [`MAX_ANGLE`].
const MAX_RATE: f64 = 2.0;
/// See [`MAX_ANGLE`].
const MAX_ACCELERATION: f64 = 20.0;

/// `|a - b| <= TOL * max(|b|, scale)`: relative to the value, or to the size of its group
/// (the largest value of the same quantity for the three legs) when the value itself is near 0.
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= TOL * b.abs().max(scale)
}

/// Difference of two angles, wrapped into (-pi, pi], so that pi and -pi are close.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

fn check_group(
    what: &str,
    gen: [f64; 3],
    reference: [f64; 3],
    state: &PlatformMotion,
) -> Result<(), TestCaseError> {
    let scale = reference.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for leg in 0..3 {
        prop_assert!(
            close(gen[leg], reference[leg], scale),
            "{what}[{leg}]: generated {:e}, reference {:e}, relative error {:e}\nstate: {state:?}",
            gen[leg],
            reference[leg],
            (gen[leg] - reference[leg]).abs() / reference[leg].abs().max(scale)
        );
    }
    Ok(())
}

fn check_angles(
    what: &str,
    gen: [f64; 3],
    reference: [f64; 3],
    state: &PlatformMotion,
) -> Result<(), TestCaseError> {
    for leg in 0..3 {
        let d = angle_diff(gen[leg], reference[leg]);
        prop_assert!(
            d.abs() <= TOL * reference[leg].abs().max(1.0),
            "{what}[{leg}]: generated {}, reference {}, difference {d:e}\nstate: {state:?}",
            gen[leg],
            reference[leg]
        );
    }
    Ok(())
}

/// Both results of a regular state, which must both be `Ok`.
fn both_ok<G: std::fmt::Debug, R: std::fmt::Debug>(
    entry: &str,
    generated: Result<G, ModelError>,
    reference: Result<R, ModelError>,
    state: &PlatformMotion,
) -> Result<(G, R), TestCaseError> {
    match (generated, reference) {
        (Ok(g), Ok(r)) => Ok((g, r)),
        (g, r) => Err(TestCaseError::fail(format!(
            "{entry} rejected a regular state: generated {:?}, reference {:?}\nstate: {state:?}",
            g.err(),
            r.err()
        ))),
    }
}

/// A regular state: Euler angles, rates and accelerations uniform in the box of
/// [`MAX_ANGLE`], [`MAX_RATE`], [`MAX_ACCELERATION`].
fn regular_state() -> impl Strategy<Value = PlatformMotion> {
    (
        prop::array::uniform3(-MAX_ANGLE..MAX_ANGLE),
        prop::array::uniform3(-MAX_RATE..MAX_RATE),
        prop::array::uniform3(-MAX_ACCELERATION..MAX_ACCELERATION),
    )
        .prop_map(|(a, ad, add)| PlatformMotion::from_euler(a, ad, add))
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(CASES))]

    #[test]
    fn generated_inverse_kinematics_matches_reference_at_regular_states(m in regular_state()) {
        let params = RobotParams::agile_wrist();
        let (g, r) = both_ok(
            "inverse_kinematics",
            generated::inverse_kinematics(&m.r),
            reference::inverse_kinematics(&params, &m.r).map(|p| p.angles()),
            &m,
        )?;
        check_angles("phi10", g.phi10, r.phi10, &m)?;
        check_angles("phi21", g.phi21, r.phi21, &m)?;
        check_angles("phi32", g.phi32, r.phi32, &m)?;
    }

    #[test]
    fn generated_kinematics_matches_reference_at_regular_states(m in regular_state()) {
        let params = RobotParams::agile_wrist();
        let (g, r) = both_ok(
            "kinematics",
            generated::kinematics(&m),
            reference::kinematics(&params, &m).map(|k| k.joints()),
            &m,
        )?;
        check_angles("phi10", g.angles.phi10, r.angles.phi10, &m)?;
        check_angles("phi21", g.angles.phi21, r.angles.phi21, &m)?;
        check_angles("phi32", g.angles.phi32, r.angles.phi32, &m)?;
        for k in 0..3 {
            check_group(&format!("omega{}", ["10", "21", "32"][k]), g.omega[k], r.omega[k], &m)?;
            check_group(&format!("epsilon{}", ["10", "21", "32"][k]), g.epsilon[k], r.epsilon[k], &m)?;
        }
    }

    #[test]
    fn generated_complete_dynamics_matches_reference_at_regular_states(m in regular_state()) {
        compare_dynamics(&m, DynamicModel::Complete)?;
    }

    #[test]
    fn generated_simplified_dynamics_matches_reference_at_regular_states(m in regular_state()) {
        compare_dynamics(&m, DynamicModel::Simplified)?;
    }
}

fn compare_dynamics(m: &PlatformMotion, model: DynamicModel) -> Result<(), TestCaseError> {
    let params = RobotParams::agile_wrist();
    let (g, r) = both_ok(
        &format!("inverse_dynamics({model:?})"),
        generated::inverse_dynamics(m, model),
        reference::inverse_dynamics(&params, m, model),
        m,
    )?;
    check_group("tau", g.tau.into(), r.tau.into(), m)?;
    check_group("power", g.power.into(), r.power.into(), m)?;
    check_group("omega10", g.omega10.into(), r.omega10.into(), m)?;
    Ok(())
}

/// What makes the regular states regular, checked with the reference on a grid of the box
/// (corners included) for both robots: every orientation is reachable and well away from
/// every singularity. The condition number of K stays below 6.5 in the box (its corners are
/// the worst) and below 3 in the ball of radius 0.5 rad (docs/model.md section 10 says
/// "each Euler angle within 0.5 rad ... cond K below about 3", which holds in the ball only).
#[test]
fn regular_box_is_well_inside_the_workspace() {
    let n = 11;
    for (name, params) in robots() {
        let (mut min_det_z, mut min_scaled, mut min_reach) =
            (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let (mut max_cond, mut max_cond_ball) = (0.0_f64, 0.0_f64);
        for q in 0..n * n * n {
            let step = |k: usize| MAX_ANGLE * (2.0 * k as f64 / (n - 1) as f64 - 1.0);
            let a = [step(q / (n * n)), step(q / n % n), step(q % n)];
            let m = PlatformMotion::from_euler(a, [0.0; 3], [0.0; 3]);
            let k = reference::kinematics(&params, &m)
                .unwrap_or_else(|e| panic!("{name}: Euler angles {a:?} rejected: {e}"));
            let sv = k.k_matrix.singular_values();
            let cond = sv.max() / sv.min();
            max_cond = max_cond.max(cond);
            if a.iter().map(|x| x * x).sum::<f64>() <= MAX_ANGLE * MAX_ANGLE {
                max_cond_ball = max_cond_ball.max(cond);
            }
            let det_z = k.legs.map(|l| l.det_z);
            min_det_z = det_z.iter().fold(min_det_z, |m, x| m.min(x.abs()));
            min_scaled = min_scaled.min((k.det_k * det_z.iter().product::<f64>()).abs());
            min_reach = k
                .positions
                .legs
                .iter()
                .fold(min_reach, |m, l| m.min(l.reach));
        }
        println!(
            "{name}: min |det Z| {min_det_z:.3}, min |det K prod det Z| {min_scaled:.3}, \
             min rho^2 - D^2 {min_reach:.3}, max cond K {max_cond:.3} (ball: {max_cond_ball:.3})"
        );
        assert!(
            min_det_z > 0.3 && min_scaled > 0.3 && min_reach > 0.1,
            "{name}: the regular box comes close to a singularity: min |det Z| {min_det_z}, \
             min |det K prod det Z| {min_scaled}, min rho^2 - D^2 {min_reach}"
        );
        assert!(max_cond < 6.5, "{name}: cond K up to {max_cond} in the box");
        assert!(
            max_cond_ball < 3.0,
            "{name}: cond K up to {max_cond_ball} in the ball"
        );
    }
}

/// One entry point's verdicts on a motion, with the validity figures of the generated code.
struct Verdict {
    entry: &'static str,
    generated: Option<ModelError>,
    reference: Option<ModelError>,
    /// The generated code's figures (inverse kinematics: reach and rho^2 only).
    figures: Validity,
    /// The figures are those of inverse kinematics.
    positions_only: bool,
}

/// Every entry point's verdicts on a motion.
fn verdicts(m: &PlatformMotion) -> Vec<Verdict> {
    let params = RobotParams::agile_wrist();
    let (r, w, e) = (row_major(&m.r), m.w.into(), m.e.into());
    let ik = gen::inverse_kinematics(&r);
    let ik_figures = Validity {
        reach: ik.reach,
        rho_sq: ik.rho_sq,
        det_z: [1.0; 3],
        det_k: 1.0,
    };
    vec![
        Verdict {
            entry: "inverse_kinematics",
            generated: generated::inverse_kinematics(&m.r).err(),
            reference: reference::inverse_kinematics(&params, &m.r).err(),
            figures: ik_figures,
            positions_only: true,
        },
        Verdict {
            entry: "kinematics",
            generated: generated::kinematics(m).err(),
            reference: reference::kinematics(&params, m).err(),
            figures: gen::kinematics(&r, &w, &e).validity,
            positions_only: false,
        },
        Verdict {
            entry: "inverse_dynamics_complete",
            generated: generated::inverse_dynamics(m, DynamicModel::Complete).err(),
            reference: reference::inverse_dynamics(&params, m, DynamicModel::Complete).err(),
            figures: gen::inverse_dynamics_complete(&r, &w, &e).validity,
            positions_only: false,
        },
        Verdict {
            entry: "inverse_dynamics_simplified",
            generated: generated::inverse_dynamics(m, DynamicModel::Simplified).err(),
            reference: reference::inverse_dynamics(&params, m, DynamicModel::Simplified).err(),
            figures: gen::inverse_dynamics_simplified(&r, &w, &e).validity,
            positions_only: false,
        },
    ]
}

/// Both engines give the same verdict on `m` for every entry point, or verdicts that a
/// rounding tie allows (printed, visible with `--nocapture`); returns how many entry points
/// reported an error in the reference.
fn assert_verdicts_agree(m: &PlatformMotion, context: &str) -> Result<usize, TestCaseError> {
    let mut errors = 0;
    for v in verdicts(m) {
        match agree_up_to_ties(v.generated, v.reference, &v.figures, v.positions_only) {
            Agreement::Equal => {}
            Agreement::Tie(tied) => println!(
                "rounding tie, {} ({context}): generated {:?}, reference {:?}, tied {tied:?}\n  state: {m:?}",
                v.entry, v.generated, v.reference
            ),
            Agreement::Differ => {
                return Err(TestCaseError::fail(format!(
                    "{} ({context}): generated {:?}, reference {:?}\nfigures: {:?}\nstate: {m:?}",
                    v.entry, v.generated, v.reference, v.figures
                )))
            }
        }
        errors += usize::from(v.reference.is_some());
    }
    Ok(errors)
}

/// The actuator axis z1 of `leg` in T0 and its platform joint axis z3 in platform
/// components (third rows of ry(theta_b) rz(alpha_i) and of a_3P).
fn leg_axes(params: &RobotParams, leg: Leg) -> (Vector3<f64>, Vector3<f64>) {
    let i = leg.index();
    let z1 = (ry(params.theta_b) * rz(params.leg_azimuths[i]))
        .row(2)
        .transpose();
    let n = (ry(params.theta_p) * rz(params.leg_azimuths[i] + params.delta_p))
        .row(2)
        .transpose();
    (z1, n)
}

/// An orientation R that puts the platform axis z3 of `leg` on its actuator axis z1
/// (rho = 0, docs/model.md section 4), the Agile Wrist's leg singularity. They form a curve,
/// `R0 rot(z1, sigma)`: R maps T0 to platform components, so z3 = R^T n = z1 needs R z1 = n.
fn axis_on_axis(params: &RobotParams, leg: Leg, sigma: f64) -> Matrix3<f64> {
    let (z1, n) = leg_axes(params, leg);
    let r0 = Rotation3::rotation_between(&z1, &n).expect("axes are not opposite");
    *(r0 * Rotation3::from_axis_angle(&Unit::new_normalize(z1), sigma)).matrix()
}

/// A state near a leg singularity of the Agile Wrist, found deterministically from a ray:
/// R(s) = R_sing rot(u, s) leaves the singular pose R_sing = `axis_on_axis(leg, sigma)` in
/// direction u; bisection between s = 0 (an error) and s = 1e-2 (regular) finds where the
/// reference's error first appears, s*, and the state is taken at s* (1 + side 10^-k).
#[derive(Clone, Debug)]
struct NearSingularity {
    leg: Leg,
    sigma: f64,
    /// Direction of the ray, (z, azimuth) of a uniform unit vector.
    u: (f64, f64),
    /// Relative distance 10^-k to the boundary, k in [0.3, 16].
    k: f64,
    /// +1 on the regular side of the boundary, -1 on the error side.
    side: f64,
    w: [f64; 3],
    e: [f64; 3],
}

fn near_singularity() -> impl Strategy<Value = NearSingularity> {
    (
        0..3usize,
        0.0..2.0 * PI,
        (-1.0..1.0f64, 0.0..2.0 * PI),
        0.3..16.0f64,
        prop::bool::ANY,
        prop::array::uniform3(-MAX_RATE..MAX_RATE),
        prop::array::uniform3(-MAX_ACCELERATION..MAX_ACCELERATION),
    )
        .prop_map(|(leg, sigma, u, k, side, w, e)| NearSingularity {
            leg: Leg::ALL[leg],
            sigma,
            u,
            k,
            side: if side { 1.0 } else { -1.0 },
            w,
            e,
        })
}

impl NearSingularity {
    /// The motion at distance `s` along the ray.
    fn at(&self, s: f64) -> PlatformMotion {
        let (z, t) = self.u;
        let r = (1.0 - z * z).sqrt();
        let u = Unit::new_normalize(Vector3::new(r * t.cos(), r * t.sin(), z));
        let r_sing = axis_on_axis(&RobotParams::agile_wrist(), self.leg, self.sigma);
        PlatformMotion {
            r: r_sing * Rotation3::from_axis_angle(&u, s).matrix(),
            w: Vector3::from(self.w),
            e: Vector3::from(self.e),
        }
    }

    /// The boundary s* (the smallest s found without an error) and the state near it.
    fn state(&self) -> Result<(f64, PlatformMotion), TestCaseError> {
        let params = RobotParams::agile_wrist();
        let error = |s: f64| {
            reference::inverse_dynamics(&params, &self.at(s), DynamicModel::Complete).err()
        };
        let (mut lo, mut hi) = (0.0_f64, 1e-2_f64);
        prop_assert!(
            error(lo).is_some(),
            "the singular pose is accepted: {self:?}"
        );
        prop_assert!(
            error(hi).is_none(),
            "1e-2 rad from the singular pose is rejected: {self:?}: {:?}",
            error(hi)
        );
        while hi - lo > 1e-15 * hi {
            let mid = 0.5 * (lo + hi);
            if error(mid).is_some() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok((hi, self.at(hi * (1.0 + self.side * 10f64.powf(-self.k)))))
    }
}

proptest! {
    #![proptest_config(config(EDGE_CASES))]

    /// Near the leg singularities, on both sides of where the error first appears, both
    /// engines give the same verdict (up to rounding ties).
    #[test]
    fn generated_and_reference_agree_near_leg_singularities(ray in near_singularity()) {
        let (boundary, m) = ray.state()?;
        assert_verdicts_agree(&m, &format!("{ray:?}, boundary s* = {boundary:e}"))?;
    }
}

/// The tie band itself: a figure within rounding of its threshold allows both verdicts, one
/// outside it allows only its own.
#[test]
fn rounding_ties_allow_both_sides_of_the_tied_threshold_only() {
    let regular = Validity {
        reach: [0.5; 3],
        rho_sq: [0.6; 3],
        det_z: [0.8, -0.7, 0.9],
        det_k: 1.3,
    };
    assert_eq!(tie_verdicts(&regular, false), [None]);
    // det K grows like 1 / det Z, so det K prod det Z stays far from its threshold.
    // Leg B as at the Agile Wrist's leg singularity: rho^2 = rho^2 - D^2 small (but not
    // tied), det Z about its square root, det K growing like 1 / det Z.
    let tied_det_z = Validity {
        reach: [0.5, 1.1e-14, 0.5],
        rho_sq: [0.6, 1.1e-14, 0.6],
        det_z: [0.8, -1e-7 * (1.0 + 0.1 * TIE), 0.9],
        det_k: 1.3e7,
    };
    assert_eq!(
        tie_verdicts(&tied_det_z, false),
        [Some(ModelError::LegSingular { leg: Leg::B }), None]
    );
    let below = Validity {
        det_z: [0.8, -1e-7 * (1.0 - 10.0 * TIE), 0.9],
        ..tied_det_z
    };
    assert_eq!(
        tie_verdicts(&below, false),
        [Some(ModelError::LegSingular { leg: Leg::B })]
    );
    let tied_rho = Validity {
        reach: [0.5, 0.5, 1e-14 * (1.0 - 0.5 * TIE)],
        rho_sq: [0.6, 0.6, 1e-14 * (1.0 - 0.5 * TIE)],
        ..regular
    };
    assert_eq!(
        tie_verdicts(&tied_rho, true),
        [Some(ModelError::LegSingular { leg: Leg::C }), None]
    );
    let tied_reach = Validity {
        reach: [0.5, -1e-15, 0.5],
        ..regular
    };
    // The reach margins of both engines are the same bits (reference::positions::
    // reach_figures), so a margin is never tied, however close to 0.
    assert_eq!(
        tie_verdicts(&tied_reach, true),
        [Some(ModelError::Unreachable { leg: Leg::B })]
    );
    assert_eq!(
        agree_up_to_ties(
            None,
            Some(ModelError::LegSingular { leg: Leg::A }),
            &tied_det_z,
            false
        ),
        Agreement::Differ,
        "a tie of leg B allows no error of leg A"
    );
}

/// Equal errors, where the NaN figures of a `NotARotation` count as equal.
fn assert_same_error(
    g: Option<ModelError>,
    r: Option<ModelError>,
    context: impl std::fmt::Display,
) {
    assert_eq!(format!("{g:?}"), format!("{r:?}"), "{context}");
}
/// Both engines report the same error (or none) at and around the leg singularities, where
/// the Agile Wrist's only invalid orientations lie.
#[test]
fn generated_and_reference_agree_on_errors_near_leg_singularities() {
    let params = RobotParams::agile_wrist();
    let mut errors = 0;
    let mut accepted = 0;
    for leg in Leg::ALL {
        let r0 = axis_on_axis(&params, leg, 0.0);
        for axis in [Vector3::x_axis(), Vector3::y_axis(), Vector3::z_axis()] {
            // Away from the thresholds themselves (rho and det Z near 1e-7), where rounding decides.
            for delta in [0.0, 1e-12, 1e-9, 1e-8, 4e-8, 2.5e-7, 1e-6, 1e-4, 1e-2] {
                let r = r0 * *Rotation3::from_axis_angle(&axis, delta).matrix();
                let m = PlatformMotion {
                    r,
                    w: Vector3::new(0.3, -0.2, 0.1),
                    e: Vector3::new(1.0, 2.0, -1.5),
                };
                for v in verdicts(&m) {
                    let context = format_args!(
                        "{} disagrees near the singularity of leg {leg}, delta {delta:e}: R = {r:?}",
                        v.entry
                    );
                    assert_same_error(v.generated, v.reference, context);
                    errors += usize::from(v.reference.is_some());
                    accepted += usize::from(v.reference.is_none());
                }
            }
        }
    }
    assert!(
        errors > 0 && accepted > 0,
        "{errors} errors, {accepted} accepted"
    );
}

/// Inputs that are not a state give the same typed error from both engines, never a panic.
#[test]
fn generated_and_reference_agree_on_bad_inputs() {
    let good = PlatformMotion::from_euler([0.1, 0.2, 0.3], [0.1, 0.0, 0.0], [0.0; 3]);
    let mut cases = Vec::new();
    let mut nan_r = good;
    nan_r.r[(1, 2)] = f64::NAN;
    cases.push(nan_r);
    let mut inf_w = good;
    inf_w.w.y = f64::INFINITY;
    cases.push(inf_w);
    let mut nan_e = good;
    nan_e.e.z = f64::NAN;
    cases.push(nan_e);
    cases.push(PlatformMotion {
        r: good.r * 1.5,
        ..good
    });
    cases.push(PlatformMotion { r: -good.r, ..good });
    cases.push(PlatformMotion {
        r: Matrix3::zeros(),
        ..good
    });
    cases.push(PlatformMotion {
        r: Matrix3::from_element(f64::MAX),
        ..good
    });
    for m in cases {
        for v in verdicts(&m) {
            // Inverse kinematics reads R only.
            let bad_for_entry = v.entry != "inverse_kinematics" || m.r != good.r;
            assert!(
                v.reference.is_some() || !bad_for_entry,
                "{}: reference accepted a bad input {m:?}",
                v.entry
            );
            assert_same_error(
                v.generated,
                v.reference,
                format_args!("{} disagrees on {m:?}", v.entry),
            );
        }
    }
}

/// Garbage matrices and huge or tiny numbers: every result is an error or finite numbers.
#[test]
fn generated_wrappers_never_panic_or_return_non_finite_numbers() {
    let mut rng = Rng::new(0x2545_f491_4f6c_dd1d);
    // Uniform in [-scale, scale), the scale drawn from 1e-300 to 1e300.
    let mut next = move || {
        let scale = [1e-300, 1e-8, 1.0, 1e8, 1e300][rng.below(5) as usize];
        rng.uniform(-scale, scale)
    };
    for _ in 0..2_000 {
        let r = Matrix3::from_fn(|_, _| next());
        let w = Vector3::from_fn(|_, _| next());
        let e = Vector3::from_fn(|_, _| next());
        // Half of the cases: a true rotation with garbage rates.
        let rotation = PlatformMotion::from_euler(
            [next().sin(), next().cos(), next().sin()],
            [0.0; 3],
            [0.0; 3],
        )
        .r;
        for m in [
            PlatformMotion { r, w, e },
            PlatformMotion { r: rotation, w, e },
        ] {
            if let Ok(d) = generated::inverse_dynamics(&m, DynamicModel::Complete) {
                assert!(
                    d.tau.iter().chain(d.power.iter()).all(|x| x.is_finite()),
                    "{m:?}"
                );
            }
            if let Ok(k) = generated::kinematics(&m) {
                assert!(k.omega.iter().flatten().all(|x| x.is_finite()), "{m:?}");
            }
        }
    }
}

/// Rates and accelerations so large that results overflow: both engines report `Overflow`
/// (or both succeed), except where the largest result lies within a factor 1e20 of
/// `f64::MAX`, where the engines' different intermediate products may overflow or not.
#[test]
fn generated_and_reference_agree_on_overflow() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x0ef1_0a7e);
    let (mut overflows, mut accepted) = (0, 0);
    for _ in 0..20 {
        let base =
            PlatformMotion::from_euler(rng.triple(MAX_ANGLE), rng.triple(1.0), rng.triple(1.0));
        for exponent in (0..=300).step_by(5) {
            let scale = 10f64.powi(exponent);
            let m = PlatformMotion {
                w: base.w * scale,
                e: base.e * scale * scale,
                ..base
            };
            let big = |v: &[f64]| v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
            let near_max = |largest: f64| largest > f64::MAX / 1e20;
            let k = (
                generated::kinematics(&m),
                reference::kinematics(&params, &m),
            );
            let largest = match &k {
                (Ok(g), _) => big(g.epsilon.as_flattened()).max(big(g.omega.as_flattened())),
                (_, Ok(r)) => r.legs.iter().fold(0.0_f64, |a, l| {
                    a.max(big(l.epsilon.as_slice()))
                        .max(big(l.omega.as_slice()))
                }),
                _ => 0.0,
            };
            let (g, r) = (k.0.err(), k.1.err());
            assert!(
                g == r || near_max(largest),
                "kinematics: generated {g:?}, reference {r:?}, largest result {largest:e}, state {m:?}"
            );
            for model in [DynamicModel::Complete, DynamicModel::Simplified] {
                let d = (
                    generated::inverse_dynamics(&m, model),
                    reference::inverse_dynamics(&params, &m, model),
                );
                let largest = match &d {
                    (Ok(x), _) | (_, Ok(x)) => big(x.tau.as_slice()).max(big(x.power.as_slice())),
                    _ => 0.0,
                };
                let (g, r) = (d.0.err(), d.1.err());
                assert!(
                    g == r || near_max(largest),
                    "inverse_dynamics({model:?}): generated {g:?}, reference {r:?}, largest result {largest:e}, state {m:?}"
                );
                overflows += usize::from(r == Some(ModelError::Overflow));
                accepted += usize::from(r.is_none());
            }
        }
    }
    assert!(
        overflows > 100 && accepted > 100,
        "{overflows} overflows, {accepted} accepted"
    );
}
