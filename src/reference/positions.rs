//! Inverse kinematics: the nine joint angles from the platform orientation (SPEC section 4).

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::RobotParams;

/// Position of one leg: joint angles [rad], wrapped to (-pi, pi], and its rotation matrices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPosition {
    /// Actuated angle phi10 [rad].
    pub phi10: f64,
    /// Elbow angle phi21 [rad].
    pub phi21: f64,
    /// Platform joint angle phi32 [rad].
    pub phi32: f64,
    /// a_10: T0 -> T1.
    pub a_10: Matrix3<f64>,
    /// a_21: T1 -> T2.
    pub a_21: Matrix3<f64>,
    /// a_32: T2 -> T3.
    pub a_32: Matrix3<f64>,
    /// a_20 = a_21 a_10: T0 -> T2.
    pub a_20: Matrix3<f64>,
    /// a_30 = a_32 a_20: T0 -> T3.
    pub a_30: Matrix3<f64>,
    /// a_3P: T_P -> T3 (constant, fixed in the platform).
    pub a_3p: Matrix3<f64>,
    /// Reach margin rho^2 - D^2 (negative when unreachable).
    pub reach: f64,
}

impl LegPosition {
    /// Joint axes z1, z2, z3 in T0 components (rows 3 of a_10, a_20, a_30).
    pub fn axes(&self) -> [Vector3<f64>; 3] {
        [
            self.a_10.row(2).transpose(),
            self.a_20.row(2).transpose(),
            self.a_30.row(2).transpose(),
        ]
    }
}

/// Inverse kinematics of the three legs, in the order A, B, C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Positions {
    /// One entry per leg.
    pub legs: [LegPosition; 3],
}

/// Solves the inverse position problem for platform orientation `r` = a_P0.
pub fn inverse_kinematics(params: &RobotParams, r: &Matrix3<f64>) -> Result<Positions, ModelError> {
    let _ = (params, r);
    todo!()
}
