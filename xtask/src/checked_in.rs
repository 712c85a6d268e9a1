//! The checked-in files that are derived from the code: what they must contain, as pure
//! functions. The `freshness` test checks them; `cargo xtask regenerate` rewrites them.

use std::path::{Path, PathBuf};

use agile_wrist_codegen::{generate, Options, Precision, RobotParams};

/// The generated source of `agile-wrist-generated`, relative to the workspace root.
pub const GENERATED_SOURCE: &str = "generated/src/agile_wrist.rs";

/// The `f32` variant of the generated source (module `agile_wrist_generated::f32`, feature
/// `f32`), relative to the workspace root.
pub const GENERATED_F32_SOURCE: &str = "generated/src/agile_wrist_f32.rs";

/// The command that rewrites every checked-in derived file.
pub const REGENERATE_COMMAND: &str = "UPDATE_EXPECT=1 cargo test -p xtask --test freshness";

/// One derived file: where it lives (relative to the workspace root) and what it must hold.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckedInFile {
    /// Path relative to the workspace root.
    pub path: PathBuf,
    /// The exact contents.
    pub contents: String,
}

/// The workspace root (the folder above this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
}

/// What `generated/src/agile_wrist.rs` must contain: the no_std code of the example robot.
pub fn generated_source() -> String {
    generate(&RobotParams::agile_wrist(), &Options::no_std_crate())
}

/// What `generated/src/agile_wrist_f32.rs` must contain: the same code in `f32`.
pub fn generated_f32_source() -> String {
    let options = Options {
        precision: Precision::F32,
        ..Options::no_std_crate()
    };
    generate(&RobotParams::agile_wrist(), &options)
}

/// What a shipped robot file must contain: a comment naming its origin, then
/// [`RobotParams::to_toml_string`].
pub fn robot_file(constructor: &str, params: &RobotParams) -> String {
    format!(
        "# Written by `RobotParams::{constructor}().to_toml_string()`; regenerate with\n\
         # {REGENERATE_COMMAND}\n{}",
        params.to_toml_string()
    )
}

/// Every derived file, in a fixed order.
pub fn files() -> Vec<CheckedInFile> {
    vec![
        CheckedInFile {
            path: PathBuf::from(GENERATED_SOURCE),
            contents: generated_source(),
        },
        CheckedInFile {
            path: PathBuf::from(GENERATED_F32_SOURCE),
            contents: generated_f32_source(),
        },
        CheckedInFile {
            path: PathBuf::from("robots/agile-wrist.toml"),
            contents: robot_file("agile_wrist", &RobotParams::agile_wrist()),
        },
        CheckedInFile {
            path: PathBuf::from("robots/non-orthogonal.toml"),
            contents: robot_file("non_orthogonal_wrist", &RobotParams::non_orthogonal_wrist()),
        },
    ]
}
