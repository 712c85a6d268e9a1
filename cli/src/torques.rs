//! `agile-wrist torques`: the torques and powers of the actuators along a motion of your own,
//! given as sampled attitudes in a CSV file ([`crate::motion_file`]).
//!
//! The results are those of `example`, in the same formats: `torques.csv` has exactly the
//! columns of `example.csv`, the plots and the summary are the same. Missing angular
//! velocities and accelerations are derived from the samples ([`crate::sampled`]).
//!
//! Order of the work: the engine is checked against the robot and the output folder prepared,
//! then the motion file is read sample by sample, the missing rates derived, the instants
//! evaluated and streamed into the folder ([`Recorder`]): memory stays bounded however long
//! the file is (a few MB). The results replace the previous ones only at the end; a bad line,
//! a derivation or a model error at some instant leaves the previous results intact and no
//! new file behind.
//!
//! The command owns its arguments ([`TorquesArgs`], long help [`TORQUES_HELP`]), its run
//! ([`run`], then [`execute`] for the command line) and its report ([`report`]).

use std::io;
use std::path::{Path, PathBuf};

use clap::Args;
use nalgebra::{UnitQuaternion, Vector3};

use agile_wrist::{ModelError, PlatformMotion, RobotParams};

use crate::common::{load_robot, write_stdout, CliError};
use crate::engine::{EngineArg, EngineMismatch};
#[cfg(test)]
use crate::motion_file;
use crate::motion_file::{MotionReader, ParseError, ReadError, Sample};
use crate::output::wrote_lines;
use crate::recorder::{self, RecordError, Recorded, Recorder};
use crate::sampled::{self, Completed, Differentiator, Given, SampledError};
use crate::summary::format_summary;

/// File name of the table of results (the columns of `example.csv`).
pub const CSV_FILE: &str = "torques.csv";

/// What [`run`] does.
#[derive(Clone, Debug, PartialEq)]
pub struct TorquesConfig {
    /// The motion file (see [`crate::motion_file`]).
    pub motion: PathBuf,
    /// Folder of the results; created if missing.
    pub out_dir: PathBuf,
    /// The implementation of the model.
    pub engine: EngineArg,
}

/// The long help of `agile-wrist torques`: the motion file and how missing rates are
/// derived (see [`crate::motion_file`] and [`crate::sampled`]).
pub const TORQUES_HELP: &str = "\
    Torques and powers of the actuators along your own motion: reads a CSV file of sampled \
    attitudes, writes torques.csv (the columns of example.csv), torques.svg and powers.svg \
    into the output folder and prints the summary.\n\n\
    The motion file's first line names the columns, in any order: t [s] (strictly \
    increasing); qw,qx,qy,qz, the platform attitude as a unit quaternion in nalgebra's sense \
    (platform to T0 components; R = a_P0 is the transpose of its rotation matrix; norms \
    within 1e-6 of 1 are renormalised, others refused); optionally wx,wy,wz, the angular \
    velocity [rad/s], and ex,ey,ez, the angular acceleration [rad/s^2], both in T0 \
    components, each group complete or absent. Other columns are an error. Every further \
    non-blank line is one sample.\n\n\
    Without wx,wy,wz and ex,ey,ez, they are derived from the samples: at each sample the \
    neighbouring attitudes are taken relative to it and log-mapped to rotation vectors, w is \
    their three-point derivative and e their four-point second derivative on the actual \
    (possibly irregular) sample times, one-sided at the ends. Both errors are O(h^2) in the \
    time step h, and both are exact for a uniform rotation about a fixed axis. This needs at \
    least 3 samples (4 for e), and at most pi/2 rad of rotation within one stencil. With \
    wx,wy,wz but no ex,ey,ez, e is the three-point derivative of the given w (O(h^2), at \
    least 3 samples).\n\n\
    Errors name the line and column (1-based, as a text editor shows them) or the instant \
    and the leg, and leave the previous results in the folder intact.";

/// Arguments of `agile-wrist torques`.
#[derive(Clone, Debug, Args)]
pub struct TorquesArgs {
    /// The motion: a CSV file with the columns t, qw, qx, qy, qz and optionally wx, wy, wz
    /// and ex, ey, ez (see above).
    #[arg(long, value_name = "FILE.csv")]
    pub motion: PathBuf,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// Implementation of the model.
    #[arg(long, value_enum, default_value_t = EngineArg::Reference)]
    pub engine: EngineArg,
}

/// Which parts of the platform motion were derived from the sampled attitudes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Derived {
    /// The angular velocity w.
    pub w: bool,
    /// The angular acceleration e (from the attitudes, or from the given w).
    pub e: bool,
}

/// What [`run`] computed and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct TorquesOutput {
    /// The results, as for the example.
    pub output: Recorded,
    /// What was derived rather than read.
    pub derived: Derived,
}

/// Why `torques` failed; every message names the file, and the line where there is one.
#[derive(Debug, thiserror::Error)]
pub enum TorquesError {
    /// The motion file cannot be read.
    #[error("cannot read the motion file {}: {source}", path.display())]
    Read {
        /// The motion file.
        path: PathBuf,
        /// What went wrong.
        source: std::io::Error,
    },
    /// The motion file is malformed.
    #[error("{}: {source}", path.display())]
    Parse {
        /// The motion file.
        path: PathBuf,
        /// Where and what.
        source: ParseError,
    },
    /// The rates or accelerations cannot be derived from the samples.
    #[error("{}: {message}", path.display())]
    Derive {
        /// The motion file.
        path: PathBuf,
        /// What is wrong, with the lines of the samples concerned.
        message: String,
    },
    /// The engine cannot evaluate this robot.
    #[error(transparent)]
    Engine(EngineMismatch),
    /// The model failed at one instant of the motion.
    #[error("the {engine} model failed at t = {t} s ({}, line {line}): {source}", path.display())]
    Model {
        /// The engine that failed.
        engine: &'static str,
        /// Time of the failing instant `[s]`.
        t: f64,
        /// The motion file.
        path: PathBuf,
        /// Its line with this instant.
        line: usize,
        /// What went wrong (names the leg where there is one).
        source: ModelError,
    },
    /// The results could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// The message of a derivation error, with sample indices turned into file lines.
fn derive_message(error: SampledError, line: impl Fn(usize) -> usize) -> String {
    match error {
        SampledError::TooFewSamples {
            given,
            needed,
            what,
        } => {
            let columns = if what == "angular velocity" {
                "wx,wy,wz"
            } else {
                "ex,ey,ez"
            };
            format!(
                "{given} sample{} are too few to derive the {what}: at least {needed} are \
                 needed (or give the columns {columns})",
                if given == 1 { "" } else { "s" }
            )
        }
        SampledError::NotIncreasing { index } => {
            format!("line {}: the time does not increase", line(index))
        }
        SampledError::TooClose {
            index,
            what,
            magnitude,
            step,
        } => format!(
            "line {}: the {what} derived there from the samples is {magnitude:e}, not a \
             number the model evaluates: the samples around it are only {step:e} s apart, too \
             close in time to divide the rotation between them by the time step; space them \
             further apart or give the columns {}",
            line(index),
            if what == "angular velocity" {
                "wx,wy,wz and ex,ey,ez"
            } else {
                "ex,ey,ez"
            }
        ),
        SampledError::Undersampled {
            first,
            second,
            angle,
        } => format!(
            "the attitude turns by {angle:.3} rad between line {} and line {}, more than the \
             {:.3} rad allowed between samples used together to derive rates: sample the \
             motion more densely or give the columns wx,wy,wz and ex,ey,ez",
            line(first),
            line(second),
            sampled::MAX_STENCIL_ANGLE
        ),
    }
}

/// The platform motion at every sample, deriving w and e where the file does not give them.
pub fn platform_motions(
    samples: &[Sample],
) -> Result<(Vec<PlatformMotion>, Derived), SampledError> {
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let q: Vec<UnitQuaternion<f64>> = samples.iter().map(|s| s.q).collect();
    let given = |pick: fn(&Sample) -> Option<Vector3<f64>>| -> Option<Vec<Vector3<f64>>> {
        samples.iter().map(pick).collect()
    };
    let (w, derived_w) = match given(|s| s.w) {
        Some(w) => (w, false),
        None => (sampled::angular_velocities(&t, &q)?, true),
    };
    let (e, derived_e) = match given(|s| s.e) {
        Some(e) => (e, false),
        None if derived_w => (sampled::angular_accelerations(&t, &q)?, true),
        None => (sampled::derivative(&t, &w)?, true),
    };
    let motions = q
        .iter()
        .zip(w)
        .zip(e)
        .map(|((q, w), e)| PlatformMotion::from_attitude(q, w, e))
        .collect();
    Ok((
        motions,
        Derived {
            w: derived_w,
            e: derived_e,
        },
    ))
}

/// Reads and checks the motion file and derives what it lacks, all in memory (the command
/// itself streams the file, see [`run`]).
pub fn load_motion(
    path: &Path,
) -> Result<(Vec<Sample>, Vec<PlatformMotion>, Derived), TorquesError> {
    let mut samples = Vec::new();
    let mut motions = Vec::new();
    let derived = stream_motion(path, |sample, motion| {
        samples.push(*sample);
        motions.push(*motion);
        Ok(())
    })?;
    Ok((samples, motions, derived))
}

/// The last lines of the motion file by sample index, enough to name the lines of a
/// derivation error (the stencils reach at most four samples back).
#[derive(Default)]
struct RecentLines(std::collections::VecDeque<(usize, usize)>);

impl RecentLines {
    fn push(&mut self, index: usize, line: usize) {
        self.0.push_back((index, line));
        if self.0.len() > 8 {
            self.0.pop_front();
        }
    }

    fn line(&self, index: usize) -> usize {
        self.0
            .iter()
            .find(|(i, _)| *i == index)
            .map_or(0, |(_, line)| *line)
    }
}

/// Reads the motion file sample by sample, derives what it lacks and hands every sample with
/// its platform motion to `each`, in order, holding only a few samples at a time: memory does
/// not grow with the file. Errors name the file and the line.
pub fn stream_motion(
    path: &Path,
    mut each: impl FnMut(&Sample, &PlatformMotion) -> Result<(), TorquesError>,
) -> Result<Derived, TorquesError> {
    let read_error = |error| match error {
        ReadError::Io(source) => TorquesError::Read {
            path: path.to_path_buf(),
            source,
        },
        ReadError::Parse(source) => TorquesError::Parse {
            path: path.to_path_buf(),
            source,
        },
    };
    let file = std::fs::File::open(path).map_err(|source| TorquesError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = MotionReader::new(file).map_err(read_error)?;
    let derived = Derived {
        w: !reader.rates_given(),
        e: !reader.accelerations_given(),
    };
    let mut differentiator = Differentiator::new(!derived.w, !derived.e);
    let mut lines = RecentLines::default();
    let mut pending: std::collections::VecDeque<Sample> = std::collections::VecDeque::new();
    let mut count = 0;
    let derive_error = |error, lines: &RecentLines| TorquesError::Derive {
        path: path.to_path_buf(),
        message: derive_message(error, |index| lines.line(index)),
    };
    let mut emit = |done: Vec<Completed>,
                    pending: &mut std::collections::VecDeque<Sample>|
     -> Result<(), TorquesError> {
        for Completed {
            sample: given,
            w,
            e,
            ..
        } in done
        {
            // Samples complete in order: the oldest pending one is this one.
            let Some(sample) = pending.pop_front() else {
                continue;
            };
            each(&sample, &PlatformMotion::from_attitude(&given.q, w, e))?;
        }
        Ok(())
    };
    while let Some(sample) = reader.next_sample().map_err(read_error)? {
        lines.push(count, sample.line);
        count += 1;
        pending.push_back(sample);
        let done = differentiator
            .push(Given {
                t: sample.t,
                q: sample.q,
                w: sample.w,
                e: sample.e,
            })
            .map_err(|error| derive_error(error, &lines))?;
        emit(done, &mut pending)?;
    }
    if count < 2 {
        return Err(TorquesError::Derive {
            path: path.to_path_buf(),
            message: "1 sample is too few: the plots and the work integrals need at least 2"
                .to_string(),
        });
    }
    let done = differentiator
        .finish()
        .map_err(|error| derive_error(error, &lines))?;
    emit(done, &mut pending)?;
    Ok(derived)
}

/// Evaluates the motion of `config.motion` for `params` and writes [`CSV_FILE`] and the two
/// plots into `config.out_dir`. The file is read, derived, evaluated and written sample by
/// sample (memory does not grow with its length); any error drops the staged results, so the
/// previous ones stay intact.
pub fn run(params: &RobotParams, config: &TorquesConfig) -> Result<TorquesOutput, TorquesError> {
    let engine = config.engine.engine(params).map_err(TorquesError::Engine)?;
    let mut recorder = Recorder::new(&config.out_dir, CSV_FILE)?;
    let derived = stream_motion(&config.motion, |sample, motion| {
        let row = recorder::evaluate(&*engine, sample.t, motion).map_err(|source| {
            TorquesError::Model {
                engine: config.engine.name(),
                t: sample.t,
                path: config.motion.clone(),
                line: sample.line,
                source,
            }
        })?;
        recorder.push(&row)?;
        Ok(())
    })?;
    let name = config
        .motion
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| config.motion.display().to_string());
    let output = recorder.finish(&name)?;
    Ok(TorquesOutput { output, derived })
}

/// `agile-wrist torques`: loads the robot, runs [`run`] and prints the [`report`].
pub fn execute(args: &TorquesArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    let (params, robot) = load_robot(args.robot.as_deref())?;
    let config = TorquesConfig {
        motion: args.motion.clone(),
        out_dir: args.out.clone(),
        engine: args.engine,
    };
    let output = run(&params, &config)?;
    write_stdout(stdout, &report(&params, &robot, &config, &output))
}

/// The text printed after a successful `torques` run: what was run, whether the rates were
/// derived, the summary table and the files written.
pub fn report(
    params: &RobotParams,
    robot: &str,
    config: &TorquesConfig,
    output: &TorquesOutput,
) -> String {
    let results = &output.output;
    let (t0, t1) = results.t_range;
    let mut text = format!(
        "Motion {}: robot \"{}\" ({robot}), {} engine, {} instants from t = {t0} s to t = {t1} s\n",
        config.motion.display(),
        params.name,
        config.engine.name(),
        results.instants,
    );
    let how = "from the sampled attitudes (log-mapped relative rotations, three- and \
               four-point formulas on the sample times, error O(h^2))";
    text.push_str(&match (output.derived.w, output.derived.e) {
        (true, true) => format!("angular velocity w and acceleration e derived {how}\n"),
        (false, true) => "angular velocity w read from the file; acceleration e derived from \
                          it (three-point formula, error O(h^2))\n"
            .to_string(),
        (true, false) => {
            format!("angular velocity w derived {how}; acceleration e read from the file\n")
        }
        (false, false) => "angular velocity w and acceleration e read from the file\n".to_string(),
    });
    text.push('\n');
    text.push_str(&format_summary(&results.summary));
    text.push('\n');
    text.push_str(&wrote_lines(&results.files));
    text
}

impl From<TorquesError> for CliError {
    fn from(error: TorquesError) -> Self {
        CliError::command(error)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(text: &str) -> Vec<Sample> {
        motion_file::parse(text).expect("valid motion file")
    }

    #[test]
    fn given_rates_are_used_as_they_are() {
        let s = samples(
            "t,qw,qx,qy,qz,wx,wy,wz,ex,ey,ez\n0,1,0,0,0,1,2,3,4,5,6\n1,1,0,0,0,1,2,3,4,5,6\n",
        );
        let (motions, derived) = platform_motions(&s).expect("two samples suffice");
        assert_eq!(derived, Derived { w: false, e: false });
        assert_eq!(motions[1].w, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(motions[1].e, Vector3::new(4.0, 5.0, 6.0));
    }

    #[test]
    fn missing_accelerations_come_from_the_given_rates() {
        // w = (0, 0, t^2): e = (0, 0, 2t), exact for the three-point formula (quadratic w).
        let s = samples(
            "t,qw,qx,qy,qz,wx,wy,wz\n0,1,0,0,0,0,0,0\n0.5,1,0,0,0,0,0,0.25\n1.5,1,0,0,0,0,0,2.25\n",
        );
        let (motions, derived) = platform_motions(&s).expect("three samples");
        assert_eq!(derived, Derived { w: false, e: true });
        for (m, t) in motions.iter().zip([0.0, 0.5, 1.5]) {
            assert!(
                (m.e - Vector3::new(0.0, 0.0, 2.0 * t)).norm() < 1e-14,
                "{:?}",
                m.e
            );
        }
    }

    #[test]
    fn too_few_samples_to_derive_say_how_many_are_needed() {
        let s = samples("t,qw,qx,qy,qz\n0,1,0,0,0\n1,1,0,0,0\n2,1,0,0,0\n");
        let error = platform_motions(&s).expect_err("three samples cannot give e");
        let message = derive_message(error, |index| s[index].line);
        assert!(message.contains("at least 4"), "{message}");
        assert!(message.contains("ex,ey,ez"), "{message}");
    }
}
