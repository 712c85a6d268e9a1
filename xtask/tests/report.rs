//! `cargo xtask report`, run as a developer would: without saved estimates it names the command to
//! run and exits with code 1 (no panic); with a criterion folder it writes the markdown report.

use std::fs;
use std::path::Path;

use std::process::{Command, Output};

use xtask::report::inputs::f32_accuracy::{to_tsv, F32Accuracy, F32Errors};

/// Runs the built `xtask` binary with `args`.
fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("run xtask")
}

/// Bytes of stdout or stderr as text.
fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A fresh temporary folder, removed when dropped.
fn temp_dir(_name: &str) -> tempfile::TempDir {
    tempfile::tempdir().expect("create a temporary folder")
}

/// Writes `<dir>/<group>/<id>/new/estimates.json` as criterion 0.8 does, mean `mean` ns.
fn write_estimates(dir: &Path, group: &str, id: &str, mean: f64) {
    let folder = dir.join(group).join(id).join("new");
    fs::create_dir_all(&folder).expect("create estimates folder");
    let json = format!(
        r#"{{"mean":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{lo},"upper_bound":{hi}}},"point_estimate":{mean},"standard_error":0.5}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{lo},"upper_bound":{hi}}},"point_estimate":{mean},"standard_error":0.2}},"median_abs_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":0.1,"upper_bound":0.5}},"point_estimate":0.3,"standard_error":0.1}},"slope":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{lo},"upper_bound":{hi}}},"point_estimate":{mean},"standard_error":0.4}},"std_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0}},"point_estimate":2.0,"standard_error":0.5}}}}"#,
        lo = mean - 1.0,
        hi = mean + 1.0,
    );
    fs::write(folder.join("estimates.json"), json).expect("write estimates");
}

/// A criterion folder with every benchmark the report reads: the entry points of the
/// generator's list (the ones the assertions read with the numbers given here, every other
/// with a time from its operation count and no reference timing, as the bench writes for an
/// entry point the reference does not have).
fn write_fixture(dir: &Path) {
    let given = [
        ("inverse_kinematics", 50.0, 950.0),
        ("kinematics", 180.0, 1430.0),
        ("inverse_dynamics_complete", 90.0, 1890.0),
        ("inverse_dynamics_simplified", 57.0, 1870.0),
        ("jacobian", 205.0, 1950.0),
        ("mass_matrix_complete", 93.0, 1560.0),
    ];
    let entries =
        agile_wrist_codegen::entry_points(&agile_wrist_codegen::RobotParams::agile_wrist())
            .expect("the example robot is valid");
    for e in &entries {
        match given.iter().find(|(name, _, _)| *name == e.name) {
            Some(&(group, generated, reference)) => {
                write_estimates(dir, group, "generated", generated);
                write_estimates(dir, group, "reference", reference);
            }
            None => write_estimates(dir, &e.name, "generated", e.ops.arithmetic() as f64 / 7.0),
        }
    }
    write_estimates(dir, "example_motion", "generated", 88.0);
    write_estimates(dir, "example_motion", "reference", 1800.0);
    write_estimates(dir, "wrapper_overhead", "raw", 90.0);
    write_estimates(dir, "wrapper_overhead", "wrapper", 120.0);
    for (entry, f64_ns, f32_ns) in [
        ("inverse_kinematics", 160.0, 150.0),
        ("kinematics", 290.0, 260.0),
        ("inverse_dynamics_complete", 90.0, 72.0),
        ("inverse_dynamics_simplified", 57.0, 50.0),
    ] {
        let group = format!("precision_{entry}");
        write_estimates(dir, &group, "f64", f64_ns);
        write_estimates(dir, &group, "f32", f32_ns);
    }
    for (group, branch_free, platform) in [("atan2_f64", 4.0, 10.0), ("atan2_f32", 3.0, 8.0)] {
        write_estimates(dir, group, "branch_free", branch_free);
        write_estimates(dir, group, "platform", platform);
    }
    // The batch bench (its optional `par` ids left out).
    for group in [
        "batch_inverse_dynamics_complete_f64",
        "batch_inverse_dynamics_complete_f32",
        "batch_kinematics_f64",
    ] {
        for (id, ns) in [
            ("scalar", 90.0),
            ("batch", 40.0),
            ("batch_sse2", 45.0),
            ("batch_portable", 88.0),
        ] {
            write_estimates(dir, group, id, ns);
        }
    }
}

#[test]
fn report_without_estimates_names_the_bench_command_and_fails() {
    let dir = temp_dir("empty");
    let out = dir.path().join("BENCHMARKS.md");
    let criterion = dir.path().join("criterion");
    fs::create_dir_all(&criterion).expect("create empty criterion folder");
    let output = xtask(&[
        "report",
        "--criterion-dir",
        criterion.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for expected in [
        "no saved criterion estimates",
        "inverse_dynamics_complete/generated",
        "`cargo bench -p agile-wrist --bench entry_points`",
        "`cargo bench -p agile-wrist --bench example_motion`",
        "`cargo bench -p agile-wrist --bench wrapper_overhead`",
    ] {
        assert!(
            stderr.contains(expected),
            "missing {expected:?} in {stderr}"
        );
    }
    assert!(!out.exists(), "a report was written without estimates");
}

#[test]
fn report_with_some_estimates_missing_names_only_their_bench() {
    let dir = temp_dir("partial");
    write_fixture(dir.path());
    fs::remove_dir_all(dir.path().join("wrapper_overhead")).expect("remove one group");
    let output = xtask(&[
        "report",
        "--criterion-dir",
        dir.path().to_str().expect("utf-8 path"),
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    assert!(
        stderr.contains("`cargo bench -p agile-wrist --bench wrapper_overhead`"),
        "{stderr}"
    );
    assert!(!stderr.contains("--bench entry_points"), "{stderr}");
}

#[test]
fn report_from_fixture_estimates_writes_the_table_and_targets() {
    let dir = temp_dir("fixture");
    let criterion = dir.path().join("criterion");
    write_fixture(&criterion);
    let fixed_cost = dir.path().join("fixed-cost.tsv");
    fs::write(
        &fixed_cost,
        "# valgrind: valgrind-3.19.0\n\
         entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n\
         inverse_dynamics_complete\thome\t1115\t0\t1115\thome pose, at rest\n\
         inverse_dynamics_complete\ttilted\t1115\t0\t1115\ttilted pose\n\
         atan2\thome\t99\t0\t99\thome pose, at rest\n\
         atan2\ttilted\t99\t0\t99\ttilted pose\n\
         atan2_platform\thome\t5\t52\t57\thome pose, at rest\n\
         atan2_platform\ttilted\t5\t137\t142\ttilted pose\n",
    )
    .expect("write fixed-cost table");
    // The f32 accuracy as the probe writes it (through the same writer).
    let f32_accuracy = dir.path().join("f32-accuracy.tsv");
    let errors = |states, x: f64| F32Errors {
        states,
        angle_abs: x,
        rate_rel: 2.0 * x,
        tau_complete_rel: 3.0 * x,
        tau_simplified_rel: 4.0 * x,
    };
    let measured = F32Accuracy {
        example: errors(1000, 2.4e-7),
        random: errors(10_000, 3.0e-7),
        tail: errors(10_000_000, 3.7e-7),
        bounds: [1.5e-6, 1e-5, 6e-5, 6e-5],
    };
    fs::write(&f32_accuracy, to_tsv(&measured)).expect("write f32 table");
    let out = dir.path().join("BENCHMARKS.md");
    let no_peer = dir.path().join("no-casadi-peer.tsv");
    let output = xtask(&[
        "report",
        "--criterion-dir",
        criterion.to_str().expect("utf-8 path"),
        "--fixed-cost",
        fixed_cost.to_str().expect("utf-8 path"),
        "--casadi-peer",
        no_peer.to_str().expect("utf-8 path"),
        "--f32-accuracy",
        f32_accuracy.to_str().expect("utf-8 path"),
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    let stdout = text(&output.stdout);
    assert!(output.status.success(), "stderr: {}", text(&output.stderr));
    assert!(stdout.contains("wrote "), "{stdout}");
    assert!(stdout.contains("targets met:"), "{stdout}");
    let md = fs::read_to_string(&out).expect("report written");
    for expected in [
        "# Benchmarks",
        "cargo bench",
        "scripts/fixed-cost.sh",
        "cargo xtask report --out BENCHMARKS.md",
        "| entry point | add/sub | mul | div | neg | arithmetic | sqrt | atan2 | generated [ns/call]",
        "| (a) speed-up, complete inverse dynamics | generated at least 20x faster than the reference | 21.0x | yes |",
        "| (d) time per call, complete | under 150 ns | 90.0 ns | yes |",
        // No CasADi table in the test's folder: the peers section says how to measure it.
        "Run `scripts/casadi-peer.sh`",
        "| `inverse_dynamics_complete` | 2 | 1115 | yes | 0 |",
        "logical CPUs",
        "rustc",
        "| `inverse_dynamics_complete` | 90.0 | 72.0 | 1.25x |",
        // The atan2 section: times, their ratio and the instruction counts.
        "| f64 | 4.0 | 10.0 | 2.50x |",
        "branch-free 99, platform 57 to 142",
        "and calls nothing in libm",
        // The f32 table, rendered from the probe's file.
        "| example motion | 1000 | 2.4e-7 | 4.8e-7 | 7.2e-7 | 9.6e-7 |",
        "| - | 1.5e-6 | 1.0e-5 | 6.0e-5 | 6.0e-5 |",
    ] {
        assert!(md.contains(expected), "missing {expected:?} in\n{md}");
    }
    // The complete entry point's row carries the generated and reference times, the speed-up
    // and the wrapper overhead (120 - 90 ns).
    let row = md
        .lines()
        .find(|l| l.starts_with("| `inverse_dynamics_complete` |") && l.contains("x |"))
        .unwrap_or_else(|| panic!("no row for the complete model in\n{md}"));
    for cell in ["| 90.0 |", "| 1890.0 |", "| 21.0x |", "| +30.0 |"] {
        assert!(row.contains(cell), "missing {cell:?} in {row}");
    }
}

#[test]
fn report_without_fixed_cost_table_says_how_to_make_it() {
    let dir = temp_dir("no-fixed-cost");
    write_fixture(dir.path());
    let missing = dir.path().join("no-such.tsv");
    let output = xtask(&[
        "report",
        "--criterion-dir",
        dir.path().to_str().expect("utf-8 path"),
        "--fixed-cost",
        missing.to_str().expect("utf-8 path"),
        "--f32-accuracy",
        missing.to_str().expect("utf-8 path"),
    ]);
    assert!(output.status.success(), "stderr: {}", text(&output.stderr));
    let md = text(&output.stdout);
    assert!(md.contains("Run `scripts/fixed-cost.sh`"), "{md}");
    assert!(
        md.contains("Run `cargo run --release -p agile-wrist-probes --bin f32-accuracy`"),
        "{md}"
    );
}

/// An f32 table that the probe did not write (a row missing) fails the report, naming the
/// file and the set, instead of rendering a partial section.
#[test]
fn report_refuses_an_invalid_f32_table_naming_it() {
    let dir = temp_dir("bad-f32");
    write_fixture(dir.path());
    let table = dir.path().join("f32-accuracy.tsv");
    fs::write(
        &table,
        "set\tstates\tangle_abs\trate_rel\ttau_complete_rel\ttau_simplified_rel\n\
         example\t1000\t1e-7\t1e-7\t1e-7\t1e-7\n",
    )
    .expect("write table");
    let output = xtask(&[
        "report",
        "--criterion-dir",
        dir.path().to_str().expect("utf-8 path"),
        "--f32-accuracy",
        table.to_str().expect("utf-8 path"),
    ]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("f32-accuracy.tsv") && stderr.contains("no row for set `random`"),
        "{stderr}"
    );
}

/// The peer table is read up to 1 MiB: an endless file is refused, not read into memory, and
/// a table that is valid apart from one line is refused naming that line.
#[test]
fn peers_refuse_an_endless_or_invalid_table_naming_the_problem() {
    let output = xtask(&["peers", "--casadi-peer", "/dev/zero"]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot read /dev/zero: the file is larger than 1048576 bytes"),
        "{stderr}"
    );
    let dir = temp_dir("peers");
    let table = dir.path().join("peer.tsv");
    fs::write(
        &table,
        "# casadi: 3.8.2\n\
         implementation\tmodel\tns_per_call\tarithmetic\tinstructions\ttrig\tsqrt\tmax_rel_error\n\
         casadi\tcomplete\t378.92\t1518\t1608\t18\t0\t3.73e-15\n\
         rust\tcomplete\t1e-320\t616\t-\t0\t3\t4.69e-15\n",
    )
    .expect("write table");
    let output = xtask(&["peers", "--casadi-peer", table.to_str().expect("utf-8")]);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("peer.tsv: casadi-peer table, line 4: time per call 1e-320 ns"),
        "{stderr}"
    );
}
