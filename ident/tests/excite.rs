//! The excitation trajectory (ident::excite): at rest at home at both ends, derivatives that
//! are the time derivatives of the angles, bad settings refused, and a design that improves on
//! its start while meeting every limit at 1 kHz.

use agile_wrist_ident::excite::{
    condition_number, design, stacked, violation, Evaluator, ExcitationError, ExcitationSpec,
    FourierTrajectory,
};

fn trajectory() -> FourierTrajectory {
    let free: Vec<f64> = (0..18).map(|i| 0.02 * ((i as f64) * 1.7).sin()).collect();
    FourierTrajectory::from_free(3.0, 4, &free)
}

#[test]
fn the_trajectory_starts_and_ends_at_rest_at_home() {
    let f = trajectory();
    for t in [0.0, 3.0] {
        let (q, qd, qdd) = f.euler(t);
        for k in 0..3 {
            assert!(
                q[k].abs() < 1e-15 && qd[k].abs() < 1e-13 && qdd[k].abs() < 1e-12,
                "t = {t}: {q:?} {qd:?} {qdd:?}"
            );
        }
    }
    // And it moves in between.
    assert!(f.euler(0.7).0.iter().any(|x| x.abs() > 1e-3));
}

#[test]
fn the_rates_are_the_derivatives_of_the_angles() {
    let f = trajectory();
    let h = 1e-5;
    for t in [0.3, 1.1, 2.4] {
        let (_, qd, qdd) = f.euler(t);
        let (before, after) = (f.euler(t - h), f.euler(t + h));
        for k in 0..3 {
            let rate = (after.0[k] - before.0[k]) / (2.0 * h);
            let acceleration = (after.1[k] - before.1[k]) / (2.0 * h);
            assert!(
                (rate - qd[k]).abs() < 1e-8,
                "t = {t}, angle {k}: {rate} vs {}",
                qd[k]
            );
            assert!((acceleration - qdd[k]).abs() < 1e-7, "t = {t}, angle {k}");
        }
    }
}

#[test]
fn bad_settings_are_refused() {
    for spec in [
        ExcitationSpec {
            harmonics: 1,
            ..ExcitationSpec::default()
        },
        ExcitationSpec {
            duration: f64::NAN,
            ..ExcitationSpec::default()
        },
        ExcitationSpec {
            min_inv_cond: 1.5,
            ..ExcitationSpec::default()
        },
        ExcitationSpec {
            max_tilt: 0.0,
            ..ExcitationSpec::default()
        },
    ] {
        let out = design(&spec, &Evaluator::Generated);
        assert!(
            matches!(out, Err(ExcitationError::BadSpec { .. })),
            "{spec:?}: {out:?}"
        );
    }
}

#[test]
fn a_small_design_improves_on_its_start_within_the_limits() {
    let spec = ExcitationSpec {
        duration: 1.0,
        harmonics: 3,
        grid: 60,
        iterations: 60,
        restarts: 1,
        ..ExcitationSpec::default()
    };
    let out = design(&spec, &Evaluator::Generated).expect("design");
    println!(
        "cond {} from {} in {} evaluations",
        out.condition_number, out.start_condition_number, out.evaluations
    );
    assert!(out.condition_number < out.start_condition_number);
    assert_eq!(out.samples.len(), 1001);
    for s in &out.samples {
        assert_eq!(violation(&spec, &s.point, 1.0), None, "t = {}", s.t);
    }
    let nb = Evaluator::Generated.base_parameters();
    assert_eq!(
        condition_number(&stacked(&out.samples, nb)),
        out.condition_number
    );
}
