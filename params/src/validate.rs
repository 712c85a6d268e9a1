//! Checks that robot parameters describe a physically possible wrist that the model (the
//! generator and the reference) can evaluate in `f64`.

use core::f64::consts::PI;

use crate::{Actuator, Body, Leg, ParamsError, RobotParams};

/// The ranges [`RobotParams::validate`] enforces beyond finiteness, and why.
///
/// The bounds are generous for any real wrist (the example robot: r = 0.15 m, bodies of 1-2 kg
/// and 0.02 kg m^2, |g| = 9.81 m/s^2) and keep every constant the model forms from the
/// parameters within about 1e16, so that the generator never meets a non-finite constant and
/// an overflow in the model can only come from the motion (rates, accelerations) or from the
/// neighbourhood of a singularity.
pub mod limits {
    /// Smallest distance \[rad\] of beta and gamma from 0 and from pi (about 0.06 degrees).
    ///
    /// The model divides by sin(beta) and sin(gamma) (`D / sin(beta)`, `1 / sin(gamma)` in the
    /// generator, the joint-centre geometry in the reference). Within 1e-12 of 0 or pi the
    /// exact trigonometry of [`crate::trig`] makes the sine exactly 0, and `1 / 0` is the
    /// infinite constant the generator cannot emit. With this margin every such quotient is at
    /// most `1 / sin(0.001) < 1001`, and the rounding of the parameters is amplified by at
    /// most as much (2e-13 relative), far inside the engines' 1e-12 agreement.
    pub const LINK_ANGLE_MARGIN: f64 = 1e-3;

    /// Largest |angle| \[rad\] of `leg_azimuths`, `theta_b`, `theta_p` and `delta_p`: 2 pi (plus
    /// 1e-9, so that 2 pi written with 10 or more digits passes).
    ///
    /// Every angle has an equivalent in [-2 pi, 2 pi], so nothing is lost, and a larger value
    /// is almost always a unit mistake (degrees written where radians are expected: 120 for
    /// 2 pi/3). It also keeps `leg_azimuths[i] + delta_p` finite and within the range where
    /// the exact trigonometry recognises multiples of pi/12.
    pub const MAX_ANGLE: f64 = 2.0 * super::PI + 1e-9;

    /// Smallest distance \[rad\] of theta_p from 0 and from pi (modulo 2 pi), and of two leg
    /// azimuths from each other (modulo 2 pi): about 0.06 degrees, as
    /// [`LINK_ANGLE_MARGIN`].
    ///
    /// At theta_p = 0 or pi the three platform joint axes coincide with the platform axis, so
    /// the platform turns freely about it with the motors locked; with two equal azimuths two
    /// legs share their actuator axis and their platform joint axis (the same leg twice), and
    /// at equal actuated angles they close on the same condition. Either way every pose is a
    /// parallel singularity (the direct kinematics is a continuum) and the model has nothing
    /// to compute; near them the velocity map is as ill-conditioned as `1 / 0.001`.
    pub const DEGENERATE_ANGLE_MARGIN: f64 = 1e-3;

    /// Largest link radius r and largest |component| of a centre of mass \[m\].
    pub const MAX_LENGTH: f64 = 1e3;

    /// Largest body mass \[kg\].
    pub const MAX_MASS: f64 = 1e6;

    /// Largest |entry| of an inertia tensor \[kg m^2\]: above 3 `MAX_MASS MAX_LENGTH^2`, the
    /// inertia of the heaviest body at the farthest centre of mass.
    pub const MAX_INERTIA: f64 = 1e13;

    /// Largest |component| of the gravity vector \[m/s^2\]: about 100 g, ten times Jupiter's
    /// surface gravity, enough for any test rig or centrifuge a wrist would see.
    pub const MAX_GRAVITY: f64 = 1e3;

    /// Largest viscous coefficient \[N m s/rad\] and Coulomb torque \[N m\] of an actuator:
    /// far above any real drive, small enough that the torques stay within the range of the
    /// other constants.
    pub const MAX_FRICTION: f64 = 1e6;

    /// Largest rate v_s of the smooth sign \[rad/s\]: 10 rad/s already makes the Coulomb
    /// term a viscous one over the whole speed range of a wrist.
    pub const MAX_SIGN_RATE: f64 = 1e3;
}

use limits::{
    DEGENERATE_ANGLE_MARGIN, LINK_ANGLE_MARGIN, MAX_ANGLE, MAX_FRICTION, MAX_GRAVITY, MAX_INERTIA,
    MAX_LENGTH, MAX_MASS, MAX_SIGN_RATE,
};

/// The ranges as they appear in error messages.
const LINK_ANGLE_RANGE: &str = "[0.001, pi - 0.001] rad (at least 0.001 rad from 0 and pi)";
const ANGLE_RANGE: &str = "[-2 pi, 2 pi] rad (angles are in radians, not degrees)";
const RADIUS_RANGE: &str = "(0, 1000] m";
const COM_RANGE: &str = "[-1000, 1000] m";
const MASS_RANGE: &str = "(0, 1e6] kg";
const INERTIA_RANGE: &str = "[-1e13, 1e13] kg m^2";
const GRAVITY_RANGE: &str = "[-1000, 1000] m/s^2";
const ACTUATOR_INERTIA_RANGE: &str = "[0, 1e13] kg m^2";
const FRICTION_RANGE: &str = "[0, 1e6] (N m s/rad for viscous, N m for Coulomb friction)";
const SIGN_RATE_RANGE: &str = "(0, 1000] rad/s";

/// Relative tolerance of the symmetry check, times the largest entry of the tensor.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Relative tolerance of the definiteness checks: a principal minor of order k of J (or of
/// S = (trace J / 2) I - J) is compared with `MINOR_TOLERANCE * (trace J)^k`.
const MINOR_TOLERANCE: f64 = 1e-12;

/// `Err(OutOfRange)` unless `min <= value <= max`.
fn check_range(
    field: impl Into<String>,
    value: f64,
    min: f64,
    max: f64,
    allowed: &'static str,
) -> Result<(), ParamsError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(ParamsError::OutOfRange {
            field: field.into(),
            value,
            allowed,
        })
    }
}

impl RobotParams {
    /// Checks every parameter; returns the first problem found.
    ///
    /// In this order: every number finite (zero gravity is allowed); `0 < r <= 1000 m`;
    /// beta and gamma in `[0.001, pi - 0.001]`; `leg_azimuths`, `theta_b`, `theta_p`,
    /// `delta_p` in `[-2 pi, 2 pi]`; theta_p at least 0.001 rad from 0 and pi and the
    /// azimuths at least 0.001 rad apart (modulo 2 pi), else every pose is singular; every gravity component within 1000 m/s^2; every mode +1
    /// or -1; for the proximal link, the distal link and the platform: `0 < mass <= 1e6 kg`,
    /// centre of mass components within 1000 m, inertia entries within 1e13 kg m^2, inertia
    /// tensor symmetric (within 1e-12 of its largest entry), positive definite (Sylvester's
    /// criterion) and satisfying the triangle inequality of the principal moments, and
    /// consistent with the mass and centre of mass (the same for every link a leg has of its
    /// own, named `legs[i].proximal`); per actuator, inertia and friction non-negative and the
    /// sign rate positive. The ranges, and why the model needs them,
    /// are in [`limits`]: within them the generator cannot meet a non-finite constant.
    ///
    /// The tensor tests divide the tensor by its largest entry first, so that they do not
    /// depend on its scale (a determinant of 1e-330 underflows). They use a relative tolerance
    /// of 1e-12, so that the thin arcs and the thin disc of docs/model.md section 7, limiting
    /// cases where the triangle inequality holds with equality, are accepted, and numerically
    /// singular tensors are rejected.
    pub fn validate(&self) -> Result<(), ParamsError> {
        for (field, value) in self.numbers() {
            if !value.is_finite() {
                return Err(ParamsError::NonFinite { field });
            }
        }
        if self.r <= 0.0 {
            return Err(ParamsError::NonPositive {
                field: "r".to_owned(),
                value: self.r,
            });
        }
        check_range("r", self.r, 0.0, MAX_LENGTH, RADIUS_RANGE)?;
        for (field, value) in [("beta", self.beta), ("gamma", self.gamma)] {
            let (min, max) = (LINK_ANGLE_MARGIN, PI - LINK_ANGLE_MARGIN);
            check_range(field, value, min, max, LINK_ANGLE_RANGE)?;
        }
        for (index, &value) in self.leg_azimuths.iter().enumerate() {
            let field = format!("leg_azimuths[{index}]");
            check_range(field, value, -MAX_ANGLE, MAX_ANGLE, ANGLE_RANGE)?;
        }
        for (field, value) in [
            ("theta_b", self.theta_b),
            ("theta_p", self.theta_p),
            ("delta_p", self.delta_p),
        ] {
            check_range(field, value, -MAX_ANGLE, MAX_ANGLE, ANGLE_RANGE)?;
        }
        self.check_not_degenerate()?;
        for (index, &value) in self.gravity.iter().enumerate() {
            let field = format!("gravity[{index}]");
            check_range(field, value, -MAX_GRAVITY, MAX_GRAVITY, GRAVITY_RANGE)?;
        }
        for leg in Leg::ALL {
            let value = self.modes[leg.index()];
            if value != 1 && value != -1 {
                return Err(ParamsError::InvalidMode { leg, value });
            }
        }
        for (name, body) in self.bodies() {
            validate_body(&name, body)?;
        }
        for (index, actuator) in self.actuators.iter().enumerate() {
            validate_actuator(index, actuator)?;
        }
        Ok(())
    }

    /// `Err(Degenerate)` for a geometry in which every pose is singular
    /// ([`limits::DEGENERATE_ANGLE_MARGIN`]): theta_p within the margin of 0 or pi, or two
    /// leg azimuths within it of each other (modulo 2 pi; the later leg is named).
    fn check_not_degenerate(&self) -> Result<(), ParamsError> {
        // Distance of an angle from the nearest multiple of `period`.
        let off = |x: f64, period: f64| (x - period * (x / period).round()).abs();
        if off(self.theta_p, PI) < DEGENERATE_ANGLE_MARGIN {
            return Err(ParamsError::Degenerate {
                field: "theta_p".to_owned(),
                value: self.theta_p,
                reason: "the three platform joint axes coincide with the platform axis \
                         (theta_p must be at least 0.001 rad from 0 and pi)",
            });
        }
        for j in 1..3 {
            for i in 0..j {
                let gap = off(self.leg_azimuths[j] - self.leg_azimuths[i], 2.0 * PI);
                if gap < DEGENERATE_ANGLE_MARGIN {
                    return Err(ParamsError::Degenerate {
                        field: format!("leg_azimuths[{j}]"),
                        value: self.leg_azimuths[j],
                        reason: if i == 0 {
                            "it equals leg_azimuths[0]: two legs share their actuator axis and \
                             platform joint axis (azimuths must differ by at least 0.001 rad)"
                        } else {
                            "it equals leg_azimuths[1]: two legs share their actuator axis and \
                             platform joint axis (azimuths must differ by at least 0.001 rad)"
                        },
                    });
                }
            }
        }
        Ok(())
    }

    /// The bodies with their field names, in declaration order: the shared links, the
    /// platform, then the links of their own of legs A, B, C.
    fn bodies(&self) -> Vec<(String, &Body)> {
        let mut bodies = vec![
            ("proximal".to_owned(), &self.proximal),
            ("distal".to_owned(), &self.distal),
            ("platform".to_owned(), &self.platform),
        ];
        for (index, leg) in self.legs.iter().enumerate() {
            if let Some(body) = &leg.proximal {
                bodies.push((format!("legs[{index}].proximal"), body));
            }
            if let Some(body) = &leg.distal {
                bodies.push((format!("legs[{index}].distal"), body));
            }
        }
        bodies
    }

    /// Every floating-point parameter with its dotted path, in declaration order.
    fn numbers(&self) -> Vec<(String, f64)> {
        let mut numbers = Vec::new();
        push_array(&mut numbers, "leg_azimuths", &self.leg_azimuths);
        for (name, value) in [
            ("theta_b", self.theta_b),
            ("beta", self.beta),
            ("gamma", self.gamma),
            ("theta_p", self.theta_p),
            ("delta_p", self.delta_p),
            ("r", self.r),
        ] {
            numbers.push((name.to_owned(), value));
        }
        push_array(&mut numbers, "gravity", &self.gravity);
        for (name, body) in self.bodies() {
            numbers.push((format!("{name}.mass"), body.mass));
            push_array(&mut numbers, &format!("{name}.com"), &body.com);
            for (row, values) in body.inertia.iter().enumerate() {
                push_array(&mut numbers, &format!("{name}.inertia[{row}]"), values);
            }
        }
        for (index, a) in self.actuators.iter().enumerate() {
            for (key, value) in actuator_numbers(a) {
                numbers.push((format!("actuators[{index}].{key}"), value));
            }
        }
        numbers
    }
}

/// Appends `values` as `name[0]`, `name[1]`, ...
fn push_array(numbers: &mut Vec<(String, f64)>, name: &str, values: &[f64]) {
    for (index, &value) in values.iter().enumerate() {
        numbers.push((format!("{name}[{index}]"), value));
    }
}

/// The numbers of an actuator with their field names, in declaration order.
fn actuator_numbers(a: &Actuator) -> [(&'static str, f64); 4] {
    [
        ("inertia", a.inertia),
        ("viscous", a.viscous),
        ("coulomb", a.coulomb),
        ("sign_rate", a.sign_rate),
    ]
}

/// Checks an actuator whose numbers are all finite: inertia and friction in
/// `[0, MAX_INERTIA]` and `[0, MAX_FRICTION]` (negative friction would feed energy in), the
/// sign rate in `(0, MAX_SIGN_RATE]` (zero would make `s(0) = 0 / 0`).
fn validate_actuator(index: usize, a: &Actuator) -> Result<(), ParamsError> {
    let field = |key: &str| format!("actuators[{index}].{key}");
    check_range(
        field("inertia"),
        a.inertia,
        0.0,
        MAX_INERTIA,
        ACTUATOR_INERTIA_RANGE,
    )?;
    check_range(
        field("viscous"),
        a.viscous,
        0.0,
        MAX_FRICTION,
        FRICTION_RANGE,
    )?;
    check_range(
        field("coulomb"),
        a.coulomb,
        0.0,
        MAX_FRICTION,
        FRICTION_RANGE,
    )?;
    if a.sign_rate <= 0.0 {
        return Err(ParamsError::NonPositive {
            field: field("sign_rate"),
            value: a.sign_rate,
        });
    }
    check_range(
        field("sign_rate"),
        a.sign_rate,
        0.0,
        MAX_SIGN_RATE,
        SIGN_RATE_RANGE,
    )
}

/// Checks the mass, centre of mass and inertia tensor of a body whose numbers are all finite.
fn validate_body(name: &str, body: &Body) -> Result<(), ParamsError> {
    if body.mass <= 0.0 {
        return Err(ParamsError::NonPositiveMass {
            field: format!("{name}.mass"),
            value: body.mass,
        });
    }
    check_range(format!("{name}.mass"), body.mass, 0.0, MAX_MASS, MASS_RANGE)?;
    for (index, &value) in body.com.iter().enumerate() {
        let field = format!("{name}.com[{index}]");
        check_range(field, value, -MAX_LENGTH, MAX_LENGTH, COM_RANGE)?;
    }
    for (row, values) in body.inertia.iter().enumerate() {
        for (column, &value) in values.iter().enumerate() {
            let field = format!("{name}.inertia[{row}][{column}]");
            check_range(field, value, -MAX_INERTIA, MAX_INERTIA, INERTIA_RANGE)?;
        }
    }
    let field = format!("{name}.inertia");
    if !is_symmetric(&body.inertia) {
        return Err(ParamsError::InertiaNotSymmetric { field });
    }
    // The tests below are homogeneous in J (minors of order k against trace^k), so dividing
    // by the largest entry changes nothing but the range of the intermediate products.
    let scale = largest_entry(&body.inertia);
    if scale == 0.0 {
        return Err(ParamsError::InertiaNotPositiveDefinite { field });
    }
    let j = body.inertia.map(|row| row.map(|x| x / scale));
    if !is_positive_definite(&j) {
        return Err(ParamsError::InertiaNotPositiveDefinite { field });
    }
    if !satisfies_triangle_inequality(&j) {
        return Err(ParamsError::InertiaTriangleInequality { field });
    }
    if !is_consistent_with_centre_of_mass(&j, body.mass, body.com, scale) {
        return Err(ParamsError::InertiaInconsistentWithCentreOfMass {
            field: name.to_string(),
        });
    }
    Ok(())
}

/// The largest |entry| of a matrix.
fn largest_entry(j: &[[f64; 3]; 3]) -> f64 {
    j.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// `|J_ij - J_ji| <= 1e-12 max |J|` for every pair.
fn is_symmetric(j: &[[f64; 3]; 3]) -> bool {
    let tolerance = SYMMETRY_TOLERANCE * largest_entry(j);
    (0..3).all(|row| (0..row).all(|column| (j[row][column] - j[column][row]).abs() <= tolerance))
}

/// Sum of the diagonal.
fn trace(j: &[[f64; 3]; 3]) -> f64 {
    j[0][0] + j[1][1] + j[2][2]
}

/// Determinant of the 2x2 submatrix of rows and columns `a` and `b`.
fn minor_2(j: &[[f64; 3]; 3], a: usize, b: usize) -> f64 {
    j[a][a] * j[b][b] - j[a][b] * j[b][a]
}

/// Determinant of a 3x3 matrix (expansion along the first row).
fn determinant(j: &[[f64; 3]; 3]) -> f64 {
    j[0][0] * (j[1][1] * j[2][2] - j[1][2] * j[2][1])
        - j[0][1] * (j[1][0] * j[2][2] - j[1][2] * j[2][0])
        + j[0][2] * (j[1][0] * j[2][1] - j[1][1] * j[2][0])
}

/// Sylvester's criterion for a symmetric J: the leading principal minors of order k exceed
/// `1e-12 (trace J)^k`.
fn is_positive_definite(j: &[[f64; 3]; 3]) -> bool {
    let scale = trace(j);
    scale > 0.0
        && j[0][0] > MINOR_TOLERANCE * scale
        && minor_2(j, 0, 1) > MINOR_TOLERANCE * scale * scale
        && determinant(j) > MINOR_TOLERANCE * scale * scale * scale
}

/// Each principal moment of J is at most the sum of the other two, i.e. the second-moment
/// matrix `S = (trace J / 2) I - J` is positive semidefinite: every principal minor of order k
/// of S is at least `-1e-12 (trace J)^k`.
fn satisfies_triangle_inequality(j: &[[f64; 3]; 3]) -> bool {
    let scale = trace(j);
    let mut s = *j;
    for (row, s_row) in s.iter_mut().enumerate() {
        for (column, entry) in s_row.iter_mut().enumerate() {
            let half_trace = if row == column { 0.5 * scale } else { 0.0 };
            *entry = half_trace - *entry;
        }
    }
    is_positive_semidefinite(&s, scale)
}

/// The second moment about O, `S_O = (trace J / 2) I - J = S_c + m c c^T`, minus `m c c^T`
/// is the second moment about the centre of mass, which must be positive semidefinite: a mass
/// m with its centre at c cannot have less inertia about O than the parallel-axis theorem
/// allows. Minors of order k are compared with `-1e-12 (trace J)^k`, so thin arcs and discs,
/// whose S_c is singular, pass.
///
/// `j` is the inertia tensor divided by `scale`; `m c c^T` is divided by the same.
fn is_consistent_with_centre_of_mass(
    j: &[[f64; 3]; 3],
    mass: f64,
    c: [f64; 3],
    scale: f64,
) -> bool {
    let trace_j = trace(j);
    let mut q = [[0.0; 3]; 3];
    for (row, q_row) in q.iter_mut().enumerate() {
        for (column, entry) in q_row.iter_mut().enumerate() {
            let half_trace = if row == column { 0.5 * trace_j } else { 0.0 };
            *entry = half_trace - j[row][column] - mass * c[row] * c[column] / scale;
        }
    }
    is_positive_semidefinite(&q, trace_j)
}

/// Every principal minor of order k of `s` is at least `-1e-12 scale^k`.
fn is_positive_semidefinite(s: &[[f64; 3]; 3], scale: f64) -> bool {
    (0..3).all(|k| s[k][k] >= -MINOR_TOLERANCE * scale)
        && [(0, 1), (0, 2), (1, 2)]
            .iter()
            .all(|&(a, b)| minor_2(s, a, b) >= -MINOR_TOLERANCE * scale * scale)
        && determinant(s) >= -MINOR_TOLERANCE * scale * scale * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_robots_are_valid() {
        for params in [
            RobotParams::agile_wrist(),
            RobotParams::non_orthogonal_wrist(),
        ] {
            assert_eq!(params.validate(), Ok(()), "{}", params.name);
            for (name, body) in [
                ("simplified proximal", params.simplified_proximal(Leg::A)),
                ("simplified platform", params.simplified_platform()),
            ] {
                assert_eq!(
                    validate_body(name, &body),
                    Ok(()),
                    "{}: {name}",
                    params.name
                );
            }
        }
    }

    #[test]
    fn limiting_cases_meet_the_triangle_inequality_with_equality() {
        // Thin arc: J_yy = J_xx + J_zz; thin disc about its centre: J_zz = J_xx + J_yy.
        let arc = Body::thin_arc(0.9, 0.15, 1.1);
        let disc = Body::disc_platform(1.5, 0.15, [0.0; 3]);
        for j in [arc.inertia, disc.inertia] {
            assert!(is_positive_definite(&j), "{j:?}");
            assert!(satisfies_triangle_inequality(&j), "{j:?}");
        }
        assert_eq!(arc.inertia[1][1], arc.inertia[0][0] + arc.inertia[2][2]);
        assert_eq!(disc.inertia[2][2], disc.inertia[0][0] + disc.inertia[1][1]);
    }

    #[test]
    fn triangle_inequality_fails_just_beyond_equality() {
        // diag(1, 1, 2 + 1e-9): J_zz exceeds J_xx + J_yy by far more than the tolerance.
        let j = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0 + 1e-9]];
        assert!(is_positive_definite(&j));
        assert!(!satisfies_triangle_inequality(&j));
    }

    #[test]
    fn single_point_mass_is_not_positive_definite() {
        // A point mass has zero moment about the axis through it: J is singular.
        let point = Body {
            mass: 1.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        }
        .with_point_mass(1.0, [0.3, -0.2, 0.5]);
        assert!(!is_positive_definite(&point.inertia), "{:?}", point.inertia);
    }

    #[cfg(feature = "toml")]
    #[test]
    fn numbers_cover_every_float_field() {
        // The float leaves of the serialized parameters, named by their TOML paths: an
        // independent list of every number, so a field missing from `numbers` shows up.
        fn leaves(path: &str, value: &toml::Value, out: &mut Vec<(String, u64)>) {
            match value {
                toml::Value::Float(x) => out.push((path.to_owned(), x.to_bits())),
                toml::Value::Array(items) => {
                    for (i, item) in items.iter().enumerate() {
                        leaves(&format!("{path}[{i}]"), item, out);
                    }
                }
                toml::Value::Table(table) => {
                    for (key, item) in table {
                        let name = if path.is_empty() {
                            key.clone()
                        } else {
                            format!("{path}.{key}")
                        };
                        leaves(&name, item, out);
                    }
                }
                _ => {}
            }
        }
        // Every optional field given, so that the file has every number the parameters hold.
        let mut full = RobotParams::non_orthogonal_wrist();
        for (i, leg) in full.legs.iter_mut().enumerate() {
            let scale = 1.0 + 0.1 * i as f64;
            leg.proximal = Some(Body::thin_arc(0.8 * scale, full.r, full.beta));
            leg.distal = Some(Body::thin_arc(0.6 * scale, full.r, full.gamma));
        }
        for (i, a) in full.actuators.iter_mut().enumerate() {
            let k = 1.0 + i as f64;
            *a = crate::Actuator {
                inertia: 1e-3 * k,
                viscous: 0.02 * k,
                coulomb: 0.05 * k,
                sign_rate: 0.02 * k,
            };
        }
        full.validate().expect("the fully specified robot is valid");
        let params = full;
        let value: toml::Value =
            toml::from_str(&params.to_toml_string()).expect("serialized parameters parse");
        let mut expected = Vec::new();
        leaves("", &value, &mut expected);
        let mut got: Vec<(String, u64)> = params
            .numbers()
            .into_iter()
            .map(|(name, x)| (name, x.to_bits()))
            .collect();
        expected.sort();
        got.sort();
        assert_eq!(got, expected);
    }
}
