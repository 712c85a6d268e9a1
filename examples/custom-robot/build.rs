//! Generates the straight-line model of the robot described in `robot.toml` into `OUT_DIR`.

use std::path::PathBuf;

use agile_wrist_codegen::{generate, MathBackend, Options, RobotParams};

fn main() {
    println!("cargo:rerun-if-changed=robot.toml");
    let params = match RobotParams::load("robot.toml") {
        Ok(params) => params,
        Err(err) => {
            // A build script reports through the build log; a clear message beats a panic trace.
            eprintln!("robot.toml: {err}");
            std::process::exit(1);
        }
    };
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    // The code an application with std uses, and the same for a no_std target (libm), which
    // the tests compare.
    write_if_changed(
        &out_dir.join("robot.rs"),
        &generate(&params, &Options::default()),
    );
    let no_std = Options {
        math: MathBackend::Libm,
    };
    write_if_changed(&out_dir.join("robot_libm.rs"), &generate(&params, &no_std));
}

/// Writes only when the content changed, so nothing downstream rebuilds needlessly.
fn write_if_changed(path: &std::path::Path, code: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(code) {
        std::fs::write(path, code).expect("OUT_DIR is writable");
    }
}
