//! Robot parameters: example robots, the files in `robots/`, TOML round trips and validation.

use std::path::PathBuf;

use agile_wrist_params::{Body, Leg, ParamsError, RobotParams};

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
        let body = p.simplified_proximal();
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
            proximal: params.simplified_proximal(),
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
fn link_angle_outside_open_interval_is_rejected() {
    let pi = std::f64::consts::PI;
    for value in [0.0, pi, -0.1, 3.5] {
        let params = RobotParams {
            beta: value,
            ..RobotParams::agile_wrist()
        };
        assert_eq!(
            rejection(&params),
            ParamsError::AngleOutOfRange {
                field: "beta".to_owned(),
                value
            }
        );
        let params = RobotParams {
            gamma: value,
            ..RobotParams::agile_wrist()
        };
        let error = rejection(&params);
        assert_eq!(
            error,
            ParamsError::AngleOutOfRange {
                field: "gamma".to_owned(),
                value
            }
        );
        assert_eq!(
            error.to_string(),
            format!("gamma must lie strictly between 0 and pi rad, got {value}")
        );
    }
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
fn missing_field_is_reported_as_toml_error() {
    let text = agile_wrist_toml_with("delta_p", "");
    match toml_rejection(&text) {
        ParamsError::Toml { message, .. } => assert!(message.contains("delta_p"), "{message}"),
        other => panic!("{other:?}"),
    }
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
        augmented.proximal = robot.simplified_proximal();
        augmented.platform = robot.simplified_platform();
        assert_eq!(augmented.validate(), Ok(()), "{}", robot.name);
    }
}
