//! The velocity map `omega10 = K w` (docs/model.md sections 5 and 11): K, its inverse and its
//! singular values, with square roots and `atan2` only.
//!
//! With the signed rows `n_i = sigma_i (z2 x z3)_i` of N and `q_i = 1 / |det Z_i|`
//! ([`LegRates`](super::LegRates)): `K = diag(q) N`, `K^-1 = N^-1 diag(|det Z|)`, whose column i
//! is `c_i |det Z_i| / det N` with the cofactor rows `c_A = n_B x n_C` (cyclic) of N, and
//! `adj K = det K K^-1` has the columns `c_A q_B q_C`, `c_B q_C q_A`, `c_C q_A q_B`.
//!
//! # Singular values without losing digits
//!
//! The singular values of K are the square roots of the eigenvalues `l1 >= l2 >= l3 >= 0` of
//! `A = K K^T`. The closed form of the eigenvalues of a symmetric 3x3 matrix is the
//! trigonometric solution of its characteristic cubic, which is accurate for the *largest*
//! eigenvalue only; the smallest is a difference that loses its digits as K nears a parallel
//! singularity. So only largest eigenvalues are computed:
//!
//! - `sigma_max^2 = l1 = lambda_max(K K^T)`;
//! - `(sigma_mid sigma_max)^2 = l1 l2 = lambda_max(adj(K)^T adj(K))` (the singular values of
//!   `adj K` are the products of pairs of those of K);
//! - `sigma_min = |det K| / (sigma_mid sigma_max)`.
//!
//! Each is then accurate to a few units in the last place relative to itself, given K.
//!
//! The largest eigenvalue of a symmetric A ([`largest_eigenvalue`]): with `m = tr A / 3`,
//! `B = A - m I`, `p = |B|_F^2 / 6` and `cos(phi) = det(B) / (2 p^(3/2))`,
//! `lambda_max = m + 2 sqrt(p) cos(phi / 3)`, `phi` in [0, pi]. Computing `phi` as an
//! `acos`, or from `sin(phi) = sqrt(p^3 - q^2) / p^(3/2)` with the difference `p^3 - q^2`, loses
//! half the digits when two eigenvalues nearly coincide (`phi` near 0 or pi), since the
//! difference cancels. Here the discriminant comes as a sum of squares instead:
//! `108 (p^3 - q^2) = prod (l_i - l_j)^2 = det Gram(I, B, B^2) = 3 |B ^ C|^2` (Frobenius
//! products, `C = B^2 - 2 p I`; the Gram matrix of `I, B, B^2` is the Hankel matrix of the power
//! sums of the eigenvalues, `V^T V` with the Vandermonde matrix V), and `|B ^ C|^2` is the sum
//! of the squared 2x2 minors of the two 6-vectors (Lagrange's identity), each of which rounds
//! with an error relative to its own size. Hence `phi = atan2(sqrt(|B ^ C|^2), 3 det B)` with no
//! cancellation, and `cos(phi / 3)` by a polynomial ([`series::cos_third`](super::series)).

use super::series::cos_third;
use super::Mechanism;
use crate::expr::sym::{Expr, Mat3, Vec3};

/// The velocity map of the mechanism at one orientation.
pub struct VelocityMapExprs<'g> {
    /// K: row i is K_i = (z2 x z3)_i / det Z_i.
    pub k_matrix: Mat3<'g>,
    /// K^-1: maps actuator rates to the platform's angular velocity (T0 components).
    pub k_inverse: Mat3<'g>,
    /// Singular values of K, largest first.
    pub singular_values: [Expr<'g>; 3],
    /// sigma_min / sigma_max.
    pub inverse_condition: Expr<'g>,
    /// det K.
    pub det_k: Expr<'g>,
}

/// The entries `(a00, a11, a22, a01, a02, a12)` of a symmetric matrix.
type Sym<'g> = [Expr<'g>; 6];

/// The Gram matrix of the rows `v`, each product scaled by `scale[i] scale[j]`.
fn gram<'g>(v: [Vec3<'g>; 3], scale: [Expr<'g>; 3]) -> Sym<'g> {
    let e = |i: usize, j: usize| v[i].dot(v[j]) * (scale[i] * scale[j]);
    [e(0, 0), e(1, 1), e(2, 2), e(0, 1), e(0, 2), e(1, 2)]
}

/// The largest eigenvalue of the symmetric matrix `a` (module documentation).
pub fn largest_eigenvalue<'g>(a: Sym<'g>) -> Expr<'g> {
    let [a00, a11, a22, a01, a02, a12] = a;
    let m = (a00 + a11 + a22) * (1.0 / 3.0);
    let (b00, b11, b22) = (a00 - m, a11 - m, a22 - m);
    let (b01, b02, b12) = (a01, a02, a12);
    let off_sq = b01.square() + b02.square() + b12.square();
    let six_p = b00.square() + b11.square() + b22.square() + 2.0 * off_sq;
    let p = six_p * (1.0 / 6.0);
    let det_b = b00 * (b11 * b22 - b12.square()) - b01 * (b01 * b22 - b12 * b02)
        + b02 * (b01 * b12 - b11 * b02);
    // C = B^2 - 2 p I (traceless, like B).
    let two_p = 2.0 * p;
    let c = [
        b00.square() + b01.square() + b02.square() - two_p,
        b01.square() + b11.square() + b12.square() - two_p,
        b02.square() + b12.square() + b22.square() - two_p,
        b00 * b01 + b01 * b11 + b02 * b12,
        b00 * b02 + b01 * b12 + b02 * b22,
        b01 * b02 + b11 * b12 + b12 * b22,
    ];
    let x = [b00, b11, b22, b01, b02, b12];
    // |x ^ c|^2 in the Frobenius product, where off-diagonal entries count twice: a minor of
    // two diagonal entries has weight 1, of one diagonal and one off-diagonal entry 2, of two
    // off-diagonal entries 4.
    let minor_sq = |i: usize, j: usize| (x[i] * c[j] - x[j] * c[i]).square();
    let sum = |pairs: &[(usize, usize)]| {
        pairs
            .iter()
            .map(|&(i, j)| minor_sq(i, j))
            .reduce(|acc, v| acc + v)
            .expect("pairs")
    };
    let diag = sum(&[(0, 1), (0, 2), (1, 2)]);
    let mixed = sum(&[
        (0, 3),
        (0, 4),
        (0, 5),
        (1, 3),
        (1, 4),
        (1, 5),
        (2, 3),
        (2, 4),
        (2, 5),
    ]);
    let off = sum(&[(3, 4), (3, 5), (4, 5)]);
    let wedge_sq = diag + 2.0 * mixed + 4.0 * off;
    // 6 p^(3/2) sin(phi) = sqrt(|B ^ C|^2), 6 p^(3/2) cos(phi) = 3 det B.
    let phi = wedge_sq.sqrt().atan2(3.0 * det_b);
    m + 2.0 * (p.sqrt() * cos_third(phi * (1.0 / 3.0)))
}

/// K, K^-1, the singular values and det K of `mech` (module documentation).
pub fn velocity_map<'g>(mech: &Mechanism<'g>) -> VelocityMapExprs<'g> {
    let n = mech.rates.map(|r| r.n1);
    let q = mech.pos.map(|p| p.inv_abs_det_z);
    let (det_n, c, det_k) = mech.k_solve();
    let inv_det_n = 1.0 / det_n;
    let k_matrix = Mat3::from_rows([0, 1, 2].map(|i| n[i] * q[i]));
    let columns = [0, 1, 2].map(|i| c[i] * (mech.pos[i].abs_det_z * inv_det_n));
    let k_inverse = Mat3::from_rows(
        [0, 1, 2].map(|r| Vec3::new(columns[0].get(r), columns[1].get(r), columns[2].get(r))),
    );
    let l1 = largest_eigenvalue(gram(n, q));
    let l1_l2 = largest_eigenvalue(gram(c, [q[1] * q[2], q[2] * q[0], q[0] * q[1]]));
    let sigma_max = l1.sqrt();
    let sigma_max_mid = l1_l2.sqrt();
    let sigma_mid = sigma_max_mid / sigma_max;
    let sigma_min = det_k.square().sqrt() / sigma_max_mid;
    VelocityMapExprs {
        k_matrix,
        k_inverse,
        singular_values: [sigma_max, sigma_mid, sigma_min],
        inverse_condition: sigma_min / sigma_max,
        det_k,
    }
}
