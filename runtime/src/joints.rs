//! Joint-space results shared by the reference and the generated engines, legs A, B, C.

/// The nine joint angles \[rad\], each wrapped to (-pi, pi].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointAngles {
    /// Actuated angles phi10 \[rad\].
    pub phi10: [f64; 3],
    /// Elbow angles phi21 \[rad\].
    pub phi21: [f64; 3],
    /// Platform joint angles phi32 \[rad\].
    pub phi32: [f64; 3],
}

/// Angles, rates and accelerations of all nine joints.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointKinematics {
    /// Joint angles \[rad\].
    pub angles: JointAngles,
    /// Rates (omega10, omega21, omega32) per leg: `omega[k][leg]` \[rad/s\].
    pub omega: [[f64; 3]; 3],
    /// Accelerations (epsilon10, epsilon21, epsilon32): `epsilon[k][leg]` \[rad/s^2\].
    pub epsilon: [[f64; 3]; 3],
}
