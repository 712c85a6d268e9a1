//! Writes `generate()` for every option set (precision, math backend, batch forms, `atan2`)
//! and `generate_c()` in both precisions (both `atan2`s), for the example robot and
//! `robots/non-orthogonal.toml`, into a directory: a byte-for-byte record of the generator's
//! output, to compare before and after a change of the generator that must not change it
//! (`cmp -r` or `diff -r` of two such directories).
//!
//! `cargo run -p agile-wrist-codegen --example dump_outputs -- DIR` from the workspace root.

use std::path::PathBuf;

use agile_wrist_codegen::{
    generate, generate_c, Atan2, COptions, CPrefix, MathBackend, Options, Precision, RobotParams,
};

fn main() {
    let Some(dir) = std::env::args_os().nth(1).map(PathBuf::from) else {
        eprintln!("usage: dump_outputs DIR");
        std::process::exit(2);
    };
    let non_orthogonal = match RobotParams::load("robots/non-orthogonal.toml") {
        Ok(params) => params,
        Err(err) => {
            eprintln!("robots/non-orthogonal.toml: {err}");
            std::process::exit(1);
        }
    };
    let robots = [
        ("agile-wrist", RobotParams::agile_wrist()),
        ("non-orthogonal", non_orthogonal),
    ];
    if let Err(err) = std::fs::create_dir_all(&dir) {
        eprintln!("{}: {err}", dir.display());
        std::process::exit(1);
    }
    let write = |name: String, text: &str| {
        let path = dir.join(name);
        if let Err(err) = std::fs::write(&path, text) {
            eprintln!("{}: {err}", path.display());
            std::process::exit(1);
        }
    };
    for (robot, params) in &robots {
        for precision in [Precision::F64, Precision::F32] {
            for (math_name, math) in [
                ("std", MathBackend::Std),
                ("libm", MathBackend::Libm),
                ("std-feature", MathBackend::StdFeature),
            ] {
                for batch in [false, true] {
                    for atan2 in [Atan2::BranchFree, Atan2::Platform] {
                        let options = Options {
                            math,
                            precision,
                            atan2,
                            batch,
                        };
                        let name = format!(
                            "{robot}.{}.{math_name}.{}.{}.rs",
                            precision.rust_type(),
                            if batch { "batch" } else { "scalar" },
                            atan2_name(atan2),
                        );
                        write(name, &generate(params, &options).expect("valid robot"));
                    }
                }
            }
            for atan2 in [Atan2::BranchFree, Atan2::Platform] {
                for prefix in ["aw_", "rb_"] {
                    let prefix = match CPrefix::new(prefix) {
                        Ok(prefix) => prefix,
                        Err(err) => {
                            eprintln!("{err}");
                            std::process::exit(1);
                        }
                    };
                    let stem = format!(
                        "{robot}.{}.{}.{}",
                        precision.rust_type(),
                        atan2_name(atan2),
                        prefix.as_str()
                    );
                    let options = COptions {
                        precision,
                        atan2,
                        prefix,
                    };
                    let (h, c) = generate_c(params, &options).expect("valid robot");
                    write(format!("{stem}model.h"), &h);
                    write(format!("{stem}model.c"), &c);
                }
            }
        }
    }
}

fn atan2_name(atan2: Atan2) -> &'static str {
    match atan2 {
        Atan2::BranchFree => "branch-free",
        Atan2::Platform => "platform",
    }
}
