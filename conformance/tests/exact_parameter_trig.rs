//! Both engines take the sines and cosines of the robot parameters from
//! `agile_wrist_params::trig` (docs/model.md section 12), so a robot whose angles sit within
//! 1e-12 of a multiple of pi/12 is the same robot for both: they agree to the model document's
//! 1e-12, not to the 1e-8 that a rounded and an exact cos(beta) gave.
//!
//! Here, not in the runtime (which must not depend on the generator) or in `examples/` (whose
//! code is generated once, by build.rs, for one robot file): this crate links both engines.
//! The generator's side is its expression graph, evaluated by `Graph::eval` - the same graph,
//! constant folding included, that `generate` emits (`emitted_code_compiles_without_warnings_and
//! _agrees_with_eval` in the generator checks that emission preserves it) - so the test needs no
//! compiler run and each robot costs milliseconds.

use std::f64::consts::PI;

use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{Leg, PlatformMotion, RobotParams};
use agile_wrist_codegen::expr::sym::Builder;
use agile_wrist_codegen::model::{inverse_dynamics, leg_angles, Inputs, Mechanism};
use rand::{rngs::StdRng, RngExt, SeedableRng};

/// The model document's relative tolerance for generated against reference.
const TOL: f64 = 1e-12;

/// What the generator computes for one motion: angles, rates and accelerations per joint
/// (`[k][leg]`, k = 10, 21, 32), torques of both models.
struct Generated {
    angles: [[f64; 3]; 3],
    omega: [[f64; 3]; 3],
    epsilon: [[f64; 3]; 3],
    tau: [[f64; 3]; 2],
}

/// Builds the generator's graph for `params` and evaluates it at `motion`.
fn generated(params: &RobotParams, motion: &PlatformMotion) -> Generated {
    let b = Builder::new();
    let inputs = Inputs::new(&b);
    let mech = Mechanism::new(&b, params, &inputs);
    let angles = Leg::ALL
        .map(|leg| leg_angles(params, &inputs, leg, &mech.pos[leg.index()]).map(|x| x.id()));
    let omega = mech.rates.map(|r| r.omega.map(|x| x.id()));
    let epsilon = mech.rates.map(|r| r.epsilon.map(|x| x.id()));
    let tau = DynamicModel::ALL.map(|model| {
        inverse_dynamics(&b, params, &inputs, model)
            .tau
            .map(|x| x.id())
    });
    let graph = b.into_graph();
    let r: Vec<f64> = (0..9).map(|k| motion.r[(k / 3, k % 3)]).collect();
    let (w, e): (Vec<f64>, Vec<f64>) = (
        motion.w.iter().copied().collect(),
        motion.e.iter().copied().collect(),
    );
    let values = graph.eval(&[&r, &w, &e]);
    let at = |id: agile_wrist_codegen::expr::NodeId| values[id.index()];
    // Per-leg arrays in the generator are [leg][k]; the reference's are [k][leg].
    let by_joint = |ids: [[agile_wrist_codegen::expr::NodeId; 3]; 3]| {
        std::array::from_fn(|k| std::array::from_fn(|leg| at(ids[leg][k])))
    };
    Generated {
        angles: by_joint(angles),
        omega: by_joint(omega),
        epsilon: by_joint(epsilon),
        tau: tau.map(|t| t.map(at)),
    }
}

/// Difference of two angles, wrapped into (-pi, pi].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

/// The largest relative disagreement between the engines for `params` at `motion`, with the
/// name of the quantity: angles absolutely, the others relative to the largest of their group.
fn disagreement(params: &RobotParams, motion: &PlatformMotion) -> (f64, String) {
    let gen = generated(params, motion);
    let kin = reference::kinematics(params, motion)
        .unwrap_or_else(|e| panic!("{e}: {motion:?}"))
        .joints();
    let mut worst = (0.0, String::new());
    let mut note = |err: f64, what: String| {
        if err > worst.0 || err.is_nan() {
            worst = (err, what);
        }
    };
    let reference_angles = [kin.angles.phi10, kin.angles.phi21, kin.angles.phi32];
    for (k, (gen_k, ref_k)) in gen.angles.iter().zip(reference_angles).enumerate() {
        for (leg, (g, r)) in gen_k.iter().zip(ref_k).enumerate() {
            note(angle_diff(*g, r).abs(), format!("angle {k} of leg {leg}"));
        }
    }
    let mut groups: Vec<(String, [f64; 3], [f64; 3])> = Vec::new();
    for k in 0..3 {
        groups.push((format!("omega {k}"), gen.omega[k], kin.omega[k]));
        groups.push((format!("epsilon {k}"), gen.epsilon[k], kin.epsilon[k]));
    }
    for (i, model) in DynamicModel::ALL.into_iter().enumerate() {
        let dynamics = reference::inverse_dynamics(params, motion, model)
            .unwrap_or_else(|e| panic!("{e}: {motion:?}"));
        groups.push((format!("tau {model}"), gen.tau[i], dynamics.tau.into()));
    }
    for (what, g, r) in groups {
        let scale = r.iter().fold(1e-300_f64, |s, x| s.max(x.abs()));
        for leg in 0..3 {
            note(
                (g[leg] - r[leg]).abs() / scale,
                format!("{what} of leg {leg}"),
            );
        }
    }
    worst
}

/// A few regular motions near the home pose.
fn motions() -> Vec<PlatformMotion> {
    vec![
        PlatformMotion::from_euler([0.1, -0.2, 0.15], [0.5, -1.0, 0.3], [2.0, 5.0, -3.0]),
        PlatformMotion::from_euler([-0.3, 0.05, 0.2], [-1.5, 0.2, 1.0], [-8.0, 1.0, 4.0]),
        PlatformMotion::from_euler([0.0, 0.0, 0.0], [1.0, 1.0, -1.0], [0.0, 10.0, 0.0]),
    ]
}

#[test]
fn engines_agree_for_angles_just_off_multiples_of_pi_over_12() {
    // The hostile tester's robot: beta = pi/2 + 5e-13, where the generator used cos(beta) = 0
    // exactly and the reference cos(beta) = -5e-13; and its companions on gamma, theta_b,
    // theta_p and the azimuths.
    let base = RobotParams::agile_wrist();
    let robots = [
        RobotParams {
            beta: PI / 2.0 + 5e-13,
            ..base.clone()
        },
        RobotParams {
            beta: PI / 2.0 + 5e-13,
            gamma: PI / 2.0 - 7e-13,
            theta_b: PI / 4.0 + 9e-13,
            theta_p: PI / 3.0 - 4e-13,
            leg_azimuths: [8e-13, 2.0 * PI / 3.0 - 6e-13, -2.0 * PI / 3.0 + 3e-13],
            delta_p: -2.0 * PI / 3.0 + 9e-13,
            ..base.clone()
        },
    ];
    for params in &robots {
        params.validate().expect("valid robot");
        for motion in motions() {
            let (err, what) = disagreement(params, &motion);
            assert!(
                err <= TOL,
                "{what}: engines differ by {err:e}\nrobot: {params:?}\nmotion: {motion:?}"
            );
        }
    }
}

/// Seeded fuzz: robots whose every angle is a random multiple of pi/12 shifted by up to
/// 1e-12 (within the exact-trigonometry tolerance) agree at regular motions near home.
#[test]
fn engines_agree_near_the_exact_angle_grid_seeded() {
    let mut rng = StdRng::seed_from_u64(0x7219_0012);
    let near =
        |rng: &mut StdRng, k: i32| f64::from(k) * PI / 12.0 + rng.random_range(-1e-12..1e-12);
    let base = RobotParams::agile_wrist();
    let mut checked = 0;
    for case in 0..60 {
        // Keep the example's layout (orthogonal-ish actuators, 120-degree legs) so that the
        // home pose stays reachable and regular; move every angle to just off its grid point.
        let beta_k = rng.random_range(4..=8);
        let params = RobotParams {
            beta: near(&mut rng, beta_k),
            gamma: near(&mut rng, 12 - beta_k),
            theta_b: base.theta_b,
            theta_p: base.theta_p,
            leg_azimuths: [near(&mut rng, 0), near(&mut rng, 8), near(&mut rng, -8)],
            delta_p: near(&mut rng, -8),
            ..base.clone()
        };
        params.validate().expect("valid robot");
        let motion = PlatformMotion::from_euler(
            std::array::from_fn(|_| rng.random_range(-0.2..0.2)),
            std::array::from_fn(|_| rng.random_range(-2.0..2.0)),
            std::array::from_fn(|_| rng.random_range(-10.0..10.0)),
        );
        // Only regular states: both engines must succeed for a comparison of values.
        if reference::kinematics(&params, &motion).is_err() {
            continue;
        }
        checked += 1;
        let (err, what) = disagreement(&params, &motion);
        assert!(
            err <= TOL,
            "case {case}, {what}: engines differ by {err:e}\nrobot: {params:?}\nmotion: {motion:?}"
        );
    }
    assert!(checked >= 30, "only {checked} regular cases");
}
