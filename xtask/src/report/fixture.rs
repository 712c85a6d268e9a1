//! The data of the report's unit tests: a complete set of inputs with known figures.

use std::path::PathBuf;

use agile_wrist_codegen::{EntryPoint, OpCounts};

use crate::report::inputs::estimates::*;
use crate::report::inputs::f32_accuracy::{F32Accuracy, F32Errors};
use crate::report::inputs::machine::Machine;
use crate::report::{ReportData, COMPLETE, SIMPLIFIED};

/// An estimates.json as criterion 0.8 writes it (shortened: the fields it has and we read).
pub fn estimates_json(mean: f64, median: f64) -> String {
    format!(
        r#"{{"mean":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{},"upper_bound":{}}},"point_estimate":{mean},"standard_error":0.5}},"median":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":{median},"upper_bound":{median}}},"point_estimate":{median},"standard_error":0.1}},"median_abs_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":0.1,"upper_bound":0.3}},"point_estimate":0.2,"standard_error":0.05}},"slope":null,"std_dev":{{"confidence_interval":{{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":2.0}},"point_estimate":1.5,"standard_error":0.2}}}}"#,
        mean - 1.0,
        mean + 1.0
    )
}

pub fn ops(
    add_sub: usize,
    mul: usize,
    div: usize,
    neg: usize,
    sqrt: usize,
    atan2: usize,
) -> OpCounts {
    OpCounts {
        add_sub,
        mul,
        div,
        neg,
        sqrt,
        atan2,
    }
}

pub fn entry(name: &str, o: OpCounts) -> EntryPoint {
    EntryPoint {
        name: name.to_string(),
        ops: o,
    }
}

pub fn estimate(mean: f64) -> Estimate {
    Estimate {
        mean,
        mean_lower: mean - 1.0,
        mean_upper: mean + 1.0,
        median: mean,
    }
}

/// A fixture: complete 638 arithmetic (232 + 396 + 7 + 3), simplified 397, 90 ns generated
/// against 1,890 ns reference (21x).
pub fn fixture() -> ReportData {
    let mut timings = Timings::default();
    for (group, generated, reference) in [
        ("inverse_kinematics", 50.0, 950.0),
        ("kinematics", 180.0, 1430.0),
        (COMPLETE, 90.0, 1890.0),
        (SIMPLIFIED, 57.0, 1870.0),
        (EXAMPLE_MOTION, 88.0, 1800.0),
    ] {
        timings.insert(group, "generated", estimate(generated));
        timings.insert(group, "reference", estimate(reference));
    }
    timings.insert(WRAPPER_OVERHEAD, "raw", estimate(90.0));
    timings.insert(WRAPPER_OVERHEAD, "wrapper", estimate(120.0));
    for name in PRECISION_ENTRY_POINTS {
        timings.insert(&precision_group(name), "f64", estimate(100.0));
        timings.insert(&precision_group(name), "f32", estimate(80.0));
    }
    ReportData {
        robot: "Agile Wrist".into(),
        entry_points: vec![
            entry("inverse_kinematics", ops(76, 127, 3, 9, 3, 9)),
            entry("kinematics", ops(179, 298, 6, 9, 3, 9)),
            entry(COMPLETE, ops(232, 396, 7, 3, 3, 0)),
            entry(SIMPLIFIED, ops(144, 243, 7, 3, 3, 0)),
        ],
        timings,
        machine: Machine {
            cpu: "Test CPU".into(),
            logical_cpus: 2,
            os: "linux x86_64".into(),
        },
        crate_version: "0.1.0".into(),
        rustc: "rustc 1.95.0".into(),
        measured: Some("2026-01-02 03:04 UTC".into()),
        written: "2026-01-02 03:05 UTC".into(),
        fixed_cost: Err(PathBuf::from("target/fixed-cost.tsv")),
        generated_up_to_date: true,
        generated_fingerprint: "0123456789abcdef".into(),
        cost_facts: Err(PathBuf::from("target/cost-facts.tsv")),
        casadi_peer: Err(PathBuf::from("target/casadi-peer.tsv")),
        f32_accuracy: Ok(F32Accuracy {
            example: F32Errors {
                states: 1000,
                angle_abs: 3.1e-7,
                rate_rel: 1.2e-6,
                tau_complete_rel: 5.5e-7,
                tau_simplified_rel: 3.6e-7,
            },
            random: F32Errors {
                states: 10000,
                angle_abs: 3.4e-7,
                rate_rel: 5.8e-7,
                tau_complete_rel: 1.7e-6,
                tau_simplified_rel: 2.5e-6,
            },
            tail: F32Errors {
                states: 10_000_000,
                angle_abs: 3.66e-7,
                rate_rel: 4.89e-6,
                tau_complete_rel: 2.93e-5,
                tau_simplified_rel: 1.99e-5,
            },
            bounds: [1.5e-6, 1e-5, 6e-5, 6e-5],
        }),
    }
}

pub const FIXED_COST: &str = "# valgrind: valgrind-3.19.0\n# date: 2026-01-02\n\
    entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n\
    inverse_kinematics\thome\t450\t1200\t1650\thome pose\n\
    inverse_kinematics\ttilted\t450\t1283\t1733\ttilted pose\n\
    inverse_dynamics_complete\thome\t1500\t0\t1500\thome pose\n\
    inverse_dynamics_complete\ttilted\t1500\t0\t1500\ttilted pose\n";
/// An estimates.json with the given mean, interval of the mean and median.
pub fn estimates_with(mean: f64, lower: f64, upper: f64, median: f64) -> String {
    serde_json::json!({
        "mean": {
            "confidence_interval": {"confidence_level": 0.95, "lower_bound": lower, "upper_bound": upper},
            "point_estimate": mean,
            "standard_error": 0.5
        },
        "median": {"point_estimate": median}
    })
    .to_string()
}
