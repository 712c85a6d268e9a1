//! Hostile probes of the generator's own validation (issue 16 follow-up).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::PI;
use std::panic::{catch_unwind, AssertUnwindSafe};

use agile_wrist_codegen::{
    entry_points, generate, generate_c, model_for, COptions, Options, Precision, RobotParams,
};

fn run_all(p: &RobotParams) -> Result<Vec<Result<(), String>>, ()> {
    catch_unwind(AssertUnwindSafe(|| {
        vec![
            generate(p, &Options::default())
                .map(|_| ())
                .map_err(|e| e.to_string()),
            generate(
                p,
                &Options {
                    precision: Precision::F32,
                    ..Options::default()
                },
            )
            .map(|code| {
                let bad = |c: &str| {
                    c.matches("NAN").count()
                        + c.matches("INFINITY").count()
                        + c.matches("inf").count()
                };
                let base = generate(
                    &RobotParams::agile_wrist(),
                    &Options {
                        precision: Precision::F32,
                        ..Options::default()
                    },
                )
                .unwrap();
                assert_eq!(bad(&code), bad(&base), "non-finite constant");
            })
            .map_err(|e| e.to_string()),
            generate(
                p,
                &Options {
                    batch: true,
                    ..Options::no_std_crate()
                },
            )
            .map(|_| ())
            .map_err(|e| e.to_string()),
            generate_c(p, &COptions::default())
                .map(|_| ())
                .map_err(|e| e.to_string()),
            entry_points(p).map(|_| ()).map_err(|e| e.to_string()),
            model_for(p).map(|_| ()).map_err(|e| e.to_string()),
        ]
    }))
    .map_err(|_| ())
}

#[test]
#[ignore = "slow hostile probe (issue 16 follow-up); run with --ignored"]
fn extreme_valid_and_invalid() {
    let base = RobotParams::agile_wrist();
    let mut cases: Vec<(&str, RobotParams)> = Vec::new();
    macro_rules! case {
        ($name:expr, |$p:ident| $body:expr) => {{
            let mut $p = base.clone();
            $body;
            cases.push(($name, $p));
        }};
    }
    case!("r tiny subnormal", |p| p.r = 5e-324);
    case!("r 1e-300", |p| p.r = 1e-300);
    case!("r 1000", |p| p.r = 1000.0);
    case!("beta min", |p| p.beta = 1e-3);
    case!("beta max", |p| p.beta = PI - 1e-3);
    case!("gamma min", |p| p.gamma = 1e-3);
    case!("beta gamma min", |p| {
        p.beta = 1e-3;
        p.gamma = 1e-3
    });
    case!("theta_b 0", |p| p.theta_b = 0.0);
    case!("theta_b pi", |p| p.theta_b = PI);
    case!("theta_p 1e-3", |p| p.theta_p = 1.0001e-3);
    case!("azimuths max", |p| p.leg_azimuths =
        [2.0 * PI + 1e-9, -2.0 * PI - 1e-9, 1.0]);
    case!("delta_p -2pi", |p| p.delta_p = -2.0 * PI - 1e-9);
    case!("mass subnormal", |p| p.platform.mass = 5e-324);
    case!("mass max", |p| p.platform.mass = 1e6);
    case!("inertia tiny", |p| {
        p.platform.com = [0.0; 3];
        p.platform.inertia = [[1e-300, 0.0, 0.0], [0.0, 1e-300, 0.0], [0.0, 0.0, 1e-300]]
    });
    case!("inertia subnormal", |p| {
        p.platform.com = [0.0; 3];
        p.platform.inertia = [[5e-324, 0.0, 0.0], [0.0, 5e-324, 0.0], [0.0, 0.0, 5e-324]]
    });
    case!("inertia max", |p| {
        p.platform.mass = 1e6;
        p.platform.com = [1e3, 0.0, 0.0];
        p.platform.inertia = [[1e13, 0.0, 0.0], [0.0, 1e13, 0.0], [0.0, 0.0, 1e13]]
    });
    case!("gravity max", |p| p.gravity = [1e3, -1e3, 1e3]);
    case!("gravity zero", |p| p.gravity = [0.0; 3]);
    case!("gravity subnormal", |p| p.gravity = [5e-324, 0.0, 0.0]);
    // invalid
    case!("modes 0", |p| p.modes = [0, 1, 1]);
    case!("modes i8 min", |p| p.modes = [1, i8::MIN, 1]);
    case!("theta_b nan", |p| p.theta_b = f64::NAN);
    case!("r negative zero", |p| p.r = -0.0);
    case!("r inf", |p| p.r = f64::INFINITY);
    case!("beta just below", |p| p.beta = 1e-3 - 1e-18);
    case!("azimuth 1e300", |p| p.leg_azimuths[1] = 1e300);
    case!("inertia -0", |p| {
        p.platform.com = [0.0; 3];
        p.platform.inertia = [[-0.0, 0.0, 0.0], [0.0, -0.0, 0.0], [0.0, 0.0, -0.0]]
    });
    case!("com 1e300", |p| p.platform.com = [1e300, 0.0, 0.0]);
    case!("name with NUL", |p| p.name = "a\0b".into());
    case!("name huge", |p| p.name = "x".repeat(1 << 20));
    case!("name */ splice", |p| p.name =
        "x */ int y; /* \\\n z".into());
    let mut bad = 0;
    for (name, p) in &cases {
        let v = p.validate();
        match run_all(p) {
            Err(()) => {
                println!("PANIC: {name} (validate: {v:?})");
                bad += 1;
            }
            Ok(results) => {
                let oks = results.iter().filter(|r| r.is_ok()).count();
                let consistent =
                    (oks == results.len()) == v.is_ok() && (oks == 0 || oks == results.len());
                println!(
                    "{name}: validate {:?}, entries ok {oks}/{}: {:?}",
                    v.as_ref().err().map(|e| e.to_string()),
                    results.len(),
                    results.iter().find_map(|r| r.as_ref().err())
                );
                if !consistent {
                    println!("  INCONSISTENT");
                    bad += 1;
                }
            }
        }
    }
    assert_eq!(bad, 0);
}
