//! Every `ModelError` is produced by some input, at the place docs/model.md sections 4 and 5 say, and
//! no input, however bad, makes the reference implementation panic or return non-finite
//! numbers.
//!
//! The singular poses are found deterministically with quantities computed here from the model document
//! section 4 (A, B, D, rho; axes rebuilt from the angles), then bisected to rounding.

mod common;

use std::panic::{catch_unwind, AssertUnwindSafe};

use agile_wrist::error::{LEG_SINGULARITY_TOLERANCE, PARALLEL_SINGULARITY_TOLERANCE};
use agile_wrist::platform::{euler_to_rotation, ry, rz};
use agile_wrist::reference::{
    bodies, inverse_dynamics, inverse_kinematics, kinematics, DynamicModel, Positions,
};
use agile_wrist::{Leg, ModelError, PlatformMotion, RobotParams};
use common::{a_3p, angles, leg_chain, reach, robots, Rng};
use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};

const MODELS: [DynamicModel; 2] = [DynamicModel::Complete, DynamicModel::Simplified];

/// Asserts that inverse kinematics (if `with_ik`), kinematics and both inverse dynamics
/// report `want` for `motion`.
fn assert_all_report(
    params: &RobotParams,
    motion: &PlatformMotion,
    want: ModelError,
    with_ik: bool,
    state: &str,
) {
    if with_ik {
        let got = inverse_kinematics(params, &motion.r).err();
        assert_eq!(got, Some(want), "inverse_kinematics at {state}");
    }
    let got = kinematics(params, motion).err();
    assert_eq!(got, Some(want), "kinematics at {state}");
    for model in MODELS {
        let got = inverse_dynamics(params, motion, model).err();
        assert_eq!(got, Some(want), "inverse_dynamics({model:?}) at {state}");
    }
}

/// z1 . (z2 x z3) of every leg, with the axes rebuilt from the angles.
fn det_z(params: &RobotParams, p: &Positions) -> [f64; 3] {
    [0, 1, 2].map(|i| {
        let [a10, a20, a30] = leg_chain(params, i, angles(p)[i]);
        let z = |a: Matrix3<f64>| a.row(2).transpose();
        z(a10).dot(&z(a20).cross(&z(a30)))
    })
}

/// det of the matrix with rows z2_i x z3_i (= det K * prod det Z_i), axes rebuilt.
fn parallel_product(params: &RobotParams, p: &Positions) -> f64 {
    let rows = [0, 1, 2].map(|i| {
        let [_, a20, a30] = leg_chain(params, i, angles(p)[i]);
        a20.row(2).cross(&a30.row(2))
    });
    Matrix3::from_rows(&rows).determinant()
}

#[test]
fn non_finite_inputs_are_reported_by_name() {
    for (name, params) in robots() {
        let base = PlatformMotion::from_euler([0.1, -0.2, 0.3], [0.5, 0.1, -0.2], [1.0, 2.0, -1.0]);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in [0, 4, 8, 5] {
                let mut m = base;
                m.r[k] = bad;
                let state = format!("{name}, R[{k}] = {bad}");
                assert_all_report(
                    &params,
                    &m,
                    ModelError::NonFinite { input: "R" },
                    true,
                    &state,
                );
            }
            for k in 0..3 {
                let mut m = base;
                m.w[k] = bad;
                let state = format!("{name}, w[{k}] = {bad}");
                assert_all_report(
                    &params,
                    &m,
                    ModelError::NonFinite { input: "w" },
                    false,
                    &state,
                );
                let mut m = base;
                m.e[k] = bad;
                let state = format!("{name}, e[{k}] = {bad}");
                assert_all_report(
                    &params,
                    &m,
                    ModelError::NonFinite { input: "e" },
                    false,
                    &state,
                );
            }
        }
    }
}

#[test]
fn non_rotations_are_rejected() {
    let r = euler_to_rotation([0.2, 0.1, -0.3]);
    // Sheared on the right so that (R S)^T (R S) - I = S^T S - I has largest entry 1e-3.
    let mut shear = Matrix3::identity();
    shear[(0, 1)] = 1e-3;
    let cases = [
        (
            "R scaled by 1.001",
            r * 1.001,
            (1.001f64 * 1.001 - 1.0),
            1.001f64.powi(3),
        ),
        (
            "R scaled by 1 - 1e-8",
            r * (1.0 - 1e-8),
            2e-8,
            (1.0f64 - 1e-8).powi(3),
        ),
        ("sheared R", r * shear, 1e-3, 1.0),
        (
            "reflection diag(1, 1, -1) R",
            Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)) * r,
            0.0,
            -1.0,
        ),
        ("-R", -r, 0.0, -1.0),
        ("zero matrix", Matrix3::zeros(), 1.0, 0.0),
    ];
    for (name, params) in robots() {
        for (label, m, want_error, want_det) in cases {
            let state = format!("{name}, {label}");
            let motion = PlatformMotion::at_rest(m);
            for got in [
                inverse_kinematics(&params, &m).err(),
                kinematics(&params, &motion).err(),
                inverse_dynamics(&params, &motion, DynamicModel::Complete).err(),
                inverse_dynamics(&params, &motion, DynamicModel::Simplified).err(),
            ] {
                match got {
                    Some(ModelError::NotARotation {
                        orthonormality_error,
                        determinant,
                    }) => {
                        assert!(
                            (orthonormality_error - want_error).abs() <= 1e-6 * want_error.max(1e-9)
                                && (determinant - want_det).abs() <= 1e-12,
                            "{state}: NotARotation reports error {orthonormality_error:e}, det {determinant}; \
                             want {want_error:e}, {want_det}"
                        );
                    }
                    other => panic!("{state}: want NotARotation, got {other:?}"),
                }
            }
        }
        // Within the tolerance ROTATION_TOLERANCE = 1e-9 a rotation is accepted.
        let near = r * (1.0 + 1e-12);
        assert!(
            inverse_kinematics(&params, &near).is_ok(),
            "{name}: R scaled by 1 + 1e-12 rejected"
        );
    }
}

/// Whether some orientation is out of reach of a leg. With beta = gamma = pi/2 (the Agile
/// Wrist) D = cos(gamma) - cos(beta) p_z vanishes, so |D| <= rho always holds: the elbow axis
/// z1 x z3 always exists and the only leg singularity is rho = 0.
fn can_be_unreachable(params: &RobotParams) -> bool {
    params.beta.cos().abs() > 1e-9 || params.gamma.cos().abs() > 1e-9
}

/// The robots with unreachable orientations.
fn robots_with_unreachable_poses() -> Vec<(&'static str, RobotParams)> {
    let v: Vec<_> = robots()
        .into_iter()
        .filter(|(_, p)| can_be_unreachable(p))
        .collect();
    assert!(v.iter().any(|(n, _)| *n == "non_orthogonal_wrist"));
    v
}

/// A rotation, drawn deterministically, at which exactly `leg` cannot reach by a margin
/// of at least 1e-2 and the other legs reach with a margin of at least 1e-2.
fn unreachable_pose(params: &RobotParams, leg: usize) -> Matrix3<f64> {
    let mut rng = Rng::new(0xaa + leg as u64);
    for _ in 0..100_000 {
        let r = rng.rotation();
        let ok = (0..3).all(|i| {
            let q = reach(params, i, &r);
            if i == leg {
                q.excess() > 1e-2
            } else {
                q.excess() < -1e-2
            }
        });
        if ok {
            return r;
        }
    }
    panic!("no pose found at which only leg {leg} cannot reach")
}

#[test]
fn unreachable_orientation_reports_the_leg_that_cannot_reach() {
    for (name, params) in robots_with_unreachable_poses() {
        for leg in Leg::ALL {
            let r = unreachable_pose(&params, leg.index());
            let q = reach(&params, leg.index(), &r);
            let state = format!(
                "{name}, R = {r:?}, leg {leg}: |D| = {}, rho = {}",
                q.d.abs(),
                q.rho
            );
            let motion = PlatformMotion::at_rest(r);
            assert_all_report(
                &params,
                &motion,
                ModelError::Unreachable { leg },
                true,
                &state,
            );
        }
    }
}

#[test]
fn reachability_agrees_with_spec_condition_at_random_orientations() {
    // |D| <= rho decides reachability (docs/model.md section 4); poses within 1e-9 of the boundary
    // are skipped.
    for (name, params) in robots() {
        let mut rng = Rng::new(0x2eac4);
        let (mut ok, mut unreachable) = (0, 0);
        for n in 0..3000 {
            let r = rng.rotation();
            let q = [0, 1, 2].map(|i| reach(&params, i, &r));
            if q.iter().any(|q| q.excess().abs() < 1e-9 || q.rho < 1e-6) {
                continue;
            }
            let state = format!(
                "{name}, random orientation {n}: R = {r:?}, (|D| - rho) per leg = {:?}",
                q.map(|q| q.excess())
            );
            match inverse_kinematics(&params, &r) {
                Ok(_) => {
                    assert!(
                        q.iter().all(|q| q.excess() < 0.0),
                        "{state}: Ok although a leg cannot reach"
                    );
                    ok += 1;
                }
                Err(ModelError::Unreachable { leg }) => {
                    assert!(
                        q[leg.index()].excess() > 0.0,
                        "{state}: Unreachable {{ leg: {leg} }} although it reaches"
                    );
                    unreachable += 1;
                }
                Err(e) => panic!("{state}: unexpected {e}"),
            }
        }
        println!("{name}: {ok} reachable, {unreachable} unreachable orientations");
        if can_be_unreachable(&params) {
            assert!(
                ok > 100 && unreachable > 100,
                "{name}: sweep not representative"
            );
        } else {
            assert!(
                ok > 2000 && unreachable == 0,
                "{name}: every orientation is reachable"
            );
        }
    }
}

#[test]
fn reach_boundary_is_a_leg_singularity() {
    // On the geodesic from R = I (reachable) to a pose only one leg cannot reach, bisect
    // the first change to Unreachable; just inside, z1, z2, z3 of that leg are coplanar.
    // (The Agile Wrist has no reach boundary, see `can_be_unreachable`.)
    for (name, params) in robots_with_unreachable_poses() {
        for target in Leg::ALL {
            let q_end = UnitQuaternion::from_matrix(&unreachable_pose(&params, target.index()));
            let at = |s: f64| {
                *UnitQuaternion::identity()
                    .slerp(&q_end, s)
                    .to_rotation_matrix()
                    .matrix()
            };
            let (mut lo, mut hi) = (0.0f64, 1.0f64);
            let leg = match inverse_kinematics(&params, &at(hi)) {
                Err(ModelError::Unreachable { leg }) => leg,
                other => panic!("{name}: end pose of the path not unreachable: {other:?}"),
            };
            assert!(inverse_kinematics(&params, &at(lo)).is_ok());
            let mut boundary_leg = leg;
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                match inverse_kinematics(&params, &at(mid)) {
                    Err(ModelError::Unreachable { leg }) => {
                        hi = mid;
                        boundary_leg = leg;
                    }
                    _ => lo = mid,
                }
            }
            let r = at(lo);
            let qr = reach(&params, boundary_leg.index(), &r);
            let mut state = format!(
                "{name}, path to leg {target} unreachable, s = {lo}, boundary leg {boundary_leg}, |D| - rho = {:e}",
                qr.excess()
            );
            if let Ok(p) = inverse_kinematics(&params, &r) {
                let dz = det_z(&params, &p);
                state += &format!(", det Z (rebuilt) = {dz:?}");
                assert!(
                    dz[boundary_leg.index()].abs() < 0.5 * LEG_SINGULARITY_TOLERANCE,
                    "{state}: bisection did not get close enough to the boundary"
                );
            }
            println!("{state}");
            let motion = PlatformMotion::at_rest(r);
            assert_all_report(
                &params,
                &motion,
                ModelError::LegSingular { leg: boundary_leg },
                false,
                &state,
            );
        }
    }
}

#[test]
fn platform_axis_on_actuator_axis_is_a_leg_singularity() {
    // rho = 0: z3 of the leg equals its actuator axis z1 = row 3 of ry(theta_b) rz(alpha_i).
    // With beta = gamma (both robots) D = cos(gamma) - cos(beta) = 0 there, so the leg is
    // singular (phi10 undetermined), not unreachable.
    for (name, params) in robots() {
        assert!(
            (params.beta - params.gamma).abs() < 1e-15,
            "{name}: test assumes beta = gamma"
        );
        for leg in Leg::ALL {
            let i = leg.index();
            let z1 = (ry(params.theta_b) * rz(params.leg_azimuths[i]))
                .row(2)
                .transpose();
            let z3_platform = a_3p(&params, i).row(2).transpose();
            // R z1 = z3_platform (the platform components of z3 are fixed), then rotate
            // about z3_platform to keep the other legs well inside their workspace.
            let r0 = Rotation3::rotation_between(&z1, &z3_platform).expect("axes not opposite");
            let axis = Unit::new_normalize(z3_platform);
            let mut found = None;
            for k in 0..720 {
                let s = k as f64 * std::f64::consts::TAU / 720.0;
                let r = *(Rotation3::from_axis_angle(&axis, s) * r0).matrix();
                let q = [0, 1, 2].map(|j| reach(&params, j, &r));
                if (0..3).filter(|&j| j != i).all(|j| q[j].excess() < -1e-2) {
                    found = Some((s, r, q[i]));
                    break;
                }
            }
            let (s, r, q) = found.unwrap_or_else(|| {
                panic!("{name}, leg {leg}: no pose with the other legs reachable")
            });
            let state = format!(
                "{name}, leg {leg}, spin {s}: R = {r:?}, rho = {:e}, D = {:e}",
                q.rho, q.d
            );
            assert!(
                q.rho < 1e-12 && q.d.abs() < 1e-12,
                "{state}: construction failed"
            );
            let motion = PlatformMotion::at_rest(r);
            assert_all_report(
                &params,
                &motion,
                ModelError::LegSingular { leg },
                true,
                &state,
            );
        }
    }
}

#[test]
fn parallel_singularity_is_detected() {
    // Walk along rays xi = s d of Euler angles; where det[z2_i x z3_i] (= det K prod det Z)
    // changes sign while every leg stays reachable and regular, bisect to rounding.
    // Only the non-orthogonal wrist: the Agile Wrist has none (see the next test).
    for (name, params) in robots()
        .into_iter()
        .filter(|(n, _)| *n == "non_orthogonal_wrist")
    {
        let mut rng = Rng::new(0x9a2a);
        let mut found = None;
        'rays: for _ in 0..400 {
            let d = Vector3::from(rng.triple(1.0)).normalize();
            let pose = |s: f64| euler_to_rotation([0, 1, 2].map(|k| s * d[k]));
            let eval = |s: f64| -> Option<(f64, f64)> {
                let p = inverse_kinematics(&params, &pose(s)).ok()?;
                let dz = det_z(&params, &p)
                    .iter()
                    .fold(f64::INFINITY, |m, x| m.min(x.abs()));
                Some((parallel_product(&params, &p), dz))
            };
            let (mut prev_s, prev_sign) = (0.0, eval(0.0).expect("home pose").0.signum());
            for k in 1..=300 {
                let s = k as f64 * 0.01;
                let Some(now) = eval(s) else { continue 'rays };
                if now.1 < 0.05 {
                    continue 'rays;
                }
                if now.0.signum() != prev_sign {
                    let (mut lo, mut hi) = (prev_s, s);
                    for _ in 0..200 {
                        let mid = 0.5 * (lo + hi);
                        if mid <= lo || mid >= hi {
                            break;
                        }
                        match eval(mid) {
                            Some(v) if v.0.signum() == prev_sign => lo = mid,
                            Some(_) => hi = mid,
                            None => continue 'rays,
                        }
                    }
                    found = Some((d, lo, eval(lo).expect("bisected pose")));
                    break 'rays;
                }
                prev_s = s;
            }
        }
        let (d, s, (product, min_det_z)) =
            found.unwrap_or_else(|| panic!("{name}: no parallel singularity found along 400 rays"));
        let xi = [0, 1, 2].map(|k| s * d[k]);
        let state =
            format!("{name}, Euler {xi:?}: det[z2 x z3] = {product:e}, min |det Z| = {min_det_z}");
        println!("{state}");
        assert!(
            product.abs() < 0.01 * PARALLEL_SINGULARITY_TOLERANCE,
            "{state}: bisection failed"
        );
        let motion = PlatformMotion::from_euler(xi, [0.1, 0.2, 0.3], [0.0; 3]);
        assert_all_report(
            &params,
            &motion,
            ModelError::ParallelSingular,
            false,
            &state,
        );
        assert!(
            inverse_kinematics(&params, &motion.r).is_ok(),
            "{state}: positions must still solve"
        );
    }
}

#[test]
fn agile_wrist_has_no_parallel_singularity_apart_from_leg_singularities() {
    // For the Agile Wrist (in every working mode, checked while writing this test with
    // 20,000 orientations each) |det[z2_i x z3_i]| >= 0.71 min_i |det Z_i|, so with
    // |det Z_i| <= 1: |det K| = |det[z2_i x z3_i]| / prod |det Z_i| >= 0.71. ParallelSingular
    // therefore cannot be produced for it with regular legs; here |det K| >= 0.5 is checked
    // through the implementation at random orientations.
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0xa9e1);
    let mut min_det_k = f64::INFINITY;
    for n in 0..3000 {
        let r = rng.rotation();
        match kinematics(&params, &PlatformMotion::at_rest(r)) {
            Ok(k) => {
                assert!(
                    k.det_k.abs() >= 0.5,
                    "agile_wrist, orientation {n}: R = {r:?}, det K = {}",
                    k.det_k
                );
                min_det_k = min_det_k.min(k.det_k.abs());
            }
            Err(ModelError::LegSingular { .. }) => {}
            Err(e) => panic!("agile_wrist, orientation {n}: R = {r:?}: unexpected {e}"),
        }
    }
    println!("agile_wrist: min |det K| over 3000 random orientations = {min_det_k}");
}

/// A random number of any magnitude and sign, now and then NaN, infinite, zero or subnormal.
fn wild(rng: &mut Rng) -> f64 {
    match rng.below(20) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => 0.0,
        4 => 5e-324,
        5 => f64::MAX,
        6..=9 => rng.uniform(-1000.0, 1000.0).exp2() * if rng.below(2) == 0 { 1.0 } else { -1.0 },
        _ => rng.uniform(-3.0, 3.0),
    }
}

fn wild_vector(rng: &mut Rng) -> Vector3<f64> {
    match rng.below(3) {
        0 => Vector3::from(rng.triple(2.0)),
        1 => Vector3::from(rng.triple(2.0)) * rng.uniform(-1000.0, 1000.0).exp2(),
        _ => Vector3::from_fn(|_, _| wild(rng)),
    }
}

fn wild_matrix(rng: &mut Rng) -> Matrix3<f64> {
    let r = rng.rotation();
    match rng.below(8) {
        0 => Matrix3::from_fn(|_, _| rng.uniform(-2.0, 2.0)),
        1 => Matrix3::from_fn(|_, _| wild(rng)),
        2 => {
            let mut m = r;
            let k = rng.below(9) as usize;
            m[k] = wild(rng);
            m
        }
        3 => r * (1.0 + rng.uniform(-30.0, -5.0).exp2()),
        4 => r + Matrix3::from_fn(|_, _| rng.uniform(-1.0, 1.0)) * rng.uniform(-50.0, -20.0).exp2(),
        5 => -r,
        _ => r,
    }
}

fn positions_finite(p: &Positions) -> bool {
    p.legs.iter().all(|l| {
        [l.phi10, l.phi21, l.phi32, l.reach]
            .iter()
            .all(|x| x.is_finite())
            && [l.a_10, l.a_21, l.a_32, l.a_20, l.a_30, l.a_3p]
                .iter()
                .all(|m| m.iter().all(|x| x.is_finite()))
    })
}

/// Short description of the magnitudes of an input, for the summary of failures.
fn describe(m: &PlatformMotion) -> String {
    let big = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    format!(
        "max |R| = {:.3e}, max |w| = {:.3e}, max |e| = {:.3e}",
        big(m.r.as_slice()),
        big(m.w.as_slice()),
        big(m.e.as_slice())
    )
}

/// What is wrong with the outputs of every function for `motion`: non-finite Ok results.
fn problems(params: &RobotParams, motion: &PlatformMotion) -> Vec<String> {
    let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
    let mut out = Vec::new();
    if let Ok(p) = inverse_kinematics(params, &motion.r) {
        if !positions_finite(&p) {
            out.push(format!("inverse_kinematics returned non-finite {p:?}"));
        }
    }
    if let Ok(k) = kinematics(params, motion) {
        let mut v: Vec<f64> = k.k_matrix.iter().copied().collect();
        v.push(k.det_k);
        for l in &k.legs {
            v.extend(l.omega.iter().chain(l.epsilon.iter()));
            v.push(l.det_z);
            for x in l
                .w_body
                .iter()
                .chain(&l.e_body)
                .chain(&l.w_world)
                .chain(&l.e_world)
            {
                v.extend(x.iter());
            }
        }
        if !positions_finite(&k.positions) || !finite(&v) {
            out.push("kinematics returned Ok with non-finite numbers".to_string());
        }
        for model in MODELS {
            let all_finite = bodies(params, &k, model).iter().all(|b| {
                finite(b.rotation.as_slice()) && finite(b.w.as_slice()) && finite(b.e.as_slice())
            });
            if !all_finite {
                out.push(format!("bodies({model:?}) returned non-finite numbers"));
            }
        }
    }
    for model in MODELS {
        if let Ok(d) = inverse_dynamics(params, motion, model) {
            if !(finite(d.tau.as_slice())
                && finite(d.power.as_slice())
                && finite(d.omega10.as_slice()))
            {
                out.push(format!("inverse_dynamics({model:?}) returned Ok({d:?})"));
            }
        }
    }
    out
}

/// Runs every function on 3000 garbage inputs per robot; returns (description, problems)
/// per input, with a panic reported as a problem.
fn garbage_sweep() -> Vec<(String, f64, Result<Vec<String>, String>)> {
    let mut out = Vec::new();
    for (name, params) in robots() {
        let mut rng = Rng::new(0x6a4b);
        for n in 0..3000 {
            let motion = PlatformMotion {
                r: wild_matrix(&mut rng),
                w: wild_vector(&mut rng),
                e: wild_vector(&mut rng),
            };
            let state = format!("{name}, input {n} ({}): {motion:?}", describe(&motion));
            let size = motion.w.amax().max(motion.e.amax());
            let result =
                catch_unwind(AssertUnwindSafe(|| problems(&params, &motion))).map_err(|panic| {
                    panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default()
                });
            out.push((state, size, result));
        }
    }
    out
}

#[test]
fn garbage_inputs_never_panic() {
    // Random 3x3 matrices, rotations with one wild entry, scaled or perturbed rotations,
    // reflections; w and e of magnitudes 2^-1000 .. 2^1000, NaN, infinities, subnormals.
    let panics: Vec<String> = garbage_sweep()
        .into_iter()
        .filter_map(|(state, _, r)| r.err().map(|msg| format!("{state}: panicked: {msg}")))
        .collect();
    assert!(
        panics.is_empty(),
        "{} of 6000 garbage inputs panic; the first ones:\n{}",
        panics.len(),
        panics
            .iter()
            .take(6)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn ok_results_are_finite_for_garbage_inputs() {
    let mut failures = Vec::new();
    // Smallest max(|w|, |e|) of an input with a non-finite Ok result.
    let mut smallest = f64::INFINITY;
    for (state, size, result) in garbage_sweep() {
        let found = result.unwrap_or_default();
        if !found.is_empty() {
            smallest = smallest.min(size);
        }
        failures.extend(found.into_iter().map(|p| format!("{state}: {p}")));
    }
    assert!(
        failures.is_empty(),
        "{} non-finite Ok results for 6000 garbage inputs (smallest max(|w|, |e|) of such an input: \
         {smallest:e}); the first ones:\n{}",
        failures.len(),
        failures.iter().take(6).cloned().collect::<Vec<_>>().join("\n")
    );
}
