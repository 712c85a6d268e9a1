//! Platform motion: orientation R = a_P0, angular velocity and acceleration
//! (docs/model.md section 3), built from Euler angles or from the attitude types nalgebra users
//! already hold.
//!
//! Two senses of "rotation" meet here. The model works with Staicu's *passive* matrix
//! R = a_P0, which maps T0 components to platform components (`v_P = R v_0`). nalgebra's
//! `UnitQuaternion` and `Rotation3` are usually *attitudes*, in the active sense: they map
//! platform components to T0 components (`v_0 = q * v_P`). The two are transposes of each
//! other: `R = rot(q)^T` (docs/model.md section 11).

use agile_wrist_params::trig::{cos_exact, sin_exact};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use crate::error::{ModelError, ROTATION_TOLERANCE};

/// Passive rotation about x by `t` \[rad\] (docs/model.md section 2): `v_k = rx(t) v_j`.
///
/// ```
/// use agile_wrist::platform::rx;
/// // Passive: the frame turns by +t, so a fixed vector appears turned by -t.
/// let v = rx(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::y();
/// approx::assert_relative_eq!(v.z, -1.0, epsilon = 1e-15);
/// ```
pub fn rx(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

/// Passive rotation about y by `t` \[rad\] (docs/model.md section 2):
/// `[[c, 0, -s], [0, 1, 0], [s, 0, c]]`.
///
/// ```
/// use agile_wrist::platform::ry;
/// let v = ry(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::z();
/// approx::assert_relative_eq!(v.x, -1.0, epsilon = 1e-15);
/// ```
pub fn ry(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Passive rotation about z by `t` \[rad\] (docs/model.md section 2):
/// `[[c, s, 0], [-s, c, 0], [0, 0, 1]]`.
///
/// ```
/// use agile_wrist::platform::rz;
/// let v = rz(std::f64::consts::FRAC_PI_2) * nalgebra::Vector3::x();
/// approx::assert_relative_eq!(v.y, -1.0, epsilon = 1e-15);
/// ```
pub fn rz(t: f64) -> Matrix3<f64> {
    let (s, c) = t.sin_cos();
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Passive rotation about y by a robot parameter `t` \[rad\] (theta_b, theta_p, beta, gamma):
/// [`ry`] with the exact sine and cosine of [`agile_wrist_params::trig`], which are correctly
/// rounded within 1e-12 of a multiple of pi/12. The generator folds the same constants, so
/// both engines evaluate the same robot (docs/model.md section 12). Joint and Euler angles,
/// which vary, go through [`ry`].
///
/// ```
/// use agile_wrist::platform::{ry, ry_param};
/// use std::f64::consts::FRAC_PI_2;
/// // Exact zeros at multiples of pi/12, where f64::cos(pi/2) leaves 6.1e-17.
/// assert_eq!(ry_param(FRAC_PI_2)[(0, 0)], 0.0);
/// assert_ne!(ry(FRAC_PI_2)[(0, 0)], 0.0);
/// assert_eq!(ry_param(0.3), ry(0.3));
/// ```
pub fn ry_param(t: f64) -> Matrix3<f64> {
    let (s, c) = (sin_exact(t), cos_exact(t));
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

/// Passive rotation about z by a robot parameter `t` \[rad\] (a leg azimuth alpha_i, or
/// alpha_i + delta_p), with exact trigonometry as [`ry_param`].
///
/// ```
/// use agile_wrist::platform::rz_param;
/// use std::f64::consts::PI;
/// // cos(2 pi / 3) = -1/2 exactly.
/// assert_eq!(rz_param(2.0 * PI / 3.0)[(0, 0)], -0.5);
/// ```
pub fn rz_param(t: f64) -> Matrix3<f64> {
    let (s, c) = (sin_exact(t), cos_exact(t));
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The state of the platform, the only input of the inverse problems.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlatformMotion {
    /// Orientation R = a_P0: maps T0 components to T_P components (row n = axis n of T_P in T0).
    pub r: Matrix3<f64>,
    /// Angular velocity w of the platform, T0 components \[rad/s\].
    pub w: Vector3<f64>,
    /// Angular acceleration e of the platform, T0 components \[rad/s^2\].
    pub e: Vector3<f64>,
}

impl PlatformMotion {
    /// A platform at rest in orientation `r` = a_P0.
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// let m = PlatformMotion::at_rest(nalgebra::Matrix3::identity());
    /// assert_eq!(m.w, nalgebra::Vector3::zeros());
    /// ```
    pub fn at_rest(r: Matrix3<f64>) -> Self {
        Self {
            r,
            w: Vector3::zeros(),
            e: Vector3::zeros(),
        }
    }

    /// From the platform's attitude `q` (active sense: platform components to T0 components,
    /// `v_0 = q * v_P`), its angular velocity `w` \[rad/s\] and acceleration `e` \[rad/s^2\]
    /// in T0 components. R = a_P0 is the transpose of q's rotation matrix.
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// use approx::assert_relative_eq;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// // The platform turned by 0.3 rad about the world z axis.
    /// let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3);
    /// let m = PlatformMotion::from_attitude(&q, Vector3::zeros(), Vector3::zeros());
    /// // The world x axis, seen in platform components, lies at -0.3 rad.
    /// let x_in_platform = m.r * Vector3::x();
    /// assert_relative_eq!(x_in_platform.y.atan2(x_in_platform.x), -0.3, epsilon = 1e-15);
    /// assert_relative_eq!(m.attitude().angle_to(&q), 0.0, epsilon = 1e-15);
    /// ```
    pub fn from_attitude(q: &UnitQuaternion<f64>, w: Vector3<f64>, e: Vector3<f64>) -> Self {
        Self {
            r: q.to_rotation_matrix().matrix().transpose(),
            w,
            e,
        }
    }

    /// From the platform's attitude as a rotation matrix in the same active sense as
    /// [`PlatformMotion::from_attitude`] (`v_0 = attitude * v_P`): R = a_P0 = attitude^T.
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// use nalgebra::{Rotation3, Vector3};
    /// let attitude = Rotation3::from_euler_angles(0.1, -0.2, 0.3);
    /// let m = PlatformMotion::from_attitude_matrix(&attitude, Vector3::zeros(), Vector3::zeros());
    /// assert_eq!(m.r, attitude.matrix().transpose());
    /// ```
    pub fn from_attitude_matrix(
        attitude: &Rotation3<f64>,
        w: Vector3<f64>,
        e: Vector3<f64>,
    ) -> Self {
        Self {
            r: attitude.matrix().transpose(),
            w,
            e,
        }
    }

    /// The platform's attitude (active sense, platform to T0 components) as a unit
    /// quaternion: the inverse of [`PlatformMotion::from_attitude`]. `r` is projected onto the
    /// nearest rotation first, so a slightly non-orthogonal `r` still gives a unit quaternion.
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let q = UnitQuaternion::from_euler_angles(0.2, 0.1, -0.4);
    /// let back = PlatformMotion::from_attitude(&q, Vector3::zeros(), Vector3::zeros()).attitude();
    /// assert!(back.angle_to(&q) < 1e-15);
    /// ```
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_matrix(&self.r.transpose())
    }

    /// From Euler angles (alpha1 about x, alpha2 about the new y, alpha3 about the new z)
    /// \[rad\] and their first \[rad/s\] and second \[rad/s^2\] time derivatives
    /// (docs/model.md section 3).
    ///
    /// These are intrinsic x-y'-z'' angles: the attitude is `Rx(alpha1) Ry(alpha2) Rz(alpha3)`
    /// (active rotations), `R = a_P0` its transpose. nalgebra's
    /// `UnitQuaternion::from_euler_angles(roll, pitch, yaw)` is another convention
    /// (`Rz(yaw) Ry(pitch) Rx(roll)`, roll-pitch-yaw): the same three numbers give another
    /// attitude.
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// use nalgebra::{UnitQuaternion, Vector3};
    /// let a = [0.3, -0.2, 0.5];
    /// let q = PlatformMotion::from_euler(a, [0.0; 3], [0.0; 3]).attitude();
    /// let intrinsic = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a[0])
    ///     * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a[1])
    ///     * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a[2]);
    /// assert!(q.angle_to(&intrinsic) < 1e-15);
    /// let roll_pitch_yaw = UnitQuaternion::from_euler_angles(a[0], a[1], a[2]);
    /// assert!(q.angle_to(&roll_pitch_yaw) > 0.1);
    /// ```
    ///
    /// ```
    /// use agile_wrist::PlatformMotion;
    /// use approx::assert_relative_eq;
    /// // A pure rate about the first Euler axis at the home pose: w = (0.5, 0, 0).
    /// let m = PlatformMotion::from_euler([0.0; 3], [0.5, 0.0, 0.0], [0.0; 3]);
    /// assert_relative_eq!(m.w.x, 0.5);
    /// assert_eq!(m.r, nalgebra::Matrix3::identity());
    /// ```
    pub fn from_euler(alpha: [f64; 3], alpha_dot: [f64; 3], alpha_ddot: [f64; 3]) -> Self {
        let r = euler_to_rotation(alpha);
        let w_p = euler_angular_velocity_platform(alpha, alpha_dot);
        let e_p = euler_angular_acceleration_platform(alpha, alpha_dot, alpha_ddot);
        Self {
            r,
            w: r.transpose() * w_p,
            e: r.transpose() * e_p,
        }
    }

    /// Checks that every number is finite and that `r` is a rotation
    /// (`max |R^T R - I| <= ROTATION_TOLERANCE`, `det R > 0`).
    ///
    /// ```
    /// use agile_wrist::{ModelError, PlatformMotion};
    /// use nalgebra::Matrix3;
    /// assert_eq!(PlatformMotion::at_rest(Matrix3::identity()).validate(), Ok(()));
    /// let mirrored = PlatformMotion::at_rest(Matrix3::from_diagonal_element(-1.0));
    /// assert!(matches!(mirrored.validate(), Err(ModelError::NotARotation { .. })));
    /// ```
    pub fn validate(&self) -> Result<(), ModelError> {
        let r = self.r.as_slice();
        let (w, e) = (self.w.as_slice(), self.e.as_slice());
        // x * 0 is (+ or -) 0 for every finite x and NaN for NaN and infinities: one test
        // of the sum covers all 15 numbers; the slow path names the input.
        let probe: f64 = r.iter().chain(w).chain(e).fold(0.0, |acc, x| acc + x * 0.0);
        if probe != 0.0 {
            for (input, values) in [("R", r), ("w", w), ("e", e)] {
                if !values.iter().all(|x| x.is_finite()) {
                    return Err(ModelError::NonFinite { input });
                }
            }
        }
        let (orthonormality_error, determinant) = rotation_defects(&self.r);
        if orthonormality_error > ROTATION_TOLERANCE || determinant <= 0.0 {
            return Err(ModelError::NotARotation {
                orthonormality_error,
                determinant,
            });
        }
        Ok(())
    }
}

/// `max |R^T R - I|` over the entries and `det R`, from the columns c_j of R: the Gram matrix
/// `c_i . c_j` is symmetric (six dot products) and `det R = c_0 . (c_1 x c_2)`.
fn rotation_defects(r: &Matrix3<f64>) -> (f64, f64) {
    let (c0, c1, c2) = (r.column(0), r.column(1), r.column(2));
    let defects = [
        c0.norm_squared() - 1.0,
        c1.norm_squared() - 1.0,
        c2.norm_squared() - 1.0,
        c0.dot(&c1),
        c0.dot(&c2),
        c1.dot(&c2),
    ];
    let error = defects.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    (error, c0.dot(&c1.cross(&c2)))
}

/// R = a_P0 = rz(alpha3) ry(alpha2) rx(alpha1), Euler angles alpha \[rad\].
///
/// ```
/// use agile_wrist::platform::{euler_to_rotation, rx, rz};
/// assert_eq!(euler_to_rotation([0.3, 0.0, 0.0]), rx(0.3));
/// assert_eq!(euler_to_rotation([0.0, 0.0, -0.2]), rz(-0.2));
/// ```
pub fn euler_to_rotation(alpha: [f64; 3]) -> Matrix3<f64> {
    rz(alpha[2]) * ry(alpha[1]) * rx(alpha[0])
}

/// w_P = alpha3' u3 + rz(alpha3) (alpha2' u2) + rz(alpha3) ry(alpha2) (alpha1' u1),
/// platform components \[rad/s\].
///
/// ```
/// use agile_wrist::platform::euler_angular_velocity_platform;
/// // At zero angles the three Euler rates are the platform's rates about its own axes.
/// let w_p = euler_angular_velocity_platform([0.0; 3], [0.1, 0.2, 0.3]);
/// assert_eq!(w_p, nalgebra::Vector3::new(0.1, 0.2, 0.3));
/// ```
pub fn euler_angular_velocity_platform(alpha: [f64; 3], alpha_dot: [f64; 3]) -> Vector3<f64> {
    let r3 = rz(alpha[2]);
    let r32 = r3 * ry(alpha[1]);
    Vector3::z() * alpha_dot[2]
        + r3 * (Vector3::y() * alpha_dot[1])
        + r32 * (Vector3::x() * alpha_dot[0])
}

/// e_P = d(w_P)/dt in platform components \[rad/s^2\], differentiated analytically.
///
/// ```
/// use agile_wrist::platform::{euler_angular_acceleration_platform, euler_angular_velocity_platform};
/// // Against a central difference of w_P along alpha(t) = alpha0 + alpha_dot t.
/// let (a0, ad) = ([0.2, -0.1, 0.4], [0.5, 0.3, -0.2]);
/// let at = |t: f64| [0, 1, 2].map(|k| a0[k] + ad[k] * t);
/// let h = 1e-5;
/// let fd = (euler_angular_velocity_platform(at(h), ad) - euler_angular_velocity_platform(at(-h), ad)) / (2.0 * h);
/// let e_p = euler_angular_acceleration_platform(a0, ad, [0.0; 3]);
/// approx::assert_relative_eq!((e_p - fd).norm(), 0.0, epsilon = 1e-9);
/// ```
pub fn euler_angular_acceleration_platform(
    alpha: [f64; 3],
    alpha_dot: [f64; 3],
    alpha_ddot: [f64; 3],
) -> Vector3<f64> {
    // d/dt rz(t) = t' * drz(t), with drz the derivative of the matrix with respect to t.
    let d_rz = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix3::new(-s, c, 0.0, -c, -s, 0.0, 0.0, 0.0, 0.0)
    };
    let d_ry = |t: f64| {
        let (s, c) = t.sin_cos();
        Matrix3::new(-s, 0.0, -c, 0.0, 0.0, 0.0, c, 0.0, -s)
    };
    let (a1d, a2d, a3d) = (alpha_dot[0], alpha_dot[1], alpha_dot[2]);
    let r3 = rz(alpha[2]);
    let r2 = ry(alpha[1]);
    let r3_dot = d_rz(alpha[2]) * a3d;
    let r2_dot = d_ry(alpha[1]) * a2d;
    let u1 = Vector3::x();
    let u2 = Vector3::y();
    let u3 = Vector3::z();
    u3 * alpha_ddot[2]
        + r3_dot * (u2 * a2d)
        + r3 * (u2 * alpha_ddot[1])
        + (r3_dot * r2 + r3 * r2_dot) * (u1 * a1d)
        + r3 * r2 * (u1 * alpha_ddot[0])
}

/// Bonev's tilt-and-torsion angles of a platform attitude (docs/model.md section 11), all
/// \[rad\]: the platform axis z_P points along
/// `(cos(azimuth) sin(tilt), sin(azimuth) sin(tilt), cos(tilt))` in T0, and the torsion is
/// the turn about it, `rot(q) = Rz(azimuth) Ry(tilt) Rz(torsion - azimuth)` with active
/// rotations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TiltTorsion {
    /// Azimuth phi of the tilt axis' plane \[rad\], in (-pi, pi]; 0 at tilt 0, where it is
    /// undefined.
    pub azimuth: f64,
    /// Tilt theta: angle between z_P and z0 \[rad\], in [0, pi].
    pub tilt: f64,
    /// Torsion sigma \[rad\], in (-pi, pi]; 0 at tilt pi, where only `2 azimuth - torsion`
    /// is defined.
    pub torsion: f64,
}

/// The attitude (active sense, platform to T0 components, `v_0 = q * v_P`) with the
/// tilt-and-torsion angles `azimuth` phi, `tilt` theta and `torsion` sigma \[rad\]:
/// `rot(q) = Rz(phi) Ry(theta) Rz(sigma - phi)` with active rotations (docs/model.md section
/// 11). The model's passive matrix is R = a_P0 = rot(q)^T; phi = theta = sigma = 0 is the home
/// pose R = I.
///
/// ```
/// use agile_wrist::platform::tilt_torsion_to_attitude;
/// use nalgebra::Vector3;
/// let (phi, theta) = (0.7_f64, 0.4_f64);
/// let q = tilt_torsion_to_attitude(phi, theta, -0.2);
/// // The platform axis z_P points along the azimuth and tilt.
/// let z_p = q * Vector3::z();
/// let expected = Vector3::new(phi.cos() * theta.sin(), phi.sin() * theta.sin(), theta.cos());
/// assert!((z_p - expected).amax() < 1e-15);
/// ```
pub fn tilt_torsion_to_attitude(azimuth: f64, tilt: f64, torsion: f64) -> UnitQuaternion<f64> {
    let rz = |t: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), t);
    rz(azimuth) * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt) * rz(torsion - azimuth)
}

/// The tilt-and-torsion angles of the attitude `q` (active sense, platform to T0 components):
/// the inverse of [`tilt_torsion_to_attitude`], with the ranges of [`TiltTorsion`].
///
/// From the components of `q = Rz(phi) Ry(theta) Rz(sigma - phi)`:
/// `(w, z) = cos(theta/2) (cos(sigma/2), sin(sigma/2))` and
/// `(y, -x) = sin(theta/2) (cos(phi - sigma/2), sin(phi - sigma/2))`, so every angle is an
/// `atan2` of two components and none loses accuracy near tilt 0 or pi (q and -q give the
/// same angles).
///
/// ```
/// use agile_wrist::platform::{attitude_to_tilt_torsion, tilt_torsion_to_attitude};
/// use approx::assert_relative_eq;
/// let angles = attitude_to_tilt_torsion(&tilt_torsion_to_attitude(-2.0, 0.5, 1.0));
/// assert_relative_eq!(angles.azimuth, -2.0, epsilon = 1e-14);
/// assert_relative_eq!(angles.tilt, 0.5, epsilon = 1e-14);
/// assert_relative_eq!(angles.torsion, 1.0, epsilon = 1e-14);
/// // At tilt 0 the attitude is a pure torsion; the azimuth is reported as 0.
/// let home = attitude_to_tilt_torsion(&nalgebra::UnitQuaternion::identity());
/// assert_eq!((home.azimuth, home.tilt, home.torsion), (0.0, 0.0, 0.0));
/// ```
pub fn attitude_to_tilt_torsion(q: &UnitQuaternion<f64>) -> TiltTorsion {
    use std::f64::consts::PI;
    // Angles in (-pi, pi]: atan2 may return -pi.
    let wrap = |a: f64| {
        let a = (a + PI).rem_euclid(2.0 * PI) - PI;
        if a <= -PI {
            a + 2.0 * PI
        } else {
            a
        }
    };
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let cos_half = w.hypot(z);
    let sin_half = x.hypot(y);
    let tilt = 2.0 * sin_half.atan2(cos_half);
    let half_torsion = if cos_half == 0.0 { 0.0 } else { z.atan2(w) };
    let azimuth = if sin_half == 0.0 {
        0.0
    } else {
        wrap((-x).atan2(y) + half_torsion)
    };
    TiltTorsion {
        azimuth,
        tilt,
        torsion: wrap(2.0 * half_torsion),
    }
}
