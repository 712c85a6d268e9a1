//! Whether the generated code of the example robot models a robot file: then the fast
//! generated tracker and base regressor serve it, otherwise the reference does.

use agile_wrist::RobotParams;

/// Whether `params` has the example robot's geometry, gravity and sign rates
/// ([`RobotParams::agile_wrist`]): everything that the regressor and the kinematics depend
/// on. Its inertial and actuator parameters (what identification estimates) may differ.
pub fn generated_models(params: &RobotParams) -> bool {
    let ex = RobotParams::agile_wrist();
    params.leg_azimuths == ex.leg_azimuths
        && params.theta_b == ex.theta_b
        && params.beta == ex.beta
        && params.gamma == ex.gamma
        && params.theta_p == ex.theta_p
        && params.delta_p == ex.delta_p
        && params.r == ex.r
        && params.modes == ex.modes
        && params.gravity == ex.gravity
        && params
            .actuators
            .iter()
            .zip(&ex.actuators)
            .all(|(a, b)| a.sign_rate == b.sign_rate)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_example_geometry_is_modelled_by_the_generated_code() {
        let mut p = RobotParams::agile_wrist();
        assert!(generated_models(&p));
        p.platform.mass = 3.0;
        p.actuators[1].viscous = 0.1;
        assert!(generated_models(&p));
        p.actuators[1].sign_rate = 0.02;
        assert!(!generated_models(&p));
        assert!(!generated_models(&RobotParams::non_orthogonal_wrist()));
    }
}
