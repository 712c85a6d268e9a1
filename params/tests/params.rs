//! Robot parameters: example robots, the files in `robots/`, TOML round trips and validation.

use std::path::PathBuf;

use agile_wrist_params::{limits, Body, Leg, ParamsError, RobotParams, MAX_ROBOT_FILE_BYTES};

/// Path of a robot file of the workspace.
fn robot_file(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../robots")
        .join(name)
}

/// The error `validate` reports for `params` (panics if it accepts them).
fn rejection(params: &RobotParams) -> ParamsError {
    match params.validate() {
        Ok(()) => panic!("accepted invalid parameters: {params:#?}"),
        Err(error) => error,
    }
}

/// The error `from_toml_str` reports for `text` (panics if it accepts it).
fn toml_rejection(text: &str) -> ParamsError {
    match RobotParams::from_toml_str(text) {
        Ok(params) => panic!("accepted invalid TOML:\n{text}\nas {params:#?}"),
        Err(error) => error,
    }
}

/// A fresh temporary folder for files a test writes, removed when dropped.
fn scratch_dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("cannot create a temporary folder")
}

// ---------------------------------------------------------------------------------------------
// Example robots and their files.

#[test]
fn agile_wrist_file_loads_equal_to_constructor() {
    let loaded = RobotParams::load(robot_file("agile-wrist.toml")).expect("cannot load");
    assert_eq!(loaded, RobotParams::agile_wrist());
}

#[test]
fn non_orthogonal_file_loads_equal_to_constructor() {
    let loaded = RobotParams::load(robot_file("non-orthogonal.toml")).expect("cannot load");
    assert_eq!(loaded, RobotParams::non_orthogonal_wrist());
}

#[test]
fn to_toml_string_round_trips_bit_for_bit() {
    for params in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        let text = params.to_toml_string();
        let back = RobotParams::from_toml_str(&text).expect("cannot parse own output");
        assert_eq!(back, params, "{text}");
        assert_eq!(back.to_toml_string(), text);
    }
}

#[test]
fn save_then_load_gives_back_the_same_params() {
    let dir = scratch_dir();
    let path = dir.path().join("saved.toml");
    let params = RobotParams::non_orthogonal_wrist();
    params.save(&path).expect("cannot save");
    assert_eq!(RobotParams::load(&path), Ok(params));
    let _ = std::fs::remove_file(&path);
}

#[test]
fn agile_wrist_has_the_values_of_spec_sections_3_and_7() {
    let p = RobotParams::agile_wrist();
    let pi = std::f64::consts::PI;
    assert_eq!(p.name, "Agile Wrist");
    assert_eq!(p.leg_azimuths, [0.0, 2.0 * pi / 3.0, -2.0 * pi / 3.0]);
    // Mutually orthogonal actuator axes: cos theta_b = 1/sqrt(3).
    assert!((p.theta_b.cos() - 1.0 / 3.0_f64.sqrt()).abs() < 1e-15);
    assert_eq!(p.theta_p, p.theta_b);
    assert_eq!((p.beta, p.gamma), (pi / 2.0, pi / 2.0));
    assert_eq!(
        (p.delta_p, p.r, p.modes),
        (-2.0 * pi / 3.0, 0.15, [1, 1, 1])
    );
    assert_eq!(p.gravity, [0.0, 0.0, -9.81]);
    // Quarter-circle arc: c = (2r/pi)(1, 0, 1), J = m r^2 [[1/2, 0, -1/pi], [0, 1, 0], ...].
    let (m1, r) = (1.2, 0.15);
    let c = 2.0 * r / pi;
    assert!((p.proximal.com[0] - c).abs() < 1e-16 && (p.proximal.com[2] - c).abs() < 1e-16);
    assert!((p.proximal.inertia[0][0] - m1 * r * r / 2.0).abs() < 1e-16);
    assert!((p.proximal.inertia[0][2] + m1 * r * r / pi).abs() < 1e-16);
    assert_eq!(p.distal.mass, 0.9);
    // Disc: m r^2 diag(1/4, 1/4, 1/2) + m (|c|^2 I - c c^T) with c = (0, 0, 0.03).
    let (mp, h) = (1.5, 0.03);
    assert_eq!(p.platform.com, [0.0, 0.0, h]);
    assert!((p.platform.inertia[0][0] - mp * (r * r / 4.0 + h * h)).abs() < 1e-16);
    assert!((p.platform.inertia[2][2] - mp * r * r / 2.0).abs() < 1e-16);
}

#[test]
fn non_orthogonal_wrist_has_the_values_of_spec_section_10() {
    let p = RobotParams::non_orthogonal_wrist();
    assert_eq!(p.name, "Non-orthogonal wrist");
    assert_eq!(
        (p.theta_b, p.theta_p),
        (40.0_f64.to_radians(), 40.0_f64.to_radians())
    );
    assert_eq!(
        (p.beta, p.gamma),
        (75.0_f64.to_radians(), 75.0_f64.to_radians())
    );
    assert_eq!((p.r, p.modes), (0.12, [1, 1, 1]));
    assert_eq!((p.proximal.mass, p.distal.mass), (0.8, 0.6));
    assert_eq!(p.proximal, Body::thin_arc(0.8, 0.12, 75.0_f64.to_radians()));
    assert_eq!(
        p.platform,
        Body::disc_platform(2.0, 0.12, [0.01, -0.005, 0.04])
    );
}

#[test]
fn simplified_proximal_carries_half_the_distal_mass_at_the_elbow() {
    for p in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        let elbow = [p.r * p.beta.sin(), 0.0, p.r * p.beta.cos()];
        let half = p.distal.mass / 2.0;
        let body = p.simplified_proximal(Leg::A);
        assert_eq!(body.mass, p.proximal.mass + half);
        for ((c, c_proximal), a2) in body.com.iter().zip(p.proximal.com).zip(elbow) {
            let first_moment = p.proximal.mass * c_proximal + half * a2;
            assert!((body.mass * c - first_moment).abs() < 1e-15, "{}", p.name);
        }
        // Moment about the y1 axis: the elbow lies at distance r from it.
        let gained = body.inertia[1][1] - p.proximal.inertia[1][1];
        assert!((gained - half * p.r * p.r).abs() < 1e-15, "{}", p.name);
    }
}

#[test]
fn simplified_platform_carries_half_the_distal_mass_at_each_platform_joint() {
    /// Row 3 of a_3P = ry(theta_p) rz(psi), multiplied out from the model document's passive matrices.
    fn z3(theta_p: f64, psi: f64) -> [f64; 3] {
        let (c, s) = (theta_p.cos(), theta_p.sin());
        let ry_row3 = [s, 0.0, c];
        let rz = [
            [psi.cos(), psi.sin(), 0.0],
            [-psi.sin(), psi.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ];
        [0, 1, 2].map(|col| (0..3).map(|k| ry_row3[k] * rz[k][col]).sum())
    }
    for p in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        let half = p.distal.mass / 2.0;
        let joints = Leg::ALL
            .map(|leg| z3(p.theta_p, p.leg_azimuths[leg.index()] + p.delta_p).map(|x| p.r * x));
        let body = p.simplified_platform();
        assert!((body.mass - (p.platform.mass + 3.0 * half)).abs() < 1e-15);
        for i in 0..3 {
            let first_moment = p.platform.mass * p.platform.com[i]
                + joints.iter().map(|a3| half * a3[i]).sum::<f64>();
            assert!(
                (body.mass * body.com[i] - first_moment).abs() < 1e-15,
                "{}",
                p.name
            );
            for j in 0..3 {
                let identity = if i == j { p.r * p.r } else { 0.0 };
                let gained: f64 = joints
                    .iter()
                    .map(|a3| half * (identity - a3[i] * a3[j]))
                    .sum();
                let actual = body.inertia[i][j] - p.platform.inertia[i][j];
                assert!((actual - gained).abs() < 1e-15, "{}: [{i}][{j}]", p.name);
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Validation: what is accepted.

#[test]
fn example_robots_and_their_simplified_bodies_are_valid() {
    for params in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        assert_eq!(params.validate(), Ok(()), "{}", params.name);
        let simplified = RobotParams {
            proximal: params.simplified_proximal(Leg::A),
            platform: params.simplified_platform(),
            ..params.clone()
        };
        assert_eq!(simplified.validate(), Ok(()), "{}", params.name);
    }
}

#[test]
fn zero_gravity_is_accepted() {
    let params = RobotParams {
        gravity: [0.0; 3],
        ..RobotParams::agile_wrist()
    };
    assert_eq!(params.validate(), Ok(()));
}

#[test]
fn minus_one_modes_are_accepted() {
    let params = RobotParams {
        modes: [-1, 1, -1],
        ..RobotParams::non_orthogonal_wrist()
    };
    assert_eq!(params.validate(), Ok(()));
}

// ---------------------------------------------------------------------------------------------
// Validation: one test per error.

#[test]
fn negative_proximal_mass_is_rejected_with_field_name() {
    let mut params = RobotParams::agile_wrist();
    params.proximal.mass = -1.0;
    let error = rejection(&params);
    assert_eq!(
        error,
        ParamsError::NonPositiveMass {
            field: "proximal.mass".to_owned(),
            value: -1.0
        }
    );
    assert_eq!(error.to_string(), "proximal.mass must be positive, got -1");
}

#[test]
fn zero_platform_mass_is_rejected_with_field_name() {
    let mut params = RobotParams::non_orthogonal_wrist();
    params.platform.mass = 0.0;
    assert_eq!(
        rejection(&params),
        ParamsError::NonPositiveMass {
            field: "platform.mass".to_owned(),
            value: 0.0
        }
    );
}

#[test]
fn non_positive_radius_is_rejected() {
    for r in [0.0, -0.15] {
        let params = RobotParams {
            r,
            ..RobotParams::agile_wrist()
        };
        let error = rejection(&params);
        assert_eq!(
            error,
            ParamsError::NonPositive {
                field: "r".to_owned(),
                value: r
            }
        );
        assert_eq!(error.to_string(), format!("r must be positive, got {r}"));
    }
}

#[test]
fn non_finite_numbers_are_rejected_with_their_path() {
    type Edit = fn(&mut RobotParams, f64);
    let cases: [(&str, Edit); 8] = [
        ("leg_azimuths[1]", |p, x| p.leg_azimuths[1] = x),
        ("theta_b", |p, x| p.theta_b = x),
        ("delta_p", |p, x| p.delta_p = x),
        ("r", |p, x| p.r = x),
        ("gravity[2]", |p, x| p.gravity[2] = x),
        ("distal.mass", |p, x| p.distal.mass = x),
        ("proximal.com[0]", |p, x| p.proximal.com[0] = x),
        ("platform.inertia[2][1]", |p, x| {
            p.platform.inertia[2][1] = x
        }),
    ];
    for (field, edit) in cases {
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut params = RobotParams::agile_wrist();
            edit(&mut params, value);
            let error = rejection(&params);
            assert_eq!(
                error,
                ParamsError::NonFinite {
                    field: field.to_owned()
                },
                "{field} = {value}"
            );
            assert_eq!(
                error.to_string(),
                format!("{field} must be a finite number")
            );
        }
    }
}

#[test]
fn asymmetric_inertia_is_rejected() {
    let mut params = RobotParams::agile_wrist();
    params.distal.inertia[0][2] *= 1.0 + 1e-9;
    let error = rejection(&params);
    assert_eq!(
        error,
        ParamsError::InertiaNotSymmetric {
            field: "distal.inertia".to_owned()
        }
    );
    assert!(error
        .to_string()
        .starts_with("distal.inertia must be symmetric"));
}

#[test]
fn symmetric_within_tolerance_inertia_is_accepted() {
    let mut params = RobotParams::agile_wrist();
    params.distal.inertia[0][2] *= 1.0 + 1e-13;
    assert_eq!(params.validate(), Ok(()));
}

#[test]
fn indefinite_inertia_is_rejected_as_not_positive_definite() {
    let mut params = RobotParams::non_orthogonal_wrist();
    // Off-diagonal products larger than the moments: det of the leading 2x2 block < 0.
    params.platform.inertia[0][1] = 2.0 * params.platform.inertia[0][0];
    params.platform.inertia[1][0] = params.platform.inertia[0][1];
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaNotPositiveDefinite {
            field: "platform.inertia".to_owned()
        }
    );
    // A negative moment.
    params.platform = Body {
        mass: 1.0,
        com: [0.0; 3],
        inertia: [[-1.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 3.0]],
    };
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaNotPositiveDefinite {
            field: "platform.inertia".to_owned()
        }
    );
}

#[test]
fn inertia_breaking_triangle_inequality_is_rejected() {
    let mut params = RobotParams::agile_wrist();
    // Principal moments 1, 1, 3 (x 1e-3): positive definite but 3 > 1 + 1.
    params.proximal.inertia = [[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0], [0.0, 0.0, 3e-3]];
    let error = rejection(&params);
    assert_eq!(
        error,
        ParamsError::InertiaTriangleInequality {
            field: "proximal.inertia".to_owned()
        }
    );
    assert!(error
        .to_string()
        .contains("exceeds the sum of the other two"));
}

#[test]
fn rotated_inertia_breaking_triangle_inequality_is_rejected() {
    // diag(1, 1, 2.1) rotated by 45 degrees about x: the violation hides in products.
    let (c, s) = (0.5_f64.sqrt(), 0.5_f64.sqrt());
    let (a, b) = (1.0, 2.1);
    let j = [
        [1.0, 0.0, 0.0],
        [0.0, c * c * a + s * s * b, c * s * (b - a)],
        [0.0, c * s * (b - a), s * s * a + c * c * b],
    ];
    let mut params = RobotParams::agile_wrist();
    params.platform.inertia = j;
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaTriangleInequality {
            field: "platform.inertia".to_owned()
        }
    );
}

#[test]
// 3.14159265358979 is the tester's value, deliberately not PI.
#[allow(clippy::approx_constant)]
fn link_angle_outside_its_range_is_rejected_with_the_range() {
    let pi = std::f64::consts::PI;
    // The values a hostile tester found to panic the generator (sin_exact is exactly 0 within
    // 1e-12 of 0 and pi), values just inside the margin, and plain nonsense.
    for value in [
        0.0,
        1e-13,
        5e-4,
        9.99e-4,
        pi,
        3.14159265358979,
        pi - 1e-13,
        pi - 5e-4,
        -0.1,
        3.5,
    ] {
        for field in ["beta", "gamma"] {
            let mut params = RobotParams::agile_wrist();
            match field {
                "beta" => params.beta = value,
                _ => params.gamma = value,
            }
            let error = rejection(&params);
            assert!(
                matches!(&error, ParamsError::OutOfRange { field: f, value: v, .. }
                    if f == field && v.to_bits() == value.to_bits()),
                "{field} = {value}: {error:?}"
            );
            assert_eq!(
                error.to_string(),
                format!(
                    "{field} must lie in [0.001, pi - 0.001] rad (at least 0.001 rad from 0 and \
                     pi), got {value}"
                )
            );
        }
    }
}

#[test]
fn link_angles_at_the_margin_are_accepted() {
    let pi = std::f64::consts::PI;
    let margin = limits::LINK_ANGLE_MARGIN;
    for value in [margin, pi - margin, 0.01, pi - 0.01] {
        let params = RobotParams {
            beta: value,
            gamma: value,
            ..RobotParams::agile_wrist()
        };
        assert_eq!(params.validate(), Ok(()), "{value}");
    }
}

/// `field` of `params`, or panics with the error.
fn assert_out_of_range(params: &RobotParams, field: &str, allowed: &str) {
    let error = rejection(params);
    match &error {
        ParamsError::OutOfRange { field: f, .. } if f == field => {
            assert!(error.to_string().contains(allowed), "{error}");
            assert!(error.to_string().starts_with(field), "{error}");
        }
        other => panic!("expected {field} out of range, got {other:?}"),
    }
}

#[test]
fn radius_too_large_for_the_model_is_rejected() {
    for r in [1e154, 1e200, f64::MAX, 1000.5] {
        let params = RobotParams {
            r,
            ..RobotParams::agile_wrist()
        };
        assert_out_of_range(&params, "r", "(0, 1000] m");
    }
    let params = RobotParams {
        r: limits::MAX_LENGTH,
        ..RobotParams::agile_wrist()
    };
    assert_eq!(params.validate(), Ok(()));
}

#[test]
// 6.2831853072 is 2 pi rounded up at 11 digits, deliberately not TAU.
#[allow(clippy::approx_constant)]
fn angles_beyond_two_pi_are_rejected_as_probable_degrees() {
    type Edit = fn(&mut RobotParams, f64);
    let cases: [(&str, Edit); 4] = [
        ("leg_azimuths[2]", |p, x| p.leg_azimuths[2] = x),
        ("theta_b", |p, x| p.theta_b = x),
        ("theta_p", |p, x| p.theta_p = x),
        ("delta_p", |p, x| p.delta_p = x),
    ];
    let two_pi = 2.0 * std::f64::consts::PI;
    for (field, edit) in cases {
        // f64::MAX: leg_azimuths[i] + delta_p overflowed in the generator.
        for value in [f64::MAX, -f64::MAX, 120.0, -7.0, two_pi + 1e-6] {
            let mut params = RobotParams::agile_wrist();
            edit(&mut params, value);
            assert_out_of_range(&params, field, "[-2 pi, 2 pi] rad (angles are in radians");
        }
        // 2 pi itself, and 2 pi written with 11 digits (rounded up), pass the range check
        // (theta_p = 2 pi and an azimuth of 2 pi, equal to leg A's, are then degenerate).
        for value in [two_pi, -two_pi, 6.2831853072, -6.2831853072] {
            let mut params = RobotParams::agile_wrist();
            edit(&mut params, value);
            match params.validate() {
                Ok(()) => {}
                Err(ParamsError::Degenerate { field: f, .. })
                    if f == field && matches!(field, "theta_p" | "leg_azimuths[2]") => {}
                other => panic!("{field} = {value}: {other:?}"),
            }
        }
    }
}

#[test]
fn gravity_beyond_a_thousand_metres_per_second_squared_is_rejected() {
    for value in [1e200, -1e4, 1000.001] {
        let mut params = RobotParams::agile_wrist();
        params.gravity[1] = value;
        assert_out_of_range(&params, "gravity[1]", "[-1000, 1000] m/s^2");
    }
    let params = RobotParams {
        gravity: [-1000.0, 1000.0, -1000.0],
        ..RobotParams::agile_wrist()
    };
    assert_eq!(params.validate(), Ok(()));
}

#[test]
fn bodies_too_heavy_or_too_large_for_the_model_are_rejected() {
    let mut params = RobotParams::agile_wrist();
    params.distal.mass = 1e7;
    assert_out_of_range(&params, "distal.mass", "(0, 1e6] kg");
    let mut params = RobotParams::agile_wrist();
    params.platform.com[2] = -1e4;
    assert_out_of_range(&params, "platform.com[2]", "[-1000, 1000] m");
    let mut params = RobotParams::agile_wrist();
    params.proximal.inertia[1][1] = 1e300;
    assert_out_of_range(&params, "proximal.inertia[1][1]", "[-1e13, 1e13] kg m^2");
    // The heaviest body at the farthest centre of mass is within the limits.
    let mut params = RobotParams::agile_wrist();
    params.platform = Body::disc_platform(limits::MAX_MASS, limits::MAX_LENGTH, [1e3; 3]);
    assert_eq!(params.validate(), Ok(()));
}

#[test]
fn mode_other_than_plus_or_minus_one_is_rejected_with_its_leg() {
    for value in [0, 2, -2, i8::MAX] {
        let mut params = RobotParams::agile_wrist();
        params.modes[2] = value;
        let error = rejection(&params);
        assert_eq!(error, ParamsError::InvalidMode { leg: Leg::C, value });
        assert_eq!(
            error.to_string(),
            format!("modes[2] (leg C) must be 1 or -1, got {value}")
        );
    }
}

// ---------------------------------------------------------------------------------------------
// TOML and file errors.

/// The Agile Wrist's TOML with the line that starts with `key =` replaced by `line`.
fn agile_wrist_toml_with(key: &str, line: &str) -> String {
    let text = RobotParams::agile_wrist().to_toml_string();
    let prefix = format!("{key} = ");
    let mut found = false;
    let lines: Vec<&str> = text
        .lines()
        .map(|l| {
            if !found && l.starts_with(&prefix) {
                found = true;
                line
            } else {
                l
            }
        })
        .collect();
    assert!(found, "no line {prefix}");
    lines.join("\n") + "\n"
}

/// 1-based number of the first line of `text` that starts with `start`.
fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(start))
        .map(|i| i + 1)
        .expect("line not found")
}

#[test]
fn toml_syntax_error_reports_line_and_column() {
    // A stray comma after the value: the error is at the comma, column 15.
    let text = agile_wrist_toml_with("theta_b", "theta_b = 0.95,");
    let line = line_of(&text, "theta_b");
    match toml_rejection(&text) {
        ParamsError::Toml {
            line: l, column, ..
        } => assert_eq!((l, column), (line, 15), "{text}"),
        other => panic!("{other:?}"),
    }
    // A malformed float on line 3 (after an empty line): the error is at the second `.`.
    match toml_rejection("name = \"x\"\n\nr = 0.1.5\n") {
        ParamsError::Toml { line, column, .. } => assert_eq!((line, column), (3, 8)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn toml_error_positions_agree_with_the_toml_crate() {
    let cases = [
        ("theta_b", "theta_b 0.95"),
        ("r", "r = 0.1.5"),
        ("r", "r = [0.15"),
        ("name", "name = \"Agile Wrist"),
        // Columns count characters, not bytes.
        ("name", "name = \"Wrist ü\" x"),
        ("gravity", "gravity = [0.0, 0.0, \"down\"]"),
    ];
    for (key, line) in cases {
        let text = agile_wrist_toml_with(key, line);
        let Err(reference) = toml::from_str::<RobotParams>(&text) else {
            panic!("parsed {line}");
        };
        match toml_rejection(&text) {
            ParamsError::Toml {
                line: l, column, ..
            } => {
                let expected = format!("TOML parse error at line {l}, column {column}\n");
                assert!(
                    reference.to_string().starts_with(&expected),
                    "{line}: ours {expected:?}, toml's {reference}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn toml_type_error_reports_line_and_column() {
    let text = agile_wrist_toml_with("r", "r = \"0.15\"");
    let line = line_of(&text, "r =");
    let error = toml_rejection(&text);
    match &error {
        ParamsError::Toml {
            line: l,
            column,
            message,
        } => {
            assert_eq!((*l, *column), (line, 5), "{message}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        error.to_string().starts_with(&format!(
            "invalid robot parameters at line {line}, column 5: "
        )),
        "{error}"
    );
}

#[test]
fn out_of_range_mode_in_toml_is_a_type_error() {
    let text = agile_wrist_toml_with("modes", "modes = [1, 300, 1]");
    let line = line_of(&text, "modes");
    match toml_rejection(&text) {
        ParamsError::Toml {
            line: l, column, ..
        } => assert_eq!((l, column), (line, 13)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn unknown_field_is_rejected_with_its_position() {
    let text = agile_wrist_toml_with("gamma", "gama = 1.5707963267948966");
    let line = line_of(&text, "gama");
    match toml_rejection(&text) {
        ParamsError::Toml {
            line: l,
            column,
            message,
        } => {
            assert_eq!((l, column), (line, 1), "{message}");
            assert!(message.contains("gama"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // Also inside a body table.
    let text = RobotParams::agile_wrist()
        .to_toml_string()
        .replace("[distal]\n", "[distal]\nmas = 1.0\n");
    let line = line_of(&text, "mas =");
    match toml_rejection(&text) {
        ParamsError::Toml {
            line: l, column, ..
        } => assert_eq!((l, column), (line, 1)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn missing_field_is_reported_by_name_not_at_line_1() {
    let text = agile_wrist_toml_with("delta_p", "");
    let error = toml_rejection(&text);
    assert_eq!(
        error,
        ParamsError::MissingField {
            field: "delta_p".to_owned()
        }
    );
    assert_eq!(
        error.to_string(),
        "invalid robot parameters: missing field `delta_p`"
    );
    let text = agile_wrist_toml_with("theta_b", "");
    assert_eq!(
        toml_rejection(&text).to_string(),
        "invalid robot parameters: missing field `theta_b`"
    );
    // In a body table, the path names the table.
    let text = RobotParams::agile_wrist()
        .to_toml_string()
        .replace("[distal]\n# Mass [kg].\nmass = 0.9\n", "[distal]\n");
    assert_eq!(
        toml_rejection(&text),
        ParamsError::MissingField {
            field: "distal.mass".to_owned()
        }
    );
}

#[test]
fn invalid_values_in_toml_are_rejected_after_parsing() {
    let text = agile_wrist_toml_with("modes", "modes = [1, 0, 1]");
    assert_eq!(
        toml_rejection(&text),
        ParamsError::InvalidMode {
            leg: Leg::B,
            value: 0
        }
    );
    let text = agile_wrist_toml_with("gravity", "gravity = [0.0, nan, -9.81]");
    assert_eq!(
        toml_rejection(&text),
        ParamsError::NonFinite {
            field: "gravity[1]".to_owned()
        }
    );
}

#[test]
fn loading_a_missing_file_gives_io_error_naming_the_path() {
    let dir = scratch_dir();
    let path = dir.path().join("does-not-exist.toml");
    match RobotParams::load(&path) {
        Err(error @ ParamsError::Io { .. }) => {
            let ParamsError::Io { path: p, message } = &error else {
                unreachable!()
            };
            assert_eq!(p, &path);
            assert!(
                message.starts_with("cannot read robot parameters"),
                "{message}"
            );
            assert!(error.to_string().starts_with(&path.display().to_string()));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn saving_into_a_missing_directory_gives_io_error() {
    let dir = scratch_dir();
    let path = dir.path().join("no-such-dir").join("robot.toml");
    match RobotParams::agile_wrist().save(&path) {
        Err(ParamsError::Io { path: p, message }) => {
            assert_eq!(p, path);
            assert!(
                message.starts_with("cannot write robot parameters"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn save_refuses_invalid_params_and_writes_nothing() {
    let dir = scratch_dir();
    let path = dir.path().join("invalid.toml");
    let _ = std::fs::remove_file(&path);
    let params = RobotParams {
        r: -1.0,
        ..RobotParams::agile_wrist()
    };
    assert!(matches!(
        params.save(&path),
        Err(ParamsError::NonPositive { .. })
    ));
    assert!(!path.exists());
}

#[test]
fn integers_are_accepted_where_floats_are_expected() {
    let text = agile_wrist_toml_with("gravity", "gravity = [0, 0, -10]");
    let params = RobotParams::from_toml_str(&text).expect("integers rejected");
    assert_eq!(params.gravity, [0.0, 0.0, -10.0]);
}

#[test]
fn inertia_too_small_for_the_centre_of_mass_is_rejected() {
    let mut params = RobotParams::agile_wrist();
    // 1.5 kg at 0.5 m from O needs at least 1.5 * 0.25 = 0.375 kg m^2 about axes across the
    // offset; the disc's 0.0087 kg m^2 is a valid tensor on its own but impossible there.
    params.platform.com = [0.0, 0.0, 0.5];
    let error = rejection(&params);
    assert_eq!(
        error,
        ParamsError::InertiaInconsistentWithCentreOfMass {
            field: "platform".to_owned()
        }
    );
    assert!(error.to_string().contains("centre of mass"), "{error}");
}

#[test]
fn inertia_consistent_with_an_off_centre_mass_is_accepted() {
    let mut params = RobotParams::agile_wrist();
    // The same disc moved to 0.5 m by the parallel-axis theorem is a real body.
    params.platform = Body::disc_platform(1.5, 0.15, [0.0, 0.0, 0.5]);
    assert_eq!(params.validate(), Ok(()));
    for robot in [
        RobotParams::agile_wrist(),
        RobotParams::non_orthogonal_wrist(),
    ] {
        let mut augmented = robot.clone();
        augmented.proximal = robot.simplified_proximal(Leg::A);
        augmented.platform = robot.simplified_platform();
        assert_eq!(augmented.validate(), Ok(()), "{}", robot.name);
    }
}

// ---------------------------------------------------------------------------------------------
// Arrays of the wrong length.

/// The line and column of a [`ParamsError::Toml`], or panics.
fn position(error: &ParamsError) -> (usize, usize) {
    match error {
        ParamsError::Toml { line, column, .. } => (*line, *column),
        other => panic!("expected a TOML error with a position, got {other:?}"),
    }
}

#[test]
fn arrays_longer_than_three_are_rejected_at_their_position() {
    let cases = [
        // Even entries of other types past the third are counted, not read.
        (
            "leg_azimuths",
            "leg_azimuths = [0.0, 2.0, -2.0, \"x\", { a = 1 }]",
            5,
        ),
        ("modes", "modes = [1, 1, 1, 7, 999999]", 5),
        ("gravity", "gravity = [0.0, 0.0, -9.81, 0.0]", 4),
    ];
    for (key, line, len) in cases {
        let text = agile_wrist_toml_with(key, line);
        let error = toml_rejection(&text);
        let column = line.find('[').map(|i| i + 1);
        assert_eq!(
            position(&error),
            (line_of(&text, key), column.unwrap_or(0)),
            "{line}: {error}"
        );
        assert!(
            error.to_string().ends_with(&format!(
                "invalid length {len}, expected an array of length 3"
            )),
            "{error}"
        );
    }
}

#[test]
fn body_arrays_longer_than_three_are_rejected_at_their_position() {
    let text = RobotParams::agile_wrist().to_toml_string();
    // A 4-entry centre of mass.
    let bad = text.replacen("com = [0.0, 0.0, 0.03]", "com = [0.0, 0.0, 0.03, 1.0]", 1);
    let error = toml_rejection(&bad);
    assert_eq!(
        position(&error),
        (line_of(&bad, "com = [0.0, 0.0, 0.03"), 7)
    );
    // A 4th inertia row: the error is at the matrix.
    let bad = text.replacen(
        "    [0.0, 0.0, 0.016874999999999998],\n]",
        "    [0.0, 0.0, 0.016874999999999998],\n    [1.0, 2.0, 3.0],\n]",
        1,
    );
    let error = toml_rejection(&bad);
    let inertia_line = bad
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("inertia = ["))
        .map(|(i, _)| i + 1)
        .last();
    assert_eq!(Some(position(&error)), inertia_line.map(|l| (l, 11)));
    assert!(error.to_string().contains("invalid length 4"), "{error}");
    // A 4-entry inertia row: the error is at the row.
    let bad = text.replacen("    [0.0, 0.027, 0.0],", "    [0.0, 0.027, 0.0, 0.0],", 1);
    let error = toml_rejection(&bad);
    assert_eq!(
        position(&error),
        (line_of(&bad, "    [0.0, 0.027, 0.0, 0.0]"), 5)
    );
    // Too short is reported as before.
    let bad = text.replacen("    [0.0, 0.027, 0.0],", "    [0.0, 0.027],", 1);
    assert!(toml_rejection(&bad)
        .to_string()
        .contains("invalid length 2, expected an array of length 3"));
}

/// Seeded fuzz: every array field of the Agile Wrist's file, with a random number of entries
/// (some of them strings or tables), is accepted exactly when it has three numbers.
#[test]
fn arrays_are_accepted_only_with_exactly_three_entries_seeded() {
    use rand::{rngs::StdRng, RngExt, SeedableRng};
    let mut rng = StdRng::seed_from_u64(0x0a11_e77e);
    let keys = ["leg_azimuths", "modes", "gravity", "com", "inertia"];
    for case in 0..400 {
        let key = keys[rng.random_range(0..keys.len())];
        let len = rng.random_range(0..8usize);
        let junk_from = rng.random_range(3..9usize);
        let entry = |i: usize, rng: &mut StdRng| -> String {
            if i >= junk_from {
                ["\"x\"", "{ a = 1 }", "[1, 2]", "true"][rng.random_range(0..4)].to_owned()
            } else if key == "modes" {
                "1".to_owned()
            } else if key == "inertia" {
                // Rows of the identity, extended or cut like the matrix.
                let row: Vec<String> = (0..3)
                    .map(|j| if i == j { "1.0".into() } else { "0.0".into() })
                    .collect();
                format!("[{}]", row.join(", "))
            } else {
                format!("{:?}", 0.1 * i as f64)
            }
        };
        let entries: Vec<String> = (0..len).map(|i| entry(i, &mut rng)).collect();
        let line = format!("{key} = [{}]", entries.join(", "));
        let text = if key == "inertia" {
            // The proximal link's tensor spans four lines, up to the `]` that closes it.
            let text = RobotParams::agile_wrist().to_toml_string();
            let start = text.find("inertia = [").expect("no inertia");
            let end = start + text[start..].find("\n]\n").expect("no end of inertia") + 2;
            format!("{}{line}{}", &text[..start], &text[end..])
        } else {
            agile_wrist_toml_with(key, &line)
        };
        let result = toml::from_str::<RobotParams>(&text);
        let parsed = RobotParams::from_toml_str(&text);
        if len == 3 {
            assert!(result.is_ok(), "case {case}: {line}: {result:?}");
        } else {
            let error = match parsed {
                Err(error) => error,
                Ok(_) => panic!("case {case}: accepted {line}"),
            };
            assert_eq!(
                position(&error).0,
                line_of(&text, &format!("{key} =")),
                "{line}"
            );
            if len < 3 || junk_from >= 3 {
                assert!(
                    error.to_string().contains("invalid length")
                        || error.to_string().contains("invalid type"),
                    "case {case}: {line}: {error}"
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Huge inputs.

#[test]
#[cfg(target_os = "linux")]
fn loading_an_endless_file_stops_at_the_limit() {
    let error = RobotParams::load("/dev/zero").expect_err("read /dev/zero as a robot");
    match &error {
        ParamsError::Io { path, message } => {
            assert_eq!(path, &PathBuf::from("/dev/zero"));
            assert!(
                message.contains("larger than 1048576 bytes (1 MiB)"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(error.to_string().starts_with("/dev/zero: "), "{error}");
}

/// The Agile Wrist's file padded with a comment to exactly `bytes` bytes.
fn padded_robot_file(bytes: usize) -> String {
    let mut text = RobotParams::agile_wrist().to_toml_string();
    text.push('#');
    let padding = bytes.saturating_sub(text.len() + 1);
    text.extend(std::iter::repeat_n('x', padding));
    text.push('\n');
    text
}

#[test]
fn files_are_read_up_to_one_mebibyte() {
    let dir = scratch_dir();
    let path = dir.path().join("padded.toml");
    std::fs::write(&path, padded_robot_file(MAX_ROBOT_FILE_BYTES)).expect("cannot write");
    assert_eq!(RobotParams::load(&path), Ok(RobotParams::agile_wrist()));
    std::fs::write(&path, padded_robot_file(MAX_ROBOT_FILE_BYTES + 1)).expect("cannot write");
    match RobotParams::load(&path) {
        Err(ParamsError::Io { path: p, message }) => {
            assert_eq!(p, path);
            assert!(message.contains("1048576"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // A 90 MB file is refused after reading 1 MiB.
    let big = dir.path().join("big.toml");
    let file = std::fs::File::create(&big).expect("cannot create");
    file.set_len(90_000_000).expect("cannot extend");
    let start = std::time::Instant::now();
    assert!(matches!(
        RobotParams::load(&big),
        Err(ParamsError::Io { .. })
    ));
    assert!(start.elapsed().as_secs() < 5, "{:?}", start.elapsed());
}

#[test]
fn texts_longer_than_the_limit_are_refused_before_parsing() {
    let text = padded_robot_file(MAX_ROBOT_FILE_BYTES + 1);
    assert_eq!(
        RobotParams::from_toml_str(&text),
        Err(ParamsError::TooLarge {
            bytes: MAX_ROBOT_FILE_BYTES + 1,
            limit: MAX_ROBOT_FILE_BYTES
        })
    );
    let text = padded_robot_file(MAX_ROBOT_FILE_BYTES);
    assert_eq!(
        RobotParams::from_toml_str(&text),
        Ok(RobotParams::agile_wrist())
    );
}

/// Seeded fuzz: files of random sizes around the limit are read exactly when they fit.
#[test]
fn file_size_limit_holds_for_random_sizes_seeded() {
    use rand::{rngs::StdRng, RngExt, SeedableRng};
    let mut rng = StdRng::seed_from_u64(0x00f1_1e5e);
    let dir = scratch_dir();
    let path = dir.path().join("random.toml");
    for _ in 0..12 {
        let bytes = MAX_ROBOT_FILE_BYTES - 64 + rng.random_range(0..128usize);
        std::fs::write(&path, padded_robot_file(bytes)).expect("cannot write");
        let result = RobotParams::load(&path);
        if bytes <= MAX_ROBOT_FILE_BYTES {
            assert_eq!(result, Ok(RobotParams::agile_wrist()), "{bytes} bytes");
        } else {
            assert!(
                matches!(result, Err(ParamsError::Io { .. })),
                "{bytes} bytes"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Inertia tensors at any scale.

#[test]
fn tiny_valid_inertia_is_accepted() {
    // diag(1e-110): the determinant 1e-330 underflows to 0, which made it "not positive definite".
    let mut params = RobotParams::agile_wrist();
    params.platform = Body {
        mass: 1.0,
        com: [0.0; 3],
        inertia: [[1e-110, 0.0, 0.0], [0.0, 1e-110, 0.0], [0.0, 0.0, 1e-110]],
    };
    assert_eq!(params.validate(), Ok(()));
    // A tiny disc off centre, and a tiny arc.
    params.platform = Body::disc_platform(1e-100, 1e-5, [0.0, 1e-6, 2e-6]);
    params.proximal = Body::thin_arc(1e-90, 1e-6, 1.1);
    assert_eq!(params.validate(), Ok(()));
}

#[test]
fn tiny_invalid_inertia_is_rejected_for_the_right_reason() {
    let mut params = RobotParams::agile_wrist();
    params.platform.inertia = [[1e-110, 0.0, 0.0], [0.0, 1e-110, 0.0], [0.0, 0.0, 3e-110]];
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaTriangleInequality {
            field: "platform.inertia".to_owned()
        }
    );
    params.platform.inertia = [
        [1e-110, 2e-110, 0.0],
        [2e-110, 1e-110, 0.0],
        [0.0, 0.0, 1e-110],
    ];
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaNotPositiveDefinite {
            field: "platform.inertia".to_owned()
        }
    );
    params.platform = Body {
        mass: 1e-100,
        com: [0.0, 0.0, 1e-3],
        inertia: [[1e-110, 0.0, 0.0], [0.0, 1e-110, 0.0], [0.0, 0.0, 1e-110]],
    };
    assert_eq!(
        rejection(&params),
        ParamsError::InertiaInconsistentWithCentreOfMass {
            field: "platform".to_owned()
        }
    );
}

/// `q j q^T` for the rotation matrix `q`.
fn rotate(q: &[[f64; 3]; 3], j: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (k, entry) in row.iter_mut().enumerate() {
            *entry = (0..3)
                .map(|a| (0..3).map(|b| q[i][a] * j[a][b] * q[k][b]).sum::<f64>())
                .sum();
        }
    }
    // Exactly symmetric, as a file would hold it.
    for (i, k) in [(1, 0), (2, 0), (2, 1)] {
        out[i][k] = out[k][i];
    }
    out
}

/// Seeded fuzz: a body's verdict does not depend on its scale. Random principal moments in a
/// random orientation, valid or breaking the triangle inequality, scaled by 10^k for k from
/// -150 to 6 (mass and centre of mass scaled consistently), get the same verdict as at k = 0.
#[test]
fn inertia_verdict_is_independent_of_scale_seeded() {
    use rand::{rngs::StdRng, RngExt, SeedableRng};
    let mut rng = StdRng::seed_from_u64(0x1e27_1a00);
    for case in 0..500 {
        // A rotation from a random unit quaternion.
        let v: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
        let n = v.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
        let [w, x, y, z] = v.map(|c| c / n);
        let q = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        let (a, b): (f64, f64) = (rng.random_range(0.1..1.0), rng.random_range(0.1..1.0));
        // Valid when c <= a + b; a clear violation (10%) otherwise.
        let valid = rng.random_bool(0.5);
        let c = if valid {
            rng.random_range(0.05..0.95) * (a + b - (a - b).abs()) + (a - b).abs()
        } else {
            (a + b) * rng.random_range(1.1..2.0)
        };
        let j = rotate(&q, &[[a, 0.0, 0.0], [0.0, b, 0.0], [0.0, 0.0, c]]);
        let k = rng.random_range(-150..=6);
        let scale = 10f64.powi(k);
        let body = |s: f64| Body {
            // Zero centre of mass: only the tensor itself is judged.
            mass: 1.0,
            com: [0.0; 3],
            inertia: j.map(|row| row.map(|x| x * s)),
        };
        let verdict = |s: f64| {
            RobotParams {
                platform: body(s),
                ..RobotParams::agile_wrist()
            }
            .validate()
        };
        let at_one = verdict(1.0);
        assert_eq!(at_one.is_ok(), valid, "case {case}: {j:?}: {at_one:?}");
        assert_eq!(verdict(scale), at_one, "case {case}: scale 1e{k}: {j:?}");
    }
}

/// theta_p at 0 or pi (modulo 2 pi), or two equal azimuths (modulo 2 pi): every pose is a
/// parallel singularity (the platform turns about its axis with the motors locked, or two
/// legs are one). The loader refuses them, naming the field; 0.001 rad away they pass.
#[test]
fn degenerate_geometries_are_refused_naming_the_field() {
    let pi = std::f64::consts::PI;
    type Edit = fn(&mut RobotParams, f64);
    let cases: [(&str, Edit, &[f64], &[f64]); 3] = [
        (
            "theta_p",
            |p, x| p.theta_p = x,
            &[0.0, -0.0, 1e-4, -9e-4, pi, -pi, pi - 5e-4, 2.0 * pi],
            &[1.001e-3, -1.001e-3, pi - 1.001e-3, pi + 1.001e-3],
        ),
        (
            "leg_azimuths[1]",
            |p, x| p.leg_azimuths[1] = x,
            &[0.0, 5e-4, 2.0 * pi, -2.0 * pi + 1e-4],
            &[1.001e-3, 2.0 * pi - 1.001e-3],
        ),
        (
            "leg_azimuths[2]",
            |p, x| p.leg_azimuths[2] = x,
            &[2.0 * pi / 3.0, 2.0 * pi / 3.0 + 9e-4, -4.0 * pi / 3.0],
            &[2.0 * pi / 3.0 + 1.001e-3],
        ),
    ];
    for (field, edit, refused, accepted) in cases {
        for robot in [
            RobotParams::agile_wrist(),
            RobotParams::non_orthogonal_wrist(),
        ] {
            for &value in refused {
                let mut params = robot.clone();
                edit(&mut params, value);
                match rejection(&params) {
                    ParamsError::Degenerate {
                        field: f, value: v, ..
                    } => {
                        assert_eq!(f, field, "{field} = {value}");
                        assert_eq!(v.to_bits(), value.to_bits());
                    }
                    other => panic!("{field} = {value}: {other:?}"),
                }
                let message = rejection(&params).to_string();
                assert!(
                    message.starts_with(field) && message.contains("every pose singular"),
                    "{message}"
                );
            }
            for &value in accepted {
                let mut params = robot.clone();
                edit(&mut params, value);
                assert_eq!(params.validate(), Ok(()), "{field} = {value}");
            }
        }
    }
    // All three azimuths equal: the second leg is named first.
    let mut params = RobotParams::agile_wrist();
    params.leg_azimuths = [0.3; 3];
    assert!(matches!(
        rejection(&params),
        ParamsError::Degenerate { field, .. } if field == "leg_azimuths[1]"
    ));
    // From a file too.
    let text = RobotParams::agile_wrist()
        .to_toml_string()
        .replace("theta_p = 0.9553166181245092", "theta_p = 0.0");
    assert!(matches!(
        toml_rejection(&text),
        ParamsError::Degenerate { field, .. } if field == "theta_p"
    ));
}
