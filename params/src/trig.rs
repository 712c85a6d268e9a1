//! Trigonometry of the robot's constant angles, with exact values at multiples of `pi/12`.
//!
//! The robot constants are mostly angles like `pi/2` or `2pi/3`, whose cosines and sines are
//! `0`, `±1/2`, ... exactly. `f64::cos(FRAC_PI_2)` is `6.1e-17`, not `0`, and such near-zeros
//! would survive into the generated code as useless multiplications. These functions return
//! the correctly rounded value instead.
//!
//! Both engines take every sine and cosine of a robot parameter (beta, gamma, theta_b,
//! theta_p, the azimuths alpha_i and alpha_i + delta_p) from here: the generator when it folds
//! its constants, the reference (`agile-wrist`) through `platform::ry_param`, `rz_param` and
//! the link-angle terms of its inverse kinematics. Otherwise an angle within 1e-12 of a grid
//! point would be two robots: with beta = pi/2 + 5e-13 the generator's cos(beta) is exactly 0,
//! `f64::cos` gives -5e-13, and the engines would disagree beyond the 1e-12 their tests hold
//! (docs/model.md section 12). Joint and Euler angles, which vary, use the ordinary functions.

/// Angles within this distance `[rad]` of a multiple of `pi/12` get the exact value.
pub const EXACT_ANGLE_TOLERANCE: f64 = 1e-12;

/// `cos(k pi/12)` for `k = 0..=6`, correctly rounded to `f64`.
///
/// `cos(pi/12) = (sqrt(6) + sqrt(2))/4 = 0.96592582628906828674...` and
/// `cos(5pi/12) = (sqrt(6) - sqrt(2))/4 = 0.25881904510252076234...`, rounded to nearest
/// (checked against 60-digit decimal arithmetic); `sqrt(3)/2` is `f64::sqrt(3.0) / 2.0`, whose
/// rounding is correct because `sqrt` is correctly rounded and halving is exact.
const COS_QUARTER: [f64; 7] = [
    1.0,
    0.965_925_826_289_068_3,
    0.866_025_403_784_438_6,
    core::f64::consts::FRAC_1_SQRT_2,
    0.5,
    0.258_819_045_102_520_74,
    0.0,
];

/// Largest |angle| `[rad]` for which the pi/12 grid is checked: beyond it the spacing of f64
/// values approaches the tolerance and a match would be meaningless.
const MAX_EXACT_ANGLE: f64 = 1e3;

/// `k mod 24` if `angle` is within [`EXACT_ANGLE_TOLERANCE`] of `k pi/12`.
fn twelfth_of_pi(angle: f64) -> Option<usize> {
    const STEP: f64 = core::f64::consts::PI / 12.0;
    if angle.is_nan() || angle.abs() > MAX_EXACT_ANGLE {
        return None;
    }
    let k = (angle / STEP).round();
    if (angle - k * STEP).abs() > EXACT_ANGLE_TOLERANCE {
        return None;
    }
    // |k| <= 1e3 / STEP < 4000, so the conversion is exact.
    Some((k as i64).rem_euclid(24) as usize)
}

/// `cos(k pi/12)` for any `k` (taken mod 24), from the first-quadrant table by symmetry;
/// zeros are `+0.0`.
fn cos_grid(k: usize) -> f64 {
    let v = match k % 24 {
        k @ 0..=6 => COS_QUARTER[k],
        k @ 7..=12 => -COS_QUARTER[12 - k],
        k @ 13..=18 => -COS_QUARTER[k - 12],
        k => COS_QUARTER[24 - k],
    };
    v + 0.0
}

/// Cosine of `angle` `[rad]`, exact (correctly rounded) within 1e-12 of a multiple of
/// `pi/12`, `libm::cos` otherwise. `cos_exact(FRAC_PI_2) == 0.0`, `cos_exact(2pi/3) == -0.5`.
///
/// `libm` rather than the platform's `f64::cos`, so that generated code is byte-identical on
/// every machine.
pub fn cos_exact(angle: f64) -> f64 {
    match twelfth_of_pi(angle) {
        Some(k) => cos_grid(k),
        None => libm::cos(angle),
    }
}

/// Sine of `angle` `[rad]`, exact (correctly rounded) within 1e-12 of a multiple of
/// `pi/12`, `libm::sin` otherwise (see [`cos_exact`]). `sin_exact(PI) == 0.0`,
/// `sin_exact(pi/6) == 0.5`.
pub fn sin_exact(angle: f64) -> f64 {
    match twelfth_of_pi(angle) {
        // sin(k pi/12) = cos((k - 6) pi/12).
        Some(k) => cos_grid(k + 18),
        None => libm::sin(angle),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn quarter_turns_are_exact() {
        assert_eq!(cos_exact(FRAC_PI_2).to_bits(), 0.0f64.to_bits());
        assert_eq!(sin_exact(FRAC_PI_2), 1.0);
        assert_eq!(cos_exact(PI), -1.0);
        assert_eq!(sin_exact(PI).to_bits(), 0.0f64.to_bits());
        assert_eq!(cos_exact(-FRAC_PI_2).to_bits(), 0.0f64.to_bits());
        assert_eq!(sin_exact(-FRAC_PI_2), -1.0);
        assert_eq!(cos_exact(3.0 * FRAC_PI_2), 0.0);
        assert_eq!(sin_exact(3.0 * FRAC_PI_2), -1.0);
        assert_eq!(cos_exact(2.0 * PI), 1.0);
        assert_eq!(sin_exact(0.0), 0.0);
    }

    #[test]
    fn thirds_and_sixths_are_exact() {
        let s3 = 3f64.sqrt() / 2.0;
        assert_eq!(cos_exact(2.0 * PI / 3.0), -0.5);
        assert_eq!(sin_exact(2.0 * PI / 3.0), s3);
        assert_eq!(cos_exact(-2.0 * PI / 3.0), -0.5);
        assert_eq!(sin_exact(-2.0 * PI / 3.0), -s3);
        assert_eq!(cos_exact(PI / 3.0), 0.5);
        assert_eq!(sin_exact(PI / 6.0), 0.5);
        assert_eq!(cos_exact(PI / 6.0), s3);
        assert_eq!(cos_exact(FRAC_PI_4), FRAC_1_SQRT_2);
        assert_eq!(sin_exact(-3.0 * FRAC_PI_4), -FRAC_1_SQRT_2);
    }

    #[test]
    fn every_grid_point_is_within_one_ulp_of_libm_and_satisfies_identities() {
        for k in -48i32..=48 {
            let t = f64::from(k) * PI / 12.0;
            let (c, s) = (cos_exact(t), sin_exact(t));
            // libm sees the rounded angle, whose error grows with |t|.
            let tol = 2e-16 * (1.0 + t.abs());
            assert!(
                (c - t.cos()).abs() <= tol,
                "cos at k = {k}: {c} vs {}",
                t.cos()
            );
            assert!(
                (s - t.sin()).abs() <= tol,
                "sin at k = {k}: {s} vs {}",
                t.sin()
            );
            assert!((c * c + s * s - 1.0).abs() <= 4e-16, "k = {k}");
        }
        // The pi/12 values against their closed forms.
        let (r6, r2) = (6f64.sqrt(), 2f64.sqrt());
        assert!((cos_exact(PI / 12.0) - (r6 + r2) / 4.0).abs() <= 1.2e-16);
        assert!((sin_exact(PI / 12.0) - (r6 - r2) / 4.0).abs() <= 1.2e-16);
        assert_eq!(sin_exact(5.0 * PI / 12.0), cos_exact(PI / 12.0));
    }

    #[test]
    fn off_grid_angles_use_libm() {
        let t = (1.0f64 / 3f64.sqrt()).acos();
        assert_eq!(cos_exact(t), t.cos());
        assert_eq!(sin_exact(t), t.sin());
        let near = FRAC_PI_2 + 1e-9;
        assert_eq!(cos_exact(near), near.cos());
        assert_eq!(cos_exact(FRAC_PI_2 + 1e-13), 0.0);
        assert!(cos_exact(f64::NAN).is_nan());
        assert_eq!(cos_exact(1e6), 1e6f64.cos());
    }
}
