//! Writes the checked-in generated sources of the example robot (f64 and f32, with batch
//! forms) using the generator alone: for when the runtime (and so xtask) cannot build because
//! those very files are stale. `cargo run -p agile-wrist-codegen --example bootstrap_generated`
//! from the workspace root; the freshness test then checks the result as usual.

use agile_wrist_codegen::{
    ensure_file_contents, generate, Options, Precision, RobotParams, Update,
};

fn main() {
    let params = RobotParams::agile_wrist();
    for (path, precision) in [
        ("generated/src/agile_wrist.rs", Precision::F64),
        ("generated/src/agile_wrist_f32.rs", Precision::F32),
    ] {
        let options = Options::generated_crate(precision);
        let code = match generate(&params, &options) {
            Ok(code) => code,
            Err(err) => {
                eprintln!("the example robot: {err}");
                std::process::exit(1);
            }
        };
        match ensure_file_contents(std::path::Path::new(path), &code, Update::Write) {
            Ok(status) => println!("{path}: {status:?}"),
            Err(err) => {
                eprintln!("{err}");
                std::process::exit(1);
            }
        }
    }
}
