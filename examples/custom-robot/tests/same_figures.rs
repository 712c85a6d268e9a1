//! Both engines decide on the same numbers: the reference computes the validity figures of a
//! leg (reach = rho^2 - D^2, rho^2, det Z) by the generated code's formulas, in the same order
//! and from the same constants, so they are bit-identical; det K (from each engine's own
//! axes) agrees to rounding. The decision is the one `validity::check` of both engines, so
//! the verdicts agree except where the parallel figure lies within rounding of its threshold.

use agile_wrist::error::PARALLEL_SINGULARITY_TOLERANCE;
use agile_wrist::generated::row_major;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::validity::{check, Validity};
use agile_wrist::{PlatformMotion, RobotParams};
use custom_robot::{robot, ROBOT_TOML};

fn params() -> RobotParams {
    RobotParams::from_toml_str(ROBOT_TOML).expect("robot.toml is valid")
}

// The tests' seeded generator of the workspace (`rand`'s `StdRng`).
use agile_wrist_conformance::random::Rng;

fn generated_validity(m: &PlatformMotion) -> Validity {
    let v = robot::inverse_dynamics_complete(&row_major(&m.r), &m.w.into(), &m.e.into()).validity;
    Validity {
        reach: v.reach,
        rho_sq: v.rho_sq,
        det_z: v.det_z,
        det_k: v.det_k,
    }
}

/// The reference's figures at `m` (the position figures exist for every orientation).
fn reference_figures(params: &RobotParams, m: &PlatformMotion) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let f = agile_wrist::Leg::ALL.map(|leg| reference::positions::reach_figures(params, &m.r, leg));
    (f.map(|x| x.reach), f.map(|x| x.rho_sq), f.map(|x| x.det_z))
}

#[test]
fn reach_figures_are_bit_identical_in_both_engines() {
    let params = params();
    let mut rng = Rng::new(11);
    for _ in 0..100_000 {
        let a = [
            rng.uniform(-3.2, 3.2),
            rng.uniform(-1.6, 1.6),
            rng.uniform(-3.2, 3.2),
        ];
        let m = PlatformMotion::from_euler(a, [0.4, -0.3, 0.2], [1.0, 2.0, -3.0]);
        let g = generated_validity(&m);
        let (reach, rho_sq, det_z) = reference_figures(&params, &m);
        for i in 0..3 {
            assert_eq!(
                reach[i].to_bits(),
                g.reach[i].to_bits(),
                "reach[{i}] at {a:?}"
            );
            assert_eq!(
                rho_sq[i].to_bits(),
                g.rho_sq[i].to_bits(),
                "rho_sq[{i}] at {a:?}"
            );
            if reach[i] >= 0.0 {
                assert_eq!(
                    det_z[i].to_bits(),
                    g.det_z[i].to_bits(),
                    "det_z[{i}] at {a:?}"
                );
            }
        }
    }
}

/// Along seeded rays of Euler angles from the home pose, bisect to where the reference's
/// verdict first changes (an unreachable leg, the thin leg-singular band or a parallel
/// singularity), then probe from 1e-16 to 1e-6 rad on both sides: the verdict of the
/// reference and of `check` on the generated figures must be the same, unless the parallel
/// figure `|det K det Z_A det Z_B det Z_C|` lies within a relative 1e-9 of its threshold
/// (det K comes from each engine's own axes, so it agrees only to rounding).
#[test]
fn verdicts_agree_at_every_probe_near_the_boundaries() {
    let params = params();
    let verdicts = |a: [f64; 3]| {
        let m = PlatformMotion::from_euler(a, [0.4, -0.3, 0.2], [1.0, 2.0, -3.0]);
        let g = generated_validity(&m);
        let scaled = (g.det_k * g.det_z[0] * g.det_z[1] * g.det_z[2]).abs();
        let tie =
            (scaled - PARALLEL_SINGULARITY_TOLERANCE).abs() < 1e-9 * PARALLEL_SINGULARITY_TOLERANCE;
        let reference = reference::inverse_dynamics(&params, &m, DynamicModel::Complete).err();
        (check(&g).err(), reference, tie)
    };
    let mut rng = Rng::new(23);
    let (mut probes, mut ties, mut errors) = (0, 0, 0);
    for _ in 0..300 {
        let d = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let at = |s: f64| d.map(|x| s * x);
        let (mut lo, mut hi) = (0.0, 6.0);
        if verdicts(at(hi)).1.is_none() {
            continue;
        }
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if verdicts(at(mid)).1.is_none() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        for k in 0..=40 {
            let delta = 1e-16 * 1.5f64.powi(k);
            for s in [lo - delta, hi + delta, lo, hi] {
                let (g, r, tie) = verdicts(at(s));
                probes += 1;
                errors += usize::from(r.is_some());
                if tie {
                    ties += 1;
                    continue;
                }
                assert_eq!(g, r, "Euler angles {:?}", at(s));
            }
        }
    }
    println!("{probes} probes, {errors} errors, {ties} within the parallel band");
    assert!(
        probes > 5_000 && errors > 2_000,
        "{probes} probes, {errors} errors"
    );
}
