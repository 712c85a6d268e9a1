//! Measures the accuracy of the `f32` generated code against the `f64` reference
//! (`agile_wrist_probes::f32_accuracy::measure`) and writes the table of BENCHMARKS.md's
//! section "f32 accuracy", which `cargo xtask report` reads.
//!
//! ```text
//! cargo run --release -p agile-wrist-probes --bin f32-accuracy [OUT.tsv]
//! ```
//!
//! OUT.tsv defaults to `target/f32-accuracy.tsv` (relative to the current folder: run it
//! from the workspace root). A few seconds in release mode.

use std::path::PathBuf;
use std::process::ExitCode;

use agile_wrist_probes::f32_accuracy;
use xtask::report::inputs::f32_accuracy::{to_tsv, DEFAULT_F32_ACCURACY};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.as_slice() {
        [] => PathBuf::from(DEFAULT_F32_ACCURACY),
        [out] if !out.starts_with('-') => PathBuf::from(out),
        _ => {
            eprintln!("usage: f32-accuracy [OUT.tsv]   (default {DEFAULT_F32_ACCURACY})");
            return ExitCode::from(2);
        }
    };
    let text = to_tsv(&f32_accuracy::measure());
    let written = out
        .parent()
        .filter(|dir| !dir.as_os_str().is_empty())
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|()| std::fs::write(&out, &text));
    match written {
        Ok(()) => {
            print!("{text}");
            println!("wrote {} (read by `cargo xtask report`)", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("f32-accuracy: error: cannot write {}: {e}", out.display());
            ExitCode::FAILURE
        }
    }
}
