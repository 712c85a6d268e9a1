//! The mass matrix and forward dynamics (docs/model.md section 11).
//!
//! - `K^T tau = M e + h` against the inverse dynamics of docs/model.md section 6 at random
//!   states of both robots, both models;
//! - M is symmetric and positive definite, and `M >= J_P` (the platform's inertia);
//! - independently of the inverse dynamics: `w^T M w / 2` is the kinetic energy of all bodies,
//!   with body angular velocities from finite differences of body rotations rebuilt from joint
//!   angles, and h at rest is the gradient of the potential energy;
//! - forward dynamics inverts inverse dynamics; errors, and the behaviour at a parallel
//!   singularity (M stays positive definite, the acceleration stays finite).
//!
//! Number of states: 10,000 per robot and model in release builds, 2,000 in debug builds.

mod common;

use agile_wrist::platform::euler_to_rotation;
use agile_wrist::reference::{
    forward_dynamics, inverse_dynamics, inverse_kinematics, kinematics, mass_matrix,
};
use agile_wrist::{DynamicModel, Leg, ModelError, PlatformMotion, RobotParams};
use common::{
    angular_velocity, d1, dynamic_robots, inertia, kinetic_energy, model_bodies, model_rotations,
    potential_energy, robots, Rng, Worst,
};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

const STATES: usize = if cfg!(debug_assertions) {
    2_000
} else {
    10_000
};

/// A random regular state: Euler angles in [-0.5, 0.5]^3 (reachable and well conditioned for
/// both robots, model sections 3 and 10), rates in [-2, 2] rad/s, accelerations in [-5, 5]
/// rad/s^2 (Euler-angle derivatives).
fn random_motion(rng: &mut Rng) -> PlatformMotion {
    PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(5.0))
}

#[test]
fn mass_matrix_and_h_reproduce_inverse_dynamics() {
    for (name, params) in dynamic_robots() {
        for model in DynamicModel::ALL {
            let mut rng = Rng::new(0xf012_a2d0);
            let mut worst = Worst::new(format!(
                "{name}, {}: |K^T tau - (M e + h)| / scale",
                model.name()
            ));
            for k in 0..STATES {
                let motion = random_motion(&mut rng);
                let state = format!("state {k}: {motion:?}");
                let tau = inverse_dynamics(&params, &motion, model)
                    .unwrap_or_else(|e| panic!("{name}: inverse dynamics failed at {state}: {e}"))
                    .tau;
                let mm = mass_matrix(&params, &motion.r, &motion.w, model)
                    .unwrap_or_else(|e| panic!("{name}: mass matrix failed at {state}: {e}"));
                let k_matrix = kinematics(&params, &motion).expect("regular").k_matrix;
                assert!(
                    (mm.k_matrix - k_matrix).amax() <= 1e-13 * k_matrix.amax(),
                    "{name}: K differs at {state}"
                );
                let lhs = k_matrix.transpose() * tau;
                let me = mm.m * motion.e;
                let rhs = me + mm.h;
                // The size of the terms that cancel: rounding is relative to them.
                let scale = lhs.amax().max(me.amax()).max(mm.h.amax());
                let err = (lhs - rhs).amax() / scale;
                assert!(
                    err <= 1e-12,
                    "{name}, {model:?}: K^T tau = {lhs:?}, M e + h = {rhs:?}, relative error \
                     {err:.3e} at {state}"
                );
                worst.record(err, &state);
            }
            worst.report();
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_at_least_the_platform_inertia() {
    for (name, params) in robots() {
        for model in DynamicModel::ALL {
            let platform = match model {
                DynamicModel::Complete => params.platform.clone(),
                DynamicModel::Simplified => params.simplified_platform(),
            };
            let mut rng = Rng::new(0x059d);
            let mut min_ratio = f64::INFINITY;
            let mut checked = 0;
            while checked < STATES / 4 {
                // Any regular orientation of SO(3), not just the well-conditioned ones.
                let r = rng.rotation();
                let w = Vector3::from(rng.triple(2.0));
                let Ok(mm) = mass_matrix(&params, &r, &w, model) else {
                    continue;
                };
                checked += 1;
                let m = mm.m;
                let asym = (m - m.transpose()).amax();
                assert!(
                    asym <= 1e-15 * m.amax(),
                    "{name}: M not symmetric ({asym:.3e}) at R = {r:?}"
                );
                let sym = (m + m.transpose()) * 0.5;
                let eig = sym.symmetric_eigenvalues();
                assert!(
                    eig.min() > 0.0,
                    "{name}: M not positive definite at R = {r:?}: {eig:?}"
                );
                // M - J_P = sum of G^T J G >= 0 (other bodies).
                let j_p = r.transpose() * inertia(&platform) * r;
                let rest = (sym - j_p).symmetric_eigenvalues().min();
                assert!(
                    rest >= -1e-14 * m.amax(),
                    "{name}: M - J_P has eigenvalue {rest:.3e} at R = {r:?}"
                );
                min_ratio = min_ratio.min(eig.min() / j_p.symmetric_eigenvalues().min());
            }
            println!(
                "{name}, {}: {checked} states; smallest eigenvalue of M / smallest of J_P = {min_ratio:.4}",
                model.name()
            );
            assert!(min_ratio >= 1.0 - 1e-12);
        }
    }
}

/// Attitude `Rot(w t) rot(q0)` as the passive matrix R(t): the platform turning at the constant
/// angular velocity w (T0 components) from `r0`.
fn turned(r0: &Matrix3<f64>, w: &Vector3<f64>, t: f64) -> Matrix3<f64> {
    (Rotation3::new(w * t).matrix() * r0.transpose()).transpose()
}

#[test]
fn half_w_m_w_is_the_kinetic_energy_from_finite_differences() {
    let h = 1e-4;
    for (name, params) in robots() {
        for model in DynamicModel::ALL {
            let bodies = model_bodies(&params, model);
            let mut rng = Rng::new(0xe0e2);
            let mut worst = Worst::new(format!(
                "{name}, {}: relative kinetic energy error",
                model.name()
            ));
            for k in 0..50 {
                let r0 = euler_to_rotation(rng.triple(0.5));
                let w = Vector3::from(rng.triple(2.0));
                let mm = mass_matrix(&params, &r0, &w, model).expect("regular");
                let want = 0.5 * w.dot(&(mm.m * w));
                let rot =
                    |t: f64| model_rotations(&params, model, &turned(&r0, &w, t)).expect("regular");
                let at = rot(0.0);
                let got: f64 = (0..bodies.len())
                    .map(|b| {
                        let a_dot = d1(|t| rot(t)[b], 0.0, h);
                        kinetic_energy(&bodies[b], &at[b], &angular_velocity(&at[b], &a_dot))
                    })
                    .sum();
                let err = (got - want).abs() / want;
                assert!(
                    err < 1e-9,
                    "{name}: T = {got}, w.M w / 2 = {want} at state {k}"
                );
                worst.record(err, format!("state {k}"));
            }
            worst.report();
        }
    }
}

#[test]
fn h_at_rest_is_the_gradient_of_the_potential_energy() {
    let h = 1e-5;
    for (name, params) in robots() {
        for model in DynamicModel::ALL {
            let bodies = model_bodies(&params, model);
            let gravity = Vector3::from(params.gravity);
            let mut rng = Rng::new(0x92a7);
            let mut worst = Worst::new(format!("{name}, {}: |h - grad V|", model.name()));
            for k in 0..50 {
                let r0 = euler_to_rotation(rng.triple(0.5));
                let mm = mass_matrix(&params, &r0, &Vector3::zeros(), model).expect("regular");
                let potential = |r: &Matrix3<f64>| -> f64 {
                    let rots = model_rotations(&params, model, r).expect("regular");
                    (0..bodies.len())
                        .map(|b| potential_energy(&bodies[b], &rots[b], &gravity))
                        .sum()
                };
                // dV along a virtual rotation about each T0 axis.
                let grad = Vector3::from_fn(|i, _| {
                    d1(
                        |t| potential(&turned(&r0, &Vector3::ith(i, 1.0), t)),
                        0.0,
                        h,
                    )
                });
                let err = (grad - mm.h).amax();
                assert!(
                    err < 1e-8 * grad.amax().max(1.0),
                    "{name}: h = {:?}, grad V = {grad:?} at state {k}",
                    mm.h
                );
                worst.record(err, format!("state {k}"));
            }
            worst.report();
        }
    }
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    for (name, params) in dynamic_robots() {
        for model in DynamicModel::ALL {
            let mut rng = Rng::new(0x1ea5e);
            let mut worst = Worst::new(format!("{name}, {}: |e - e(tau(e))| / |e|", model.name()));
            for k in 0..STATES / 4 {
                let motion = random_motion(&mut rng);
                let tau = inverse_dynamics(&params, &motion, model)
                    .expect("regular")
                    .tau;
                let e =
                    forward_dynamics(&params, &motion.r, &motion.w, &tau, model).expect("regular");
                let err = (e - motion.e).amax() / motion.e.amax().max(1.0);
                assert!(
                    err < 1e-11,
                    "{name}: e = {e:?}, want {:?} at state {k}",
                    motion.e
                );
                worst.record(err, format!("state {k}: {motion:?}"));
            }
            worst.report();
        }
    }
}

#[test]
fn bad_inputs_are_reported_by_name() {
    let params = RobotParams::non_orthogonal_wrist();
    let (r, w, tau) = (Matrix3::identity(), Vector3::zeros(), Vector3::zeros());
    let model = DynamicModel::Complete;
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        forward_dynamics(&params, &r, &w, &nan, model),
        Err(ModelError::NonFinite { input: "tau" })
    );
    assert_eq!(
        forward_dynamics(&params, &r, &nan, &nan, model),
        Err(ModelError::NonFinite { input: "w" })
    );
    assert_eq!(
        mass_matrix(&params, &r, &nan, model),
        Err(ModelError::NonFinite { input: "w" })
    );
    let mut bad_r = r;
    bad_r[(0, 1)] = f64::INFINITY;
    assert_eq!(
        forward_dynamics(&params, &bad_r, &w, &tau, model),
        Err(ModelError::NonFinite { input: "R" })
    );
    assert!(matches!(
        mass_matrix(&params, &(r * 1.01), &w, model),
        Err(ModelError::NotARotation { .. })
    ));
}

/// Slerp between two orientations (passive matrices): the attitude at fraction s.
fn between(r0: &Matrix3<f64>, r1: &Matrix3<f64>, s: f64) -> Matrix3<f64> {
    let q0 = UnitQuaternion::from_matrix(&r0.transpose());
    let q1 = UnitQuaternion::from_matrix(&r1.transpose());
    q0.slerp(&q1, s).to_rotation_matrix().matrix().transpose()
}

#[test]
fn leg_singular_poses_are_reported_like_the_kinematics() {
    // Bisect towards the edge of a leg's workspace, where det Z -> 0 (D = +-rho).
    let params = RobotParams::non_orthogonal_wrist();
    let mut rng = Rng::new(0x01e9);
    let mut found = 0;
    while found < 5 {
        let (r_in, r_out) = (rng.rotation(), rng.rotation());
        if inverse_kinematics(&params, &r_in).is_err() {
            continue;
        }
        if !matches!(
            inverse_kinematics(&params, &r_out),
            Err(ModelError::Unreachable { .. })
        ) {
            continue;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if inverse_kinematics(&params, &between(&r_in, &r_out, mid)).is_ok() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let r = between(&r_in, &r_out, lo);
        let kin = kinematics(&params, &PlatformMotion::at_rest(r));
        let Err(ModelError::LegSingular { leg }) = kin else {
            continue;
        };
        found += 1;
        let w = Vector3::new(0.1, 0.2, 0.3);
        for model in DynamicModel::ALL {
            assert_eq!(
                mass_matrix(&params, &r, &w, model),
                Err(ModelError::LegSingular { leg })
            );
            assert_eq!(
                forward_dynamics(&params, &r, &w, &Vector3::zeros(), model),
                Err(ModelError::LegSingular { leg })
            );
        }
    }
}

/// The signed parallel-singularity figure `det [z2_i x z3_i]` (model section 12).
fn signed_parallel_figure(params: &RobotParams, r: &Matrix3<f64>) -> Option<f64> {
    let pos = inverse_kinematics(params, r).ok()?;
    let rows: Vec<_> = Leg::ALL
        .iter()
        .map(|l| {
            let [_, z2, z3] = pos.legs[l.index()].axes();
            z2.cross(&z3).transpose()
        })
        .collect();
    Some(Matrix3::from_rows(&rows).determinant())
}

/// Only the non-orthogonal wrist: with its working modes (+1, +1, +1) the Agile Wrist has no
/// parallel singularity anywhere in SO(3) (in 20,000 uniform random orientations the figure
/// `|det [z2_i x z3_i]|` stayed above 0.011, and it never changed sign).
#[test]
fn forward_dynamics_stays_finite_at_a_parallel_singularity() {
    for (name, params) in [("non_orthogonal_wrist", RobotParams::non_orthogonal_wrist())] {
        let mut rng = Rng::new(0x9a2a_1100);
        let mut found = 0;
        let mut tries = 0;
        while found < 3 {
            tries += 1;
            assert!(tries < 100_000, "{name}: no parallel singularity found");
            let (r0, r1) = (rng.rotation(), rng.rotation());
            // A short path, so that the legs stay regular along it.
            let r1 = between(&r0, &r1, 0.1);
            let (Some(f0), Some(f1)) = (
                signed_parallel_figure(&params, &r0),
                signed_parallel_figure(&params, &r1),
            ) else {
                continue;
            };
            if f0.signum() == f1.signum() {
                continue;
            }
            let (mut lo, mut hi) = (0.0, 1.0);
            let mut ok = true;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                match signed_parallel_figure(&params, &between(&r0, &r1, mid)) {
                    Some(f) if f.signum() == f0.signum() => lo = mid,
                    Some(_) => hi = mid,
                    None => {
                        ok = false;
                        break;
                    }
                }
            }
            let r = between(&r0, &r1, lo);
            if !ok
                || kinematics(&params, &PlatformMotion::at_rest(r))
                    != Err(ModelError::ParallelSingular)
            {
                continue;
            }
            found += 1;
            let w = Vector3::new(0.1, -0.2, 0.3);
            for model in DynamicModel::ALL {
                let mm = mass_matrix(&params, &r, &w, model)
                    .expect("M exists at a parallel singularity");
                let eig = mm.m.symmetric_eigenvalues();
                let sv = mm.k_matrix.singular_values();
                let e = forward_dynamics(&params, &r, &w, &Vector3::new(1.0, -0.5, 0.2), model)
                    .expect("finite acceleration");
                assert!(eig.min() > 0.0 && e.iter().all(|x| x.is_finite()));
                println!(
                    "{name}, {}: parallel singularity with sigma_min/sigma_max(K) = {:.1e}, \
                     eigenvalues of M in [{:.3e}, {:.3e}], e = {e:?}",
                    model.name(),
                    sv.min() / sv.max(),
                    eig.min(),
                    eig.max()
                );
            }
        }
    }
}
