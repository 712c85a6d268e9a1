//! `agile-wrist excite` with a small budget: the written trajectory reads back as a motion
//! file, is reachable with the margins and within the limits at every sample (checked by the
//! reference, not by the generated code that designed it), starts and ends at rest, and the
//! condition number printed is the one an independent recomputation (reference regressor,
//! SVD) finds on the written samples.

use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_cli::cli::{run, Cli};
use agile_wrist_cli::motion_file;
use agile_wrist_ident::excite::ExcitationSpec;
use clap::Parser;
use nalgebra::DMatrix;

#[test]
fn the_written_excitation_is_feasible_and_its_condition_number_is_reproduced() {
    let dir = tempfile::tempdir().expect("temporary folder");
    let out = dir.path().join("excite");
    let (max_tilt, max_rate, max_accel, min_inv_cond) = (25.0_f64, 2.5, 25.0, 0.35);
    let args = [
        "agile-wrist".to_string(),
        "excite".into(),
        "--out".into(),
        out.display().to_string(),
        "--duration".into(),
        "2".into(),
        "--harmonics".into(),
        "3".into(),
        "--iterations".into(),
        "40".into(),
        "--max-tilt".into(),
        max_tilt.to_string(),
        "--max-rate".into(),
        max_rate.to_string(),
        "--max-accel".into(),
        max_accel.to_string(),
        "--min-inv-cond".into(),
        min_inv_cond.to_string(),
    ];
    let cli = Cli::try_parse_from(args).expect("arguments");
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    run(&cli, &mut stdout, &mut stderr).expect("excite runs");
    let report = String::from_utf8(stdout).expect("utf-8");
    println!("{report}");
    let printed: f64 = report
        .split("(1 kHz): ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .expect("the report prints the condition number");
    assert!(out.join("excitation.svg").exists());

    let text = std::fs::read_to_string(out.join("excitation.csv")).expect("csv");
    let samples = motion_file::parse(&text).expect("reads back as a motion file");
    assert_eq!(samples.len(), 2001, "2 s at 1 kHz, both ends");
    let phi10: Vec<[f64; 3]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            [v[11], v[12], v[13]]
        })
        .collect();

    let params = RobotParams::agile_wrist();
    let defaults = ExcitationSpec::default();
    let columns = agile_wrist_ident::base::base_parameters(&params)
        .expect("valid")
        .columns;
    let nb = columns.len();
    let mut w = DMatrix::zeros(3 * samples.len(), nb);
    for (s, sample) in samples.iter().enumerate() {
        let motion = PlatformMotion::from_attitude(
            &sample.q,
            sample.w.expect("rates written"),
            sample.e.expect("accelerations written"),
        );
        let kin = agile_wrist::reference::kinematics(&params, &motion)
            .unwrap_or_else(|e| panic!("t = {}: {e}", sample.t));
        let map = agile_wrist::reference::jacobian(&params, &motion.r).expect("jacobian");
        let tilt = motion.r[(2, 2)].acos().to_degrees();
        assert!(tilt <= max_tilt, "t = {}: tilt {tilt}", sample.t);
        assert!(
            map.inverse_condition >= min_inv_cond,
            "t = {}: {}",
            sample.t,
            map.inverse_condition
        );
        for (i, leg) in kin.legs.iter().enumerate() {
            assert!(
                kin.positions.legs[i].reach >= defaults.min_reach,
                "t = {}",
                sample.t
            );
            assert!(leg.det_z.abs() >= defaults.min_det_z, "t = {}", sample.t);
            assert!(
                leg.omega[0].abs() <= max_rate,
                "t = {}: rate {}",
                sample.t,
                leg.omega[0]
            );
            assert!(
                leg.epsilon[0].abs() <= max_accel,
                "t = {}: {}",
                sample.t,
                leg.epsilon[0]
            );
            let d = (kin.positions.legs[i].phi10 - phi10[s][i]).abs();
            assert!(d < 1e-12, "t = {}: phi10 of leg {i} off by {d}", sample.t);
        }
        let y = agile_wrist::reference::regressor(&params, &motion).expect("regressor");
        for i in 0..3 {
            for (j, &c) in columns.iter().enumerate() {
                w[(3 * s + i, j)] = y[(i, c)];
            }
        }
    }
    for end in [&samples[0], &samples[samples.len() - 1]] {
        let (rate, acceleration) = (end.w.expect("w").amax(), end.e.expect("e").amax());
        assert!(
            rate < 1e-12 && acceleration < 1e-10,
            "t = {}: not at rest",
            end.t
        );
    }
    for mut column in w.column_iter_mut() {
        let norm = column.norm();
        column /= norm;
    }
    let s = w.singular_values();
    let recomputed = s.max() / s.min();
    println!("printed {printed}, recomputed {recomputed}");
    assert!(
        (printed - recomputed).abs() <= 5e-4 + 1e-9 * recomputed,
        "printed {printed}, recomputed {recomputed}"
    );
}
