//! Checks that robot parameters describe a physically possible wrist.

use crate::{Body, Leg, ParamsError, RobotParams};

/// Relative tolerance of the symmetry check, times the largest entry of the tensor.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Relative tolerance of the definiteness checks: a principal minor of order k of J (or of
/// S = (trace J / 2) I - J) is compared with `MINOR_TOLERANCE * (trace J)^k`.
const MINOR_TOLERANCE: f64 = 1e-12;

impl RobotParams {
    /// Checks every parameter; returns the first problem found.
    ///
    /// In this order: every number finite (zero gravity is allowed); `r > 0`;
    /// `0 < beta, gamma < pi`; every mode +1 or -1; for the proximal link, the distal link and
    /// the platform: mass > 0, inertia tensor symmetric (within 1e-12 of its largest entry),
    /// positive definite (Sylvester's criterion) and satisfying the triangle inequality of the
    /// principal moments. The last two use a relative tolerance of 1e-12, so that the thin arcs
    /// and the thin disc of docs/model.md section 7, limiting cases where the triangle inequality holds
    /// with equality, are accepted, and numerically singular tensors are rejected.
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
        for (field, value) in [("beta", self.beta), ("gamma", self.gamma)] {
            if !(value > 0.0 && value < core::f64::consts::PI) {
                return Err(ParamsError::AngleOutOfRange {
                    field: field.to_owned(),
                    value,
                });
            }
        }
        for leg in Leg::ALL {
            let value = self.modes[leg.index()];
            if value != 1 && value != -1 {
                return Err(ParamsError::InvalidMode { leg, value });
            }
        }
        for (name, body) in self.bodies() {
            validate_body(name, body)?;
        }
        Ok(())
    }

    /// The three bodies with their field names, in declaration order.
    fn bodies(&self) -> [(&'static str, &Body); 3] {
        [
            ("proximal", &self.proximal),
            ("distal", &self.distal),
            ("platform", &self.platform),
        ]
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
        numbers
    }
}

/// Appends `values` as `name[0]`, `name[1]`, ...
fn push_array(numbers: &mut Vec<(String, f64)>, name: &str, values: &[f64]) {
    for (index, &value) in values.iter().enumerate() {
        numbers.push((format!("{name}[{index}]"), value));
    }
}

/// Checks the mass and the inertia tensor of a body whose numbers are all finite.
fn validate_body(name: &str, body: &Body) -> Result<(), ParamsError> {
    if body.mass <= 0.0 {
        return Err(ParamsError::NonPositiveMass {
            field: format!("{name}.mass"),
            value: body.mass,
        });
    }
    let field = format!("{name}.inertia");
    let j = &body.inertia;
    if !is_symmetric(j) {
        return Err(ParamsError::InertiaNotSymmetric { field });
    }
    if !is_positive_definite(j) {
        return Err(ParamsError::InertiaNotPositiveDefinite { field });
    }
    if !satisfies_triangle_inequality(j) {
        return Err(ParamsError::InertiaTriangleInequality { field });
    }
    if !is_consistent_with_centre_of_mass(body) {
        return Err(ParamsError::InertiaInconsistentWithCentreOfMass {
            field: name.to_string(),
        });
    }
    Ok(())
}

/// `|J_ij - J_ji| <= 1e-12 max |J|` for every pair.
fn is_symmetric(j: &[[f64; 3]; 3]) -> bool {
    let largest = j.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
    let tolerance = SYMMETRY_TOLERANCE * largest;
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
fn is_consistent_with_centre_of_mass(body: &Body) -> bool {
    let j = &body.inertia;
    let scale = trace(j);
    let c = body.com;
    let mut q = [[0.0; 3]; 3];
    for (row, q_row) in q.iter_mut().enumerate() {
        for (column, entry) in q_row.iter_mut().enumerate() {
            let half_trace = if row == column { 0.5 * scale } else { 0.0 };
            *entry = half_trace - j[row][column] - body.mass * c[row] * c[column];
        }
    }
    is_positive_semidefinite(&q, scale)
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
                ("simplified proximal", params.simplified_proximal()),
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

    #[test]
    fn numbers_cover_every_float_field() {
        // 3 azimuths, 6 scalars, 3 gravity, 3 bodies x (1 mass + 3 com + 9 inertia).
        let numbers = RobotParams::agile_wrist().numbers();
        assert_eq!(numbers.len(), 3 + 6 + 3 + 3 * 13);
        assert_eq!(numbers[0].0, "leg_azimuths[0]");
        assert_eq!(
            numbers.last().map(|n| n.0.as_str()),
            Some("platform.inertia[2][2]")
        );
    }
}
