//! Real roots of a real polynomial of degree 8 from the eigenvalues of its companion matrix.

use nalgebra::{Complex, SMatrix};

/// Degree of the elimination polynomial of the direct kinematics.
const DEGREE: usize = 8;

/// A root u is kept as (nearly) real when `|Im u| <= IMAGINARY_TOLERANCE (1 + |u|)`: far above
/// the eigenvalue error of a double root (about sqrt(eps) relative), so that no real root is
/// lost; the candidates are verified on the original equations afterwards.
const IMAGINARY_TOLERANCE: f64 = 1e-3;

/// The nearly real roots of `sum_k c[k] u^k`, whose leading coefficient `c[8]` must be
/// nonzero, each refined by Newton's method on the polynomial; `None` when the eigenvalue
/// solver does not converge.
///
/// nalgebra's Schur decomposition has no exceptional shifts, so it can cycle on structured
/// companion matrices (`u^8 - 1` is one). When it does not converge, the roots are sought
/// again for the polynomial in `w = u - sigma` (a Taylor shift), for two values of sigma of the
/// size of the roots, which destroys such structure; the roots of the original polynomial are
/// then `w + sigma`.
pub(super) fn real_roots(c: &[f64; DEGREE + 1]) -> Option<Vec<f64>> {
    if c[DEGREE] == 0.0 || !c.iter().all(|x| x.is_finite()) {
        return None;
    }
    let lambda = root_bound(c).max(f64::MIN_POSITIVE);
    [0.0, 0.123_456_789, -0.314_159_265]
        .into_iter()
        .find_map(|fraction| {
            let sigma = fraction * lambda;
            let shifted = taylor_shift(c, sigma);
            companion_roots(&shifted).map(|w| w.into_iter().map(|w| refine(c, w + sigma)).collect())
        })
}

/// Fujiwara's bound on the roots, `max_k |c_k / c_8|^(1 / (8 - k))`.
fn root_bound(c: &[f64; DEGREE + 1]) -> f64 {
    (0..DEGREE)
        .map(|k| (c[k] / c[DEGREE]).abs().powf(1.0 / (DEGREE - k) as f64))
        .fold(0.0_f64, f64::max)
}

/// The coefficients of `p(w + sigma)` (repeated synthetic division).
fn taylor_shift(c: &[f64; DEGREE + 1], sigma: f64) -> [f64; DEGREE + 1] {
    let mut a = *c;
    if sigma != 0.0 {
        for k in 0..DEGREE {
            for j in (k..DEGREE).rev() {
                a[j] += sigma * a[j + 1];
            }
        }
    }
    a
}

/// The nearly real eigenvalues of the companion matrix of `c`, scaled first: `u = lambda v`
/// with Fujiwara's bound lambda, so that every coefficient of the monic polynomial in v is at
/// most 1 in magnitude and the companion matrix is well scaled.
fn companion_roots(c: &[f64; DEGREE + 1]) -> Option<Vec<f64>> {
    let lambda = root_bound(c);
    if lambda == 0.0 {
        // c = c_8 u^8: the only root is u = 0.
        return Some(vec![0.0]);
    }
    if !lambda.is_finite() {
        return None;
    }
    // Monic polynomial in v: b_k = c_k lambda^k / (c_8 lambda^8).
    let b: [f64; DEGREE] =
        std::array::from_fn(|k| c[k] / c[DEGREE] * lambda.powi(k as i32 - DEGREE as i32));
    // Companion matrix: ones on the subdiagonal, last column -b_k.
    let companion = SMatrix::<f64, DEGREE, DEGREE>::from_fn(|i, j| {
        if j == DEGREE - 1 {
            -b[i]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let schur = companion.try_schur(f64::EPSILON, 10_000)?;
    let roots = schur
        .complex_eigenvalues()
        .iter()
        .filter(|z: &&Complex<f64>| z.im.abs() <= IMAGINARY_TOLERANCE * (1.0 + z.norm()))
        .map(|z| z.re * lambda)
        .collect();
    Some(roots)
}

/// A few Newton steps on the polynomial from `u`, each kept only if it reduces |p(u)|.
fn refine(c: &[f64; DEGREE + 1], mut u: f64) -> f64 {
    let eval = |u: f64| {
        // Horner's rule for p and p'.
        c.iter()
            .rev()
            .fold((0.0, 0.0), |(p, dp), &ck| (p * u + ck, dp * u + p))
    };
    let (mut p, mut dp) = eval(u);
    for _ in 0..8 {
        if dp == 0.0 || p == 0.0 {
            break;
        }
        let next = u - p / dp;
        let (pn, dpn) = eval(next);
        // Stop unless the step strictly improves (also when pn is NaN).
        if pn.abs().partial_cmp(&p.abs()) != Some(std::cmp::Ordering::Less) {
            break;
        }
        (u, p, dp) = (next, pn, dpn);
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of prod (u - r_k) for real r_k.
    fn from_roots(roots: &[f64; DEGREE]) -> [f64; DEGREE + 1] {
        let mut c = [0.0; DEGREE + 1];
        c[0] = 1.0;
        for (n, r) in roots.iter().enumerate() {
            for k in (0..=n + 1).rev() {
                let lower = if k > 0 { c[k - 1] } else { 0.0 };
                c[k] = lower - r * c[k];
            }
        }
        c
    }

    #[test]
    fn taylor_shift_moves_the_roots() {
        let c = from_roots(&[-3.0, -1.5, -0.2, 0.1, 0.7, 1.0, 2.5, 40.0]);
        let shifted = taylor_shift(&c, 0.5);
        let p = |c: &[f64; 9], u: f64| c.iter().rev().fold(0.0, |acc, &ck| acc * u + ck);
        for w in [-1.0, 0.0, 0.3, 2.0] {
            assert!((p(&shifted, w) - p(&c, w + 0.5)).abs() < 1e-9 * p(&c, w + 0.5).abs().max(1.0));
        }
    }

    #[test]
    fn finds_eight_real_roots() {
        let want = [-3.0, -1.5, -0.2, 0.1, 0.7, 1.0, 2.5, 40.0];
        let mut got = real_roots(&from_roots(&want)).expect("converges");
        got.sort_by(f64::total_cmp);
        assert_eq!(got.len(), 8);
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-9 * (1.0 + w.abs()), "{got:?}");
        }
    }

    #[test]
    fn drops_complex_roots() {
        // (u^2 + 1)^2 (u^2 + 4) (u - 1) (u + 2): two real roots.
        let p = |u: f64| (u * u + 1.0).powi(2) * (u * u + 4.0) * (u - 1.0) * (u + 2.0);
        // Coefficients by interpolation would be fragile; expand by hand instead.
        let a = [1.0, 0.0, 2.0, 0.0, 1.0]; // (u^2 + 1)^2
        let b = [4.0, 0.0, 1.0]; // u^2 + 4
        let c = [-2.0, 1.0, 1.0]; // (u - 1)(u + 2)
        let mut ab = [0.0; 7];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                ab[i + j] += x * y;
            }
        }
        let mut coeffs = [0.0; 9];
        for (i, x) in ab.iter().enumerate() {
            for (j, y) in c.iter().enumerate() {
                coeffs[i + j] += x * y;
            }
        }
        let got = real_roots(&coeffs).expect("converges");
        assert_eq!(got.len(), 2, "{got:?}");
        for u in got {
            assert!(p(u).abs() < 1e-9, "{u}");
        }
    }

    #[test]
    fn symmetric_polynomial_converges() {
        // u^8 - 1: the companion matrix is a permutation matrix, on which QR iterations
        // without exceptional shifts cycle; the Taylor shift rescues it.
        let mut c = [0.0; 9];
        c[0] = -1.0;
        c[8] = 1.0;
        let got = real_roots(&c);
        assert!(got.is_some(), "the Schur decomposition did not converge");
        if let Some(mut got) = got {
            got.sort_by(f64::total_cmp);
            assert_eq!(got.len(), 2);
            assert!((got[0] + 1.0).abs() < 1e-12 && (got[1] - 1.0).abs() < 1e-12);
        }
    }
}
