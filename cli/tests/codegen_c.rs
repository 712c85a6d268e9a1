//! `agile-wrist codegen --lang c` and `--precision`: the files are those of the generator, the
//! prefix is validated, and options that do not apply are refused with a message.

use std::fs;

use agile_wrist::RobotParams;
use agile_wrist_codegen::{generate, generate_c, COptions, CPrefix, Options, Precision};

mod support;

use support::{agile_wrist, text};

#[test]
fn codegen_lang_c_writes_the_header_and_source_of_the_generator() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("c");
    let out_text = out.to_str().expect("utf-8 path");
    let output = agile_wrist(&[
        "codegen",
        "--lang",
        "c",
        "--precision",
        "f32",
        "--prefix",
        "wr_",
        "--out",
        out_text,
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let options = COptions {
        precision: Precision::F32,
        prefix: CPrefix::new("wr_").expect("valid prefix"),
        ..COptions::default()
    };
    let (header, source) = generate_c(&RobotParams::agile_wrist(), &options).expect("valid robot");
    assert_eq!(
        fs::read_to_string(out.join("wr_model.h")).expect("header"),
        header
    );
    assert_eq!(
        fs::read_to_string(out.join("wr_model.c")).expect("source"),
        source
    );
    let stdout = text(&output.stdout);
    assert!(
        stdout.contains("wrote") && stdout.contains("wr_model.h"),
        "{stdout}"
    );
    // A second run changes nothing.
    let again = agile_wrist(&[
        "codegen",
        "--lang",
        "c",
        "--precision",
        "f32",
        "--prefix",
        "wr_",
        "--out",
        out_text,
    ]);
    assert!(
        text(&again.stdout).contains("unchanged"),
        "{}",
        text(&again.stdout)
    );
}

#[test]
fn codegen_precision_f32_prints_the_f32_rust_code() {
    let output = agile_wrist(&["codegen", "--precision", "f32", "--out", "-"]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let expected = generate(
        &RobotParams::agile_wrist(),
        &Options {
            precision: Precision::F32,
            ..Options::default()
        },
    )
    .expect("valid robot");
    assert!(output.stdout == expected.as_bytes());
}

#[test]
fn codegen_refuses_bad_prefixes_and_options_that_do_not_apply() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().to_str().expect("utf-8 path");
    let long_prefix = "p".repeat(241);
    for (args, expected) in [
        (
            vec!["codegen", "--lang", "c", "--prefix", "9a", "--out", out],
            "not the start of a C identifier",
        ),
        (
            vec!["codegen", "--lang", "c", "--prefix", "__a", "--out", out],
            "reserves",
        ),
        // `_Validity` and `_MODEL_H`: a leading underscore is reserved at file scope.
        (
            vec!["codegen", "--lang", "c", "--prefix", "_", "--out", out],
            "makes the C name `_real`, which C reserves",
        ),
        (
            vec![
                "codegen",
                "--lang",
                "c",
                "--prefix",
                &long_prefix,
                "--out",
                out,
            ],
            "prefix of 241 bytes is too long",
        ),
        (
            vec!["codegen", "--lang", "c", "--out", "-"],
            "give a folder",
        ),
        (
            vec!["codegen", "--lang", "c", "--math", "libm", "--out", out],
            "<math.h>",
        ),
        (vec!["codegen", "--prefix", "aw_", "--out", "-"], "--lang c"),
    ] {
        let output = agile_wrist(&args);
        let stderr = text(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    assert!(
        fs::read_dir(dir.path()).expect("list").next().is_none(),
        "nothing written"
    );
}

/// The names in a folder, sorted.
fn names(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn codegen_lang_c_replaces_header_and_source_together_or_not_at_all() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().to_str().expect("utf-8 path");
    // An f32 header from an earlier run, and a folder where the source must go.
    fs::write(dir.path().join("awm_model.h"), "old f32 header").expect("write");
    fs::create_dir(dir.path().join("awm_model.c")).expect("folder");
    let output = agile_wrist(&["codegen", "--lang", "c", "--out", out]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("awm_model.c") && stderr.contains("not a regular file"),
        "{stderr}"
    );
    assert!(
        fs::read_to_string(dir.path().join("awm_model.h")).expect("header") == "old f32 header",
        "the header was replaced although the source could not be"
    );
    assert_eq!(
        names(dir.path()),
        ["awm_model.c", "awm_model.h"],
        "no temporary file is left"
    );
    // Once the folder is gone, both are written; a run with the same options changes nothing,
    // and the new source of another precision replaces both.
    fs::remove_dir(dir.path().join("awm_model.c")).expect("remove");
    let output = agile_wrist(&["codegen", "--lang", "c", "--out", out]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let (header, source) =
        generate_c(&RobotParams::agile_wrist(), &COptions::default()).expect("valid robot");
    assert_eq!(
        fs::read_to_string(dir.path().join("awm_model.h")).expect("h"),
        header
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("awm_model.c")).expect("c"),
        source
    );
    let again = agile_wrist(&["codegen", "--lang", "c", "--out", out]);
    assert_eq!(
        text(&again.stdout).matches("unchanged").count(),
        2,
        "{}",
        text(&again.stdout)
    );
    assert_eq!(names(dir.path()), ["awm_model.c", "awm_model.h"]);
}

#[cfg(unix)]
#[test]
fn codegen_lang_c_into_a_device_says_it_is_not_a_folder() {
    let output = agile_wrist(&["codegen", "--lang", "c", "--out", "/dev/full"]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("/dev/full is not a folder") && !stderr.contains("File exists"),
        "{stderr}"
    );
}
