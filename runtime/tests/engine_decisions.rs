//! The decision of both engines is defined once (docs/model.md section 12): the same input
//! bounds, the same validity figures through the same `validity::check`, and a finiteness
//! test of every returned number. These tests pin the states where the engines used to
//! disagree, and check that no NaN leaves an engine inside `Ok`.

use agile_wrist::error::{MAX_ACCELERATION, MAX_RATE, PARALLEL_SINGULARITY_TOLERANCE};
use agile_wrist::generated::{self, row_major};
use agile_wrist::platform::{ry, rz};
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::validity::{check, Validity};
use agile_wrist::{Leg, ModelError, PlatformMotion, RobotParams};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The verdicts of both engines at every entry point with rates: (name, generated, reference).
fn verdicts(m: &PlatformMotion) -> Vec<(&'static str, Option<ModelError>, Option<ModelError>)> {
    let params = RobotParams::agile_wrist();
    let mut out = vec![(
        "kinematics",
        generated::kinematics(m).err(),
        reference::kinematics(&params, m).err(),
    )];
    for model in DynamicModel::ALL {
        out.push((
            model.name(),
            generated::inverse_dynamics(m, model).err(),
            reference::inverse_dynamics(&params, m, model).err(),
        ));
    }
    out
}

fn assert_agree(m: &PlatformMotion, want: Option<ModelError>) {
    for (name, g, r) in verdicts(m) {
        assert_eq!(g, r, "{name} disagrees at {m:?}");
        assert_eq!(r, want, "{name} at {m:?}");
    }
}

/// The hostile tester's states: w = (1.5e154, 0, 0) at R = I (generated Overflow, reference
/// Ok) and e = (f64::MAX, 0, 0) (generated Ok, reference Overflow).
#[test]
fn huge_rates_and_accelerations_give_overflow_in_both_engines() {
    let mut m = PlatformMotion::at_rest(Matrix3::identity());
    m.w.x = 1.5e154;
    assert_agree(&m, Some(ModelError::Overflow));
    let mut m = PlatformMotion::at_rest(Matrix3::identity());
    m.e.x = f64::MAX;
    assert_agree(&m, Some(ModelError::Overflow));
    // Just beyond the bounds, and at them.
    let mut m = PlatformMotion::at_rest(Matrix3::identity());
    m.w.y = -MAX_RATE * (1.0 + f64::EPSILON);
    assert_agree(&m, Some(ModelError::Overflow));
    m.w.y = -MAX_RATE;
    m.e.z = MAX_ACCELERATION;
    assert_agree(&m, None);
    m.e.z = MAX_ACCELERATION * (1.0 + f64::EPSILON);
    assert_agree(&m, Some(ModelError::Overflow));
}

/// The orientation that puts the platform axis of `leg` on its actuator axis.
fn axis_on_axis(params: &RobotParams, leg: Leg) -> Matrix3<f64> {
    let i = leg.index();
    let z1 = (ry(params.theta_b) * rz(params.leg_azimuths[i]))
        .row(2)
        .transpose();
    let n = (ry(params.theta_p) * rz(params.leg_azimuths[i] + params.delta_p))
        .row(2)
        .transpose();
    *Rotation3::rotation_between(&z1, &n)
        .expect("axes are not opposite")
        .matrix()
}

/// Within the bounds no result overflows, even next to the leg singularities with the largest
/// rates and accelerations: both engines return finite numbers (seeded).
#[test]
fn largest_accepted_inputs_near_singularities_give_finite_results() {
    let params = RobotParams::agile_wrist();
    let mut rng = StdRng::seed_from_u64(1);
    let mut accepted = 0;
    for i in 0..600 {
        let axis = Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)));
        let turn = Rotation3::from_axis_angle(&axis, rng.random_range(1e-7..1e-5));
        let sign = |rng: &mut StdRng| if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let m = PlatformMotion {
            r: axis_on_axis(&params, Leg::ALL[i % 3]) * turn.matrix(),
            w: Vector3::from_fn(|_, _| sign(&mut rng) * MAX_RATE),
            e: Vector3::from_fn(|_, _| sign(&mut rng) * MAX_ACCELERATION),
        };
        for (name, g, r) in verdicts(&m) {
            assert_eq!(g, r, "{name} at {m:?}");
            assert!(
                !matches!(r, Some(ModelError::Overflow)),
                "{name} overflowed at {m:?}"
            );
            accepted += usize::from(r.is_none());
        }
    }
    assert!(accepted > 1000, "{accepted} accepted");
}

/// The reference's validity figures are the generated code's, bit for bit, and its det K
/// agrees to rounding, at seeded random orientations of the whole rotation group.
#[test]
fn validity_figures_of_the_engines_are_the_same_numbers() {
    let params = RobotParams::agile_wrist();
    let mut rng = StdRng::seed_from_u64(2);
    for _ in 0..20_000 {
        let axis = Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)));
        let r = *Rotation3::from_axis_angle(&axis, rng.random_range(-3.2..3.2)).matrix();
        let g = agile_wrist_generated::kinematics(&row_major(&r), &[0.1; 3], &[0.0; 3]).validity;
        for leg in Leg::ALL {
            let f = reference::positions::reach_figures(&params, &r, leg);
            let i = leg.index();
            assert_eq!(f.reach.to_bits(), g.reach[i].to_bits(), "reach at {r:?}");
            assert_eq!(f.rho_sq.to_bits(), g.rho_sq[i].to_bits(), "rho^2 at {r:?}");
            assert_eq!(f.det_z.to_bits(), g.det_z[i].to_bits(), "det Z at {r:?}");
        }
        if let Ok(k) = reference::kinematics(&params, &PlatformMotion::at_rest(r)) {
            assert!(
                (k.det_k - g.det_k).abs() <= 1e-12 * g.det_k.abs(),
                "det K {} vs {} at {r:?}",
                k.det_k,
                g.det_k
            );
        }
    }
}

/// Around the leg-singular threshold |det Z| = 1e-7 the engines' verdicts agree at every
/// probe, since they decide on the same bits (the tester's probes within 4e-14 rad of a
/// crossing), except within the documented band of the parallel figure: at the Agile Wrist's
/// leg singularities det N is about det Z, so that threshold is crossed nearby.
#[test]
fn verdicts_agree_at_probes_across_the_leg_singular_threshold() {
    let params = RobotParams::agile_wrist();
    let mut rng = StdRng::seed_from_u64(3);
    let (mut probes, mut singular, mut band) = (0, 0, 0);
    for i in 0..90 {
        let leg = Leg::ALL[i % 3];
        let axis = Unit::new_normalize(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)));
        let r0 = axis_on_axis(&params, leg);
        let at = |t: f64| PlatformMotion {
            r: r0 * Rotation3::from_axis_angle(&axis, t).matrix(),
            w: Vector3::new(0.3, -0.2, 0.1),
            e: Vector3::new(1.0, 2.0, -1.5),
        };
        let singular_at = |t: f64| reference::kinematics(&params, &at(t)).is_err();
        let (mut lo, mut hi) = (1e-9, 1e-5);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if singular_at(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        for k in 0..60 {
            let delta = 1e-17 * 1.4f64.powi(k);
            for t in [lo - delta, lo, hi, hi + delta] {
                let m = at(t);
                let g =
                    agile_wrist_generated::kinematics(&row_major(&m.r), &m.w.into(), &m.e.into())
                        .validity;
                // det N = det K det Z_A det Z_B det Z_C comes from each engine's own axes:
                // within a relative 1e-8 of its threshold the verdicts may differ.
                let scaled = (g.det_k * g.det_z[0] * g.det_z[1] * g.det_z[2]).abs();
                if (scaled - PARALLEL_SINGULARITY_TOLERANCE).abs()
                    < 1e-8 * PARALLEL_SINGULARITY_TOLERANCE
                {
                    band += 1;
                    continue;
                }
                for (name, g, r) in verdicts(&m) {
                    assert_eq!(g, r, "{name} at {m:?}");
                    singular += usize::from(r.is_some());
                    probes += 1;
                }
                let v = Validity {
                    reach: g.reach,
                    rho_sq: g.rho_sq,
                    det_z: g.det_z,
                    det_k: g.det_k,
                };
                assert_eq!(check(&v).err(), reference::kinematics(&params, &m).err());
            }
        }
    }
    println!("{probes} probes, {singular} errors, {band} in the parallel band");
    assert!(
        singular > 1000 && probes - singular > 1000,
        "{singular} of {probes}"
    );
}

/// A robot whose azimuth plus delta_p overflows (the loader refuses it; built here directly):
/// its constants are NaN, and no entry point of the reference may return Ok with NaN.
#[test]
fn broken_robot_constants_never_give_nan_inside_ok() {
    let mut overflowing = RobotParams::agile_wrist();
    overflowing.leg_azimuths[1] = f64::MAX;
    overflowing.delta_p = f64::MAX;
    let mut nan_link = RobotParams::agile_wrist();
    nan_link.beta = f64::NAN;
    let mut nan_mass = RobotParams::agile_wrist();
    nan_mass.platform.mass = f64::NAN;
    let m = PlatformMotion::from_euler([0.1, -0.2, 0.05], [0.3, 0.1, -0.2], [1.0, 0.0, 2.0]);
    for (name, params) in [
        ("overflowing azimuth", &overflowing),
        ("NaN beta", &nan_link),
        ("NaN mass", &nan_mass),
    ] {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match reference::inverse_kinematics(params, &m.r) {
            Ok(p) => {
                let a = p.angles();
                assert!(
                    finite(&[a.phi10, a.phi21, a.phi32].concat()),
                    "{name}: {a:?}"
                );
            }
            Err(e) => assert_ne!(name, "NaN mass", "{e}"),
        }
        if let Ok(k) = reference::kinematics(params, &m) {
            let j = k.joints();
            assert!(
                finite(&j.omega.concat()) && finite(&j.epsilon.concat()),
                "{name}"
            );
        }
        for model in DynamicModel::ALL {
            let d = reference::inverse_dynamics(params, &m, model);
            assert!(d.is_err(), "{name} {model:?}: {d:?}");
        }
    }
    // The overflowing robot's figures are NaN, which count as singular.
    assert_eq!(
        reference::inverse_kinematics(&overflowing, &m.r).err(),
        Some(ModelError::LegSingular { leg: Leg::B })
    );
}

/// The shared figure det Z = -m sin(beta) S is the triple product z1 . (z2 x z3) of the
/// reference's own axes (the identity the figure rests on), at seeded orientations of both
/// robots.
#[test]
fn det_z_figure_is_the_triple_product_of_the_reference_axes() {
    let mut rng = StdRng::seed_from_u64(4);
    for params in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        for _ in 0..5_000 {
            let a = [0; 3].map(|_| rng.random_range(-0.8..0.8));
            let m = PlatformMotion::from_euler(a, [0.0; 3], [0.0; 3]);
            let Ok(p) = reference::inverse_kinematics(&params, &m.r) else {
                continue;
            };
            for l in &p.legs {
                let [z1, z2, z3] = l.axes();
                let triple = z1.dot(&z2.cross(&z3));
                assert!(
                    (l.figures.det_z - triple).abs() < 1e-14,
                    "{}: figure {} vs triple product {triple} at {a:?}",
                    params.name,
                    l.figures.det_z
                );
            }
        }
    }
}
