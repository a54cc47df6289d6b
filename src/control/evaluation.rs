//! What the controller reads of the robot at one control step: the kinematic quantities
//! its tasks are built from, as plain matrices in world axes. The experiment fills it from
//! the state the simulator reports (`experiment::RobotKinematics`); a real robot's state
//! estimator would fill it the same way.

use nalgebra::{Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3};

/// What one evaluation gives the controller (Jacobians with all 6 + n columns, world axes).
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Foot contact points (wheel centres), world.
    pub feet: Vec<Vector3<f64>>,
    /// Point Jacobians (6 x (6 + n), linear rows first) of the foot contact points.
    pub foot_jacobians: Vec<Matrix6xX<f64>>,
    /// Foot link orientations, world.
    pub foot_rotations: Vec<UnitQuaternion<f64>>,
    /// Hand positions, world, in the scenario's end-effector order.
    pub hands: Vec<Vector3<f64>>,
    /// Point Jacobians of the hands (linear rows 0..3, angular rows 3..6).
    pub hand_jacobians: Vec<Matrix6xX<f64>>,
    /// Hand orientations, world.
    pub hand_rotations: Vec<UnitQuaternion<f64>>,
    /// Whole-body centre of mass.
    pub com: Vector3<f64>,
    /// Its Jacobian (3 x (6 + n)).
    pub com_jacobian: Matrix3xX<f64>,
    /// The robot's ellipsoid: velocity manipulability of the end-effector (SM) or dual-arm
    /// force manipulability of the right and left hands (C5).
    pub manipulability: Matrix3<f64>,
    /// Its manipulability Jacobian (6 x (6 + n), Mandel rows).
    pub manipulability_jacobian: Matrix6xX<f64>,
    /// The centroidal momentum matrix `A_G` (6 x (6 + n), method.md section 1.3), when
    /// the evaluation was asked for it (the relative grasp needs it); zero otherwise.
    pub momentum_matrix: Matrix6xX<f64>,
}
