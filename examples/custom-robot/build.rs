//! Generates the straight-line model of the robot described in `robot.toml` into `OUT_DIR`.

use std::path::PathBuf;

use agile_wrist_codegen::{generate, Options, RobotParams};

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
    let code = generate(&params, &Options::default());
    let out =
        PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR")).join("robot.rs");
    // Write only when the content changed, so nothing downstream rebuilds needlessly.
    if std::fs::read_to_string(&out).ok().as_deref() != Some(code.as_str()) {
        std::fs::write(&out, code).expect("OUT_DIR is writable");
    }
}
