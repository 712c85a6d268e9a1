//! The generated velocity map (K, K^-1, singular values) against the reference, whose
//! singular values are nalgebra's SVD: at random regular states, at the isotropic home pose
//! of the Agile Wrist (all three singular values equal), near it, and along the torsion
//! poses R = rz(sigma), where the three-fold symmetry of the wrist makes two singular values
//! equal; plus the agreement of the two engines on errors over the whole rotation group.

mod common;

use agile_wrist::generated;
use agile_wrist::platform::{euler_to_rotation, rz};
use agile_wrist::reference::{self, VelocityMap};
use agile_wrist::{ModelError, RobotParams};
use common::Rng;
use nalgebra::{Matrix3, Rotation3};

/// Relative tolerance of the model document's "generated vs reference" check.
const TOL: f64 = 1e-12;

/// Both engines at `r`, which must both succeed.
fn both(r: &Matrix3<f64>) -> (VelocityMap, VelocityMap) {
    let params = RobotParams::agile_wrist();
    match (generated::jacobian(r), reference::jacobian(&params, r)) {
        (Ok(g), Ok(f)) => (g, f),
        (g, f) => {
            panic!("jacobian rejected a regular pose: generated {g:?}, reference {f:?}\nR = {r}")
        }
    }
}

/// Largest relative error of every output (matrices relative to their largest entry,
/// singular values and the inverse condition number relative to themselves).
fn errors(g: &VelocityMap, f: &VelocityMap) -> [f64; 5] {
    let rel_m = |a: &Matrix3<f64>, b: &Matrix3<f64>| (a - b).amax() / b.amax();
    let sv = (0..3).fold(0.0_f64, |m, i| {
        m.max((g.singular_values[i] - f.singular_values[i]).abs() / f.singular_values[i])
    });
    [
        rel_m(&g.k_matrix, &f.k_matrix),
        rel_m(&g.k_inverse, &f.k_inverse),
        (g.det_k - f.det_k).abs() / f.det_k.abs(),
        sv,
        (g.inverse_condition - f.inverse_condition).abs() / f.inverse_condition,
    ]
}

const NAMES: [&str; 5] = ["K", "K^-1", "det K", "singular values", "inverse condition"];

#[test]
fn generated_jacobian_matches_reference_at_regular_states() {
    let mut rng = Rng::new(0x7AC0_B1A2);
    let mut worst = [(0.0_f64, [0.0; 3]); 5];
    for _ in 0..10_000 {
        let alpha = rng.triple(0.5);
        let r = euler_to_rotation(alpha);
        let (g, f) = both(&r);
        for (k, err) in errors(&g, &f).into_iter().enumerate() {
            assert!(
                err <= TOL,
                "{}: relative error {err:e} at Euler angles {alpha:?}\ngenerated {g:?}\nreference {f:?}",
                NAMES[k]
            );
            if err > worst[k].0 {
                worst[k] = (err, alpha);
            }
        }
        // K^-1 is the inverse, the inverse condition number is in [0, 1].
        assert!((g.k_matrix * g.k_inverse - Matrix3::identity()).amax() < 1e-13);
        assert!(g.inverse_condition > 0.0 && g.inverse_condition <= 1.0);
    }
    for (k, (err, alpha)) in worst.iter().enumerate() {
        println!(
            "{}: worst relative error {err:.2e} at Euler angles {alpha:?}",
            NAMES[k]
        );
    }
}

#[test]
fn singular_values_are_exact_at_the_isotropic_home_pose() {
    let (g, f) = both(&Matrix3::identity());
    println!(
        "home: generated {:?} {:e}, SVD {:?} {:e}",
        g.singular_values.as_slice(),
        1.0 - g.inverse_condition,
        f.singular_values.as_slice(),
        1.0 - f.inverse_condition
    );
    for i in 0..3 {
        assert!(
            (g.singular_values[i] - 1.0).abs() <= 4.0 * f64::EPSILON,
            "{g:?}"
        );
    }
    assert!(1.0 - g.inverse_condition <= 4.0 * f64::EPSILON, "{g:?}");
}

/// Near the home pose all three singular values nearly coincide; along the torsion poses two
/// do exactly. Where closed forms through `acos` (or `sqrt(p^3 - q^2)`) lose half their digits,
/// these must agree with the SVD to the rounding level.
#[test]
fn singular_values_stay_accurate_where_they_coincide() {
    let mut rng = Rng::new(0x5EED_0D0B);
    let mut worst = (0.0_f64, String::new());
    let mut record = |r: &Matrix3<f64>, what: String| {
        let (g, f) = both(r);
        let err = errors(&g, &f)[3].max(errors(&g, &f)[4]);
        assert!(err <= TOL, "{what}: relative error {err:e}\n{g:?}\n{f:?}");
        if err > worst.0 {
            worst = (err, what);
        }
    };
    for k in 1..=15 {
        let angle = 10f64.powi(-k);
        for _ in 0..20 {
            let axis = nalgebra::Unit::new_normalize(rng.direction());
            let r = *Rotation3::from_axis_angle(&axis, angle).matrix();
            record(
                &r,
                format!("{angle:e} rad from home about {:?}", axis.as_slice()),
            );
        }
    }
    for k in -100..=100 {
        let sigma = 0.005 * f64::from(k);
        let r = rz(sigma);
        // The symmetry makes two singular values equal (to rounding, in the SVD too).
        let f = reference::jacobian(&RobotParams::agile_wrist(), &r).expect("regular");
        let sv = f.singular_values;
        assert!(
            (sv[0] - sv[1]).abs().min((sv[1] - sv[2]).abs()) < 1e-14 * sv[0],
            "torsion {sigma}: {sv:?}"
        );
        record(&r, format!("torsion {sigma}"));
        // And slightly off the symmetric poses, where they are close but distinct.
        for off in [1e-9, 1e-6, 1e-3] {
            let tilt = euler_to_rotation([off, -0.5 * off, 0.0]) * r;
            record(&tilt, format!("torsion {sigma}, tilt {off:e}"));
        }
    }
    println!(
        "coinciding singular values: worst relative error {:.2e} at {}",
        worst.0, worst.1
    );
}

/// Over the whole rotation group (unreachable poses and singularities included), both
/// engines give the same verdict: the same error, or both Ok.
#[test]
fn both_engines_agree_on_errors() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0xE770_0001);
    let mut counts = std::collections::BTreeMap::<String, usize>::new();
    for _ in 0..20_000 {
        let r = rng.rotation();
        let g = generated::jacobian(&r).map(|_| ());
        let f = reference::jacobian(&params, &r).map(|_| ());
        assert_eq!(g, f, "verdicts differ at R = {r}");
        *counts.entry(format!("{g:?}")).or_default() += 1;
    }
    println!("verdicts: {counts:?}");
    // The Agile Wrist reaches every orientation (beta = gamma = pi/2), and singular poses have
    // measure zero: put the platform joint axis of each leg on its actuator axis,
    // z3 = R^T v = +-z1, where rho = 0 and both engines must report that leg singular.
    for (leg, l) in agile_wrist::Leg::ALL.into_iter().enumerate() {
        let a_3p = common::a_3p(&params, leg);
        let z1 = common::a_10(&params, leg, 0.0).row(2).transpose();
        let v = a_3p.row(2).transpose();
        for sign in [1.0, -1.0] {
            // R^T maps v to sign z1.
            let rot = Rotation3::rotation_between(&v, &(z1 * sign)).expect("not opposite");
            let r = rot.matrix().transpose();
            let g = generated::jacobian(&r).map(|_| ());
            let f = reference::jacobian(&params, &r).map(|_| ());
            assert_eq!(g, f, "leg {l}, sign {sign}");
            assert_eq!(
                g,
                Err(ModelError::LegSingular { leg: l }),
                "leg {l}, sign {sign}"
            );
        }
    }
    // Bad inputs.
    let mut bad = Matrix3::identity();
    bad[(0, 1)] = f64::NAN;
    assert_eq!(
        generated::jacobian(&bad).map(|_| ()),
        Err(ModelError::NonFinite { input: "R" })
    );
    let scaled = Matrix3::identity() * 1.1;
    assert!(matches!(
        generated::jacobian(&scaled),
        Err(ModelError::NotARotation { .. })
    ));
}
