//! The generated direct-kinematics tracker (`generated::direct_kinematics_track`) against the
//! truth along the example motion sampled at 1 kHz, at random poses from nearby guesses, and
//! against the reference's complete direct kinematics (`reference::direct_kinematics`) on
//! random actuated angles.

mod common;

use agile_wrist::generated::{self, TrackError};
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference;
use agile_wrist::trajectory::EulerMotion;
use agile_wrist::{ModelError, RobotParams};
use common::Rng;
use nalgebra::{Matrix3, Rotation3, Unit};

/// Rotation angle \[rad\] between two rotation matrices, accurate for small angles.
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (common::vee(&(a * b.transpose()))).norm()
}

/// det of the closure Jacobian (rows `z3_i x z2_i`) at `r`, from the reference's axes.
fn closure_det(params: &RobotParams, phi10: [f64; 3], r: &Matrix3<f64>) -> f64 {
    let z2 = reference::elbow_axes(params, phi10);
    let rows = [0, 1, 2].map(|i| {
        let z3 = (common::a_3p(params, i) * r).row(2).transpose();
        z3.cross(&z2[i]).transpose()
    });
    Matrix3::from_rows(&rows).determinant()
}

/// `r` turned by `angle` about a random axis.
fn perturbed(rng: &mut Rng, r: &Matrix3<f64>, angle: f64) -> Matrix3<f64> {
    let axis = Unit::new_normalize(rng.direction());
    r * Rotation3::from_axis_angle(&axis, angle).matrix()
}

#[test]
fn tracker_follows_the_example_motion_at_1_khz() {
    let params = RobotParams::agile_wrist();
    let motion = EulerMotion::example();
    let mut r = Matrix3::identity();
    let (mut worst, mut worst_t, mut worst_residual) = (0.0_f64, 0.0, 0.0_f64);
    for (t, state) in motion.sample(1000) {
        let phi10 = reference::inverse_kinematics(&params, &state.r)
            .expect("the example motion is regular")
            .angles()
            .phi10;
        let tracked = generated::direct_kinematics_track(phi10, &r)
            .unwrap_or_else(|e| panic!("t = {t}: {e}, guess {r}"));
        r = tracked.r;
        let err = angle_between(&r, &state.r);
        assert!(
            err < 1e-12,
            "t = {t}: orientation error {err:e} rad\ntracked {r}true {}",
            state.r
        );
        assert!(
            (r.transpose() * r - Matrix3::identity()).amax() < 1e-14,
            "t = {t}"
        );
        if err > worst {
            (worst, worst_t) = (err, t);
        }
        worst_residual = worst_residual.max(tracked.residual);
    }
    println!(
        "example motion at 1 kHz: worst orientation error {worst:.2e} rad at t = {worst_t} s, \
         worst closure residual {worst_residual:.2e}"
    );
}

/// From a guess `angle` away, at random regular poses: the pose behind the actuated angles,
/// within `tol` rad. Returns the worst error.
fn converges_from(angle: f64, seed: u64, tol: f64) -> f64 {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(seed);
    let mut worst = 0.0_f64;
    for _ in 0..2_000 {
        let alpha = rng.triple(0.5);
        let r = euler_to_rotation(alpha);
        let phi10 = reference::inverse_kinematics(&params, &r)
            .expect("regular")
            .angles()
            .phi10;
        let guess = perturbed(&mut rng, &r, angle);
        let tracked = generated::direct_kinematics_track(phi10, &guess)
            .unwrap_or_else(|e| panic!("Euler angles {alpha:?}, guess {angle} rad away: {e}"));
        let err = angle_between(&tracked.r, &r);
        assert!(
            err < tol,
            "Euler angles {alpha:?}, guess {angle} rad away: error {err:e}"
        );
        worst = worst.max(err);
    }
    worst
}

#[test]
fn tracker_converges_from_nearby_guesses_at_random_poses() {
    // Three steps reach the rounding level from 0.01 rad (about 10 rad/s at 1 kHz); from
    // 0.05 rad the error after three steps is near 1e-12 rad.
    for (angle, seed, tol) in [(1e-3, 1, 1e-14), (1e-2, 2, 1e-14), (5e-2, 3, 1e-10)] {
        let worst = converges_from(angle, 0x7AC4_0000 + seed, tol);
        println!("guess {angle} rad away: worst orientation error {worst:.2e} rad");
    }
}

/// On random actuated angles: from a guess 0.01 rad from any of the reference's assemblies
/// the tracker returns that assembly (or `ParallelSingular` if the assembly is one), and from
/// the home pose, when it returns an orientation, it is one of the reference's assemblies.
///
/// The Agile Wrist has assemblies for every phi10 (beta = gamma = pi/2: the orientations with
/// z3_i = +-z1_i close every leg), so the reference's list is never empty here; the case of
/// no assembly is tested for the non-orthogonal wrist in `examples/custom-robot`.
#[test]
fn tracker_and_reference_agree_on_assemblies() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x7AC4_E770);
    let (mut near, mut singular, mut slow, mut from_home, mut not_from_home) = (0, 0, 0, 0, 0);
    let mut worst = 0.0_f64;
    for _ in 0..500 {
        let phi10 = rng.triple(std::f64::consts::PI);
        let assemblies = reference::direct_kinematics(&params, phi10, None)
            .unwrap_or_else(|e| panic!("phi10 {phi10:?}: {e}"));
        assert!(!assemblies.is_empty(), "phi10 {phi10:?}: no assembly");
        let nearest = |r: &Matrix3<f64>| {
            assemblies
                .iter()
                .map(|a| angle_between(&a.r, r))
                .fold(f64::INFINITY, f64::min)
        };
        let pick = &assemblies[rng.below(assemblies.len() as u64) as usize];
        let det_j = closure_det(&params, phi10, &pick.r);
        let guess = perturbed(&mut rng, &pick.r, 0.01);
        match generated::direct_kinematics_track(phi10, &guess) {
            Ok(t) => {
                // The same assembly, within the error estimate (or 1e-12 rad).
                let err = angle_between(&t.r, &pick.r);
                worst = worst.max(err);
                assert!(
                    err < 1e-12_f64.max(2.0 * t.error),
                    "phi10 {phi10:?}: {err:e} rad from the assembly {} (det J {det_j:e})",
                    pick.r
                );
                near += 1;
            }
            Err(TrackError::ParallelSingular { det_j }) => {
                assert!(det_j.abs() < 1e-7, "{det_j}");
                singular += 1;
            }
            // Near a parallel singularity the basin of quadratic convergence shrinks.
            Err(TrackError::NotConverged { .. }) if det_j.abs() < 0.2 => slow += 1,
            Err(e) => panic!(
                "phi10 {phi10:?}, 0.01 rad from {} (det J {det_j:e}): {e}",
                pick.r
            ),
        }
        match generated::direct_kinematics_track(phi10, &Matrix3::identity()) {
            Ok(t) => {
                let d = nearest(&t.r);
                assert!(
                    d < 1e-9,
                    "phi10 {phi10:?}: tracked {} is no assembly ({d:e} rad)",
                    t.r
                );
                from_home += 1;
            }
            Err(_) => not_from_home += 1,
        }
    }
    println!(
        "random phi10: {near} assemblies tracked from 0.01 rad (worst {worst:.1e} rad), {singular} at a parallel \
         singularity, {slow} not converged in 3 steps (all with |det J| < 0.2); from R = I {from_home} \
         converged (each to an assembly), {not_from_home} not"
    );
}

#[test]
fn tracker_rejects_bad_inputs() {
    let id = Matrix3::identity();
    assert_eq!(
        generated::direct_kinematics_track([0.0, f64::NAN, 0.0], &id),
        Err(TrackError::Input(ModelError::NonFinite { input: "phi10" }))
    );
    let mut nan = id;
    nan[(2, 2)] = f64::INFINITY;
    assert_eq!(
        generated::direct_kinematics_track([0.0; 3], &nan),
        Err(TrackError::Input(ModelError::NonFinite { input: "guess" }))
    );
    assert!(matches!(
        generated::direct_kinematics_track([0.0; 3], &(id * 1.01)),
        Err(TrackError::Input(ModelError::NotARotation { .. }))
    ));
    // Angles beyond one turn are reduced first: the same result as the wrapped angles.
    let phi10 = [-std::f64::consts::FRAC_PI_4; 3];
    let turned = phi10.map(|x| x + 6.0 * std::f64::consts::TAU);
    let a = generated::direct_kinematics_track(phi10, &id).expect("home");
    let b = generated::direct_kinematics_track(turned, &id).expect("home");
    assert!(angle_between(&a.r, &b.r) < 1e-13);
    assert!(angle_between(&a.r, &id) < 1e-15);
}

/// Closure residual `max_i |z2_i . z3_i - cos(gamma)|` at `r`, from the chain of model
/// section 3 with the standard library's cosines and sines (which reduce any angle exactly):
/// independent of the tracker's reduction.
fn true_residual(params: &RobotParams, phi10: [f64; 3], r: &Matrix3<f64>) -> f64 {
    (0..3)
        .map(|i| {
            let z2 = (agile_wrist::platform::ry(params.beta) * common::a_10(params, i, phi10[i]))
                .row(2)
                .transpose();
            let z3 = (common::a_3p(params, i) * r).row(2).transpose();
            (z2.dot(&z3) - params.gamma.cos()).abs()
        })
        .fold(0.0, f64::max)
}

/// Actuated angles of any size up to the bound are reduced exactly: from a guess 0.01 rad
/// from one of the reference's assemblies (the reference's cosines reduce exactly), the
/// tracker returns that assembly, and the residual it reports is the true one. Before the
/// reduction moved into the generated code, `[1e7, -0.7, -0.8]` was Ok with a reported
/// residual of 5.6e-17 and a true one of 1.3e-9.
#[test]
fn huge_actuated_angles_are_reduced_exactly_and_the_residual_is_honest() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x7AC4_B16A);
    let mut cases = vec![
        [1e7, -0.7, -0.8],
        [-5.7e7, 3.0e7, 1e3],
        [5.0e7, 5.0e7, -5.0e7],
    ];
    for _ in 0..60 {
        // Magnitudes 1 to 5.7e7 rad on a logarithmic scale, random signs.
        let t = rng.triple(1.0);
        cases.push(t.map(|u| u.signum() * 10f64.powf(7.75 * u.abs())));
    }
    let (mut worst_err, mut worst_res, mut tracked_count) = (0.0_f64, 0.0_f64, 0);
    for phi10 in cases {
        let assemblies = reference::direct_kinematics(&params, phi10, None)
            .unwrap_or_else(|e| panic!("phi10 {phi10:?}: {e}"));
        for a in &assemblies {
            let guess = perturbed(&mut rng, &a.r, 0.01);
            let t = match generated::direct_kinematics_track(phi10, &guess) {
                Ok(t) => t,
                Err(TrackError::ParallelSingular { .. } | TrackError::NotConverged { .. })
                    if closure_det(&params, phi10, &a.r).abs() < 0.2 =>
                {
                    continue
                }
                Err(e) => panic!("phi10 {phi10:?}, 0.01 rad from {}: {e}", a.r),
            };
            let err = angle_between(&t.r, &a.r);
            let truth = true_residual(&params, phi10, &t.r);
            // Both engines pin the attitude to about their residual over |det J|.
            let det_j = closure_det(&params, phi10, &a.r).abs();
            assert!(
                err < 1e-12_f64.max(2.0 * t.error).max(1e-15 / det_j),
                "phi10 {phi10:?}: tracked {} is {err:e} rad from the reference's {}",
                t.r,
                a.r
            );
            assert!(
                truth <= generated::TRACK_RESIDUAL_TOLERANCE && (truth - t.residual).abs() < 1e-15,
                "phi10 {phi10:?}: reported residual {:e}, true residual {truth:e}",
                t.residual
            );
            worst_err = worst_err.max(err);
            worst_res = worst_res.max(truth);
            tracked_count += 1;
        }
    }
    println!(
        "huge angles: {tracked_count} assemblies tracked, worst {worst_err:.1e} rad from the \
         reference, worst true residual {worst_res:.1e}"
    );
    assert!(
        tracked_count > 100,
        "only {tracked_count} assemblies tracked"
    );
}

/// Beyond the bound of the exact reduction the tracker refuses, naming the angles' size;
/// before, 1e15 and f64::MAX gave Ok results 1.5e-2 to 3.6e-2 rad off.
#[test]
fn actuated_angles_beyond_the_reduction_bound_are_refused() {
    use generated::TRACK_PHI10_BOUND;
    let id = Matrix3::identity();
    for phi10 in [
        [1e15, -0.7, -0.8],
        [f64::MAX, 0.0, 0.0],
        [0.0, -f64::MAX, 1.0],
        [TRACK_PHI10_BOUND * 1.000_001, 0.0, 0.0],
        [0.8 * TRACK_PHI10_BOUND, 0.8 * TRACK_PHI10_BOUND, 0.0],
    ] {
        match generated::direct_kinematics_track(phi10, &id) {
            Err(TrackError::AngleOutOfRange { norm }) => {
                assert!(norm > TRACK_PHI10_BOUND, "{phi10:?}: norm {norm:e}");
                let message = TrackError::AngleOutOfRange { norm }.to_string();
                assert!(message.contains("too large"), "{message}");
            }
            other => panic!("phi10 {phi10:?}: {other:?}"),
        }
    }
    // At the bound the angles are accepted (and the result is that of the reference).
    let phi10 = [TRACK_PHI10_BOUND, -0.7, 0.0].map(|x: f64| x / 1.000_000_1);
    let r = match reference::direct_kinematics(&RobotParams::agile_wrist(), phi10, None) {
        Ok(list) => list[0].r,
        Err(e) => panic!("{e}"),
    };
    let t = generated::direct_kinematics_track(phi10, &r).expect("within the bound");
    assert!(angle_between(&t.r, &r) < 1e-12);
}

/// At a self-motion of the Agile Wrist (the continuum the reference reports for these
/// actuated angles), tracking from a member closes the legs but the Jacobian is singular:
/// the error names the parallel singularity, not a failure to converge.
#[test]
fn at_a_self_motion_the_tracker_names_the_parallel_singularity() {
    let params = RobotParams::agile_wrist();
    let phi10 = [-2.356194490192345, 2.356194490192345, 0.2617993877991496];
    let member = match reference::direct_kinematics(&params, phi10, None) {
        Err(reference::DirectError::Continuum {
            self_motion: Some(m),
        }) => m,
        other => panic!("expected a continuum: {other:?}"),
    };
    let r = member.member.to_rotation_matrix().matrix().transpose();
    let mut rng = Rng::new(0x5e1f);
    for guess in [
        r,
        perturbed(&mut rng, &r, 1e-9),
        perturbed(&mut rng, &r, 1e-6),
    ] {
        match generated::direct_kinematics_track(phi10, &guess) {
            Err(TrackError::ParallelSingular { det_j }) => {
                assert!(det_j.is_nan() || det_j.abs() < 1e-7, "det J {det_j:e}");
            }
            other => panic!("guess {guess}: {other:?}"),
        }
    }
}
