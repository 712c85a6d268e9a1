//! Generates the straight-line model of the robot described in `robot.toml` into `OUT_DIR`.

use std::path::PathBuf;

use agile_wrist_codegen::{
    ensure_file_contents, generate, generate_manifest, MathBackend, Options, Precision,
    RobotParams, Update,
};

fn main() {
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // The code an application with std uses, and the same for a no_std target (libm), which
    // the tests compare. Written only when changed, so nothing downstream rebuilds needlessly.
    let no_std = Options {
        math: MathBackend::Libm,
        ..Options::default()
    };
    generate_into(
        "robot.toml",
        &[("robot.rs", Options::default()), ("robot_libm.rs", no_std)],
        &out_dir,
    );
    // A second robot whose legs differ and whose actuators have rotor inertia and friction.
    generate_into(
        "robot_varied.toml",
        &[("robot_varied.rs", Options::default())],
        &out_dir,
    );
}

/// Generates the code of the robot file `file` with each of `outputs` into `out_dir`; on an
/// error, reports it and exits (a build script reports through the build log: a clear
/// message beats a panic trace).
fn generate_into(file: &str, outputs: &[(&str, Options)], out_dir: &std::path::Path) {
    println!("cargo:rerun-if-changed={file}");
    let params = match RobotParams::load(file) {
        Ok(params) => params,
        Err(err) => {
            eprintln!("{file}: {err}");
            std::process::exit(1);
        }
    };
    for (name, options) in outputs {
        // The loader validated the parameters; generate checks them again for callers that
        // build them in code, with the same typed error.
        let code = match generate(&params, options) {
            Ok(code) => code,
            Err(err) => {
                eprintln!("{file}: {err}");
                std::process::exit(1);
            }
        };
        if let Err(err) = ensure_file_contents(&out_dir.join(name), &code, Update::Write) {
            eprintln!("{err}");
            std::process::exit(1);
        }
    }
    // The list of entry points of both files (`for_each_entry_point!`), which `include!`d code
    // cannot export: the tests include it to cover every entry point without naming them.
    let manifest = generate_manifest(&params, Precision::F64).unwrap_or_else(|err| {
        eprintln!("robot.toml: {err}");
        std::process::exit(1);
    });
    if let Err(err) = ensure_file_contents(
        &out_dir.join("robot_entry_points.rs"),
        &manifest,
        Update::Write,
    ) {
        eprintln!("{err}");
        std::process::exit(1);
    }
}
