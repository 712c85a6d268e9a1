//! `gravity_torques(r)`, the holding torques at rest (docs/model.md section 6, "At rest"),
//! against the nalgebra reference's complete inverse dynamics at w = e = 0 and against the
//! generated `inverse_dynamics_complete(r, 0, 0)`, at random regular orientations.

mod common;

use agile_wrist::generated::row_major;
use agile_wrist::reference::{self, DynamicModel};
use agile_wrist::validity::check;
use agile_wrist::{PlatformMotion, RobotParams};
use agile_wrist_generated as gen;
use common::Rng;

#[test]
fn gravity_torques_are_the_complete_inverse_dynamics_at_rest() {
    let params = RobotParams::agile_wrist();
    let mut rng = Rng::new(0x6A7_1717);
    let mut compared = 0;
    for _ in 0..2000 {
        let motion = PlatformMotion::from_euler(rng.triple(0.6), [0.0; 3], [0.0; 3]);
        let r = row_major(&motion.r);
        let held = gen::gravity_torques(&r);
        let full = gen::inverse_dynamics_complete(&r, &[0.0; 3], &[0.0; 3]);
        assert_eq!(held.validity, full.validity, "R {r:?}");
        assert_eq!(held.power, [0.0; 3], "R {r:?}");
        assert_eq!(held.omega10, [0.0; 3], "R {r:?}");
        if check(&held.validity).is_err() {
            continue;
        }
        let reference = reference::inverse_dynamics(&params, &motion, DynamicModel::Complete)
            .expect("the generated figures accept the state");
        let scale = reference.tau.amax().max(1e-3);
        for i in 0..3 {
            for (what, value) in [
                ("generated at rest", full.tau[i]),
                ("reference", reference.tau[i]),
            ] {
                assert!(
                    (held.tau[i] - value).abs() <= 1e-12 * scale,
                    "leg {i}: gravity_torques {} vs {what} {value}, R {r:?}",
                    held.tau[i]
                );
            }
        }
        compared += 1;
    }
    assert!(compared > 1500, "{compared} regular states");
}
