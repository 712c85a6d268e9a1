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
    // Made one at a time, so that with UPDATE_EXPECT=1 the C headers are made from the
    // generated code just rewritten.
    for file in checked_in::derived() {
        let path = root.join(&file.path);
        if let Err(err) =
            ensure_file_contents(&path, &(file.make)(), Update::from_env(TEST_COMMAND))
        {
            stale.push(err.to_string());
        }
    }
    assert!(stale.is_empty(), "{}", stale.join("\n"));
}

#[test]
fn every_shipped_robot_file_and_the_generated_source_are_checked() {
    // Listed from the repository, not from the set: a robot file added without registering it
    // in `checked_in::derived` fails here.
    let root = workspace_root();
    let listed: Vec<PathBuf> = checked_in::derived().into_iter().map(|f| f.path).collect();
    let mut shipped: Vec<PathBuf> = std::fs::read_dir(root.join("robots"))
        .expect("robots/ is readable")
        .map(|e| PathBuf::from("robots").join(e.expect("entry").file_name()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    // And every derived file of the other crates: the generated code in both precisions and
    // the C headers of the static library (listed from capi/include/ too).
    for derived in [
        checked_in::GENERATED_SOURCE,
        "generated/src/agile_wrist_f32.rs",
    ] {
        shipped.push(PathBuf::from(derived));
    }
    shipped.extend(
        std::fs::read_dir(root.join("capi/include"))
            .expect("capi/include/ is readable")
            .map(|e| PathBuf::from("capi/include").join(e.expect("entry").file_name()))
            .filter(|p| p.extension().is_some_and(|e| e == "h")),
    );
    assert!(shipped.len() >= 6, "{shipped:?}");
    for path in shipped {
        assert!(
            listed.contains(&path),
            "{} is not checked: {listed:?}",
            path.display()
        );
    }
}
