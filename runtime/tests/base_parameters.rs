//! The base parameters (docs/model.md section 6, "Base parameters"), checked independently of
//! the generator's analysis:
//!
//! - the rank: the singular values of the reference regressor stacked over other states
//!   (another seed, a wider range) have a gap after the 39th, and the generator's base columns
//!   alone keep that rank;
//! - the regrouping: for random theta, `Y_b theta_b` (the generated `regressor_base` with the
//!   generator's combinations) equals the reference's inverse dynamics of the robot built from
//!   theta;
//! - the same for a robot whose legs and actuators differ.

mod common;

use agile_wrist::generated::row_major;
use agile_wrist::params::standard::{standard_parameters, STANDARD_PARAMETER_COUNT};
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use common::Rng;
use nalgebra::{DMatrix, DVector};

/// The reference regressor stacked over `n` regular states drawn from `seed`, Euler angles
/// within 0.7 rad (wider than the generator's 0.58 rad rotation vectors).
fn stacked(params: &RobotParams, seed: u64, n: usize) -> DMatrix<f64> {
    let mut rng = Rng::new(seed);
    let mut rows = Vec::new();
    while rows.len() < 3 * n * STANDARD_PARAMETER_COUNT {
        let m = PlatformMotion::from_euler(rng.triple(0.7), rng.triple(3.0), rng.triple(15.0));
        if let Ok(y) = reference::regressor(params, &m) {
            for i in 0..3 {
                rows.extend(y.row(i).iter());
            }
        }
    }
    DMatrix::from_row_slice(3 * n, STANDARD_PARAMETER_COUNT, &rows)
}

/// Singular values, largest first.
fn singular_values(w: &DMatrix<f64>) -> Vec<f64> {
    let mut s: Vec<f64> = w
        .clone()
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// The standard indices of the generated code's base columns.
fn generated_base_columns() -> Vec<usize> {
    let all = standard_parameters();
    gen::BASE_PARAMETER_NAMES
        .iter()
        .map(|name| {
            all.iter()
                .position(|p| p.name() == *name)
                .expect("a standard name")
        })
        .collect()
}

#[test]
fn the_singular_values_of_other_states_have_a_gap_after_the_base_rank() {
    for params in [RobotParams::agile_wrist(), common::varied_wrist()] {
        let w = stacked(&params, 0xba5e_0001, 400);
        let s = singular_values(&w);
        let rank = gen::BASE_PARAMETERS;
        let (last_kept, first_dropped) = (s[rank - 1], s[rank]);
        assert!(
            last_kept > 1e-6 * s[0] && first_dropped < 1e-12 * s[0],
            "{}: sigma_{rank} / sigma_1 = {:e}, sigma_{} / sigma_1 = {:e}; all: {s:?}",
            params.name,
            last_kept / s[0],
            rank + 1,
            first_dropped / s[0]
        );
        // The base columns alone keep the whole rank.
        let s_b = singular_values(&w.select_columns(&generated_base_columns()));
        assert!(
            s_b[rank - 1] > 1e-6 * s_b[0],
            "{}: the base columns lose rank: {s_b:?}",
            params.name
        );
    }
}

#[test]
fn the_base_regressor_times_the_base_vector_is_the_inverse_dynamics() {
    let params = RobotParams::agile_wrist();
    let base = agile_wrist_codegen::model_for(&params).expect("valid").base;
    assert_eq!(base.columns, generated_base_columns());
    let own = params.standard_vector();
    let mut rng = Rng::new(0xba5e_0002);
    let mut worst = 0.0_f64;
    for n in 0..1000 {
        let m = PlatformMotion::from_euler(rng.triple(0.5), rng.triple(2.0), rng.triple(10.0));
        // Random theta (not necessarily physical): the identity holds for every theta.
        let theta: Vec<f64> = own
            .iter()
            .map(|&x| x * (1.0 + rng.uniform(-0.5, 0.5)) + 0.01 * rng.uniform(-1.0, 1.0))
            .collect();
        let theta_b = DVector::from_vec(base.base_vector(&theta));
        let out = gen::regressor_base(&row_major(&m.r), &m.w.into(), &m.e.into());
        let y_b = DMatrix::from_row_slice(3, gen::BASE_PARAMETERS, &out.y);
        let tau = reference::inverse_dynamics(
            &params.with_standard_vector(&theta),
            &m,
            DynamicModel::Complete,
        )
        .expect("regular")
        .tau;
        let got = y_b * theta_b;
        let err =
            (0..3).map(|i| (got[i] - tau[i]).abs()).fold(0.0, f64::max) / tau.amax().max(1e-3);
        assert!(
            err <= 1e-12,
            "state {n}: Y_b theta_b = {got:?}, tau = {tau:?}, relative error {err:e}; {m:?}"
        );
        worst = worst.max(err);
    }
    eprintln!("worst relative error of Y_b theta_b: {worst:e}");
}
