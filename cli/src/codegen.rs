//! `agile-wrist codegen`: straight-line code for a robot, Rust (one file, what
//! `agile-wrist-codegen` does from build.rs) or C99 (`--lang c`: a header and a source in a
//! folder, replaced together through [`Staging`]).
//!
//! The command owns its arguments ([`CodegenArgs`] and the mirrors of the generator's
//! options, so that clap stays out of the generator), its run ([`execute`]) and its status
//! lines.

use std::io;
use std::path::PathBuf;

use clap::Args;

use agile_wrist_codegen::{
    ensure_file_contents, generate, generate_c, Atan2, COptions, CPrefix, FileStatus, MathBackend,
    Options, Precision, Update,
};

use crate::common::{load_robot, write_stderr, write_stdout, CliError};
use crate::output::Staging;

/// Where the generated code takes `sqrt` and `atan2` from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Math {
    /// `f64::sqrt`, `f64::atan2` (the crate uses std).
    Std,
    /// `libm::sqrt`, `libm::atan2` (a no_std crate depending on libm).
    Libm,
    /// std with the crate's `std` feature, libm without (as `agile-wrist-generated`).
    StdFeature,
}

impl From<Math> for MathBackend {
    fn from(m: Math) -> Self {
        match m {
            Math::Std => MathBackend::Std,
            Math::Libm => MathBackend::Libm,
            Math::StdFeature => MathBackend::StdFeature,
        }
    }
}

/// The language of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Lang {
    /// One Rust file (a module body).
    Rust,
    /// A C99 header and source: `<prefix>model.h`, `<prefix>model.c`.
    C,
}

/// The floating-point type of the generated code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PrecisionArg {
    /// `f64` / `double`.
    F64,
    /// `f32` / `float` (constants rounded once from f64 at generation).
    F32,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F64 => Precision::F64,
            PrecisionArg::F32 => Precision::F32,
        }
    }
}

/// Which `atan2` the generated angles use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Atan2Arg {
    /// The generator's branch-free polynomial: the same instructions for every input, at most
    /// 2 ulp from the platform's (docs/model.md section 13).
    BranchFree,
    /// The platform's `atan2` (std, libm or `<math.h>`): correctly rounded on glibc, with a
    /// cost that depends on the argument.
    Platform,
}

impl From<Atan2Arg> for Atan2 {
    fn from(a: Atan2Arg) -> Self {
        match a {
            Atan2Arg::BranchFree => Atan2::BranchFree,
            Atan2Arg::Platform => Atan2::Platform,
        }
    }
}

/// Arguments of `agile-wrist codegen`.
#[derive(Clone, Debug, Args)]
pub struct CodegenArgs {
    /// Robot parameters (TOML); the built-in Agile Wrist when omitted.
    #[arg(long, value_name = "FILE.toml")]
    pub robot: Option<PathBuf>,
    /// The Rust file to write (rewritten only when its content changes; a link to a file
    /// replaces the file and keeps the link), or `-` for stdout (then only the code goes to
    /// stdout, the status line to stderr; likewise for a device, a pipe or a descriptor link
    /// such as `/dev/stdout`, which are written in place, never replaced); with `--lang c`, the
    /// folder that receives `<prefix>model.h` and `<prefix>model.c` (created if missing).
    #[arg(long, value_name = "FILE.rs|DIR")]
    pub out: PathBuf,
    /// Where `sqrt` and `atan2` come from (Rust only).
    #[arg(long, value_enum, default_value_t = Math::Std)]
    pub math: Math,
    /// The language of the code.
    #[arg(long, value_enum, default_value_t = Lang::Rust)]
    pub lang: Lang,
    /// The floating-point type of every number.
    #[arg(long, value_enum, default_value_t = PrecisionArg::F64)]
    pub precision: PrecisionArg,
    /// Which `atan2` the angles use.
    #[arg(long, value_enum, default_value_t = Atan2Arg::BranchFree)]
    pub atan2: Atan2Arg,
    /// Start of every public C name (`--lang c` only; default `awm_`, so that the code
    /// coexists with the C ABI of `capi/`, whose names start with `aw_`): the start of a C
    /// identifier, at most 36 bytes, that makes no name C reserves (no leading `_`, no `is`,
    /// `to`, `str`, `mem` and a lowercase letter, no include guard `E...` or `SIG...`, ...).
    #[arg(long, value_name = "PREFIX")]
    pub prefix: Option<String>,
    /// Also emit the batch forms of every entry point (modules `batch`, `batch_sse2`,
    /// `batch_avx`: several states per instruction; Rust only).
    #[arg(long)]
    pub batch: bool,
}

/// `agile-wrist codegen`: generates code for the robot and writes it when it changed; with
/// `--out -`, writes it to `stdout` and the status line to `stderr`.
pub fn execute(
    args: &CodegenArgs,
    stdout: &mut impl io::Write,
    stderr: &mut impl io::Write,
) -> Result<(), CliError> {
    if args.lang == Lang::C {
        return run_codegen_c(args, stdout);
    }
    if args.prefix.is_some() {
        return Err(CliError::Usage(
            "--prefix names C functions and types; use it with --lang c".into(),
        ));
    }
    let (params, _) = load_robot(args.robot.as_deref())?;
    let code = generate(
        &params,
        &Options {
            math: args.math.into(),
            precision: args.precision.into(),
            atan2: args.atan2.into(),
            batch: args.batch,
        },
    )
    .map_err(CliError::Generate)?;
    if args.out.as_os_str() == "-" {
        write_stdout(stdout, &code)?;
        let status = format!(
            "wrote the code to stdout ({} lines, robot \"{}\")\n",
            code.lines().count(),
            params.name
        );
        return write_stderr(stderr, &status);
    }
    let status = ensure_file_contents(&args.out, &code, Update::Write)?;
    let line = format!(
        "{} {} ({} lines, robot \"{}\")\n",
        verb(status),
        args.out.display(),
        code.lines().count(),
        params.name
    );
    if status == FileStatus::Streamed {
        // The stream may be this process's own stdout (`--out /dev/stdout > robot.rs`): the
        // status line must not land in the code.
        return write_stderr(stderr, &line);
    }
    write_stdout(stdout, &line)
}

/// The verb of a status line.
fn verb(status: FileStatus) -> &'static str {
    match status {
        FileStatus::Unchanged => "unchanged",
        FileStatus::Written | FileStatus::Streamed => "wrote",
    }
}

/// `agile-wrist codegen --lang c`: writes `<prefix>model.h` and `<prefix>model.c` into the
/// `--out` folder (each only when it changed), together: both are staged in temporary files
/// and replaced at the end ([`Staging`]), so an error (a folder named `aw_model.c`, a full
/// disk, `--out` not a folder) leaves both files as they were, never a header and a source
/// of different precisions or prefixes.
fn run_codegen_c(args: &CodegenArgs, stdout: &mut impl io::Write) -> Result<(), CliError> {
    if args.batch {
        return Err(CliError::Usage(
            "--batch emits Rust batch forms; the C backend has none".into(),
        ));
    }
    if args.math != Math::Std {
        return Err(CliError::Usage(
            "--math chooses Rust's math functions; C code uses <math.h>".into(),
        ));
    }
    if args.out.as_os_str() == "-" {
        return Err(CliError::Usage(
            "--lang c writes two files (header and source): give a folder with --out DIR".into(),
        ));
    }
    let options = COptions {
        precision: args.precision.into(),
        atan2: args.atan2.into(),
        prefix: CPrefix::new(args.prefix.as_deref().unwrap_or(CPrefix::DEFAULT))?,
    };
    let (params, _) = load_robot(args.robot.as_deref())?;
    let (header, source) = generate_c(&params, &options).map_err(CliError::Generate)?;
    let outputs = [
        (options.header_name(), &header),
        (options.source_name(), &source),
    ];
    // A file that already holds its new text is left alone (nothing downstream rebuilds);
    // anything unreadable counts as changed, and Staging says what is wrong with it.
    let unchanged = outputs.clone().map(|(name, text)| {
        std::fs::read(args.out.join(name)).is_ok_and(|old| old == text.as_bytes())
    });
    let changed: Vec<&str> = outputs
        .iter()
        .zip(unchanged)
        .filter(|(_, same)| !same)
        .map(|((name, _), _)| name.as_str())
        .collect();
    if !changed.is_empty() {
        let mut staging = Staging::prepare(&args.out, &changed)?;
        let texts = outputs.iter().zip(unchanged).filter(|(_, same)| !same);
        for (index, ((_, text), _)) in texts.enumerate() {
            staging.write_all(index, text.as_bytes())?;
        }
        staging.commit()?;
    }
    let mut report = String::new();
    for ((name, text), same) in outputs.iter().zip(unchanged) {
        report.push_str(&format!(
            "{} {} ({} lines, robot \"{}\")\n",
            if same { "unchanged" } else { "wrote" },
            args.out.join(name).display(),
            text.lines().count(),
            params.name
        ));
    }
    write_stdout(stdout, &report)
}
