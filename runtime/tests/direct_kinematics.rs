//! Direct kinematics (docs/model.md section 11), checked against the inverse kinematics and
//! against an independent solver.
//!
//! - Round trip: for random reachable orientations R of both robots, the actuated angles of
//!   the inverse kinematics give back a set of assemblies that contains R.
//! - Every returned assembly closes all three legs, and the inverse kinematics with its
//!   reported working modes gives back the actuated angles; the chain rebuilt from its joint
//!   angles (test code only) equals `a_3P R`.
//! - Completeness: the number of assemblies agrees, at a few actuated angles per robot, with
//!   a count made without the elimination: damped Newton (Levenberg-Marquardt) from thousands
//!   of random attitudes, the converged solutions clustered.
//!
//! Number of poses: 10,000 per robot in release builds (`cargo test --release`), 500 in debug
//! builds: the unoptimised solver takes 5 to 20 ms a call (nalgebra's Schur decomposition
//! without optimisation), so 40,000 calls would take several minutes.

mod common;

use agile_wrist::platform::ry;
use agile_wrist::reference::direct::{SelfMotion, SELF_MOTION_RESIDUAL};
use agile_wrist::reference::{direct_kinematics, inverse_kinematics, Assembly, DirectError};
use agile_wrist::RobotParams;
use common::{a_10, a_3p, leg_chain, max_abs_diff, robots, wrap, Rng, Worst};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

/// Random poses per robot for the round trip.
const POSES: usize = if cfg!(debug_assertions) {
    1_000
} else {
    10_000
};

/// Tolerance of the round trip: rotation angle between R and the nearest assembly \[rad\].
const ROUND_TRIP_TOLERANCE: f64 = 1e-9;

/// Random starting attitudes of the independent multi-start count.
const STARTS: usize = 2_000;

/// The rotation angle between two orientations (passive matrices), accurate near zero:
/// `2 asin(|R1 - R2|_F / sqrt(8))`.
fn angle_between(r1: &Matrix3<f64>, r2: &Matrix3<f64>) -> f64 {
    2.0 * ((r1 - r2).norm() / 8.0_f64.sqrt()).min(1.0).asin()
}

/// Closure residuals `z2_i . z3_i - cos(gamma)` computed here from the chain of model section
/// 3: z2 = row 3 of `ry(beta) a_10`, z3 = row 3 of `a_3P R`.
fn closure(params: &RobotParams, phi10: [f64; 3], r: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::from_fn(|i, _| {
        let z2 = (ry(params.beta) * a_10(params, i, phi10[i]))
            .row(2)
            .transpose();
        let z3 = (a_3p(params, i) * r).row(2).transpose();
        z2.dot(&z3) - params.gamma.cos()
    })
}

/// Random orientations reachable by the robot's own working modes, with their actuated angles.
fn reachable_poses(params: &RobotParams, seed: u64, n: usize) -> Vec<(Matrix3<f64>, [f64; 3])> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let r = rng.rotation();
        if let Ok(pos) = inverse_kinematics(params, &r) {
            out.push((r, pos.angles().phi10));
        }
    }
    out
}

/// `|det [z2_i x z3_i]|`: the parallel-singularity figure of docs/model.md section 12 at R.
fn parallel_figure(params: &RobotParams, phi10: [f64; 3], r: &Matrix3<f64>) -> f64 {
    let rows: Vec<_> = (0..3)
        .map(|i| {
            let z2 = (ry(params.beta) * a_10(params, i, phi10[i]))
                .row(2)
                .transpose();
            let z3 = (a_3p(params, i) * r).row(2).transpose();
            z2.cross(&z3).transpose()
        })
        .collect();
    Matrix3::from_rows(&rows).determinant().abs()
}

#[test]
fn direct_kinematics_of_inverse_kinematics_contains_the_pose() {
    for (name, params) in robots() {
        let mut worst = Worst::new(format!(
            "{name}: angle from R to its nearest assembly [rad]"
        ));
        let mut worst_near = Worst::new(format!("{name}: same, with near = R [rad]"));
        let mut counts = [0usize; 17];
        let start = std::time::Instant::now();
        for (k, (r, phi10)) in reachable_poses(&params, 0xd12e_c700, POSES)
            .iter()
            .enumerate()
        {
            let state = format!(
                "pose {k}, phi10 = {phi10:?}, parallel figure {:.1e}",
                parallel_figure(&params, *phi10, r)
            );
            let all = direct_kinematics(&params, *phi10, None)
                .unwrap_or_else(|e| panic!("{name}: direct kinematics failed at {state}: {e}"));
            counts[all.len()] += 1;
            let nearest = all
                .iter()
                .map(|a| angle_between(&a.r, r))
                .fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= ROUND_TRIP_TOLERANCE,
                "{name}: no assembly within {ROUND_TRIP_TOLERANCE:e} rad of R at {state}: \
                 nearest {nearest:.3e}, R = {r:?}"
            );
            worst.record(nearest, &state);

            // With the pose itself as `near`, it comes first.
            let q = UnitQuaternion::from_matrix(&r.transpose());
            let sorted = direct_kinematics(&params, *phi10, Some(&q)).expect("succeeded above");
            assert_eq!(
                sorted.len(),
                all.len(),
                "{name}: count depends on near at {state}"
            );
            let first = angle_between(&sorted[0].r, r);
            assert!(
                first <= ROUND_TRIP_TOLERANCE,
                "{name}: the first assembly is {first:.3e} rad from near = R at {state}"
            );
            worst_near.record(first, &state);
        }
        worst.report();
        worst_near.report();
        println!(
            "{name}: {POSES} poses in {:.2?}; poses by number of assemblies {:?}",
            start.elapsed(),
            counts
                .iter()
                .enumerate()
                .filter(|(_, c)| **c > 0)
                .collect::<Vec<_>>()
        );
    }
}

/// Checks one assembly of `phi10`: closure, attitude conventions, modes and joint angles.
fn check_assembly(name: &str, params: &RobotParams, phi10: [f64; 3], a: &Assembly, state: &str) {
    let f = closure(params, phi10, &a.r).amax();
    assert!(f <= 1e-12, "{name}: closure residual {f:.3e} at {state}");
    assert!(
        (a.residual - f).abs() <= 1e-15,
        "{name}: reported residual {:.3e}, recomputed {f:.3e} at {state}",
        a.residual
    );
    assert!(a.attitude.w >= 0.0, "{name}: qw < 0 at {state}");
    let rot_t = a.attitude.to_rotation_matrix().matrix().transpose();
    assert!(
        max_abs_diff(&rot_t, &a.r) <= 1e-15,
        "{name}: R != rot(q)^T at {state}"
    );
    let Ok(joints) = &a.joints else {
        // Only a leg with its platform axis on its actuator axis has no inverse kinematics.
        return;
    };
    let mut with_modes = params.clone();
    with_modes.modes = joints.modes;
    let pos = inverse_kinematics(&with_modes, &a.r).expect("the assembly's own modes reach R");
    for i in 0..3 {
        let err = wrap(pos.legs[i].phi10 - phi10[i]).abs();
        assert!(
            err <= 1e-9,
            "{name}: modes {:?} give phi10 {:?}, want {phi10:?} (error {err:.3e}) at {state}",
            joints.modes,
            pos.angles().phi10
        );
        assert!(
            joints.phi10_error >= err - 1e-15,
            "{name}: phi10_error {:e} < {err:e} at {state}",
            joints.phi10_error
        );
        // The chain rebuilt from the reported angles closes.
        let l = &joints.positions.legs[i];
        let [_, _, a30] = leg_chain(params, i, [l.phi10, l.phi21, l.phi32]);
        let err = max_abs_diff(&a30, &(a_3p(params, i) * a.r));
        assert!(
            err <= 1e-12,
            "{name}: leg {i} chain does not close ({err:.3e}) at {state}"
        );
    }
    assert_eq!(
        joints.positions, pos,
        "{name}: reported joints differ at {state}"
    );
}

#[test]
fn every_assembly_closes_and_its_modes_reproduce_phi10() {
    for (name, params) in robots() {
        let mut rng = Rng::new(0xa55e_b1e5);
        let mut checked = [0usize; 2];
        for k in 0..300 {
            // Actuated angles both from reachable poses and uniformly at random.
            let phi10 = if k % 2 == 0 {
                reachable_poses(&params, rng.next_u64(), 1)[0].1
            } else {
                rng.triple(std::f64::consts::PI)
            };
            let all = direct_kinematics(&params, phi10, None).expect("regular actuated angles");
            for (j, a) in all.iter().enumerate() {
                check_assembly(name, &params, phi10, a, &format!("phi10 {phi10:?}, #{j}"));
                checked[usize::from(a.joints.is_ok())] += 1;
            }
            for w in all.windows(2) {
                assert!(
                    w[0].distance <= w[1].distance,
                    "{name}: not sorted at {phi10:?}"
                );
            }
            for a in &all {
                let d = UnitQuaternion::identity().angle_to(&a.attitude);
                assert!((a.distance - d).abs() < 1e-15, "{name}: distance to home");
            }
        }
        println!(
            "{name}: {} assemblies checked with joints, {} with a leg singular at position level",
            checked[1], checked[0]
        );
    }
}

/// The closure equations for fixed actuated angles, for the multi-start solver: elbow axes
/// z2_i (T0) and platform joint axes v_i (platform components, row 3 of a_3P), built here from
/// the chain of model section 3.
struct Closure {
    z2: [Vector3<f64>; 3],
    v: [Vector3<f64>; 3],
    cos_gamma: f64,
}

impl Closure {
    fn new(params: &RobotParams, phi10: [f64; 3]) -> Self {
        Self {
            z2: [0, 1, 2].map(|i| {
                (ry(params.beta) * a_10(params, i, phi10[i]))
                    .row(2)
                    .transpose()
            }),
            v: [0, 1, 2].map(|i| a_3p(params, i).row(2).transpose()),
            cos_gamma: params.gamma.cos(),
        }
    }

    /// `z2_i . (R^T v_i) - cos(gamma)`.
    fn residuals(&self, r: &Matrix3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.z2[i].dot(&r.tr_mul(&self.v[i])) - self.cos_gamma)
    }

    /// Levenberg-Marquardt from the orientation `r0` over right increments `R <- R rot(d)`.
    /// Returns the orientation if the residual falls below 1e-13.
    ///
    /// Jacobian: `(R rot(d))^T v_i = rot(d)^T z3_i = z3_i - d x z3_i` to first order, so
    /// `df_i = -z2_i . (d x z3_i) = (z2_i x z3_i) . d`.
    fn solve_from(&self, r0: Matrix3<f64>) -> Option<Matrix3<f64>> {
        let turn = |r: &Matrix3<f64>, d: &Vector3<f64>| r * Rotation3::new(*d).matrix();
        let mut r = r0;
        let mut fr = self.residuals(&r);
        let mut lambda = 1e-2;
        for _ in 0..200 {
            if fr.amax() < 1e-13 {
                return Some(r);
            }
            let rows = [0, 1, 2].map(|i| self.z2[i].cross(&r.tr_mul(&self.v[i])).transpose());
            let jac = Matrix3::from_rows(&rows);
            let jtj = jac.transpose() * jac;
            let a = jtj + Matrix3::from_diagonal(&jtj.diagonal()) * lambda;
            let step = a.lu().solve(&(-jac.transpose() * fr))?;
            let trial = turn(&r, &step);
            let ft = self.residuals(&trial);
            if ft.norm() < fr.norm() {
                (r, fr) = (trial, ft);
                lambda = (lambda / 4.0).max(1e-12);
            } else {
                lambda *= 3.0;
                if lambda > 1e12 {
                    return None;
                }
            }
        }
        None
    }
}

/// The distinct solutions found by [`Closure::solve_from`] from `STARTS` random orientations.
fn multistart_count(params: &RobotParams, phi10: [f64; 3], seed: u64) -> Vec<Matrix3<f64>> {
    let closure = Closure::new(params, phi10);
    let mut rng = Rng::new(seed);
    let mut found: Vec<Matrix3<f64>> = Vec::new();
    for _ in 0..STARTS {
        if let Some(r) = closure.solve_from(rng.rotation()) {
            if found.iter().all(|s| angle_between(s, &r) > 1e-6) {
                found.push(r);
            }
        }
    }
    found
}

#[test]
fn assembly_count_agrees_with_multistart_newton() {
    for (name, params) in robots() {
        let mut cases: Vec<[f64; 3]> = reachable_poses(&params, 0xc00e, 3)
            .into_iter()
            .map(|(_, phi10)| phi10)
            .collect();
        cases.push(
            inverse_kinematics(&params, &Matrix3::identity())
                .unwrap()
                .angles()
                .phi10,
        );
        cases.push([0.3, -2.0, 1.2]);
        for (k, phi10) in cases.into_iter().enumerate() {
            let direct = direct_kinematics(&params, phi10, None).expect("regular actuated angles");
            let multi = multistart_count(&params, phi10, 0x57a7 + k as u64);
            println!(
                "{name}, phi10 = {phi10:?}: direct kinematics {} assemblies, multi-start {}",
                direct.len(),
                multi.len()
            );
            assert_eq!(
                direct.len(),
                multi.len(),
                "{name}: counts differ at phi10 = {phi10:?}"
            );
            for r in &multi {
                let nearest = direct
                    .iter()
                    .map(|a| angle_between(&a.r, r))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 1e-9,
                    "{name}: multi-start solution {r:?} missing at phi10 = {phi10:?} ({nearest:.3e})"
                );
            }
        }
    }
}

/// A wrist with beta != gamma (the non-orthogonal wrist with gamma = 60 degrees): it has no
/// assembly that exists for every phi10 (model docs of `direct`), so some actuated angles admit
/// none. The empty list, and the counts, are checked against the multi-start solver.
#[test]
fn counts_agree_with_multistart_newton_when_beta_differs_from_gamma() {
    let mut params = RobotParams::non_orthogonal_wrist();
    params.gamma = 60.0_f64.to_radians();
    let mut rng = Rng::new(0xbe7a);
    let mut by_count = std::collections::BTreeMap::new();
    for _ in 0..400 {
        let phi10 = rng.triple(std::f64::consts::PI);
        let n = direct_kinematics(&params, phi10, None)
            .expect("regular")
            .len();
        by_count.entry(n).or_insert(phi10);
    }
    println!("beta != gamma: actuated angles by number of assemblies {by_count:?}");
    assert!(
        by_count.contains_key(&0),
        "no actuated angles without assembly found"
    );
    for (k, (&n, &phi10)) in by_count.iter().enumerate() {
        let multi = multistart_count(&params, phi10, 0xbe + k as u64);
        assert_eq!(n, multi.len(), "counts differ at phi10 = {phi10:?}");
    }
}

#[test]
fn non_finite_inputs_are_reported_by_name() {
    let params = RobotParams::agile_wrist();
    assert_eq!(
        direct_kinematics(&params, [0.0, f64::NAN, 0.0], None),
        Err(DirectError::NonFinite { input: "phi10" })
    );
    assert_eq!(
        direct_kinematics(&params, [f64::INFINITY, 0.0, 0.0], None),
        Err(DirectError::NonFinite { input: "phi10" })
    );
    let bad = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    assert_eq!(
        direct_kinematics(&params, [0.0; 3], Some(&bad)),
        Err(DirectError::NonFinite { input: "near" })
    );
}

/// The distinct solutions of the closure equations found by Levenberg-Marquardt from `starts`
/// random orientations, clustered: a solution within `GRID_CLUSTER` rad of an earlier one is
/// the same. More than 8 means a continuum (isolated assemblies are at most 8, the degree of
/// the elimination polynomial; a continuum gives a different point from almost every start).
fn multistart_clusters(
    params: &RobotParams,
    phi10: [f64; 3],
    seed: u64,
    starts: usize,
) -> Vec<Matrix3<f64>> {
    let closure = Closure::new(params, phi10);
    let mut rng = Rng::new(seed);
    let mut found: Vec<Matrix3<f64>> = Vec::new();
    for _ in 0..starts {
        if let Some(r) = closure.solve_from(rng.rotation()) {
            if found.iter().all(|s| angle_between(s, &r) > GRID_CLUSTER) {
                found.push(r);
            }
        }
    }
    found
}

/// Clustering radius of [`multistart_clusters`] \[rad\]: the solver's copies of a double
/// root scatter by about sqrt(1e-13) = 3e-7 rad, of a triple root by about 5e-5 rad.
const GRID_CLUSTER: f64 = 1e-4;

/// Checks the direct kinematics at `phi10` against the multi-start count; returns whether it
/// is a continuum. Every listed assembly is one of the clusters and every cluster is within
/// `GRID_CLUSTER` of a listed assembly; a continuum (more than 8 clusters) must be reported
/// as one, with a member that closes the legs and an axis along which J vanishes.
fn check_against_multistart(
    params: &RobotParams,
    phi10: [f64; 3],
    seed: u64,
    starts: usize,
) -> bool {
    let clusters = multistart_clusters(params, phi10, seed, starts);
    let got = direct_kinematics(params, phi10, None);
    let state = format!("phi10 = {phi10:?} ({} clusters)", clusters.len());
    if clusters.len() > 8 {
        match got {
            Err(DirectError::Continuum {
                self_motion: Some(m),
            }) => check_self_motion(params, phi10, &m, &state),
            other => panic!("continuum expected at {state}, got {other:?}"),
        }
        return true;
    }
    let list = got.unwrap_or_else(|e| panic!("isolated assemblies expected at {state}: {e}"));
    assert!(list.len() <= 8, "{} assemblies at {state}", list.len());
    // An assembly with a small basin (a double root at a parallel singularity, where
    // Levenberg-Marquardt stalls from 1e-4 rad away) may be missed by the random starts: it
    // counts when the solver, started 1e-2 to 1e-6 rad from it, converges to it.
    let closure_eq = Closure::new(params, phi10);
    let mut rng = Rng::new(seed ^ 0xba51);
    let mut clusters = clusters;
    for a in &list {
        if clusters
            .iter()
            .all(|c| angle_between(&a.r, c) >= GRID_CLUSTER)
        {
            let confirmed = (0..50).find_map(|k| {
                let axis = nalgebra::Unit::new_normalize(rng.direction());
                let angle = 10f64.powi(-2 - (k % 5));
                let start = a.r * Rotation3::from_axis_angle(&axis, angle).matrix();
                closure_eq
                    .solve_from(start)
                    .filter(|r| angle_between(r, &a.r) < GRID_CLUSTER)
            });
            if let Some(r) = confirmed {
                println!("small basin at {state}: {:?}", a.attitude);
                clusters.push(r);
            }
        }
    }
    for c in &clusters {
        let nearest = list
            .iter()
            .map(|a| angle_between(&a.r, c))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < GRID_CLUSTER,
            "multi-start solution {c:?} missing at {state} (nearest {nearest:.2e})"
        );
    }
    for a in &list {
        let nearest = clusters
            .iter()
            .map(|c| angle_between(&a.r, c))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < GRID_CLUSTER,
            "assembly {:?} not found by the multi-start solver at {state} ({nearest:.2e})",
            a.attitude
        );
    }
    assert_eq!(list.len(), clusters.len(), "count differs at {state}");
    false
}

/// A reported self-motion: its member closes the legs (to the self-motion residual), its axis
/// is a unit null vector of the closure Jacobian there (rows z2_i x z3_i, built here), and
/// turning the member about the axis by 1e-3 rad stays within 1e-7 of closing.
fn check_self_motion(params: &RobotParams, phi10: [f64; 3], m: &SelfMotion, state: &str) {
    let r = m.member.to_rotation_matrix().matrix().transpose();
    let f = closure(params, phi10, &r).amax();
    assert!(
        f <= SELF_MOTION_RESIDUAL,
        "member residual {f:.2e} at {state}"
    );
    assert!(
        (m.residual - f).abs() < 1e-15,
        "reported residual {:.2e}, recomputed {f:.2e} at {state}",
        m.residual
    );
    assert!(
        (m.axis.norm() - 1.0).abs() < 1e-12,
        "axis {:?} at {state}",
        m.axis
    );
    let rows: Vec<_> = (0..3)
        .map(|i| {
            let z2 = (ry(params.beta) * a_10(params, i, phi10[i]))
                .row(2)
                .transpose();
            let z3 = (a_3p(params, i) * r).row(2).transpose();
            z2.cross(&z3).transpose()
        })
        .collect();
    let j_axis = (Matrix3::from_rows(&rows) * m.axis).amax();
    assert!(j_axis < 1e-6, "|J axis| = {j_axis:.2e} at {state}");
    let turned = UnitQuaternion::from_scaled_axis(m.axis * 1e-3) * m.member;
    let r2 = turned.to_rotation_matrix().matrix().transpose();
    let f2 = closure(params, phi10, &r2).amax();
    assert!(
        f2 < 1e-7,
        "1e-3 rad along the axis the residual is {f2:.2e} at {state}"
    );
}

/// The grid of actuated angles in steps of pi/12 (24^3 points), where the Agile Wrist has
/// self-motions (about 2 % of the points): in release builds every point against the
/// multi-start count; in debug builds a seeded sample, half of it on the plane phi10_A =
/// -3 pi/4 where self-motions are frequent. Then, at every self-motion found (by the
/// multi-start count), the actuated angles perturbed by 1e-9 rad: the documented result is
/// `Continuum` (within about `SELF_MOTION_RESIDUAL` of a self-motion), never more than 8
/// assemblies.
#[test]
fn grid_of_actuated_angles_agrees_with_multistart_and_self_motions_are_continua() {
    let step = std::f64::consts::PI / 12.0;
    let release = !cfg!(debug_assertions);
    let (starts, sample) = if release { (400, 0) } else { (150, 24) };
    for (name, params) in robots() {
        let mut rng = Rng::new(0x6e1d);
        let points: Vec<[i32; 3]> = if release {
            (0..24 * 24 * 24)
                .map(|k| [k / 576 - 12, (k / 24) % 24 - 12, k % 24 - 12])
                .collect()
        } else {
            let mut pick = |fixed: Option<i32>| {
                let mut k = || (rng.below(24) as i32) - 12;
                [fixed.unwrap_or_else(&mut k), k(), k()]
            };
            (0..sample)
                .map(|n| pick((n % 2 == 0).then_some(-9)))
                .collect()
        };
        let mut continua = Vec::new();
        for (n, k) in points.iter().enumerate() {
            let phi10 = k.map(|k| f64::from(k) * step);
            if check_against_multistart(&params, phi10, 0x6e1d + n as u64, starts) {
                continua.push(phi10);
            }
        }
        println!(
            "{name}: {} grid points, {} self-motions (multi-start count above 8)",
            points.len(),
            continua.len()
        );
        let mut perturbed = 0;
        for phi10 in continua.iter().take(if release { 300 } else { 6 }) {
            for _ in 0..if release { 4 } else { 2 } {
                let near = phi10.map(|x| x + 1e-9 * rng.uniform(-1.0, 1.0));
                let state = format!("phi10 = {near:?}, 1e-9 rad from the self-motion {phi10:?}");
                match direct_kinematics(&params, near, None) {
                    Err(DirectError::Continuum {
                        self_motion: Some(m),
                    }) => check_self_motion(&params, near, &m, &state),
                    other => panic!("continuum expected at {state}: {other:?}"),
                }
                perturbed += 1;
            }
        }
        println!("{name}: {perturbed} perturbations by 1e-9 rad, each a continuum");
    }
}

/// The issue's example: 3,000 Newton starts found 1,804 distinct solutions up to pi rad apart,
/// and the reference said "no assembly mode".
#[test]
fn the_self_motion_of_the_issue_is_a_continuum() {
    let params = RobotParams::agile_wrist();
    let phi10 = [-2.356194490192345, 2.356194490192345, 0.2617993877991496];
    assert!(check_against_multistart(&params, phi10, 0x5e1f, 300));
}

/// `phi10 = (-2.3649211364523164, 2.3649211364523164, 0)`: 4 attitudes, each a multiple root
/// whose polished copies scattered by up to 5.7e-7 rad, were printed as 11 lines.
#[test]
fn copies_of_a_multiple_root_are_reported_once() {
    let params = RobotParams::agile_wrist();
    let phi10 = [-2.3649211364523164, 2.3649211364523164, 0.0];
    let list = direct_kinematics(&params, phi10, None).expect("isolated");
    assert_eq!(list.len(), 4, "{list:#?}");
    for (i, a) in list.iter().enumerate() {
        for b in &list[..i] {
            let d = angle_between(&a.r, &b.r);
            assert!(d > 1e-2, "two assemblies {d:.2e} rad apart: {list:#?}");
        }
    }
    assert!(!check_against_multistart(&params, phi10, 0xd0b1e, 300));
}
