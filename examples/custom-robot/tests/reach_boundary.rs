//! At the reach boundary of this (non-orthogonal) wrist, where a leg's reach margin
//! rho^2 - D^2 is exactly 0.0, the generated inverse kinematics gives finite angles, the
//! reference's, whenever `validity::check_reach` accepts its figures: the decision and the
//! numbers of both engines are the same (the hostile tester found NaN for phi10 and phi32 of
//! that leg inside an accepted result at 219 of 30,000 such probes).

use agile_wrist::generated::row_major;
use agile_wrist::reference;
use agile_wrist::validity::check_reach;
use agile_wrist::RobotParams;
use custom_robot::{robot, robot_libm, ROBOT_TOML};
use nalgebra::{Matrix3, Rotation3, Unit};

// The tests' seeded generator of the workspace (`rand`'s `StdRng`).
use agile_wrist_conformance::random::Rng;

/// Seeded rays from random reachable orientations; each is bisected to adjacent floats.
const PROBES: usize = 3000;

/// The orientation `r0` turned by `t` rad about `axis` (T0 components).
fn along(r0: &Matrix3<f64>, axis: &Unit<nalgebra::Vector3<f64>>, t: f64) -> Matrix3<f64> {
    // R = a_P0 maps T0 to platform components: turning the platform by Q (active, T0) gives
    // R Q^T.
    r0 * Rotation3::from_axis_angle(axis, t).matrix().transpose()
}

/// `true` when the generated figures pass the reach check at `r`.
fn reachable(r: &Matrix3<f64>) -> bool {
    let out = robot::inverse_kinematics(&row_major(r));
    check_reach(&out.reach, &out.rho_sq).is_ok()
}

/// The difference of two angles \[rad\], wrapped to [0, pi].
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

#[test]
fn generated_inverse_kinematics_is_finite_where_the_reach_margin_is_zero_seeded() {
    let params = RobotParams::from_toml_str(ROBOT_TOML).expect("robot.toml is valid");
    let mut rng = Rng::new(0x2eac_b0d5);
    let (mut boundary, mut exact_zero) = (0, 0);
    for probe in 0..PROBES {
        // A random reachable start within 0.5 rad of home, a random direction.
        let start = nalgebra::Vector3::from(rng.triple(0.5));
        let r0 = *Rotation3::new(start).matrix();
        let axis = Unit::new_normalize(rng.direction());
        if !reachable(&r0) {
            continue;
        }
        // March out until the check fails, then bisect to adjacent angles.
        let Some(mut hi) = (1..=40)
            .map(|k| 0.1 * f64::from(k))
            .find(|&t| !reachable(&along(&r0, &axis, t)))
        else {
            continue;
        };
        let mut lo = hi - 0.1;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if reachable(&along(&r0, &axis, mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        boundary += 1;
        let r = along(&r0, &axis, lo);
        for (engine, out) in [
            ("std", robot::inverse_kinematics(&row_major(&r))),
            ("libm", {
                // The same struct, from the libm build of the same code.
                let o = robot_libm::inverse_kinematics(&row_major(&r));
                robot::InverseKinematics {
                    phi10: o.phi10,
                    phi21: o.phi21,
                    phi32: o.phi32,
                    reach: o.reach,
                    rho_sq: o.rho_sq,
                }
            }),
        ] {
            assert!(
                check_reach(&out.reach, &out.rho_sq).is_ok(),
                "{engine}: probe {probe}"
            );
            if engine == "std" && out.reach.contains(&0.0) {
                exact_zero += 1;
            }
            let reference = reference::inverse_kinematics(&params, &r).unwrap_or_else(|e| {
                panic!(
                    "probe {probe}: generated accepted, reference {e:?}; reach {:?}",
                    out.reach
                )
            });
            let want = reference.angles();
            for (name, got, want) in [
                ("phi10", out.phi10, want.phi10),
                ("phi21", out.phi21, want.phi21),
                ("phi32", out.phi32, want.phi32),
            ] {
                for leg in 0..3 {
                    assert!(
                        got[leg].is_finite() && angle_gap(got[leg], want[leg]) < 1e-6,
                        "{engine} probe {probe}: {name}[{leg}] generated {}, reference {}; \
                         reach {:?}, rho_sq {:?}, R {r:?}",
                        got[leg],
                        want[leg],
                        out.reach,
                        out.rho_sq
                    );
                }
            }
        }
    }
    assert!(
        boundary > PROBES / 2,
        "only {boundary} rays reached the boundary"
    );
    // The case of the report must occur, or the test proves nothing.
    assert!(
        exact_zero > 0,
        "no probe with a reach margin of exactly 0.0 in {boundary}"
    );
    eprintln!("{boundary} boundary probes, {exact_zero} with a margin of exactly 0.0");
}
