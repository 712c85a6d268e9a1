//! Direct kinematics: every assembly mode of the platform for given actuated angles
//! (docs/model.md section 11).
//!
//! # The equations
//!
//! The actuated angle phi10 of leg i fixes its elbow axis, row 3 of `ry(beta) a_10` with
//! `a_10 = rz(phi10) ry(theta_b) rz(alpha_i)`:
//!
//! ```text
//! z2_i = sin(beta) x1_i + cos(beta) z1_i                       (T0 components)
//! ```
//!
//! The platform joint axis of leg i is fixed in the platform: `v_i` = row 3 of `a_3P` in
//! platform components, `z3_i = R^T v_i = rot(q) v_i` in T0. The legs close when
//!
//! ```text
//! f_i(R) = z2_i . z3_i - cos(gamma) = 0          i = A, B, C
//! ```
//!
//! # The method: elimination to one polynomial of degree 8
//!
//! Leg A closes exactly when z3_A lies on the cone of half-angle gamma about z2_A. With the
//! first two rows e1, e2 of `ry(beta) a_10` (orthonormal, perpendicular to z2),
//!
//! ```text
//! z3_A = cos(gamma) z2_A + sin(gamma) (cos t1 e1_A + sin t1 e2_A)
//! z3_B = cos(gamma) z2_B + sin(gamma) (cos t2 e1_B + sin t2 e2_B)
//! ```
//!
//! (t1 and t2 are the elbow angles phi21 of legs A and B, model section 4). The platform fixes
//! the angle between its joint axes: `z3_A . z3_B = v_A . v_B` (equation E1). When E1 holds,
//! exactly one rotation maps v_A to z3_A and v_B to z3_B, so (t1, t2) determines R and, with
//! `v_C = a v_A + b v_B + c (v_A x v_B)`, leg C's axis `z3_C = a z3_A + b z3_B + c z3_A x z3_B`.
//! Leg C closes when `z2_C . z3_C = cos(gamma)` (equation E2). Both equations are bilinear in
//! `x = (1, cos t1, sin t1)` and `y = (1, cos t2, sin t2)`: `E_j = x^T M_j y = 0`.
//!
//! For fixed t2, write `p_j = M_j y`. A real t1 solves both equations only if x is proportional
//! to `n = p_1 x p_2` (or the two rows p_j are dependent, when n = 0), and x lies on the
//! circle `x_1^2 + x_2^2 = x_0^2`. Hence every solution satisfies
//!
//! ```text
//! F(t2) = n_y^2 + n_z^2 - n_x^2 = 0
//! ```
//!
//! (when n = 0 this holds trivially, so the condition is necessary in every case). p_j is of
//! degree 1 in (cos t2, sin t2), n of degree 2 and F of degree 4: with `u = tan((t2 - t0)/2)`,
//! `(1 + u^2)^4 F` is a real polynomial of degree 8 in u. The shift t0 puts `u = infinity` at
//! the largest of 16 samples of |F|, so the leading coefficient is that sample: the degree
//! is exactly 8 and no root hides at infinity.
//!
//! # Why it finds every real solution
//!
//! 1. The map R <-> (t1, t2) is one-to-one on the solution set (above), so every real
//!    assembly gives a real root t2 of F, i.e. a real root u of the polynomial.
//! 2. All eight complex roots of the polynomial are computed at once, as the eigenvalues of
//!    its companion matrix (nalgebra's real Schur decomposition; should it not converge, of
//!    the Taylor-shifted polynomial, then of another shift t0), and every root with a small
//!    imaginary part (`|Im u| <= 1e-3 (1 + |u|)`, far above the eigenvalue error even of a
//!    double root) is kept as a candidate. No starting point is guessed.
//! 3. For each candidate t2, every t1 that solves E1 or E2 (each is a line meeting the circle
//!    of (cos t1, sin t1) in at most two points) is a candidate. The true t1 solves both, so
//!    it is among them whatever the rank of the 2x3 system.
//! 4. Each candidate is polished by Newton's method on the original equations f_i(R) = 0 and
//!    kept when its residual is below [`RESIDUAL_TOLERANCE`]; spurious candidates (complex
//!    roots near the real axis, the wrong intersection point) fail this test. Solutions closer
//!    than [`DUPLICATE_ANGLE`] (1e-5 rad) are one: the copies of a multiple root scatter by up
//!    to about 6e-6 rad.
//!
//! # Continua (self-motions)
//!
//! The argument fails where the assemblies are not isolated: a self-motion, where the
//! platform moves with the motors locked (every member is a parallel singularity). Along a
//! self-motion the eliminated angle t2 either varies, and F vanishes identically, or stays
//! fixed, and both equations vanish for every t1 at one root t2; either can happen for any
//! leg, so detecting it from the polynomial would depend on which elbow angle was eliminated.
//! Instead a continuum is recognised on the solutions themselves:
//!
//! 1. Unless the first order of the legs (t_B eliminated) gives a clean result (a complete
//!    elimination, some solution, every polished candidate well-conditioned), the elimination
//!    is repeated for the orders (B, C, A) and (C, A, B), which eliminate t_C and t_A; where
//!    an eliminant vanishes (to 1e-6 of its scale) or both equations vanish at a t2, members
//!    are sampled on a grid of the free angle. Along a self-motion at most one elbow angle is
//!    constant (two fix R), so some order meets it.
//! 2. Every candidate that polishes to [`SELF_MOTION_RESIDUAL`] (1e-8) where the closure
//!    Jacobian is ill-conditioned (smallest singular value below 1e-3) is followed along the
//!    null direction of the Jacobian: 1e-3 and 1e-2 rad on both sides, Gauss-Newton steps
//!    perpendicular to it must reach the same residual. An isolated root fails (its residual
//!    grows along the null direction, quadratically at a double root), a continuum passes,
//!    and [`DirectError::Continuum`] carries the member and the axis.
//! 3. Near-continuum inputs pass the same test: the arc closes to 1e-8, so the isolated
//!    assemblies near it cannot be told apart at that residual, and the result is
//!    `Continuum`, never a list. Measured on 29 self-motions: always within 1e-6 rad (tested
//!    at 1e-9), about half of them at 3e-6 rad, 3 of 29 at 3e-5 rad, none from 1e-4 rad on.
//! 4. More than [`MAX_ASSEMBLIES`] distinct solutions cannot be isolated assemblies (at most
//!    the 8 roots of the polynomial): also `Continuum`. The list has at most 8 entries.
//!
//! On the pi/12 grid of actuated angles (24^3 points) the Agile Wrist has 288 self-motions,
//! all reported as `Continuum`, and 656 points with 4 assemblies and 12,880 with 8; the
//! non-orthogonal wrist none. Near a parallel singularity that is not a self-motion two
//! assembly modes merge into a double root, reported once; a pair of complex roots within
//! about 1e-5 rad of the real axis may be reported as a real solution.
//!
//! The count is checked independently, by multi-start Newton from thousands of random
//! attitudes, in `runtime/tests/direct_kinematics.rs`.
//!
//! # Assemblies with every leg singular
//!
//! When beta = gamma, the orientation that puts every platform joint axis on its actuator axis,
//! `z3_i = z1_i`, closes every leg whatever phi10 (`z2 . z3 = z2 . z1 = cos(beta)`), if such a
//! rotation exists; it does for both shipped robots (theta_p = theta_b). For beta = gamma =
//! pi/2 the same holds for `z3_i = -z1_i`, and the Agile Wrist has four such orientations
//! (sign patterns with a proper rotation). They are genuine solutions of the closure equations
//! and are returned, but phi10 is undetermined there, so the inverse kinematics reports
//! `LegSingular` and [`Assembly::joints`] holds that error. In the tests the Agile Wrist always
//! had 8 assemblies (4 of them of this kind) and the non-orthogonal wrist 2, 4, 6 or 8 (one).
//!
//! # Accuracy
//!
//! The returned attitudes are polished to a residual of a few 1e-16, so their error is about
//! that residual times the inverse of the parallel-singularity figure `|det [z2_i x z3_i]|`
//! (the Jacobian of the closure equations has the rows `z3_i x z2_i`). Over 10,000 random
//! reachable poses per robot the tests recover the pose behind the actuated angles to within
//! 1.4e-13 rad (Agile Wrist) and 1.1e-10 rad (non-orthogonal wrist, at a pose whose figure is
//! 3e-6; about 1e-13 rad at regular poses), and require 1e-9 rad.

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::positions::{a_3p, actuator_base, inverse_kinematics, wrap_angle, Positions};
use crate::error::ModelError;
use crate::platform::{ry, rz};
use crate::{Leg, RobotParams};

mod polynomial;

pub use crate::validity::RESIDUAL_TOLERANCE;

/// Two solutions whose attitudes differ by less than this rotation angle \[rad\] are the same
/// assembly, reported once (the one with the smaller residual).
///
/// Newton's method pins a simple root to about its residual over the parallel-singularity
/// figure, but at a multiple root (two or more assembly modes merging, a parallel
/// singularity) the closure equations are flat: the polished copies of a double root scatter
/// by about sqrt(eps) = 1.5e-8 rad, of a triple root by about eps^(1/3) = 6e-6 rad (measured:
/// up to 5.7e-7 rad at `phi10 = (-2.3649211364523164, 2.3649211364523164, 0)` of the Agile
/// Wrist, 4 attitudes that came out as 11). Two distinct assemblies this close exist only
/// within about 1e-10 rad of a parallel singularity, where they are reported as one.
pub const DUPLICATE_ANGLE: f64 = 1e-5;

/// The closure residual below which the attitudes along an arc count as a continuum
/// (dimensionless): a self-motion of the given actuated angles, or of actuated angles within
/// about this much (in rad) of them. See [`DirectError::Continuum`].
pub const SELF_MOTION_RESIDUAL: f64 = 1e-8;

/// The arcs tried on each side of an ill-conditioned solution, by their length \[rad\].
const SELF_MOTION_ARCS: [f64; 2] = [1e-3, 1e-2];

/// A solution is examined for a self-motion when the smallest singular value of the closure
/// Jacobian (rows `z3_i x z2_i`, each of length at most 1) is below this.
const SELF_MOTION_CONDITION: f64 = 1e-3;

/// The eliminant counts as vanishing identically when its largest sample is at most this
/// times its scale `(|M1| |M2|)^2` (a few thousand times its rounding).
const VANISHING: f64 = 1e-12;

/// Below this (relative, as [`VANISHING`]) the eliminant nearly vanishes, as within about 1e-6
/// rad of a self-motion: members are also sampled on a grid of t2.
const NEARLY_VANISHING: f64 = 1e-6;

/// Grid sizes of the sampled elbow angles t2 (when the eliminant nearly vanishes) and t1
/// (when both equations vanish for a t2).
const T2_GRID: usize = 64;
const T1_GRID: usize = 8;

/// Most isolated assemblies there can be: the degree of the elimination polynomial.
pub const MAX_ASSEMBLIES: usize = 8;

/// One assembly mode: a platform orientation for which the three legs close.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembly {
    /// Platform attitude (active sense, platform to T0 components, `v_0 = q * v_P`), with
    /// `q.w >= 0` (docs/model.md section 11).
    pub attitude: UnitQuaternion<f64>,
    /// R = a_P0 = rot(q)^T: T0 components to platform components.
    pub r: Matrix3<f64>,
    /// Closure residual `max_i |z2_i . z3_i - cos(gamma)|` (dimensionless), z3_i = row 3 of
    /// `a_3P R`.
    pub residual: f64,
    /// Rotation angle \[rad\] from the reference attitude (`near`, or the home pose R = I when
    /// no `near` is given) to this attitude: the sort key.
    pub distance: f64,
    /// Working modes and joint angles of this assembly, or the error of the inverse kinematics
    /// at R (a leg whose platform axis lies on its actuator axis: `LegSingular`).
    pub joints: Result<AssemblyJoints, ModelError>,
}

/// The legs of an assembly: the working modes that reproduce the given phi10, and the nine
/// joint angles from the inverse kinematics with those modes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AssemblyJoints {
    /// Working mode of each leg A, B, C: whichever of +1 and -1 makes the inverse kinematics
    /// give back the actuated angle (ties, at the edge of a leg's workspace, go to the mode
    /// of the parameters).
    pub modes: [i8; 3],
    /// Inverse kinematics of R with these modes (all nine angles, rotation matrices).
    pub positions: Positions,
    /// `max_i |wrap(phi10_i(R) - phi10_i)|` \[rad\]: how well the modes reproduce phi10.
    pub phi10_error: f64,
}

/// Why the direct kinematics could not be solved. No real solution is not an error: the
/// result is then an empty list.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum DirectError {
    /// An input number is NaN or infinite; `input` names it (`"phi10"`, `"near"`).
    #[error("input {input} contains a non-finite number")]
    NonFinite {
        /// Name of the offending input.
        input: &'static str,
    },
    /// The assemblies for these actuated angles are not isolated: they form a continuum (a
    /// self-motion, where the platform moves with the motors locked: a parallel singularity
    /// at every member).
    ///
    /// Reported when a solution lies on an arc of attitudes, at least 1e-2 rad long on both
    /// sides, each closing the legs to [`SELF_MOTION_RESIDUAL`]: this holds on an exact
    /// self-motion and also near one (always within 1e-6 rad, at times up to 3e-5 rad: the
    /// near-continuum inputs of the module documentation), where the
    /// isolated assemblies cannot be told apart from the arc at that residual. Also when more
    /// than [`MAX_ASSEMBLIES`] distinct solutions are found, which isolated assemblies cannot
    /// give. `self_motion` is `None` only when the elimination degenerates for every order of
    /// the legs and no member was found on a grid of elbow angles: a continuum or no assembly.
    #[error("{}", continuum_message(self_motion))]
    Continuum {
        /// A member of the continuum and the axis the platform turns about along it.
        self_motion: Option<SelfMotion>,
    },
    /// The eigenvalue solver did not converge for any of the shifted polynomials tried.
    #[error("the roots of the elimination polynomial could not be computed")]
    RootFinding,
}

/// What is known of a continuum of assemblies ([`DirectError::Continuum`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelfMotion {
    /// One member: an attitude (as [`Assembly::attitude`], `q.w >= 0`) on the continuum.
    pub member: UnitQuaternion<f64>,
    /// Its closure residual `max_i |z2_i . z3_i - cos(gamma)|`.
    pub residual: f64,
    /// Unit axis (T0 components) about which the platform turns when it moves along the
    /// continuum from `member`: the null direction of the closure Jacobian there.
    pub axis: Vector3<f64>,
}

fn continuum_message(self_motion: &Option<SelfMotion>) -> String {
    match self_motion {
        Some(m) => {
            let q = m.member;
            format!(
                "the actuated angles admit a continuum of assemblies (a self-motion, a parallel \
                 singularity), among them q = ({:.12}, {:.12}, {:.12}, {:.12}) with residual \
                 {:.1e}, turning about the axis ({:.9}, {:.9}, {:.9}) (T0)",
                q.w, q.i, q.j, q.k, m.residual, m.axis.x, m.axis.y, m.axis.z
            )
        }
        None => "the elimination degenerates for these actuated angles and no assembly was \
                 found: a continuum of assemblies (a self-motion) or none"
            .to_owned(),
    }
}

/// Elbow axes z2 of legs A, B, C in T0 for the actuated angles `phi10` \[rad\]: row 3 of
/// `ry(beta) rz(phi10) ry(theta_b) rz(alpha_i)`.
///
/// ```
/// use agile_wrist::reference::direct::elbow_axes;
/// use agile_wrist::RobotParams;
/// // Unit vectors for any actuated angles.
/// for z2 in elbow_axes(&RobotParams::non_orthogonal_wrist(), [0.3, -1.0, 2.0]) {
///     assert!((z2.norm() - 1.0).abs() < 1e-15);
/// }
/// ```
pub fn elbow_axes(params: &RobotParams, phi10: [f64; 3]) -> [Vector3<f64>; 3] {
    Leg::ALL.map(|leg| {
        elbow_frame(params, leg, phi10[leg.index()])
            .row(2)
            .transpose()
    })
}

/// Closure residuals `f_i = z2_i . z3_i - cos(gamma)` of legs A, B, C for actuated angles
/// `phi10` \[rad\] and platform orientation `r` = a_P0 (z3_i = row 3 of `a_3P r`).
///
/// ```
/// use agile_wrist::reference::{self, direct::closure_residuals};
/// use agile_wrist::RobotParams;
/// let params = RobotParams::non_orthogonal_wrist();
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let phi10 = reference::inverse_kinematics(&params, &r)?.angles().phi10;
/// // The pose the actuated angles came from closes every leg.
/// assert!(closure_residuals(&params, phi10, &r).amax() < 1e-14);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn closure_residuals(params: &RobotParams, phi10: [f64; 3], r: &Matrix3<f64>) -> Vector3<f64> {
    let z2 = elbow_axes(params, phi10);
    Vector3::from_fn(|i, _| {
        let z3 = (a_3p(params, Leg::ALL[i]) * r).row(2).transpose();
        z2[i].dot(&z3) - params.gamma.cos()
    })
}

/// Every real assembly mode of the platform for the actuated angles `phi10` (legs A, B, C)
/// \[rad\], sorted by the rotation angle to `near` (an attitude in the same active sense as
/// [`Assembly::attitude`]), or to the home pose R = I when `near` is `None`; equal distances
/// are ordered by residual.
///
/// The method, and why it is complete, are in the module documentation. The list has at most
/// [`MAX_ASSEMBLIES`] entries, no two within [`DUPLICATE_ANGLE`]; an empty list means no real
/// assembly. Errors: `NonFinite` for a NaN or infinite phi10 or `near`; `Continuum` (with a
/// member and the axis of the motion) when the assemblies are not isolated, also near such
/// actuated angles (always within 1e-6 rad, at times up to 3e-5 rad); `RootFinding` if the eigenvalue solver fails.
///
/// ```
/// use agile_wrist::reference::{direct_kinematics, inverse_kinematics};
/// use agile_wrist::RobotParams;
/// use nalgebra::{Matrix3, UnitQuaternion};
/// let params = RobotParams::agile_wrist();
/// let r = agile_wrist::platform::euler_to_rotation([0.2, -0.1, 0.3]);
/// let phi10 = inverse_kinematics(&params, &r)?.angles().phi10;
/// let q = UnitQuaternion::from_matrix(&r.transpose());
/// let assemblies = direct_kinematics(&params, phi10, Some(&q)).expect("regular pose");
/// // The nearest assembly is the pose the actuated angles came from.
/// assert!(assemblies[0].distance < 1e-9);
/// assert!((assemblies[0].r - r).amax() < 1e-9);
/// assert_eq!(assemblies[0].joints?.modes, [1, 1, 1]);
/// # Ok::<(), agile_wrist::ModelError>(())
/// ```
pub fn direct_kinematics(
    params: &RobotParams,
    phi10: [f64; 3],
    near: Option<&UnitQuaternion<f64>>,
) -> Result<Vec<Assembly>, DirectError> {
    if !phi10.iter().all(|x| x.is_finite()) {
        return Err(DirectError::NonFinite { input: "phi10" });
    }
    if let Some(q) = near {
        if !q.coords.iter().all(|x| x.is_finite()) {
            return Err(DirectError::NonFinite { input: "near" });
        }
    }
    let closure = Closure::new(params, phi10);
    // Candidates from the elimination, polished. Unless the first order of the legs gives a
    // clean result (complete, some solution, every solution well-conditioned), also those of
    // the other orders (other eliminated elbow angles) and, where an eliminant (nearly)
    // vanishes, members sampled on a grid of the eliminated angle.
    let mut polished: Vec<(UnitQuaternion<f64>, f64)> = Vec::new();
    let mut eliminated = false;
    for (k, order) in LEG_ORDERS.into_iter().enumerate() {
        let elimination = System::new(params, phi10, order).candidates()?;
        eliminated |= elimination.complete;
        polished.extend(
            elimination
                .candidates
                .into_iter()
                .map(|q0| closure.polish(q0))
                .filter(|(_, residual)| *residual <= SELF_MOTION_RESIDUAL),
        );
        let clean = elimination.complete
            && polished.iter().any(|(_, r)| *r <= RESIDUAL_TOLERANCE)
            && polished.iter().all(|(q, _)| closure.well_conditioned(q));
        if k == 0 && clean {
            break;
        }
    }
    polished.sort_by(|a, b| a.1.total_cmp(&b.1));
    let distinct = merge(polished);
    // A continuum (or a near one) shows as an arc of solutions through an ill-conditioned one.
    for (q, _) in &distinct {
        if let Some(axis) = closure.self_motion_axis(q) {
            return Err(DirectError::Continuum {
                self_motion: Some(self_motion(params, phi10, *q, axis)),
            });
        }
    }
    if !eliminated {
        return Err(DirectError::Continuum { self_motion: None });
    }
    let found: Vec<(UnitQuaternion<f64>, f64)> = distinct
        .into_iter()
        .filter(|(_, residual)| *residual <= RESIDUAL_TOLERANCE)
        .collect();
    if found.len() > MAX_ASSEMBLIES {
        // Isolated assemblies are roots of a polynomial of degree 8: so many distinct
        // solutions are points of a continuum that the arc test did not follow.
        let q = found[0].0;
        return Err(DirectError::Continuum {
            self_motion: Some(self_motion(params, phi10, q, closure.null_direction(&q).1)),
        });
    }
    let reference = near.copied().unwrap_or_else(UnitQuaternion::identity);
    let mut out: Vec<Assembly> = found
        .into_iter()
        .map(|(q, _)| assembly(params, phi10, canonical(q), &reference))
        .collect();
    out.sort_by(|a, b| {
        a.distance
            .total_cmp(&b.distance)
            .then(a.residual.total_cmp(&b.residual))
    });
    Ok(out)
}

/// The orders of the legs for the elimination: the elbow angle of the second leg is
/// eliminated, so each order eliminates another one.
const LEG_ORDERS: [[Leg; 3]; 3] = [
    [Leg::A, Leg::B, Leg::C],
    [Leg::B, Leg::C, Leg::A],
    [Leg::C, Leg::A, Leg::B],
];

/// The rotation angle \[rad\] between two attitudes, `2 asin |vec(p^-1 q)|`: accurate near
/// zero, where `2 acos |w|` loses half the digits.
fn angle_between(p: &UnitQuaternion<f64>, q: &UnitQuaternion<f64>) -> f64 {
    2.0 * (p.inverse() * q).imag().norm().min(1.0).asin()
}

/// The solutions (sorted by residual) without duplicates: each is dropped when one with a
/// smaller residual lies within [`DUPLICATE_ANGLE`].
fn merge(sorted: Vec<(UnitQuaternion<f64>, f64)>) -> Vec<(UnitQuaternion<f64>, f64)> {
    let mut kept: Vec<(UnitQuaternion<f64>, f64)> = Vec::with_capacity(sorted.len());
    for (q, residual) in sorted {
        if kept
            .iter()
            .all(|(p, _)| angle_between(p, &q) >= DUPLICATE_ANGLE)
        {
            kept.push((q, residual));
        }
    }
    kept
}

/// `ry(beta) a_10` of leg `leg`: rows e1, e2, z2 (T0 components).
fn elbow_frame(params: &RobotParams, leg: Leg, phi10: f64) -> Matrix3<f64> {
    ry(params.beta) * rz(phi10) * actuator_base(params, leg)
}

/// The representative of the attitude with a non-negative scalar part.
fn canonical(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    if q.w < 0.0 {
        UnitQuaternion::new_unchecked(-q.into_inner())
    } else {
        q
    }
}

/// The record of a continuum through `q` with `axis`; the residual as [`Assembly::residual`].
fn self_motion(
    params: &RobotParams,
    phi10: [f64; 3],
    q: UnitQuaternion<f64>,
    axis: Vector3<f64>,
) -> SelfMotion {
    let member = canonical(q);
    let r = member.to_rotation_matrix().matrix().transpose();
    SelfMotion {
        member,
        residual: closure_residuals(params, phi10, &r).amax(),
        axis,
    }
}

/// Builds the assembly record of attitude `q`: residual, distance, modes and joint angles.
fn assembly(
    params: &RobotParams,
    phi10: [f64; 3],
    q: UnitQuaternion<f64>,
    reference: &UnitQuaternion<f64>,
) -> Assembly {
    let r = q.to_rotation_matrix().matrix().transpose();
    let residual = closure_residuals(params, phi10, &r).amax();
    Assembly {
        attitude: q,
        r,
        residual,
        distance: reference.angle_to(&q),
        joints: joints(params, phi10, &r),
    }
}

/// The working modes that reproduce `phi10` at orientation `r`, and the inverse kinematics
/// with them (docs/model.md section 11).
fn joints(
    params: &RobotParams,
    phi10: [f64; 3],
    r: &Matrix3<f64>,
) -> Result<AssemblyJoints, ModelError> {
    let with_modes = |modes: [i8; 3]| {
        let mut p = params.clone();
        p.modes = modes;
        inverse_kinematics(&p, r)
    };
    let plus = with_modes([1; 3])?.angles().phi10;
    let minus = with_modes([-1; 3])?.angles().phi10;
    let mut modes = params.modes;
    for i in 0..3 {
        let e_plus = wrap_angle(plus[i] - phi10[i]).abs();
        let e_minus = wrap_angle(minus[i] - phi10[i]).abs();
        if e_plus < e_minus {
            modes[i] = 1;
        } else if e_minus < e_plus {
            modes[i] = -1;
        }
    }
    let positions = with_modes(modes)?;
    let got = positions.angles().phi10;
    let phi10_error = (0..3).fold(0.0_f64, |m, i| m.max(wrap_angle(got[i] - phi10[i]).abs()));
    Ok(AssemblyJoints {
        modes,
        positions,
        phi10_error,
    })
}

/// The closure equations `f_i = z2_i . (q v_i) - cos(gamma)` for fixed actuated angles, legs
/// A, B, C, with Newton's method and the test for a self-motion.
struct Closure {
    /// Elbow axes z2 (T0 components).
    z2: [Vector3<f64>; 3],
    /// Platform joint axes v_i (platform components): row 3 of a_3P.
    v: [Vector3<f64>; 3],
    cos_gamma: f64,
}

impl Closure {
    fn new(params: &RobotParams, phi10: [f64; 3]) -> Self {
        Self {
            z2: elbow_axes(params, phi10),
            v: Leg::ALL.map(|leg| a_3p(params, leg).row(2).transpose()),
            cos_gamma: params.gamma.cos(),
        }
    }

    /// Closure residuals f_i = z2_i . (q v_i) - cos(gamma).
    fn residuals(&self, q: &UnitQuaternion<f64>) -> Vector3<f64> {
        Vector3::from_fn(|i, _| self.z2[i].dot(&(q * self.v[i])) - self.cos_gamma)
    }

    /// The Jacobian of f for left increments `q <- exp(d) q` (T0 components): rows
    /// `z3_i x z2_i`, since `df_i = z2_i . (d x z3_i) = d . (z3_i x z2_i)`.
    fn jacobian(&self, q: &UnitQuaternion<f64>) -> Matrix3<f64> {
        let rows = [0, 1, 2].map(|i| (q * self.v[i]).cross(&self.z2[i]).transpose());
        Matrix3::from_rows(&rows)
    }

    /// Newton's method on f(q) = 0 with left increments. Returns the best iterate and its
    /// residual `max |f_i|`.
    fn polish(&self, q0: UnitQuaternion<f64>) -> (UnitQuaternion<f64>, f64) {
        let mut q = q0;
        let mut best = (q, self.residuals(&q).amax());
        for _ in 0..30 {
            let f = self.residuals(&q);
            let Some(step) = self.jacobian(&q).lu().solve(&(-f)) else {
                break;
            };
            if !step.iter().all(|x| x.is_finite()) || step.norm() > 1.0 {
                break;
            }
            // Renormalised: products of unit quaternions drift from unit length.
            q = UnitQuaternion::new_normalize(
                (UnitQuaternion::from_scaled_axis(step) * q).into_inner(),
            );
            let res = self.residuals(&q).amax();
            if res < best.1 {
                best = (q, res);
            }
            if step.norm() < 1e-15 || res < 1e-16 {
                break;
            }
        }
        best
    }

    /// Whether the smallest singular value of the Jacobian at q is at least
    /// [`SELF_MOTION_CONDITION`]. The rows have length at most 1, so `sigma_1 sigma_2 <=
    /// |J|_F^2 / 2 <= 3/2` and `sigma_min >= |det J| / 1.5`: the determinant settles most
    /// cases without a singular value decomposition.
    fn well_conditioned(&self, q: &UnitQuaternion<f64>) -> bool {
        self.jacobian(q).determinant().abs() >= 1.5 * SELF_MOTION_CONDITION
            || self.null_direction(q).0 >= SELF_MOTION_CONDITION
    }

    /// The smallest singular value of the Jacobian at q and its right singular vector (unit,
    /// T0 components): the direction in which f changes least.
    fn null_direction(&self, q: &UnitQuaternion<f64>) -> (f64, Vector3<f64>) {
        let svd = self.jacobian(q).svd(false, true);
        let k = svd.singular_values.imin();
        let axis = svd
            .v_t
            .map(|v_t| v_t.row(k).transpose())
            .unwrap_or_else(Vector3::z);
        (svd.singular_values[k], axis)
    }

    /// The axis of a self-motion through `q` (a solution with residual at most
    /// [`SELF_MOTION_RESIDUAL`]), if there is one: the Jacobian is ill-conditioned at q and
    /// solutions to that residual continue along its null direction for every arc of
    /// [`SELF_MOTION_ARCS`] on both sides. An isolated root, even a multiple one, fails: its
    /// residual grows along the null direction (quadratically at a double root), and two
    /// roots that happen to lie one arc length apart do not lie at the other.
    fn self_motion_axis(&self, q: &UnitQuaternion<f64>) -> Option<Vector3<f64>> {
        let (sigma, axis) = self.null_direction(q);
        if sigma.is_nan() || sigma >= SELF_MOTION_CONDITION {
            return None;
        }
        let continues = SELF_MOTION_ARCS
            .iter()
            .flat_map(|&h| [h, -h])
            .all(|h| self.on_arc(q, &axis, h));
        continues.then_some(axis)
    }

    /// Whether a solution to [`SELF_MOTION_RESIDUAL`] lies about `h` rad from q along `axis`:
    /// from `exp(h axis) q`, Gauss-Newton steps restricted to the plane perpendicular to the
    /// axis (so that they cannot slide back to q) must bring the residual down to it.
    fn on_arc(&self, q: &UnitQuaternion<f64>, axis: &Vector3<f64>, h: f64) -> bool {
        let helper = if axis.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let b1 = axis.cross(&helper).normalize();
        let b2 = axis.cross(&b1);
        let basis = nalgebra::Matrix3x2::from_columns(&[b1, b2]);
        let mut p = UnitQuaternion::from_scaled_axis(axis * h) * q;
        for _ in 0..30 {
            let f = self.residuals(&p);
            if f.amax() <= 1e-16 {
                break;
            }
            let a = self.jacobian(&p) * basis;
            let Some(c) = (a.transpose() * a).lu().solve(&(-(a.transpose() * f))) else {
                return false;
            };
            if !c.iter().all(|x| x.is_finite()) || c.norm() > h.abs() {
                return false;
            }
            p = UnitQuaternion::from_scaled_axis(basis * c) * p;
        }
        let distance = angle_between(q, &p);
        self.residuals(&p).amax() <= SELF_MOTION_RESIDUAL
            && (distance - h.abs()).abs() <= 0.5 * h.abs()
    }
}

/// The candidates of one elimination.
struct Elimination {
    /// Candidate attitudes, unpolished.
    candidates: Vec<UnitQuaternion<f64>>,
    /// Whether the elimination is complete (every assembly is among the candidates): false
    /// when the eliminant vanishes identically, and the candidates are only samples.
    complete: bool,
}

/// The eliminated system of the first two legs of an order (module documentation).
struct System {
    /// Rows e1, e2, z2 of `ry(beta) a_10` for each leg of the order (T0 components).
    frames: [Matrix3<f64>; 3],
    /// Platform joint axes v_i (platform components) of the legs of the order.
    v: [Vector3<f64>; 3],
    cos_gamma: f64,
    sin_gamma: f64,
    /// E1 = x^T m1 y and E2 = x^T m2 y, x = (1, cos t1, sin t1), y = (1, cos t2, sin t2).
    m1: Matrix3<f64>,
    m2: Matrix3<f64>,
}

impl System {
    fn new(params: &RobotParams, phi10: [f64; 3], order: [Leg; 3]) -> Self {
        let frames = order.map(|leg| elbow_frame(params, leg, phi10[leg.index()]));
        let v = order.map(|leg| a_3p(params, leg).row(2).transpose());
        let (sin_gamma, cos_gamma) = params.gamma.sin_cos();
        // z3_A = a_0 + cos t1 a_1 + sin t1 a_2, z3_B likewise with b_k and t2.
        let cone = |f: &Matrix3<f64>| -> [Vector3<f64>; 3] {
            [
                f.row(2).transpose() * cos_gamma,
                f.row(0).transpose() * sin_gamma,
                f.row(1).transpose() * sin_gamma,
            ]
        };
        let (a, b) = (cone(&frames[0]), cone(&frames[1]));
        // v_C = k_a v_A + k_b v_B + k_c (v_A x v_B).
        let basis = Matrix3::from_columns(&[v[0], v[1], v[0].cross(&v[1])]);
        let k = basis
            .try_inverse()
            .map(|inv| inv * v[2])
            .unwrap_or_else(Vector3::zeros);
        let z2c = frames[2].row(2).transpose();
        let mut m1 = Matrix3::from_fn(|i, j| a[i].dot(&b[j]));
        m1[(0, 0)] -= v[0].dot(&v[1]);
        let mut m2 = Matrix3::from_fn(|i, j| k.z * z2c.dot(&a[i].cross(&b[j])));
        for i in 0..3 {
            m2[(i, 0)] += k.x * z2c.dot(&a[i]);
            m2[(0, i)] += k.y * z2c.dot(&b[i]);
        }
        m2[(0, 0)] -= cos_gamma;
        Self {
            frames,
            v,
            cos_gamma,
            sin_gamma,
            m1,
            m2,
        }
    }

    /// F(t2) = n_y^2 + n_z^2 - n_x^2, n = (m1 y) x (m2 y).
    fn eliminant(&self, t2: f64) -> f64 {
        let y = Vector3::new(1.0, t2.cos(), t2.sin());
        let n = (self.m1 * y).cross(&(self.m2 * y));
        n.y * n.y + n.z * n.z - n.x * n.x
    }

    /// Candidate attitudes (unpolished) for every near-real root of the eliminant; when the
    /// eliminant (nearly) vanishes, also those at a grid of elbow angles t2.
    fn candidates(&self) -> Result<Elimination, DirectError> {
        const SAMPLES: usize = 16;
        let mut samples: Vec<(f64, f64)> = (0..SAMPLES)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / SAMPLES as f64;
                (t, self.eliminant(t))
            })
            .collect();
        let scale = (self.m1.norm() * self.m2.norm()).powi(2);
        samples.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let mut out = Vec::new();
        if samples[0].1.abs() <= NEARLY_VANISHING * scale {
            // At (or near) a continuum in which t2 varies, every t2 of an interval has
            // solutions: sample it.
            for k in 0..T2_GRID {
                let t2 = std::f64::consts::TAU * k as f64 / T2_GRID as f64;
                out.extend(self.back_substitute(t2));
            }
        }
        if samples[0].1.abs() <= VANISHING * scale {
            return Ok(Elimination {
                candidates: out,
                complete: false,
            });
        }
        // Try shifts at the largest samples until the eigenvalue solver converges.
        let roots = samples
            .iter()
            .take(4)
            .find_map(|&(t_inf, _)| {
                let t0 = t_inf - std::f64::consts::PI;
                polynomial::real_roots(&self.polynomial(t0)).map(|u| (t0, u))
            })
            .ok_or(DirectError::RootFinding)?;
        let (t0, us) = roots;
        for u in us {
            let t2 = t0 + 2.0 * u.atan();
            out.extend(self.back_substitute(t2));
        }
        Ok(Elimination {
            candidates: out,
            complete: true,
        })
    }

    /// Coefficients (ascending powers of u) of `(1 + u^2)^4 F(t0 + 2 atan u)`.
    fn polynomial(&self, t0: f64) -> [f64; 9] {
        let (s0, c0) = t0.sin_cos();
        // y = T y_s with y_s = (1, cos s, sin s), s = t2 - t0.
        let t = Matrix3::new(1.0, 0.0, 0.0, 0.0, c0, -s0, 0.0, s0, c0);
        // (1 + u^2) y_s = (1 + u^2, 1 - u^2, 2u) = Y0 + Y1 u + Y2 u^2.
        let ys = [
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(0.0, 0.0, 2.0),
            Vector3::new(1.0, -1.0, 0.0),
        ];
        let p1 = ys.map(|y| self.m1 * t * y);
        let p2 = ys.map(|y| self.m2 * t * y);
        // n(u) = p1(u) x p2(u), degree 4 in u, component by component.
        let mut n = [[0.0; 5]; 3];
        for (i, a) in p1.iter().enumerate() {
            for (j, b) in p2.iter().enumerate() {
                let c = a.cross(b);
                for (comp, nc) in n.iter_mut().enumerate() {
                    nc[i + j] += c[comp];
                }
            }
        }
        let mut f = [0.0; 9];
        for (comp, sign) in [(0, -1.0), (1, 1.0), (2, 1.0)] {
            for i in 0..5 {
                for j in 0..5 {
                    f[i + j] += sign * n[comp][i] * n[comp][j];
                }
            }
        }
        f
    }

    /// Candidate attitudes with elbow angle t2 of leg B: every t1 on the circle that solves E1
    /// or E2, if it nearly solves the other too.
    fn back_substitute(&self, t2: f64) -> Vec<UnitQuaternion<f64>> {
        let y = Vector3::new(1.0, t2.cos(), t2.sin());
        let (p1, p2) = (self.m1 * y, self.m2 * y);
        let tiny = 1e-12 * (self.m1.norm() + self.m2.norm());
        if p1.amax() < tiny && p2.amax() < tiny {
            // Both equations hold for every t1: a continuum in which t2 stays fixed. Sample
            // it; the self-motion test recognises it.
            return (0..T1_GRID)
                .map(|k| self.attitude(std::f64::consts::TAU * k as f64 / T1_GRID as f64, t2))
                .collect();
        }
        let mut t1s: Vec<f64> = Vec::with_capacity(4);
        for p in [p1, p2] {
            // p_0 + p_1 cos t1 + p_2 sin t1 = 0: h cos(t1 - phi) = -p_0.
            let h = p.y.hypot(p.z);
            if h < tiny {
                continue;
            }
            let phi = p.z.atan2(p.y);
            let delta = (-p.x / h).clamp(-1.0, 1.0).acos();
            for t1 in [phi + delta, phi - delta] {
                let x = Vector3::new(1.0, t1.cos(), t1.sin());
                let residual = (x.dot(&p1)).abs().max(x.dot(&p2).abs());
                // The true t1 solves both equations, so it usually comes twice.
                let seen = t1s.iter().any(|s| wrap_angle(s - t1).abs() < 1e-9);
                if !seen && residual < 1e-3 * (1.0 + self.m1.norm() + self.m2.norm()) {
                    t1s.push(t1);
                }
            }
        }
        t1s.into_iter().map(|t1| self.attitude(t1, t2)).collect()
    }

    /// The attitude that maps v_A to z3_A(t1) and (as nearly as possible) v_B to z3_B(t2).
    fn attitude(&self, t1: f64, t2: f64) -> UnitQuaternion<f64> {
        let axis = |f: &Matrix3<f64>, t: f64| {
            (f.row(2) * self.cos_gamma + (f.row(0) * t.cos() + f.row(1) * t.sin()) * self.sin_gamma)
                .transpose()
        };
        let (za, zb) = (axis(&self.frames[0], t1), axis(&self.frames[1], t2));
        let triad = |a: &Vector3<f64>, b: &Vector3<f64>| {
            let e1 = a.normalize();
            let e2 = a.cross(b).normalize();
            Matrix3::from_columns(&[e1, e2, e1.cross(&e2)])
        };
        let q = triad(&za, &zb) * triad(&self.v[0], &self.v[1]).transpose();
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(q))
    }
}
