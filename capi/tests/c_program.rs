//! Builds the no_std static library (`--profile capi --no-default-features --features
//! panic-handler`, what firmware links), compiles a C99 program against the checked-in header
//! with `-Wall -Wextra -Werror -pedantic`, links it with nothing but the library, and checks
//! its results against the generated Rust code and its null-pointer handling.
//!
//! Without a C compiler (`$CC`, else `cc`) the test fails when `CI=true` and is skipped with a
//! message otherwise.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use agile_wrist_generated as gen;

/// The library's `atan2` is the `libm` crate's, the Rust side's the system's: they may differ
/// in the last bit, and angles are about 1. Everything else is the same code.
const TOL: f64 = 1e-15;

fn compiler() -> Option<String> {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    if Command::new(&cc)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
    {
        return Some(cc);
    }
    let in_ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
    assert!(
        !in_ci,
        "no C compiler: `{cc} --version` failed; CI needs one (.ci/run installs gcc)"
    );
    eprintln!("SKIPPED: no C compiler (`{cc} --version` failed); set CC or install gcc");
    None
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Builds the static library into a target folder of this test's own (a nested cargo must not
/// wait for the lock of the outer one) and returns its path.
fn build_staticlib() -> PathBuf {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("capi-target");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let out = Command::new(cargo)
        .args([
            "build",
            "--profile",
            "capi",
            "-p",
            "agile-wrist-capi",
            "--no-default-features",
            "--features",
            "panic-handler",
            "--target-dir",
        ])
        .arg(&target)
        .current_dir(workspace_root())
        .output()
        .expect("run cargo");
    assert!(
        out.status.success(),
        "cargo build of the static library failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    target.join("capi").join("libagile_wrist_capi.a")
}

const R: [f64; 9] = [
    0.9362933635841992,
    -0.2750958473402997,
    0.21835066314633442,
    0.28962947762551555,
    0.9564250858492325,
    -0.03695701352462464,
    -0.19866933079506122,
    0.0978433950072557,
    0.9751703272018158,
];
const W: [f64; 3] = [0.3, -0.2, 0.5];
const E: [f64; 3] = [2.0, 1.0, -3.0];

fn array(name: &str, values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|x| format!("{x:?}")).collect();
    format!(
        "    const double {name}[{}] = {{{}}};\n",
        values.len(),
        items.join(", ")
    )
}

fn program() -> String {
    let mut c = String::from(
        "#include <stdio.h>\n#include \"agile_wrist.h\"\n\n\
         static void print(const double *x, int n)\n{\n    int i;\n    for (i = 0; i < n; i++) {\n        \
         printf(\" %.17g\", x[i]);\n    }\n}\n\nint main(void)\n{\n",
    );
    c.push_str(&array("r", &R));
    c.push_str(&array("w", &W));
    c.push_str(&array("e", &E));
    c.push_str(
        "    aw_InverseKinematics ik;\n    aw_Kinematics k;\n    aw_Dynamics dc;\n    aw_Dynamics ds;\n\
         \x20   int s = aw_inverse_kinematics(&r, &ik);\n\
         \x20   s |= aw_kinematics(&r, &w, &e, &k);\n\
         \x20   s |= aw_inverse_dynamics_complete(&r, &w, &e, &dc);\n\
         \x20   s |= aw_inverse_dynamics_simplified(&r, &w, &e, &ds);\n\
         \x20   printf(\"status %d\\n\", s);\n\
         \x20   print(ik.phi10, 3); print(ik.phi21, 3); print(ik.phi32, 3); printf(\"\\n\");\n\
         \x20   print(k.omega21, 3); print(k.epsilon32, 3); print(&k.validity.det_k, 1); printf(\"\\n\");\n\
         \x20   print(dc.tau, 3); print(dc.power, 3); printf(\"\\n\");\n\
         \x20   print(ds.tau, 3); printf(\"\\n\");\n\
         \x20   printf(\"null %d %d %d %d\\n\", aw_inverse_kinematics(NULL, &ik), aw_kinematics(&r, NULL, &e, &k),\n\
         \x20          aw_inverse_dynamics_complete(&r, &w, &e, NULL), aw_inverse_dynamics_simplified(NULL, NULL, NULL, NULL));\n\
         \x20   return 0;\n}\n",
    );
    c
}

fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|x| x.parse().expect("number"))
        .collect()
}

#[test]
fn a_c_program_links_the_no_std_staticlib_and_gets_the_generated_results() {
    let Some(cc) = compiler() else { return };
    let lib = build_staticlib();
    let dir = tempfile::tempdir().expect("temporary folder");
    std::fs::write(dir.path().join("main.c"), program()).expect("write program");
    let include = workspace_root().join("capi").join("include");
    let exe = dir.path().join("main");
    let out = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O2",
            "-I",
        ])
        .arg(&include)
        .arg(dir.path().join("main.c"))
        .arg(&lib)
        // The host's precompiled `core` is built for unwinding and refers to
        // `rust_eh_personality` from unwind tables that nothing calls; dropping unused sections
        // drops the reference (bare-metal targets ship `core` built with `panic = "abort"`).
        .arg("-Wl,--gc-sections")
        .arg("-o")
        .arg(&exe)
        .output()
        .expect("run the C compiler");
    assert!(
        out.status.success(),
        "compiling or linking against {} failed:\n{}",
        lib.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("run the program");
    assert!(run.status.success(), "the C program failed");
    let text = String::from_utf8(run.stdout).expect("utf-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "status 0", "{text}");
    assert_eq!(lines[5], "null 1 1 1 1", "{text}");

    let ik = gen::inverse_kinematics(&R);
    let k = gen::kinematics(&R, &W, &E);
    let dc = gen::inverse_dynamics_complete(&R, &W, &E);
    let ds = gen::inverse_dynamics_simplified(&R, &W, &E);
    let expected: [Vec<f64>; 4] = [
        [ik.phi10, ik.phi21, ik.phi32].concat(),
        [&k.omega21[..], &k.epsilon32[..], &[k.validity.det_k][..]].concat(),
        [dc.tau, dc.power].concat(),
        ds.tau.to_vec(),
    ];
    let mut report = String::new();
    for (line, want) in lines[1..5].iter().zip(&expected) {
        let got = numbers(line);
        assert_eq!(got.len(), want.len(), "{line}");
        for (g, w) in got.iter().zip(want) {
            if (g - w).abs() > TOL * w.abs().max(1.0) {
                let _ = writeln!(report, "C {g:e}, Rust {w:e}");
            }
        }
    }
    assert!(report.is_empty(), "C results differ from Rust:\n{report}");
}
