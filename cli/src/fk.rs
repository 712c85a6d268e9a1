//! `agile-wrist fk`: every assembly mode of the platform for given actuated angles, from the
//! reference direct kinematics (`agile_wrist::reference::direct_kinematics`, docs/model.md
//! section 11).
//!
//! Each assembly is printed on one line as `qw,qx,qy,qz,residual`: the attitude quaternion in
//! the sense of the `torques` motion file (platform to T0 components, R = a_P0 = rot(q)^T),
//! with `qw >= 0`, and the closure residual `max_i |z2_i . z3_i - cos(gamma)|`. The lines
//! are sorted by the rotation angle to `--near`, or to the home pose R = I without it.
//! Attitudes closer than `DUPLICATE_ANGLE` (1e-5 rad, the scatter of a multiple root) are one
//! line; there are never more than 8.
//!
//! A continuum of assemblies (a self-motion, or actuated angles near one: always within 1e-6
//! rad, at times up to 3e-5 rad, docs/model.md section 11)
//! prints nothing on stdout: it is an error (exit code 1) whose message gives one member
//! `q = (qw, qx, qy, qz)` with its residual and the axis (T0 components) the platform turns
//! about along the continuum.

use nalgebra::UnitQuaternion;

use agile_wrist::reference::{direct_kinematics, Assembly, DirectError};
use agile_wrist::RobotParams;

use crate::args::format_number;

/// Why `fk` gave no assembly.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FkError {
    /// The direct kinematics failed: a continuum of assemblies (self-motion, with a member and
    /// its axis in the message), or the root finding.
    #[error("direct kinematics for phi10 = {}: {source}", list(phi10))]
    Direct {
        /// The actuated angles \[rad\].
        phi10: [f64; 3],
        /// What went wrong.
        source: DirectError,
    },
    /// No real assembly: the three legs cannot close for these actuated angles.
    #[error(
        "no assembly mode: the legs cannot close for phi10 = {} rad (no real solution)",
        list(phi10)
    )]
    NoAssembly {
        /// The actuated angles \[rad\].
        phi10: [f64; 3],
    },
}

fn list(values: &[f64; 3]) -> String {
    values.map(format_number).join(", ")
}

/// Every assembly for `phi10` \[rad\], nearest to `near` first (home pose without it); an
/// empty list is an error.
pub fn assemblies(
    params: &RobotParams,
    phi10: [f64; 3],
    near: Option<&UnitQuaternion<f64>>,
) -> Result<Vec<Assembly>, FkError> {
    let found = direct_kinematics(params, phi10, near)
        .map_err(|source| FkError::Direct { phi10, source })?;
    if found.is_empty() {
        return Err(FkError::NoAssembly { phi10 });
    }
    Ok(found)
}

/// The lines `qw,qx,qy,qz,residual` of the assemblies, in their order.
pub fn format_assemblies(assemblies: &[Assembly]) -> String {
    let mut text = String::new();
    for a in assemblies {
        let q = a.attitude;
        // The direct kinematics already gives qw >= 0; keep it so for qw = -0.
        let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
        let values = [q.w, q.i, q.j, q.k].map(|x| format_number(sign * x));
        text.push_str(&values.join(","));
        text.push(',');
        text.push_str(&format_number(a.residual));
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use agile_wrist::reference::inverse_kinematics;

    #[test]
    fn the_home_pose_is_found_and_printed_first() {
        let params = RobotParams::agile_wrist();
        let phi10 = inverse_kinematics(&params, &nalgebra::Matrix3::identity())
            .expect("home")
            .angles()
            .phi10;
        let found = assemblies(&params, phi10, None).expect("assemblies");
        let text = format_assemblies(&found);
        let first: Vec<f64> = text
            .lines()
            .next()
            .expect("a line")
            .split(',')
            .map(|f| f.parse().expect("number"))
            .collect();
        assert_eq!(first.len(), 5);
        assert!((first[0] - 1.0).abs() < 1e-12, "{text}");
        assert!(first[1..4].iter().all(|x| x.abs() < 1e-12), "{text}");
        assert_eq!(text.lines().count(), found.len());
    }
}
