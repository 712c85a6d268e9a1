//! `generate` never panics on a robot that `RobotParams::validate` accepts: the ranges of
//! `agile_wrist_params::limits` keep every constant the generator forms finite.

use std::f64::consts::PI;

use agile_wrist_codegen::{entry_points, generate, Actuator, Body, Options, RobotParams};
use agile_wrist_params::limits::{
    LINK_ANGLE_MARGIN, MAX_ANGLE, MAX_FRICTION, MAX_GRAVITY, MAX_INERTIA, MAX_LENGTH, MAX_MASS,
    MAX_SIGN_RATE,
};
use agile_wrist_params::LegBodies;
use rand::{rngs::StdRng, RngExt, SeedableRng};

/// Generates, counts and parses the code of `params`, which must be valid.
fn generate_and_parse(params: &RobotParams, what: &str) {
    assert_eq!(params.validate(), Ok(()), "{what}: {params:#?}");
    let code = generate(params, &Options::default()).expect("valid robot generates");
    if let Err(error) = syn::parse_file(&code) {
        panic!("{what}: generated code does not parse: {error}\n{params:#?}");
    }
    // Every robot has the example robot's entry points.
    let names = |p: &RobotParams| {
        entry_points(p).map(|e| e.into_iter().map(|e| e.name).collect::<Vec<_>>())
    };
    assert_eq!(names(params), names(&RobotParams::agile_wrist()), "{what}");
}

/// The robot the hostile tester edited: the Agile Wrist from its TOML, with one line changed.
fn agile_wrist_with(
    key: &str,
    value: &str,
) -> Result<RobotParams, agile_wrist_params::ParamsError> {
    let text = RobotParams::agile_wrist().to_toml_string();
    let prefix = format!("{key} = ");
    let text: Vec<String> = text
        .lines()
        .map(|line| {
            if line.starts_with(&prefix) {
                format!("{prefix}{value}")
            } else {
                line.to_owned()
            }
        })
        .collect();
    RobotParams::from_toml_str(&(text.join("\n") + "\n"))
}

#[test]
fn robots_that_panicked_the_generator_are_rejected_by_the_loader_naming_the_field() {
    let cases = [
        ("beta", "3.14159265358979"),
        ("beta", "1e-13"),
        ("gamma", "3.141592653589793"),
        ("gamma", "1e-300"),
        ("r", "1e154"),
        ("r", "1e300"),
        ("delta_p", "1.7e308"),
        ("leg_azimuths", "[0.0, 1.7e308, -2.0943951023931953]"),
        ("gravity", "[0.0, 0.0, -1e300]"),
    ];
    for (key, value) in cases {
        // Whatever the loader accepts, the generator must survive; these it must refuse.
        match agile_wrist_with(key, value) {
            Ok(params) => {
                generate_and_parse(&params, &format!("{key} = {value}"));
                panic!("{key} = {value} was accepted");
            }
            Err(error) => assert!(
                error.to_string().starts_with(key),
                "{key} = {value}: {error}"
            ),
        }
    }
}

#[test]
fn robots_at_the_limits_generate() {
    let margin = LINK_ANGLE_MARGIN;
    let heavy = Body::disc_platform(MAX_MASS, MAX_LENGTH, [MAX_LENGTH; 3]);
    let light = Body::disc_platform(1e-300, 1e-3, [0.0; 3]);
    let corners = [
        (margin, margin),
        (PI - margin, PI - margin),
        (margin, PI - margin),
        (PI / 2.0 + 5e-13, PI - margin),
    ];
    for (beta, gamma) in corners {
        for (r, body) in [(MAX_LENGTH, &heavy), (1e-300, &light)] {
            let params = RobotParams {
                beta,
                gamma,
                r,
                // At the limit of the range, yet distinct legs (0, 2 pi/3, -2 pi/3 modulo
                // 2 pi) and platform joint axes off the platform axis: equal azimuths or
                // theta_p = 0 modulo pi are degenerate robots, which the loader refuses.
                leg_azimuths: [
                    MAX_ANGLE,
                    -MAX_ANGLE + 2.0 * PI / 3.0,
                    MAX_ANGLE - 2.0 * PI / 3.0,
                ],
                delta_p: MAX_ANGLE,
                theta_b: -MAX_ANGLE,
                theta_p: MAX_ANGLE - PI / 2.0,
                gravity: [MAX_GRAVITY, -MAX_GRAVITY, MAX_GRAVITY],
                modes: [1, -1, 1],
                proximal: body.clone(),
                distal: body.clone(),
                platform: body.clone(),
                ..RobotParams::agile_wrist()
            };
            generate_and_parse(&params, &format!("beta {beta}, gamma {gamma}, r {r:e}"));
        }
    }
}

/// A random number in `[lo, hi]`, often one of the ends or near them.
fn edgy(rng: &mut StdRng, lo: f64, hi: f64) -> f64 {
    match rng.random_range(0..6) {
        0 => lo,
        1 => hi,
        2 => lo + (hi - lo) * rng.random_range(0.0..1e-9),
        3 => hi - (hi - lo) * rng.random_range(0.0..1e-9),
        // Near a multiple of pi/12 (exact trigonometry) when that is in range.
        4 => {
            let k = rng.random_range(-24..=24);
            let x = f64::from(k) * PI / 12.0 + rng.random_range(-2e-12..2e-12);
            x.clamp(lo, hi)
        }
        _ => rng.random_range(lo..=hi),
    }
}

/// A positive number in `(0, hi]`, log-uniform down to 1e-300, or `hi`.
fn magnitude(rng: &mut StdRng, hi: f64) -> f64 {
    if rng.random_bool(0.2) {
        hi
    } else {
        hi * 10f64.powf(-rng.random_range(0.0..300.0))
    }
}

/// A random body that passes validation: a disc or an arc, or a point-like body with a
/// random diagonal tensor, in the allowed ranges.
fn random_body(rng: &mut StdRng) -> Body {
    loop {
        let mass = magnitude(rng, MAX_MASS);
        let size = magnitude(rng, MAX_LENGTH);
        let body = match rng.random_range(0..3) {
            0 => {
                let com = std::array::from_fn(|_| edgy(rng, -size, size));
                Body::disc_platform(mass, size, com)
            }
            1 => Body::thin_arc(mass, size, edgy(rng, LINK_ANGLE_MARGIN, PI)),
            _ => {
                let j = magnitude(rng, MAX_INERTIA);
                let (a, b) = (rng.random_range(0.5..1.0), rng.random_range(0.5..1.0));
                Body {
                    mass,
                    com: [0.0; 3],
                    inertia: [[j * a, 0.0, 0.0], [0.0, j * b, 0.0], [0.0, 0.0, j]],
                }
            }
        };
        let params = RobotParams {
            platform: body.clone(),
            ..RobotParams::agile_wrist()
        };
        if params.validate().is_ok() {
            return body;
        }
    }
}

/// Sometimes (one draw in sixteen) a value from far outside the allowed range, else `value`.
fn wild(rng: &mut StdRng, value: f64, outside: &[f64]) -> f64 {
    if rng.random_bool(0.0625) {
        outside[rng.random_range(0..outside.len())]
    } else {
        value
    }
}

/// Seeded fuzz: random robots, geometry often at or near the limits and now and then beyond
/// them (the values that panicked the generator before the loader refused them): every robot
/// `validate` accepts generates code that parses, and every robot it refuses is refused with
/// the name of a field. 60 robots keep this under ten seconds in a debug build.
#[test]
// 3.14159265358979 is the tester's value, deliberately not PI.
#[allow(clippy::approx_constant)]
fn random_valid_robots_generate_code_that_parses_seeded() {
    let mut rng = StdRng::seed_from_u64(0x9e7e_7a7e);
    let near_0_or_pi = [1e-13, -0.0, 5e-324, PI, PI - 1e-13, 3.14159265358979, 1e-4];
    let huge = [1e154, 1e200, f64::MAX, -f64::MAX, 1e20];
    let (mut accepted, mut refused) = (0, 0);
    for case in 0..60 {
        let angle = |rng: &mut StdRng| {
            let value = edgy(rng, -MAX_ANGLE, MAX_ANGLE);
            wild(rng, value, &huge)
        };
        let link = |rng: &mut StdRng| {
            let value = edgy(rng, LINK_ANGLE_MARGIN, PI - LINK_ANGLE_MARGIN);
            wild(rng, value, &near_0_or_pi)
        };
        let r = magnitude(&mut rng, MAX_LENGTH);
        let mut params = RobotParams {
            name: format!("random robot {case}"),
            // Legs about a third of a turn apart (equal azimuths modulo 2 pi are refused as
            // degenerate, which the edges of the angle range would give most of the time),
            // now and then wild.
            leg_azimuths: std::array::from_fn(|i| {
                let spread = 2.0 * PI / 3.0 * (i as f64 - 1.0);
                let value = spread + edgy(&mut rng, -1.0, 1.0);
                wild(&mut rng, value, &huge)
            }),
            theta_b: angle(&mut rng),
            beta: link(&mut rng),
            gamma: link(&mut rng),
            // Like the link angles: 0 and pi (modulo 2 pi) are degenerate.
            theta_p: link(&mut rng),
            delta_p: angle(&mut rng),
            r: wild(&mut rng, r, &huge[..3]),
            modes: std::array::from_fn(|_| if rng.random_bool(0.5) { 1 } else { -1 }),
            gravity: std::array::from_fn(|_| {
                let g = edgy(&mut rng, -MAX_GRAVITY, MAX_GRAVITY);
                wild(&mut rng, g, &huge)
            }),
            proximal: random_body(&mut rng),
            distal: random_body(&mut rng),
            platform: random_body(&mut rng),
            // Now and then a leg with links of its own, and actuators with friction.
            legs: std::array::from_fn(|_| LegBodies {
                proximal: rng.random_bool(0.2).then(|| random_body(&mut rng)),
                distal: rng.random_bool(0.2).then(|| random_body(&mut rng)),
            }),
            actuators: std::array::from_fn(|_| {
                if rng.random_bool(0.5) {
                    Actuator::NONE
                } else {
                    Actuator {
                        inertia: magnitude(&mut rng, MAX_INERTIA),
                        viscous: magnitude(&mut rng, MAX_FRICTION),
                        coulomb: magnitude(&mut rng, MAX_FRICTION),
                        sign_rate: magnitude(&mut rng, MAX_SIGN_RATE),
                    }
                }
            }),
        };
        if rng.random_bool(0.125) {
            params.distal.mass = 1e300;
        }
        match params.validate() {
            Ok(()) => {
                accepted += 1;
                generate_and_parse(&params, &format!("case {case}"));
            }
            Err(error) => {
                refused += 1;
                let message = error.to_string();
                assert!(
                    [
                        "leg_azimuths",
                        "theta",
                        "beta",
                        "gamma",
                        "delta_p",
                        "r ",
                        "gravity",
                        "distal"
                    ]
                    .iter()
                    .any(|field| message.starts_with(field)),
                    "case {case}: {message}"
                );
            }
        }
    }
    // Both sides of the boundary are exercised.
    assert!(
        accepted >= 10 && refused >= 10,
        "{accepted} accepted, {refused} refused"
    );
}
