//! With the parameters inside `agile_wrist_params::limits`, an `Overflow` of the model can only
//! come from the motion: the largest robot the loader accepts gives finite torques for an
//! ordinary motion in both engines, and the robots that overflowed at rest are refused.

use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{Body, PlatformMotion, RobotParams};
use agile_wrist_codegen::expr::sym::Builder;
use agile_wrist_codegen::model::{inverse_dynamics, Inputs};
use agile_wrist_params::limits::{MAX_GRAVITY, MAX_LENGTH, MAX_MASS};
use rand::{rngs::StdRng, RngExt, SeedableRng};

/// The generator's torques for `params` at `motion`, by evaluating its expression graph.
fn generated_tau(params: &RobotParams, motion: &PlatformMotion, model: DynamicModel) -> [f64; 3] {
    let b = Builder::new();
    let inputs = Inputs::new(&b);
    let tau = inverse_dynamics(&b, params, &inputs, model)
        .tau
        .map(|x| x.id());
    let graph = b.into_graph();
    let r: Vec<f64> = (0..9).map(|k| motion.r[(k / 3, k % 3)]).collect();
    let w: Vec<f64> = motion.w.iter().copied().collect();
    let e: Vec<f64> = motion.e.iter().copied().collect();
    let values = graph.eval(&[&r, &w, &e]);
    tau.map(|id| values[id.index()])
}

/// The Agile Wrist's geometry with every size, mass and gravity at its limit.
fn largest_robot() -> RobotParams {
    let body = Body::disc_platform(MAX_MASS, MAX_LENGTH, [MAX_LENGTH; 3]);
    RobotParams {
        r: MAX_LENGTH,
        gravity: [MAX_GRAVITY, -MAX_GRAVITY, -MAX_GRAVITY],
        proximal: body.clone(),
        distal: body.clone(),
        platform: body,
        ..RobotParams::agile_wrist()
    }
}

/// Seeded fuzz: regular motions (rates up to 1e3 rad/s, accelerations up to 1e6 rad/s^2) of
/// the largest valid robot give finite torques in both engines.
#[test]
fn largest_valid_robot_does_not_overflow_for_ordinary_motions_seeded() {
    let params = largest_robot();
    params.validate().expect("the largest robot is valid");
    let mut rng = StdRng::seed_from_u64(0x0bad_f10a);
    for case in 0..50 {
        let motion = PlatformMotion::from_euler(
            std::array::from_fn(|_| rng.random_range(-0.3..0.3)),
            std::array::from_fn(|_| rng.random_range(-1e3..1e3)),
            std::array::from_fn(|_| rng.random_range(-1e6..1e6)),
        );
        for model in DynamicModel::ALL {
            let dynamics = reference::inverse_dynamics(&params, &motion, model)
                .unwrap_or_else(|e| panic!("case {case}, {model}: {e}\n{motion:?}"));
            assert!(dynamics.tau.iter().all(|t| t.is_finite()), "case {case}");
            let tau = generated_tau(&params, &motion, model);
            assert!(tau.iter().all(|t| t.is_finite()), "case {case}: {tau:?}");
        }
    }
}

#[test]
fn robots_that_overflowed_at_rest_are_refused() {
    // r = 1e200 (the simplified model's m r^2) and a huge gravity overflowed for a platform at
    // rest, and the error blamed the rates or accelerations.
    let huge_r = RobotParams {
        r: 1e200,
        ..RobotParams::agile_wrist()
    };
    let huge_g = RobotParams {
        gravity: [0.0, 0.0, -1e307],
        ..RobotParams::agile_wrist()
    };
    for (params, field) in [(huge_r, "r"), (huge_g, "gravity[2]")] {
        let error = params.validate().expect_err("accepted");
        assert!(error.to_string().starts_with(field), "{error}");
    }
}
