//! `agile-wrist identify` as a user runs it: a synthetic log of a plant that differs from the
//! robot file, the outputs, the summary and the refusals of bad logs.

mod support;

use std::f64::consts::PI;
use std::path::Path;

use agile_wrist::RobotParams;
use agile_wrist_ident::log::{to_csv, Log};
use agile_wrist_ident::synthetic::{log, Fourier, Measurement};
use support::{agile_wrist, text};

/// The example robot with heavier B links and friction on every actuator.
fn plant() -> RobotParams {
    let file = RobotParams::agile_wrist();
    let mut theta = file.standard_vector();
    for x in &mut theta[9..18] {
        *x *= 1.1;
    }
    for i in 0..3 {
        theta[63 + 3 * i] = 2e-3;
        theta[64 + 3 * i] = 0.04;
        theta[65 + 3 * i] = 0.1;
    }
    file.with_standard_vector(&theta)
}

fn synthetic(seed: u64, duration: f64) -> Log {
    let measurement = Measurement {
        rate: 1000.0,
        duration,
        resolution: 2.0 * PI / (1u64 << 17) as f64,
        torque_noise: [0.01; 3],
        seed,
    };
    log(&plant(), &Fourier::random(seed, 2.0, 5, 0.35), &measurement).expect("reachable")
}

fn write(path: &Path, log: &Log) {
    std::fs::write(path, to_csv(log)).expect("write the log");
}

#[test]
fn identify_writes_the_parameters_and_the_plot_and_validates() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (data, check, out) = (
        dir.path().join("log.csv"),
        dir.path().join("log2.csv"),
        dir.path().join("out"),
    );
    write(&data, &synthetic(3, 4.0));
    write(&check, &synthetic(5, 3.0));
    let run = agile_wrist(&[
        "identify",
        "--data",
        data.to_str().expect("utf-8"),
        "--validate",
        check.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    let stdout = text(&run.stdout);
    assert!(run.status.success(), "{}\n{stdout}", text(&run.stderr));
    assert!(
        stdout.contains("condition number of the weighted base regressor"),
        "{stdout}"
    );
    assert!(
        stdout.contains("generated regressor, low-pass cut-off 25 Hz"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(out.join("parameters.csv")).expect("parameters.csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "name,estimate,std_dev,relative_std_dev");
    let names: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap_or(""))
        .collect();
    assert_eq!(names, agile_wrist_generated::BASE_PARAMETER_NAMES.to_vec());
    for l in &lines[1..] {
        let v: Vec<f64> = l
            .split(',')
            .skip(1)
            .map(|x| x.parse().expect("number"))
            .collect();
        assert!(v[1] > 0.0 && v[1].is_finite(), "{l}");
    }
    let svg = std::fs::read_to_string(out.join("fit.svg")).expect("fit.svg");
    assert!(svg.starts_with("<svg") && svg.contains("predicted"));
    let rms: f64 = stdout
        .lines()
        .find_map(|l| l.split("relative rms torque error ").nth(1))
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .expect("validation line");
    assert!(rms < 0.02, "{stdout}");
    // The physically consistent robot: a robot file the generator accepts, whose fit on the
    // log costs little against the unconstrained estimate's.
    let identified = agile_wrist::RobotParams::load(out.join("identified.toml"))
        .unwrap_or_else(|e| panic!("identified.toml: {e}\n{stdout}"));
    agile_wrist_codegen::generate(&identified, &agile_wrist_codegen::Options::default())
        .expect("the generator accepts the identified robot");
    let line = stdout
        .lines()
        .find(|l| l.starts_with("physically consistent parameters"))
        .unwrap_or_else(|| panic!("no consistency line in\n{stdout}"));
    let numbers: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let (held, free) = (numbers[numbers.len() - 2], numbers[numbers.len() - 1]);
    assert!(held >= free * 0.999 && held < free + 0.01, "{line}");
}

#[test]
fn bad_logs_are_refused_with_line_and_column_and_nothing_is_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let good = synthetic(7, 3.0);
    // t not increasing at the sample on line 102.
    let mut bad = good.clone();
    bad.t[100] = bad.t[99];
    // An encoder that jumps by 1 rad on line 502: tracking refuses it.
    let mut jump = good.clone();
    for k in 500..jump.len() {
        jump.phi10[k][1] += 1.0;
    }
    let cases = [
        (bad, "line 102, column t: t = 0.099 s does not increase"),
        (jump, "line 502, columns phi10_A,phi10_B,phi10_C"),
    ];
    for (k, (log, message)) in cases.into_iter().enumerate() {
        let data = dir.path().join(format!("bad{k}.csv"));
        write(&data, &log);
        let run = agile_wrist(&[
            "identify",
            "--data",
            data.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        let stderr = text(&run.stderr);
        assert!(!run.status.success());
        assert!(stderr.contains(message), "{stderr}");
        assert!(!out.exists(), "the output folder was created");
    }
    // Torques missing.
    let data = dir.path().join("short.csv");
    std::fs::write(
        &data,
        "t,phi10_A,phi10_B,phi10_C,tau_A,tau_B\n0,0,0,0,0,0\n",
    )
    .expect("write");
    let run = agile_wrist(&["identify", "--data", data.to_str().expect("utf-8")]);
    assert!(
        text(&run.stderr).contains("the log has no column tau_C"),
        "{}",
        text(&run.stderr)
    );
}

#[test]
fn explain_prints_the_regrouping() {
    let run = agile_wrist(&["identify", "--explain"]);
    let stdout = text(&run.stdout);
    assert!(run.status.success(), "{}", text(&run.stderr));
    assert!(
        stdout.starts_with("39 base parameters (of 72 standard"),
        "{stdout}"
    );
    assert!(stdout.contains("+ 1.000000 actuator_A.ia"), "{stdout}");
}
