//! Hostile probe (issue 16 follow-up): the generated code of the non-orthogonal wrist against
//! the reference at states whose reach margin is exactly 0.0 or within a few ulps of it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use agile_wrist::generated::row_major;
use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference;
use agile_wrist::RobotParams;
use custom_robot::{robot, ROBOT_TOML};

// The tests' seeded generator of the workspace (`rand`'s `StdRng`).
use agile_wrist_conformance::random::Rng;

#[test]
#[ignore = "slow hostile probe (issue 16 follow-up); run with --ignored"]
fn reach_margin_zero_gives_finite_angles_and_the_same_decision() {
    let params = RobotParams::from_toml_str(ROBOT_TOML).expect("robot.toml");
    let mut rng = Rng::new(0x5eed);
    let (mut zeros, mut probes, mut bad) = (0, 0, 0);
    for _ in 0..3000 {
        let d = rng.triple(1.0);
        let margin = |s: f64| {
            let r = euler_to_rotation(d.map(|x| s * x));
            let out = robot::inverse_kinematics(&row_major(&r));
            out.reach.iter().copied().fold(f64::INFINITY, f64::min)
        };
        let Some(k) = (1..=150).find(|&k| margin(0.02 * k as f64) < 0.0) else {
            continue;
        };
        let (mut lo, mut hi) = (0.02 * (k - 1) as f64, 0.02 * k as f64);
        if margin(lo) < 0.0 {
            continue;
        }
        while hi - lo > 4.0 * f64::EPSILON * hi {
            let mid = 0.5 * (lo + hi);
            if margin(mid) < 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let mut s = lo;
        for _ in 0..40 {
            s = s.next_down();
        }
        for _ in 0..80 {
            s = s.next_up();
            let r = euler_to_rotation(d.map(|x| s * x));
            let out = robot::inverse_kinematics(&row_major(&r));
            let m = out.reach.iter().copied().fold(f64::INFINITY, f64::min);
            if m.abs() > 1e-15 {
                continue;
            }
            probes += 1;
            if m == 0.0 {
                zeros += 1;
            }
            let gen_ok = agile_wrist::validity::check_reach(&out.reach, &out.rho_sq).is_ok();
            let finite = out
                .phi10
                .iter()
                .chain(&out.phi21)
                .chain(&out.phi32)
                .all(|x| x.is_finite());
            let refr = reference::inverse_kinematics(&params, &r);
            if gen_ok && !finite {
                println!(
                    "NaN inside accepted: s {s:e} d {d:?} reach {:?} {out:?}",
                    out.reach
                );
                bad += 1;
            }
            if gen_ok != refr.is_ok() {
                println!(
                    "DECISION: gen {gen_ok} ref {:?} reach {:?}",
                    refr.as_ref().err(),
                    out.reach
                );
                bad += 1;
            }
            if let (true, Ok(p)) = (gen_ok && finite, &refr) {
                let a = p.angles();
                let diff = a
                    .phi10
                    .iter()
                    .zip(&out.phi10)
                    .map(|(x, y)| {
                        let d = (x - y).rem_euclid(std::f64::consts::TAU);
                        d.min(std::f64::consts::TAU - d)
                    })
                    .fold(0.0_f64, f64::max);
                if diff > 1e-6 {
                    println!("phi10 differ by {diff:e} at margin {m:e}");
                    bad += 1;
                }
            }
        }
    }
    println!("{probes} probes within 1e-15 of the boundary, {zeros} at exactly 0.0, {bad} bad");
    assert_eq!(bad, 0);
}
