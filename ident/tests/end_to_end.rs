//! End to end: a plant that differs from the robot file (per-leg links, rotor inertia,
//! viscous and Coulomb friction) follows a Fourier excitation sampled at 1 kHz; its log
//! (encoders quantised to 2^-17 rev, torque noise) is written as CSV, read back and
//! identified; the base parameters must be recovered within 3 standard deviations and the
//! torques of a second, different trajectory predicted to 2 % (1e-6 without noise and
//! quantisation).

use std::f64::consts::PI;

use agile_wrist::RobotParams;
use agile_wrist_ident::base::base_parameters;
use agile_wrist_ident::fit::{identify, validate, Identified};
use agile_wrist_ident::log::{read, to_csv, Log};
use agile_wrist_ident::synthetic::{log, Fourier, Measurement};

/// The plant: the example robot with each leg's links scaled differently (a scaled body stays
/// physical), a 0.2 kg point mass on the platform, and actuator terms.
fn plant() -> RobotParams {
    let file = RobotParams::agile_wrist();
    let mut theta = file.standard_vector();
    let scale = |theta: &mut Vec<f64>, body: usize, s: f64| {
        for x in &mut theta[9 * body..9 * body + 9] {
            *x *= s;
        }
    };
    for (leg, (sp, sd)) in [(1.0, 1.05), (1.12, 0.93), (0.9, 1.1)]
        .into_iter()
        .enumerate()
    {
        scale(&mut theta, leg, sp);
        scale(&mut theta, 3 + leg, sd);
    }
    // Point mass m at p on the platform: m p, and m (|p|^2 I - p p^T) about O.
    let (m, p) = (0.2, [0.03, -0.02, 0.05]);
    let pp: f64 = p.iter().map(|x| x * x).sum();
    for i in 0..3 {
        theta[54 + i] += m * p[i];
    }
    let j = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
    for (k, (a, b)) in j.into_iter().enumerate() {
        let delta = if a == b { pp } else { 0.0 };
        theta[57 + k] += m * (delta - p[a] * p[b]);
    }
    for (i, (ia, fv, fc)) in [(2e-3, 0.05, 0.08), (3e-3, 0.03, 0.12), (2.5e-3, 0.04, 0.1)]
        .into_iter()
        .enumerate()
    {
        theta[63 + 3 * i] = ia;
        theta[64 + 3 * i] = fv;
        theta[65 + 3 * i] = fc;
    }
    file.with_standard_vector(&theta)
}

fn measurement(noisy: bool, seed: u64) -> Measurement {
    Measurement {
        rate: 1000.0,
        duration: 10.0,
        resolution: if noisy {
            2.0 * PI / (1u64 << 17) as f64
        } else {
            0.0
        },
        torque_noise: if noisy {
            [0.01, 0.015, 0.008]
        } else {
            [0.0; 3]
        },
        seed,
    }
}

/// The excitation (period 2 s, 5 harmonics: up to 2.5 Hz) and a different validation motion.
fn trajectories() -> (Fourier, Fourier) {
    (
        Fourier::random(17, 2.0, 5, 0.35),
        Fourier::random(42, 2.5, 4, 0.3),
    )
}

/// Through the CSV text, as a log file would be.
fn through_csv(log: &Log) -> Log {
    read(to_csv(log).as_bytes()).expect("a synthetic log reads back")
}

fn run(noisy: bool) -> (Identified, Vec<f64>, f64) {
    let plant = plant();
    let (excitation, other) = trajectories();
    let fit_log =
        through_csv(&log(&plant, &excitation, &measurement(noisy, 1)).expect("reachable"));
    let check_log = through_csv(&log(&plant, &other, &measurement(noisy, 2)).expect("reachable"));
    let file = RobotParams::agile_wrist();
    let model = identify(&file, &fit_log, None).expect("identifies");
    let truth = base_parameters(&file)
        .expect("valid")
        .base_vector(&plant.standard_vector());
    let validation = validate(&model, &check_log).expect("validates");
    println!(
        "{} noise: condition {:.1}, residual rms {:?} N m, validation relative rms {:.3e} (per actuator {:?})",
        if noisy { "with" } else { "without" },
        model.fit.condition,
        model.fit.residual_rms,
        validation.relative_rms,
        validation.per_actuator
    );
    (model, truth, validation.relative_rms)
}

#[test]
fn noise_free_identification_recovers_the_plant_and_predicts_another_motion_to_1e_6() {
    let (model, truth, relative_rms) = run(false);
    assert_eq!(model.regressor.name(), "generated");
    // Errors relative to the largest base parameter (many are exactly 0).
    let largest = truth.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let (worst, j) = (0..truth.len())
        .map(|j| ((model.fit.estimate[j] - truth[j]).abs() / largest, j))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
    println!(
        "worst error {worst:.3e} of the largest base parameter ({})",
        model.fit.names[j]
    );
    assert!(worst < 1e-5, "{} off by {worst:e}", model.fit.names[j]);
    assert!(
        relative_rms < 1e-6,
        "validation relative rms {relative_rms:e}"
    );
}

#[test]
fn noisy_identification_recovers_every_base_parameter_within_3_sigma_and_predicts_to_2_percent() {
    let (model, truth, relative_rms) = run(true);
    let z: Vec<f64> = (0..truth.len())
        .map(|j| (model.fit.estimate[j] - truth[j]) / model.fit.std_dev[j])
        .collect();
    let within = z.iter().filter(|z| z.abs() <= 3.0).count();
    let (worst, j) = z
        .iter()
        .enumerate()
        .map(|(j, z)| (z.abs(), j))
        .fold((0.0, 0), |a, b| if b.0 > a.0 { b } else { a });
    for j in 0..truth.len() {
        println!(
            "{:<18} true {:+.6e} estimate {:+.6e} std {:.2e} ({:+.2} sigma)",
            model.fit.names[j], truth[j], model.fit.estimate[j], model.fit.std_dev[j], z[j]
        );
    }
    println!(
        "{within} of {} within 3 sigma; worst {worst:.2} sigma ({})",
        truth.len(),
        model.fit.names[j]
    );
    assert_eq!(
        within,
        truth.len(),
        "worst {worst} sigma at {}",
        model.fit.names[j]
    );
    assert!(
        relative_rms < 0.02,
        "validation relative rms {relative_rms:e}"
    );
}

/// Any robot: the non-orthogonal wrist (no generated code) goes through the reference
/// tracker and regressor, and is exact without noise too.
#[test]
fn another_robot_is_identified_through_the_reference() {
    let file = RobotParams::non_orthogonal_wrist();
    let mut theta = file.standard_vector();
    for x in &mut theta[18..27] {
        *x *= 1.2;
    }
    for i in 0..3 {
        theta[63 + 3 * i] = 1e-3;
        theta[64 + 3 * i] = 0.02;
        theta[65 + 3 * i] = 0.05;
    }
    let plant = file.with_standard_vector(&theta);
    let exact = Measurement {
        duration: 2.7,
        ..measurement(false, 0)
    };
    let fit_log = log(&plant, &Fourier::random(3, 2.0, 5, 0.3), &exact).expect("reachable");
    let check_log = log(&plant, &Fourier::random(4, 1.5, 4, 0.3), &exact).expect("reachable");
    let model = identify(&file, &fit_log, None).expect("identifies");
    assert_eq!(model.regressor.name(), "reference");
    let truth = base_parameters(&file)
        .expect("valid")
        .base_vector(&plant.standard_vector());
    let largest = truth.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = (0..truth.len())
        .map(|j| (model.fit.estimate[j] - truth[j]).abs() / largest)
        .fold(0.0_f64, f64::max);
    let relative_rms = validate(&model, &check_log)
        .expect("validates")
        .relative_rms;
    println!(
        "non-orthogonal wrist: {} base parameters, condition {:.1}, worst error {worst:.3e} of the largest, validation {relative_rms:.3e}",
        truth.len(),
        model.fit.condition
    );
    assert!(
        worst < 1e-5 && relative_rms < 1e-6,
        "{worst:e} {relative_rms:e}"
    );
}
