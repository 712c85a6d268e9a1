//! Constant 3x3 matrix helpers for the generator, with the exact trigonometry of
//! [`agile_wrist_params::trig`].
//!
//! Matrices are row-major `[[f64; 3]; 3]` (`m[row][col]`); rotations follow Staicu's passive
//! convention of docs/model.md section 2 (`v_k = a_kj v_j`).

pub use agile_wrist_params::trig::{cos_exact, sin_exact};

/// A constant 3x3 matrix, row-major: `m[row][col]`.
pub type Matrix3 = [[f64; 3]; 3];

/// A constant 3-vector.
pub type Vector3 = [f64; 3];

/// Elementary passive rotation about x built from `c = cos t`, `s = sin t`:
/// `[[1, 0, 0], [0, c, s], [0, -s, c]]`.
pub fn rx_cs(c: f64, s: f64) -> Matrix3 {
    [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]
}

/// Elementary passive rotation about y from `c`, `s`: `[[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
pub fn ry_cs(c: f64, s: f64) -> Matrix3 {
    [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]
}

/// Elementary passive rotation about z from `c`, `s`: `[[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
pub fn rz_cs(c: f64, s: f64) -> Matrix3 {
    [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]
}

/// Passive rotation `rx(t)` of docs/model.md section 2, angle `t` `[rad]`, with exact trigonometry.
pub fn rx(t: f64) -> Matrix3 {
    rx_cs(cos_exact(t), sin_exact(t))
}

/// Passive rotation `ry(t)` of docs/model.md section 2, angle `t` `[rad]`, with exact trigonometry.
pub fn ry(t: f64) -> Matrix3 {
    ry_cs(cos_exact(t), sin_exact(t))
}

/// Passive rotation `rz(t)` of docs/model.md section 2, angle `t` `[rad]`, with exact trigonometry.
pub fn rz(t: f64) -> Matrix3 {
    rz_cs(cos_exact(t), sin_exact(t))
}

/// The 3x3 identity.
pub fn identity() -> Matrix3 {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}

/// Matrix product `a b`; every entry is `(a_i0 b_0j + a_i1 b_1j) + a_i2 b_2j`.
pub fn matmul(a: &Matrix3, b: &Matrix3) -> Matrix3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// Transpose `a^T`.
pub fn transpose(a: &Matrix3) -> Matrix3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            *entry = a[j][i];
        }
    }
    m
}

/// Matrix-vector product `a v`.
pub fn mat_vec(a: &Matrix3, v: &Vector3) -> Vector3 {
    [
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    ]
}

/// Dot product `a . b`.
pub fn dot(a: &Vector3, b: &Vector3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product `a x b`.
pub fn cross(a: &Vector3, b: &Vector3) -> Vector3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn rotations_follow_the_passive_convention() {
        let t = 0.3f64;
        let (c, s) = (t.cos(), t.sin());
        assert_eq!(rx(t), [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]]);
        assert_eq!(ry(t), [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]);
        assert_eq!(rz(t), [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]]);
        // Passive: rz(pi/2) maps the world x axis to (0, -1, 0) in the rotated frame.
        assert_eq!(mat_vec(&rz(FRAC_PI_2), &[1.0, 0.0, 0.0]), [0.0, -1.0, 0.0]);
        assert_eq!(
            rz(FRAC_PI_2),
            [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
        );
    }

    #[test]
    fn matrix_helpers_agree_with_hand_computation() {
        let a = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 10.0]];
        let b = [[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 2.0]];
        assert_eq!(
            matmul(&a, &b),
            [[-2.0, 1.0, 6.0], [-5.0, 4.0, 12.0], [-8.0, 7.0, 20.0]]
        );
        assert_eq!(transpose(&a)[0], [1.0, 4.0, 7.0]);
        assert_eq!(mat_vec(&a, &[1.0, 0.0, -1.0]), [-2.0, -2.0, -3.0]);
        assert_eq!(matmul(&a, &identity()), a);
        assert_eq!(dot(&[1.0, 2.0, 3.0], &[4.0, -5.0, 6.0]), 12.0);
        assert_eq!(cross(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        // A product of exact rotations is orthogonal to rounding.
        let r = matmul(&rz(2.0 * PI / 3.0), &ry(0.7));
        let rrt = matmul(&r, &transpose(&r));
        for (i, row) in rrt.iter().enumerate() {
            for (j, &v) in row.iter().enumerate() {
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((v - expected).abs() < 1e-15, "({i}, {j}): {v}");
            }
        }
    }
}
