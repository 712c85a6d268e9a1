//! Every checked-in file that is derived from the code is up to date with it: the generated
//! crate's source and the shipped robot files.
//!
//! Like rust-analyzer's codegen tests, each test *is* the generator run in check mode: a stale
//! file fails with the command that fixes it (this test with `UPDATE_EXPECT=1`), which
//! rewrites it through the same `ensure_file_contents` that build scripts and the command line
//! use.

use std::path::PathBuf;

use agile_wrist_codegen::{ensure_file_contents, Update};
use xtask::checked_in;

/// The command that runs these tests.
const TEST_COMMAND: &str = "cargo test -p xtask --test freshness";

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn checked_in_files_are_up_to_date() {
    let root = workspace_root();
    let mut stale = Vec::new();
    for file in checked_in::files() {
        let path = root.join(&file.path);
        if let Err(err) =
            ensure_file_contents(&path, &file.contents, Update::from_env(TEST_COMMAND))
        {
            stale.push(err.to_string());
        }
    }
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

#[test]
fn the_checked_in_set_covers_the_generated_crate_in_both_precisions_and_both_robot_files() {
    let files = checked_in::files();
    let paths: Vec<String> = files.iter().map(|f| f.path.display().to_string()).collect();
    for expected in [
        "generated/src/agile_wrist.rs",
        "generated/src/agile_wrist_f32.rs",
        "capi/include/agile_wrist.h",
        "robots/agile-wrist.toml",
        "robots/non-orthogonal.toml",
    ] {
        assert!(paths.iter().any(|p| p == expected), "{paths:?}");
    }
}
