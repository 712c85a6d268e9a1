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
    let (header, source) = generate_c(&RobotParams::agile_wrist(), &options);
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
    );
    assert!(output.stdout == expected.as_bytes());
}

#[test]
fn codegen_refuses_bad_prefixes_and_options_that_do_not_apply() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().to_str().expect("utf-8 path");
    for (args, expected) in [
        (
            vec!["codegen", "--lang", "c", "--prefix", "9a", "--out", out],
            "not the start of a C identifier",
        ),
        (
            vec!["codegen", "--lang", "c", "--prefix", "__a", "--out", out],
            "reserves",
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
