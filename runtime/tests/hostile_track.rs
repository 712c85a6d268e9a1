//! Hostile probes of the tracker (issue 16 follow-up): angles near the bound 1e8, huge
//! negative, subnormal, NaN, infinities; honest residuals against an exact reduction.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use agile_wrist::generated::{self, direct_kinematics_track, TrackError};
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::direct::closure_residuals;
use agile_wrist::{ModelError, RobotParams};

/// x mod 2 pi, exactly enough: with 2 pi split into three doubles (TwoProd-free, using f64
/// products of a 26-bit k only).
fn reduce(x: f64) -> f64 {
    let p1 = f64::from_bits(std::f64::consts::TAU.to_bits() & !((1u64 << 27) - 1));
    let rest = std::f64::consts::TAU - p1; // exact (Sterbenz)
    let p2 = f64::from_bits(rest.to_bits() & !((1u64 << 27) - 1));
    let p3 = 2.4492935982947064e-16 + (rest - p2); // tail of 2 pi beyond TAU is 2.449e-16
    let k = (x / std::f64::consts::TAU).round();
    // split k into 26-bit halves so that k * p1, k * p2 are exact
    let kh = f64::from_bits(k.to_bits() & !((1u64 << 27) - 1));
    let kl = k - kh;
    ((((x - kh * p1) - kl * p1) - kh * p2) - kl * p2) - k * p3
}

#[test]
#[ignore = "slow hostile probe (issue 16 follow-up); run with --ignored"]
fn tracker_at_huge_and_odd_angles() {
    let params = RobotParams::agile_wrist();
    let r = euler_to_rotation([0.1, -0.05, 0.2]);
    let phi = generated::inverse_kinematics(&r).unwrap().phi10;
    let mut worst = 0.0_f64;
    let mut problems = 0;
    for &(scale_turns, label) in &[
        (1.0e6, "1e6 turns"),
        (1.5e7, "1.5e7 turns"),
        (1.59e7, "1.59e7 turns (~1e8 rad)"),
        (-1.59e7, "-1.59e7 turns"),
    ] {
        for j in 0..200 {
            let k = (scale_turns + f64::from(j)).round();
            let big = [
                phi[0] + k * std::f64::consts::TAU,
                phi[1] - 3.0 * std::f64::consts::TAU,
                phi[2],
            ];
            let reduced = [reduce(big[0]), big[1], big[2]];
            match direct_kinematics_track(big, &r) {
                Ok(t) => {
                    let honest = closure_residuals(&params, reduced, &t.r).amax();
                    worst = worst.max(honest);
                    if honest > 1e-10 || (honest - t.residual).abs() > 1e-13 {
                        println!(
                            "{label}: phi {big:?}: reported residual {:.2e}, honest {honest:.2e}",
                            t.residual
                        );
                        problems += 1;
                    }
                }
                Err(TrackError::AngleOutOfRange { norm }) => {
                    if norm <= 1e8 {
                        println!("{label}: refused below the bound: {norm}");
                        problems += 1;
                    }
                }
                Err(e) => {
                    println!("{label}: {big:?}: {e}");
                    problems += 1;
                }
            }
        }
    }
    println!("worst honest residual {worst:e}");
    assert_eq!(problems, 0);
    for phi0 in [
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        1e8,
        1e8 + 1.0,
        99_999_999.99,
        -1e8,
        1.3e154,
        1e300,
        f64::MAX,
        -f64::MAX,
    ] {
        let res = direct_kinematics_track([phi0, phi[1], phi[2]], &r);
        println!("phi0 = {phi0:e}: {res:?}");
        // Never Ok with a dishonest residual, never a non-finite number inside Ok.
        if let Ok(t) = res {
            let honest = closure_residuals(&params, [reduce(phi0), phi[1], phi[2]], &t.r).amax();
            assert!(
                honest <= 1e-10 && t.r.iter().all(|x| x.is_finite()),
                "phi0 {phi0:e}"
            );
        }
        if phi0.is_nan() || phi0.is_infinite() {
            assert_eq!(
                res,
                Err(TrackError::Input(ModelError::NonFinite { input: "phi10" }))
            );
        }
        if phi0.is_finite() && phi0.abs() > 1.0000001e8 {
            assert!(
                matches!(res, Err(TrackError::AngleOutOfRange { .. })),
                "phi0 {phi0:e}"
            );
        }
    }
    // The tracker with subnormal and f64::MAX entries in the guess.
    let mut g = r;
    g[(0, 1)] += 5e-324;
    println!(
        "guess + subnormal: {:?}",
        direct_kinematics_track(phi, &g).map(|t| t.residual)
    );
}

/// The f32 tracker does not reduce the angles (documented: keep them within 2 pi), yet its
/// validity figure `phi10_range` is the f64 one (|phi10|^2 / 1e16): at phi10_A + 10 turns the
/// result is 0.5 off with phi10_range 3.9e-13 ("exact"), at 100 turns it is NaN with
/// phi10_range 3.9e-11. Expected: a figure above 1 whenever the f32 result is not that of the
/// reduced angles (or the angles reduced in f32 too).
#[cfg(feature = "f32")]
#[test]
#[ignore = "issue 16 follow-up: the f32 tracker's phi10_range says exact for angles it does not reduce (wrong R, NaN beyond a few turns)"]
fn f32_tracker_flags_angles_it_cannot_reduce() {
    use agile_wrist_generated::f32 as g32;
    let r = euler_to_rotation([0.1, -0.05, 0.2]);
    let phi = generated::inverse_kinematics(&r).unwrap().phi10;
    let guess: [f32; 9] = std::array::from_fn(|k| r[(k / 3, k % 3)] as f32);
    for turns in [0.0, 1.0, 2.0, 5.0, 10.0, 100.0, 1000.0, 1e4, 1e5] {
        let p: [f32; 3] = [
            (phi[0] + turns * std::f64::consts::TAU) as f32,
            phi[1] as f32,
            phi[2] as f32,
        ];
        let t = g32::direct_kinematics_track(&p, &guess);
        // NaN counts as off.
        let off =
            t.r.iter()
                .zip(guess.iter())
                .any(|(a, b)| (a - b).abs().is_nan() || (a - b).abs() > 1e-3);
        println!(
            "f32, phi0 + {turns} turns: residual {:?}, off {off}, phi10_range {:e}",
            t.residual, t.phi10_range
        );
        assert!(
            !off || t.phi10_range > 1.0,
            "phi0 + {turns} turns: R off by more than 1e-3 (or NaN), phi10_range {:e}",
            t.phi10_range
        );
    }
}

/// At a self-motion and 1e-9 .. 1e-5 rad from it, started at the reference's member, the
/// tracker never returns Ok with a well-conditioned claim: it names the parallel singularity
/// (or, off the continuum, converges to an assembly with |det J| reported).
#[test]
fn tracker_at_and_near_a_self_motion() {
    use agile_wrist::reference::{direct_kinematics, DirectError};
    let phi = [-2.356194490192345, 2.356194490192345, 0.2617993877991496];
    let Err(DirectError::Continuum {
        self_motion: Some(m),
    }) = direct_kinematics(&RobotParams::agile_wrist(), phi, None)
    else {
        panic!("the issue's self-motion is a continuum");
    };
    let guess = m.member.to_rotation_matrix().matrix().transpose();
    for eps in [0.0, 1e-12, 1e-9, 1e-7, 1e-5] {
        let p = [phi[0] + eps, phi[1] - eps, phi[2] + eps];
        let res = direct_kinematics_track(p, &guess);
        println!("eps {eps:e}: {res:?}");
        if eps == 0.0 {
            assert!(
                matches!(res, Err(TrackError::ParallelSingular { .. })),
                "at the self-motion: {res:?}"
            );
        }
        if let Ok(t) = res {
            assert!(
                t.det_j.abs() >= 1e-12 && t.residual <= 1e-10,
                "eps {eps:e}: {t:?}"
            );
        }
    }
}
