//! What the C tests of the capi share: the C compiler (a failure in CI, a skip elsewhere) and
//! the no_std static library, built once into a target folder of the tests' own.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The C compiler (`$CC`, else `cc`), or `None` (skip) outside CI; fails in CI.
pub fn compiler() -> Option<String> {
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

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Builds the no_std static library (`--profile capi --no-default-features --features
/// panic-handler,f32`, what firmware links) into a target folder of the tests' own (a nested
/// cargo must not wait for the lock of the outer one; the C tests share the build) and
/// returns its path.
pub fn build_staticlib() -> PathBuf {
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
            "panic-handler,f32",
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
