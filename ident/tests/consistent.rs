//! The physically consistent parameters (ident::consistent): a consistent truth comes back
//! from its exact base vector; an inconsistent estimate is refused as an exact match and gives,
//! matched weighted, a valid robot on the boundary of the constraint.

use agile_wrist::params::standard::Part;
use agile_wrist::params::{Actuator, LegBodies};
use agile_wrist::{Body, RobotParams};
use agile_wrist_ident::base::{base_parameters, BaseParameters};
use agile_wrist_ident::consistent::{
    consistent_parameters, fit_cost, BaseMatch, ConsistentError, ConsistentOptions,
};
use nalgebra::DMatrix;

/// A consistent robot that differs from the file: per-leg links with off-plane point masses
/// (so every body is strictly inside the cone), a heavier platform, actuator terms.
fn truth() -> RobotParams {
    let mut p = RobotParams::agile_wrist();
    let arc = |m: f64, y: f64| Body::thin_arc(m, p.r, p.beta).with_point_mass(0.1, [0.05, y, 0.1]);
    p.legs = [
        LegBodies {
            proximal: Some(arc(1.2, 0.02)),
            distal: Some(arc(0.9, -0.03)),
        },
        LegBodies {
            proximal: Some(arc(1.3, -0.01)),
            distal: Some(arc(0.95, 0.02)),
        },
        LegBodies {
            proximal: Some(arc(1.1, 0.03)),
            distal: Some(arc(0.85, 0.01)),
        },
    ];
    p.proximal = arc(1.2, 0.02);
    p.distal = arc(0.9, -0.03);
    p.platform = Body::disc_platform(1.8, p.r, [0.004, -0.002, 0.035])
        .with_point_mass(0.05, [0.0, 0.05, 0.0]);
    p.actuators = [
        Actuator {
            inertia: 2e-4,
            viscous: 0.05,
            coulomb: 0.08,
            ..Actuator::NONE
        },
        Actuator {
            inertia: 3e-4,
            viscous: 0.04,
            coulomb: 0.1,
            ..Actuator::NONE
        },
        Actuator {
            inertia: 2.5e-4,
            viscous: 0.06,
            coulomb: 0.07,
            ..Actuator::NONE
        },
    ];
    p.validate().expect("the truth is valid");
    p
}

/// Y_b stacked over regular states of the example robot (generated base regressor).
fn stacked(states: usize) -> DMatrix<f64> {
    let nb = agile_wrist_generated::BASE_PARAMETERS;
    let mut y = DMatrix::zeros(3 * states, nb);
    for s in 0..states {
        let t = s as f64;
        let motion = agile_wrist::PlatformMotion::from_euler(
            [
                0.3 * (0.7 * t).sin(),
                0.25 * (1.3 * t).cos(),
                0.4 * (0.9 * t).sin(),
            ],
            [(1.1 * t).cos(), -(0.5 * t).sin(), 0.8 * (2.1 * t).cos()],
            [
                3.0 * (0.3 * t).sin(),
                2.0 * (1.7 * t).cos(),
                -4.0 * (0.2 * t).sin(),
            ],
        );
        let out = agile_wrist_generated::regressor_base(
            &agile_wrist::generated::row_major(&motion.r),
            &motion.w.into(),
            &motion.e.into(),
        );
        for i in 0..3 {
            for j in 0..nb {
                y[(3 * s + i, j)] = out.y[nb * i + j];
            }
        }
    }
    y
}

fn base() -> BaseParameters {
    base_parameters(&RobotParams::agile_wrist()).expect("valid")
}

fn max_relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

#[test]
fn a_consistent_truth_is_recovered_from_its_exact_base_vector() {
    let base = base();
    let truth = truth();
    let estimate = base.base_vector(&truth.standard_vector());
    let prior = RobotParams::agile_wrist();
    let out = consistent_parameters(&prior, &base, &estimate, &ConsistentOptions::default())
        .expect("a consistent robot has these base parameters");
    let error = max_relative(&out.base, &estimate);
    println!(
        "exact match from the file's prior: base error {error:.3e} relative, {} rounds, {} cuts, \
         smallest eigenvalues {:?}",
        out.rounds, out.cuts, out.min_eigenvalues
    );
    assert!(error < 1e-8, "base vector off by {error:e}");
    out.params.validate().expect("valid");
    agile_wrist_codegen::generate(&out.params, &agile_wrist_codegen::Options::default())
        .expect("codegen accepts the result");
    let text = out.params.to_toml_string();
    let back = RobotParams::from_toml_str(&text).expect("reads back");
    assert!(max_relative(&back.standard_vector(), &out.theta) < 1e-15);
    let cost = fit_cost(&stacked(200), &out.base, &estimate);
    let scale = (stacked(200) * nalgebra::DVector::from_vec(estimate.clone())).amax();
    println!("fit cost {cost:.3e} N m (torques up to {scale:.3} N m)");
    assert!(cost < 1e-8 * scale, "fit cost {cost:e}");

    // With the truth as its own prior, every standard parameter comes back (the truth is
    // strictly inside the cone, so no constraint is active).
    let own = consistent_parameters(&truth, &base, &estimate, &ConsistentOptions::default())
        .expect("the truth itself");
    let error = max_relative(&own.theta, &truth.standard_vector());
    println!(
        "the truth as prior: standard error {error:.3e} relative, {} rounds",
        own.rounds
    );
    assert!(error < 1e-8, "standard vector off by {error:e}");
    assert!(own.active(1e-6).is_empty(), "{:?}", own.min_eigenvalues);
}

#[test]
fn an_inconsistent_estimate_gives_a_valid_robot_on_the_constraint() {
    let base = base();
    let truth = truth();
    let mut estimate = base.base_vector(&truth.standard_vector());
    // distal_A.jxy alone is a base parameter; |J_xy| <= J_zz / 2 for any body, and 0.05 kg m^2
    // is five times the distal link's J_zz.
    let k = base
        .columns
        .iter()
        .position(|&c| c == 3 * 9 + 4)
        .expect("distal_A.jxy is a base parameter");
    estimate[k] = 0.05;
    // The truth as the prior: strictly inside the cone, so that an active constraint is the
    // push's doing (the file's thin arcs lie on the boundary already).
    let prior = truth.clone();
    let exact = consistent_parameters(&prior, &base, &estimate, &ConsistentOptions::default());
    assert!(
        matches!(exact, Err(ConsistentError::Infeasible { .. })),
        "{exact:?}"
    );
    // Weighted: every base parameter known to 1e-4 of its own size (floor 1e-6).
    let sd: Vec<f64> = estimate
        .iter()
        .map(|x| (1e-4 * x.abs()).max(1e-6))
        .collect();
    let options = ConsistentOptions {
        base_match: BaseMatch::Weighted(sd),
        ..ConsistentOptions::default()
    };
    let out = consistent_parameters(&prior, &base, &estimate, &options).expect("weighted");
    out.params.validate().expect("valid");
    agile_wrist_codegen::generate(&out.params, &agile_wrist_codegen::Options::default())
        .expect("codegen accepts the result");
    let y = stacked(200);
    let cost = fit_cost(&y, &out.base, &estimate);
    let scale =
        (&y * nalgebra::DVector::from_vec(estimate.clone())).norm() / (y.nrows() as f64).sqrt();
    println!(
        "inconsistent distal_A.jxy = 0.05: estimate -> consistent {:.6}, fit cost {cost:.4e} N m \
         RMS (torque RMS {scale:.4} N m), {} rounds, {} cuts, smallest eigenvalues {:?}",
        out.base[k], out.rounds, out.cuts, out.min_eigenvalues
    );
    let active = out.active(1e-6);
    println!("active: {active:?}");
    assert!(
        active.contains(&Part::Distal(agile_wrist::Leg::A)),
        "{active:?}"
    );
    // (Every body ends on the boundary here: distal A's J_zz and J_xx, J_yy can only grow
    // at the expense of the proximal links and the platform they are folded with.)
    assert!(cost > 0.0);
    assert!(out.base[k] < 0.05, "{}", out.base[k]);
}

#[test]
fn bad_inputs_are_refused() {
    let base = base();
    let prior = RobotParams::agile_wrist();
    let options = ConsistentOptions::default();
    let short = vec![0.0; base.len() - 1];
    assert!(matches!(
        consistent_parameters(&prior, &base, &short, &options),
        Err(ConsistentError::Length { .. })
    ));
    let mut nan = base.base_vector(&prior.standard_vector());
    nan[3] = f64::NAN;
    assert!(matches!(
        consistent_parameters(&prior, &base, &nan, &options),
        Err(ConsistentError::BadEntry { index: 3, .. })
    ));
    let good = base.base_vector(&prior.standard_vector());
    let zero_sd = ConsistentOptions {
        base_match: BaseMatch::Weighted(vec![0.0; base.len()]),
        ..options
    };
    assert!(matches!(
        consistent_parameters(&prior, &base, &good, &zero_sd),
        Err(ConsistentError::BadEntry { index: 0, .. })
    ));
}
