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
//! With `--engine generated` (the example robot only), the generated tracker
//! (`agile_wrist::generated::direct_kinematics_track`) gives the one assembly its Newton steps
//! reach from `--near` (the home pose without it), printed the same way: the nearest
//! assembly when the guess is within a few hundredths of a radian, else possibly another one
//! or an error (not converged, or a parallel singularity); the reference finds them all.
//!
//! A continuum of assemblies (a self-motion, or actuated angles near one: always within 1e-6
//! rad, at times up to 3e-5 rad, docs/model.md section 11)
//! prints nothing on stdout: it is an error (exit code 1) whose message gives one member
//! `q = (qw, qx, qy, qz)` with its residual and the axis (T0 components) the platform turns
//! about along the continuum.
//!
//! The command owns its arguments ([`FkArgs`], long help [`FK_HELP`]), its run ([`find`],
//! then [`execute`] for the command line) and its report ([`format_assemblies`]).

use std::io;
use std::path::PathBuf;

use clap::Args;
use nalgebra::{Rotation3, UnitQuaternion};

use agile_wrist::generated::{direct_kinematics_track, TrackError};
use agile_wrist::reference::{direct_kinematics, Assembly, DirectError};
use agile_wrist::RobotParams;

use crate::args::{self, format_number};
use crate::common::{load_robot, write_stdout, CliError};
use crate::engine::{check_engine, EngineArg, EngineMismatch};

/// The long help of `agile-wrist fk`.
pub const FK_HELP: &str = "\
    Direct kinematics: every assembly mode of the platform for the three actuated angles, \
    from the reference implementation (docs/model.md section 11).\n\n\
    Each assembly is printed on one line as qw,qx,qy,qz,residual: the platform attitude as a \
    unit quaternion in nalgebra's sense (platform to T0 components, R = a_P0 is the transpose \
    of its rotation matrix, as in the motion file of `torques`), with qw >= 0, and the closure \
    residual max |z2 . z3 - cos(gamma)| over the legs. The lines are sorted by the rotation \
    angle to --near, or to the home pose (R = I) without it. Numbers are written so that they \
    read back to the same f64.\n\n\
    When the legs cannot close (no real solution), nothing is printed on stdout, the error \
    says so on stderr and the exit code is 1.";

/// Arguments of `agile-wrist fk`.
#[derive(Clone, Debug, Args)]
pub struct FkArgs {
    /// The actuated angles phi10 of legs A, B, C in rad, comma-separated.
    #[arg(long, value_name = "A,B,C", value_parser = args::parse_phi10, allow_hyphen_values = true)]
    pub phi10: [f64; 3],
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Sort the assemblies by their rotation angle to this attitude (a unit quaternion,
    /// platform to T0 components; norms within 1e-6 of 1 are renormalised).
    #[arg(long, value_name = "qw,qx,qy,qz", value_parser = args::parse_near, allow_hyphen_values = true)]
    pub near: Option<UnitQuaternion<f64>>,
    /// Implementation of the model: `reference` finds every assembly; `generated` (the
    /// example robot only) tracks the one nearest to --near (the home pose without it).
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// Why `fk` gave no assembly.
#[derive(Debug, thiserror::Error)]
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
    /// The generated tracker found no orientation from the guess.
    #[error("direct kinematics (generated tracker) for phi10 = {}: {source}; try --near with an attitude closer to the assembly, or --engine reference for every assembly", list(phi10))]
    Track {
        /// The actuated angles \[rad\].
        phi10: [f64; 3],
        /// What went wrong.
        source: TrackError,
    },
    /// The engine cannot evaluate this robot.
    #[error(transparent)]
    Engine(#[from] EngineMismatch),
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

/// One assembly found by an engine: the attitude (platform to T0 components) and the closure
/// residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Found {
    /// Platform attitude (active sense, `R = a_P0 = rot(q)^T`).
    pub attitude: UnitQuaternion<f64>,
    /// Closure residual `max_i |z2_i . z3_i - cos(gamma)|`.
    pub residual: f64,
}

impl From<&Assembly> for Found {
    fn from(a: &Assembly) -> Self {
        Self {
            attitude: a.attitude,
            residual: a.residual,
        }
    }
}

/// The assemblies of `engine` for `phi10` \[rad\]: every one, nearest to `near` first, from
/// the reference; the one the generated tracker reaches from `near` (home without it), for
/// the example robot only. An empty list is an error.
pub fn find(
    engine: EngineArg,
    params: &RobotParams,
    phi10: [f64; 3],
    near: Option<&UnitQuaternion<f64>>,
) -> Result<Vec<Found>, FkError> {
    check_engine(engine, params)?;
    match engine {
        EngineArg::Reference => Ok(assemblies(params, phi10, near)?
            .iter()
            .map(Found::from)
            .collect()),
        EngineArg::Generated => {
            let guess = near.copied().unwrap_or_else(UnitQuaternion::identity);
            let r = guess.to_rotation_matrix().matrix().transpose();
            let tracked = direct_kinematics_track(phi10, &r)
                .map_err(|source| FkError::Track { phi10, source })?;
            let attitude = Rotation3::from_matrix_unchecked(tracked.r.transpose());
            Ok(vec![Found {
                attitude: UnitQuaternion::from_rotation_matrix(&attitude),
                residual: tracked.residual,
            }])
        }
    }
}

/// The lines `qw,qx,qy,qz,residual` of the assemblies, in their order.
pub fn format_assemblies(assemblies: &[Found]) -> String {
    let mut text = String::new();
    for a in assemblies {
        let q = a.attitude;
        // qw >= 0 (the reference already gives it; keep it so for qw = -0).
        let sign = if q.w < 0.0 { -1.0 } else { 1.0 };
        let values = [q.w, q.i, q.j, q.k].map(|x| format_number(sign * x));
        text.push_str(&values.join(","));
        text.push(',');
        text.push_str(&format_number(a.residual));
        text.push('\n');
    }
    text
}

/// `agile-wrist fk`: prints every assembly mode (see [`FK_HELP`]).
pub fn execute(args: &FkArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, _) = load_robot(args.robot.as_deref())?;
    let found = find(args.engine, &params, args.phi10, args.near.as_ref())?;
    write_stdout(stdout, &format_assemblies(&found))
}

impl From<FkError> for CliError {
    fn from(error: FkError) -> Self {
        CliError::command(error)
    }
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
        let found = find(EngineArg::Reference, &params, phi10, None).expect("assemblies");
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

#[cfg(test)]
mod engine_tests {
    use super::*;
    use agile_wrist::platform::euler_to_rotation;

    #[test]
    fn the_generated_tracker_finds_the_reference_assembly_nearest_to_the_guess() {
        let params = RobotParams::agile_wrist();
        let r = euler_to_rotation([0.2, -0.1, 0.3]);
        let phi10 = agile_wrist::reference::inverse_kinematics(&params, &r)
            .expect("regular")
            .angles()
            .phi10;
        let near = UnitQuaternion::from_matrix(&euler_to_rotation([0.21, -0.1, 0.29]).transpose());
        let all = find(EngineArg::Reference, &params, phi10, Some(&near)).expect("reference");
        let one = find(EngineArg::Generated, &params, phi10, Some(&near)).expect("generated");
        assert_eq!(one.len(), 1);
        assert!(
            one[0].attitude.angle_to(&all[0].attitude) < 1e-12,
            "{one:?} {all:?}"
        );
        let first = |found: &[Found]| format_assemblies(found).lines().next().map(str::to_owned);
        let (a, b) = (first(&one).expect("a line"), first(&all).expect("a line"));
        let numbers = |line: &str| -> Vec<f64> {
            line.split(',')
                .map(|f| f.parse().expect("number"))
                .collect()
        };
        for (x, y) in numbers(&a).iter().zip(numbers(&b)).take(4) {
            assert!((x - y).abs() < 1e-12, "{a} vs {b}");
        }
    }

    #[test]
    fn the_generated_engine_refuses_another_robot() {
        let params = RobotParams::non_orthogonal_wrist();
        let err = find(EngineArg::Generated, &params, [0.0; 3], None).expect_err("other robot");
        assert!(matches!(err, FkError::Engine(_)), "{err}");
    }
}
