//! Prints the log (CSV) that the example robot with heavier B links and friction would record
//! along a Fourier excitation, for trying `agile-wrist identify` without a wrist:
//!
//! ```text
//! cargo run --release -p agile-wrist-ident --example synthetic_log -- SEED SECONDS > log.csv
//! agile-wrist identify --data log.csv --out identified
//! ```
//!
//! 1 kHz, encoders quantised to 2^-17 rev, 0.01 N m of torque noise.

use std::f64::consts::PI;

use agile_wrist::RobotParams;
use agile_wrist_ident::log::to_csv;
use agile_wrist_ident::synthetic::{log, Fourier, Measurement};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seed: u64 = args.first().map_or(Ok(1), |s| s.parse())?;
    let duration: f64 = args.get(1).map_or(Ok(10.0), |s| s.parse())?;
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
    let plant = file.with_standard_vector(&theta);
    let measurement = Measurement {
        rate: 1000.0,
        duration,
        resolution: 2.0 * PI / (1u64 << 17) as f64,
        torque_noise: [0.01; 3],
        seed,
    };
    let trajectory = Fourier::random(seed, 2.0, 5, 0.35);
    print!("{}", to_csv(&log(&plant, &trajectory, &measurement)?));
    Ok(())
}
