//! A `#![no_std]` consumer of `agile-wrist-generated` without its `std` feature, as firmware
//! uses it. Built alone (`cargo build -p no-std-consumer`, and for
//! `--target thumbv7em-none-eabihf` in `.ci/run`), it proves that the generated crate needs
//! nothing from std; inside the whole workspace cargo unifies features and may turn `std` on.
#![no_std]
#![forbid(unsafe_code)]

use agile_wrist_generated as gen;

/// Torques \[N m\] of the complete model, or `None` when a validity figure says the state is
/// unreachable or singular (the thresholds of docs/model.md section 12).
pub fn torques(r: &[f64; 9], w: &[f64; 3], e: &[f64; 3]) -> Option<[f64; 3]> {
    let d = gen::inverse_dynamics_complete(r, w, e);
    let v = d.validity;
    let reachable = v.reach.iter().all(|&m| m >= 0.0);
    let regular = v.det_z.iter().all(|z| z.abs() >= 1e-7)
        && (v.det_k * v.det_z[0] * v.det_z[1] * v.det_z[2]).abs() >= 1e-7;
    (reachable && regular && d.tau.iter().all(|t| t.is_finite())).then_some(d.tau)
}

/// The same in `f32` (`agile_wrist_generated::f32`), for a single-precision FPU.
pub fn torques_f32(r: &[f32; 9], w: &[f32; 3], e: &[f32; 3]) -> [f32; 3] {
    gen::f32::inverse_dynamics_complete(r, w, e).tau
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn home_pose_at_rest_gives_finite_torques_in_both_precisions() {
        let r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let tau = torques(&r, &[0.0; 3], &[0.0; 3]).expect("home pose is regular");
        let single = torques_f32(&r.map(|x| x as f32), &[0.0; 3], &[0.0; 3]);
        for i in 0..3 {
            assert!((f64::from(single[i]) - tau[i]).abs() <= 1e-5 * (1.0 + tau[i].abs()));
        }
    }
}
