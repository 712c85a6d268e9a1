//! The checked-in files that are derived from the code: what they must contain, as pure
//! functions. The `freshness` test checks them; `cargo xtask regenerate` rewrites them.

use std::path::{Path, PathBuf};

use agile_wrist_codegen::{generate, generate_capi, Options, Precision, RobotParams};

/// The generated source of `agile-wrist-generated`, relative to the workspace root.
pub const GENERATED_SOURCE: &str = "generated/src/agile_wrist.rs";

/// The `f32` variant of the generated source (module `agile_wrist_generated::f32`, feature
/// `f32`), relative to the workspace root.
pub const GENERATED_F32_SOURCE: &str = "generated/src/agile_wrist_f32.rs";

/// The generated C ABI functions of `agile-wrist-capi` over `f64` (one per entry point),
/// relative to the workspace root; cbindgen reads them for [`CAPI_HEADER`].
pub const CAPI_F64_SOURCE: &str = "capi/src/f64.rs";

/// The same over `f32` (feature `f32`), read for [`CAPI_F32_HEADER`].
pub const CAPI_F32_SOURCE: &str = "capi/src/f32.rs";

/// What a generated C ABI module of `agile-wrist-capi` must contain, in `precision`.
pub fn capi_source(precision: Precision) -> String {
    generate_capi(&RobotParams::agile_wrist(), precision)
        .unwrap_or_else(|e| panic!("the example robot is valid: {e}"))
}

/// The C header of `agile-wrist-capi`, relative to the workspace root.
pub const CAPI_HEADER: &str = "capi/include/agile_wrist.h";

/// The command that rewrites every checked-in derived file.
pub const REGENERATE_COMMAND: &str = "UPDATE_EXPECT=1 cargo test -p xtask --test freshness";

/// The workspace root (the folder above this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from(".."), Path::to_path_buf)
}

/// What `generated/src/agile_wrist.rs` must contain: the no_std code of the example robot.
pub fn generated_source() -> String {
    generate(
        &RobotParams::agile_wrist(),
        &Options::generated_crate(Precision::F64),
    )
    .unwrap_or_else(|e| panic!("the example robot is valid: {e}"))
}

/// What `generated/src/agile_wrist_f32.rs` must contain: the same code in `f32`.
pub fn generated_f32_source() -> String {
    generate(
        &RobotParams::agile_wrist(),
        &Options::generated_crate(Precision::F32),
    )
    .unwrap_or_else(|e| panic!("the example robot is valid: {e}"))
}

/// The `f32` C header of `agile-wrist-capi` (feature `f32`), relative to the workspace root.
pub const CAPI_F32_HEADER: &str = "capi/include/agile_wrist_f32.h";

/// What `capi/include/agile_wrist.h` must contain: cbindgen's header of the status codes and
/// the `double` functions (`capi/src/status.rs`, `capi/src/f64.rs`), with the output types
/// read from the checked-in generated code (so it needs no `cargo metadata`), types prefixed
/// `aw_` like the C backend's (`aw_Dynamics`, `aw_Validity`).
///
/// # Panics
/// If cbindgen cannot parse the sources (a bug in the capi crate, caught by the freshness test).
pub fn capi_header() -> String {
    let config = capi_config(
        "AGILE_WRIST_H",
        &format!(
            "capi/src/status.rs, {CAPI_F64_SOURCE}, capi/src/atan2.rs, capi/src/decision.rs and \
             {GENERATED_SOURCE}"
        ),
        "/* agile-wrist-capi: C ABI over the generated code of the Agile Wrist example robot.\n \
         * R = a_P0 row-major (r[3 i + j] = R[i][j]); w [rad/s], e [rad/s^2] in T0 components;\n \
         * results in SI units, legs A, B, C, with the validity figures of docs/model.md\n \
         * section 12. Arrays are passed by address: double r[9]; aw_kinematics(&r, &w, &e,\n \
         * &out). Every function returns aw_STATUS_OK, or aw_STATUS_NULL_POINTER (writing\n \
         * nothing) when a pointer is null; non-null pointers must be valid and aligned.\n \
         * aw_validity_status(&out.validity) decides as the Rust runtime whether a result is\n \
         * valid, naming the leg (tolerances from agile_wrist_params::validity).\n \
         * The float functions are in agile_wrist_f32.h (feature f32, on by default).\n \
         * The C backend (agile-wrist codegen --lang c) names its code awm_ by default, so a\n \
         * program can include awm_model.h and this header and link both.\n \
         * Link libagile_wrist_capi.a (std build: also -lm -lpthread -ldl). */",
        "aw_",
        Vec::new(),
    );
    capi_bindings(
        config,
        &[
            "capi/src/status.rs",
            CAPI_F64_SOURCE,
            "capi/src/atan2.rs",
            "capi/src/decision.rs",
            GENERATED_SOURCE,
        ],
    )
}

/// What `capi/include/agile_wrist_f32.h` must contain: cbindgen's header of the `float`
/// functions (`capi/src/f32.rs`, feature `f32`) with the output types of the `f32` generated
/// code, prefixed `aw_f32_` (`aw_f32_Dynamics`) so that they do not collide with the `double`
/// ones; the status codes come from `agile_wrist.h`, which it includes.
///
/// # Panics
/// If cbindgen cannot parse the sources (a bug in the capi crate, caught by the freshness test).
pub fn capi_f32_header() -> String {
    let config = capi_config(
        "AGILE_WRIST_F32_H",
        &format!(
            "{CAPI_F32_SOURCE}, capi/src/atan2_f32.rs, capi/src/decision_f32.rs and \
             {GENERATED_F32_SOURCE}"
        ),
        "/* agile-wrist-capi, float functions (feature f32, on by default): the functions of\n \
         * agile_wrist.h over float, named aw_f32_<entry point>, with the output types\n \
         * aw_f32_Dynamics, ... (same fields as the double ones). Same conventions: R = a_P0\n \
         * row-major (r[3 i + j] = R[i][j]); w [rad/s], e [rad/s^2] in T0 components; results\n \
         * in SI units, legs A, B, C; arrays passed by address: float r[9];\n \
         * aw_f32_kinematics(&r, &w, &e, &out); aw_STATUS_OK, or aw_STATUS_NULL_POINTER\n \
         * (writing nothing) when a pointer is null. Accuracy against the double code:\n \
         * BENCHMARKS.md, \"f32 accuracy\". */",
        "aw_f32_",
        vec!["agile_wrist.h".into()],
    );
    let mut config = config;
    // The tolerances and status codes of the validity decision are the same in both
    // precisions: defined once, in agile_wrist.h, which this header includes.
    config.export.exclude.extend(
        [
            "LEG_SINGULARITY_TOLERANCE",
            "PARALLEL_SINGULARITY_TOLERANCE",
            "STATUS_UNREACHABLE_A",
            "STATUS_UNREACHABLE_B",
            "STATUS_UNREACHABLE_C",
            "STATUS_LEG_SINGULAR_A",
            "STATUS_LEG_SINGULAR_B",
            "STATUS_LEG_SINGULAR_C",
            "STATUS_PARALLEL_SINGULAR",
        ]
        .map(String::from),
    );
    capi_bindings(
        config,
        &[
            CAPI_F32_SOURCE,
            "capi/src/atan2_f32.rs",
            "capi/src/decision_f32.rs",
            GENERATED_F32_SOURCE,
        ],
    )
}

/// The cbindgen configuration shared by both C headers: C with C++ guards, documentation
/// kept, `<stdint.h>` and `includes` only, types prefixed `type_prefix`.
fn capi_config(
    include_guard: &str,
    sources: &str,
    header: &str,
    type_prefix: &str,
    includes: Vec<String>,
) -> cbindgen::Config {
    let mut config = cbindgen::Config {
        language: cbindgen::Language::C,
        include_guard: Some(include_guard.into()),
        cpp_compat: true,
        usize_is_size_t: true,
        autogen_warning: Some(format!(
            "/* @generated by cbindgen from {sources}; do not edit.\n * \
             Rebuilt by `{REGENERATE_COMMAND}`. */"
        )),
        header: Some(header.into()),
        documentation: true,
        sys_includes: vec!["stdint.h".into()],
        includes,
        no_includes: true,
        ..cbindgen::Config::default()
    };
    config.export.prefix = Some(type_prefix.into());
    // The lane count of the Rust batch modules is no part of the C ABI.
    config.export.exclude = vec!["LANES".into(), "Lanes".into()];
    config
}

/// cbindgen's header of exactly these files (relative to the workspace root). The files are
/// given one by one, not through `capi/src/lib.rs`, whose modules would bring in the types of
/// both precisions under the same names.
fn capi_bindings(config: cbindgen::Config, sources: &[&str]) -> String {
    let root = workspace_root();
    let mut builder = cbindgen::Builder::new().with_config(config);
    for source in sources {
        builder = builder.with_src(root.join(source));
    }
    let mut bytes = Vec::new();
    builder
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen: {e}"))
        .write(&mut bytes);
    String::from_utf8(bytes).unwrap_or_else(|e| panic!("cbindgen wrote non-UTF-8: {e}"))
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

/// One derived file and the function that makes its contents, called only when the file is
/// reached: the C headers are read by cbindgen from the checked-in generated code, so making
/// them after the generated sources are written (see [`derived`]) lets regeneration start from
/// generated code that does not even parse.
#[derive(Clone, Debug)]
pub struct Derived {
    /// Path relative to the workspace root.
    pub path: PathBuf,
    /// Makes the exact contents.
    pub make: fn() -> String,
}

impl Derived {
    fn new(path: &str, make: fn() -> String) -> Self {
        Self {
            path: PathBuf::from(path),
            make,
        }
    }
}

fn capi_f64_source() -> String {
    capi_source(Precision::F64)
}

fn capi_f32_source() -> String {
    capi_source(Precision::F32)
}

fn agile_wrist_robot_file() -> String {
    robot_file("agile_wrist", &RobotParams::agile_wrist())
}

fn non_orthogonal_robot_file() -> String {
    robot_file("non_orthogonal_wrist", &RobotParams::non_orthogonal_wrist())
}

/// Every derived file, in the order to write them: the generated sources before the C headers
/// that cbindgen reads from them.
pub fn derived() -> Vec<Derived> {
    vec![
        Derived::new(GENERATED_SOURCE, generated_source),
        Derived::new(GENERATED_F32_SOURCE, generated_f32_source),
        // Before the headers, which cbindgen writes from them as they are on disk.
        Derived::new(CAPI_F64_SOURCE, capi_f64_source),
        Derived::new(CAPI_F32_SOURCE, capi_f32_source),
        Derived::new(CAPI_HEADER, capi_header),
        Derived::new(CAPI_F32_HEADER, capi_f32_header),
        Derived::new("robots/agile-wrist.toml", agile_wrist_robot_file),
        Derived::new("robots/non-orthogonal.toml", non_orthogonal_robot_file),
    ]
}
