//! Cosine and sine by polynomials: the generated code has no trigonometric primitive besides
//! `atan2`, so the few angles that are inputs or intermediate results (the actuated angles of
//! the direct-kinematics tracker, the third of an angle in the closed-form eigenvalue) go
//! through truncated Taylor series, Horner's scheme in `x^2`, and exact angle doublings.
//!
//! Truncation bounds (the first omitted term bounds the error of an alternating series with
//! decreasing terms): on `|x| <= pi/4` the series to `x^16` (cosine) and `x^17` (sine) are
//! within `(pi/4)^18 / 18! = 2.0e-18`; on `[0, pi/3]` the cosine to `x^20` is within
//! `(pi/3)^22 / 22! = 2.5e-21`. Rounding then dominates: a few units in the last place.

use crate::expr::sym::Expr;

/// `sum_{k=0}^{n} (-1)^k x^(2k) / (2k)!` (cosine, `n + 1` terms) in Horner form in `x^2`.
fn cos_series(x2: Expr<'_>, n: u32) -> Expr<'_> {
    series(x2, n, 0)
}

/// `sum_{k=0}^{n} (-1)^k x^(2k) / (2k + 1)!` (sine divided by x).
fn sinc_series(x2: Expr<'_>, n: u32) -> Expr<'_> {
    series(x2, n, 1)
}

/// `sum_{k=0}^{n} (-1)^k x2^k / (2k + offset)!` by Horner's scheme.
fn series(x2: Expr<'_>, n: u32, offset: u32) -> Expr<'_> {
    let coefficient = |k: u32| {
        let factorial = (1..=2 * k + offset).fold(1.0_f64, |f, m| f * f64::from(m));
        let sign = if k.is_multiple_of(2) { 1.0 } else { -1.0 };
        sign / factorial
    };
    (0..n)
        .rev()
        .fold(x2.constant(coefficient(n)), |p, k| coefficient(k) + x2 * p)
}

/// `cos(x)` for `0 <= x <= pi/3` (error below 1e-20 before rounding), 11 terms.
pub fn cos_third(x: Expr<'_>) -> Expr<'_> {
    cos_series(x.square(), 10)
}

/// `(cos(x), sin(x))` for `|x| <= 2 pi`: the series at `x / 8` (`|x / 8| <= pi/4`), then
/// three doublings `cos 2a = (c - s)(c + s)`, `sin 2a = 2 s c`. Each doubling at most
/// doubles the absolute error, which stays within a few 1e-16.
pub fn sin_cos(x: Expr<'_>) -> (Expr<'_>, Expr<'_>) {
    let a = x * 0.125;
    let a2 = a.square();
    let mut c = cos_series(a2, 8);
    let mut s = a * sinc_series(a2, 8);
    for _ in 0..3 {
        (c, s) = ((c - s) * (c + s), 2.0 * (s * c));
    }
    (c, s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::sym::Builder;
    use core::f64::consts::PI;

    #[test]
    fn sin_cos_agrees_with_libm_over_two_turns() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let (c, s) = sin_cos(x);
        let g = b.graph();
        let mut worst = 0.0_f64;
        for k in -2000..=2000 {
            let t = 2.0 * PI * f64::from(k) / 2000.0;
            let v = g.eval(&[&[t]]);
            let err = (v[s.id().index()] - t.sin())
                .abs()
                .max((v[c.id().index()] - t.cos()).abs());
            worst = worst.max(err);
        }
        assert!(worst < 1e-15, "worst error {worst:e}");
    }

    #[test]
    fn cos_third_agrees_with_libm() {
        let b = Builder::new();
        let [x] = b.inputs::<1>(0);
        let c = cos_third(x);
        let g = b.graph();
        for k in 0..=1000 {
            let t = PI / 3.0 * f64::from(k) / 1000.0;
            let got = g.eval(&[&[t]])[c.id().index()];
            assert!((got - t.cos()).abs() < 3e-16, "cos({t}) = {got}");
        }
    }
}
