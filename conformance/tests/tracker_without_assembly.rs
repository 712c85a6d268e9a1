//! The generated direct-kinematics tracker where the actuated angles admit no assembly.
//!
//! Both shipped robots have beta = gamma, so the orientation with z3_i = z1_i closes every
//! leg for any phi10 and the reference's list is never empty. A variant of the non-orthogonal
//! wrist with gamma = 85 degrees has no assembly for some actuated angles (about 8 % of random ones). Its tracker is
//! built by the generator and evaluated by the graph's interpreter (the arithmetic of the
//! generated code, in the same order), and compared with `reference::direct_kinematics`: no
//! assembly, no convergence, from any guess; a converged result is one of the assemblies.

use agile_wrist::reference;
use agile_wrist_codegen::expr::sym::Builder;
use agile_wrist_codegen::model::tracker::{direct_kinematics_track, TRACK_STEPS};
use agile_wrist_codegen::RobotParams;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::{RngExt, SeedableRng};

fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let e = a * b.transpose();
    0.5 * Vector3::new(
        e[(2, 1)] - e[(1, 2)],
        e[(0, 2)] - e[(2, 0)],
        e[(1, 0)] - e[(0, 1)],
    )
    .norm()
}

fn random_rotation(rng: &mut rand::rngs::StdRng) -> Matrix3<f64> {
    let axis = Unit::new_normalize(Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    ));
    *Rotation3::from_axis_angle(&axis, rng.random_range(0.0..std::f64::consts::PI)).matrix()
}

#[test]
fn no_assembly_means_no_convergence() {
    let mut params = RobotParams::non_orthogonal_wrist();
    params.gamma = 85f64.to_radians();
    params.validate().expect("a valid robot");
    let b = Builder::new();
    let t = direct_kinematics_track(&b, &params, TRACK_STEPS);
    let ids = |v: &[agile_wrist_codegen::expr::sym::Expr<'_>]| {
        v.iter().map(|e| e.id()).collect::<Vec<_>>()
    };
    let (r_ids, f_ids, d_ids) = (
        ids(&t.r.to_array().concat()),
        ids(&t.residual.to_array()),
        ids(&t.correction.to_array()),
    );
    let graph = b.graph();
    let mut rng = rand::rngs::StdRng::seed_from_u64(0x7AC4_0A55);
    let (mut empty, mut converged_runs, mut regular) = (0, 0, 0);
    for _ in 0..400 {
        let phi10: [f64; 3] =
            std::array::from_fn(|_| rng.random_range(-std::f64::consts::PI..std::f64::consts::PI));
        let assemblies = reference::direct_kinematics(&params, phi10, None).expect("isolated");
        let mut guesses: Vec<Matrix3<f64>> = assemblies
            .iter()
            .map(|a| a.r * Rotation3::from_axis_angle(&Vector3::x_axis(), 0.01).matrix())
            .collect();
        guesses.push(Matrix3::identity());
        guesses.extend((0..4).map(|_| random_rotation(&mut rng)));
        for guess in &guesses {
            let flat: Vec<f64> = (0..9).map(|k| guess[(k / 3, k % 3)]).collect();
            let v = graph.eval(&[&phi10, &flat]);
            let residual = f_ids
                .iter()
                .fold(0.0_f64, |m, id| m.max(v[id.index()].abs()));
            let error = d_ids
                .iter()
                .map(|id| v[id.index()].powi(2))
                .sum::<f64>()
                .sqrt();
            if residual <= 1e-10 && error <= 1e-10 {
                let r = Matrix3::from_fn(|i, j| v[r_ids[3 * i + j].index()]);
                let d = assemblies
                    .iter()
                    .map(|a| angle_between(&a.r, &r))
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d < 1e-9,
                    "phi10 {phi10:?}: converged to {r}, none of the {} assemblies",
                    assemblies.len()
                );
                converged_runs += 1;
            }
        }
        if assemblies.is_empty() {
            empty += 1;
        } else {
            regular += 1;
        }
    }
    println!(
        "gamma = 85 deg: {empty} of 400 random phi10 without assembly (never converged), \
         {regular} with, {converged_runs} converged runs (each to an assembly)"
    );
    assert!(
        empty > 10 && regular > 40,
        "both cases must occur: {empty}, {regular}"
    );
}
