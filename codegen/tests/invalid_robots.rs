//! Parameters built in code (not read by the loader) reach the generator unchecked: every
//! public entry of the generator (`generate`, `generate_c`, `entry_points`, `model_for`)
//! validates them itself and returns the loader's typed error, naming the field, never a panic.

use std::f64::consts::PI;
use std::panic::{catch_unwind, AssertUnwindSafe};

use agile_wrist_codegen::{
    entry_points, generate, generate_c, model_for, COptions, Options, ParamsError, RobotParams,
};
use rand::{rngs::StdRng, RngExt, SeedableRng};

/// The field an error names (its dotted path), as the loader reports it.
fn field_of(error: &ParamsError) -> String {
    match error {
        ParamsError::NonFinite { field }
        | ParamsError::NonPositiveMass { field, .. }
        | ParamsError::NonPositive { field, .. }
        | ParamsError::InertiaNotSymmetric { field }
        | ParamsError::InertiaNotPositiveDefinite { field }
        | ParamsError::InertiaTriangleInequality { field }
        | ParamsError::InertiaInconsistentWithCentreOfMass { field }
        | ParamsError::OutOfRange { field, .. }
        | ParamsError::Degenerate { field, .. } => field.clone(),
        ParamsError::InvalidMode { leg, .. } => format!("modes[{}]", leg.index()),
        other => panic!("not an error of a parameter: {other}"),
    }
}

/// Every generator entry refuses `params` with exactly the loader's error, without a panic;
/// returns that error.
fn refused_by_every_entry(params: &RobotParams, what: &str) -> ParamsError {
    let expected = params
        .validate()
        .expect_err(&format!("{what}: the loader accepts {params:#?}"));
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        [
            generate(params, &Options::default()).err(),
            generate(
                params,
                &Options {
                    batch: true,
                    ..Options::no_std_crate()
                },
            )
            .err(),
            generate_c(params, &COptions::default()).err(),
            entry_points(params).err(),
            model_for(params).err(),
        ]
    }));
    let results =
        outcome.unwrap_or_else(|_| panic!("{what}: the generator panicked on {params:#?}"));
    for (entry, got) in [
        "generate",
        "generate batch",
        "generate_c",
        "entry_points",
        "model_for",
    ]
    .iter()
    .zip(results)
    {
        assert_eq!(got.as_ref(), Some(&expected), "{what}: {entry}");
    }
    expected
}

/// The hostile tester's 14 parameter sets, built in code, each with the field it breaks.
fn tester_sets() -> Vec<(&'static str, RobotParams)> {
    let base = RobotParams::agile_wrist;
    let mut sets = vec![
        (
            "beta",
            RobotParams {
                beta: 0.0,
                ..base()
            },
        ),
        (
            "beta",
            RobotParams {
                beta: 1e-13,
                ..base()
            },
        ),
        (
            "beta",
            RobotParams {
                beta: PI - 1e-13,
                ..base()
            },
        ),
        ("beta", RobotParams { beta: PI, ..base() }),
        (
            "gamma",
            RobotParams {
                gamma: 0.0,
                ..base()
            },
        ),
        (
            "gamma",
            RobotParams {
                gamma: PI - 1e-13,
                ..base()
            },
        ),
        (
            "theta_b",
            RobotParams {
                theta_b: f64::NAN,
                ..base()
            },
        ),
        ("r", RobotParams { r: 1e308, ..base() }),
        (
            "r",
            RobotParams {
                r: f64::NAN,
                ..base()
            },
        ),
        (
            "leg_azimuths[1]",
            RobotParams {
                leg_azimuths: [0.0, 1.7e308, -2.0 * PI / 3.0],
                ..base()
            },
        ),
        (
            "delta_p",
            RobotParams {
                delta_p: f64::MAX,
                ..base()
            },
        ),
        (
            "modes[0]",
            RobotParams {
                modes: [0, 5, -3],
                ..base()
            },
        ),
    ];
    let mut nan_inertia = base();
    nan_inertia.platform.inertia[0][0] = f64::NAN;
    sets.push(("platform.inertia[0][0]", nan_inertia));
    let mut infinite_mass = base();
    infinite_mass.distal.mass = f64::INFINITY;
    sets.push(("distal.mass", infinite_mass));
    sets
}

#[test]
fn the_testers_fourteen_invalid_sets_are_refused_naming_the_field() {
    let sets = tester_sets();
    assert_eq!(sets.len(), 14);
    for (field, params) in &sets {
        let error = refused_by_every_entry(params, field);
        assert_eq!(field_of(&error), *field, "{error}");
        assert!(error.to_string().starts_with(field), "{error}");
    }
}

/// One field of the example robot, by its dotted path, set to `value` (modes take the value
/// rounded to an `i8`).
fn set_field(params: &mut RobotParams, field: usize, index: usize, value: f64) -> String {
    let i = index % 3;
    match field {
        0 => {
            params.leg_azimuths[i] = value;
            format!("leg_azimuths[{i}]")
        }
        1 => {
            params.theta_b = value;
            "theta_b".into()
        }
        2 => {
            params.beta = value;
            "beta".into()
        }
        3 => {
            params.gamma = value;
            "gamma".into()
        }
        4 => {
            params.theta_p = value;
            "theta_p".into()
        }
        5 => {
            params.delta_p = value;
            "delta_p".into()
        }
        6 => {
            params.r = value;
            "r".into()
        }
        7 => {
            params.gravity[i] = value;
            format!("gravity[{i}]")
        }
        8 => {
            // Any i8 that is neither 1 nor -1.
            let mode = (value.abs() % 127.0) as i8;
            params.modes[i] = if mode.abs() == 1 { 3 } else { mode };
            format!("modes[{i}]")
        }
        _ => {
            let (name, b) = match index / 3 % 3 {
                0 => ("proximal", &mut params.proximal),
                1 => ("distal", &mut params.distal),
                _ => ("platform", &mut params.platform),
            };
            match field {
                9 => {
                    b.mass = value;
                    format!("{name}.mass")
                }
                10 => {
                    b.com[i] = value;
                    format!("{name}.com[{i}]")
                }
                _ => {
                    let j = index / 9 % 3;
                    b.inertia[i][j] = value;
                    format!("{name}.inertia[{i}][{j}]")
                }
            }
        }
    }
}

/// Seeded property test: the example robot with one field set to a random invalid value (NaN,
/// an infinity, a huge or tiny magnitude, zero, a negative number, a link angle near 0 or pi,
/// a mode other than +-1). Whenever the loader refuses the set, every generator entry refuses
/// it with the same error and no panic; the error names the changed field or, for an inertia
/// entry that breaks symmetry or definiteness, its tensor.
#[test]
fn random_invalid_fields_are_refused_by_the_generator_seeded() {
    let mut rng = StdRng::seed_from_u64(0x1a7a_11d0);
    let bad = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        -f64::MAX,
        1e308,
        1e154,
        1e20,
        -1e20,
        0.0,
        -0.0,
        -1.0,
        5e-324,
        1e-13,
        PI,
        PI - 1e-13,
        -7.0,
    ];
    let mut refused = 0;
    for case in 0..400 {
        if refused == 40 {
            break;
        }
        let mut params = RobotParams::agile_wrist();
        let field = rng.random_range(0..12);
        let index = rng.random_range(0..27);
        let value = bad[rng.random_range(0..bad.len())];
        let name = set_field(&mut params, field, index, value);
        if params.validate().is_ok() {
            continue;
        }
        refused += 1;
        let error = refused_by_every_entry(&params, &format!("case {case}: {name} = {value:e}"));
        let named = field_of(&error);
        let tensor = name.split("[").next().unwrap_or_default();
        let body = name.split('.').next().unwrap_or_default();
        assert!(
            named == name || named == tensor || named == body,
            "case {case}: {name} = {value:e} reported as {named}: {error}"
        );
    }
    assert!(
        refused >= 30,
        "only {refused} of 40 random sets were invalid"
    );
}
