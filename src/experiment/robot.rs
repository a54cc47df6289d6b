//! The controller's view of the robot at one control step: the kinematic quantities the
//! tasks need, computed with [`crate::kinematics`] from the state the simulator reports.

use std::borrow::Cow;

use nalgebra::{DVector, Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3};

use crate::control::Evaluation;

use super::error::ExperimentError;
use crate::ellipsoid;
use crate::kinematics::{
    self, Configuration, Data, KinematicsError, LinkId, Model, center_of_mass, com_jacobian,
    forward_kinematics, link_pose, point_jacobian,
};
use crate::robot::{JointGroup, RobotDescription};
use crate::scenario::{Scenario, TransferTask};
use crate::sides::Side;
use crate::sim::RobotState;

/// The kinematic model, its workspace, the links and columns a run uses and the
/// evaluation it fills at every control step (reused: an evaluation allocates nothing).
#[derive(Debug, Clone)]
pub struct RobotKinematics {
    model: Model,
    data: Data,
    task: TransferTask,
    feet: Vec<LinkId>,
    hands: Vec<LinkId>,
    right: usize,
    left: usize,
    columns: Vec<usize>,
    configuration: Configuration,
    force_j: Matrix6xX<f64>,
    momentum: bool,
    evaluation: Evaluation,
}

/// The robot description of scenario `s`: the one read when it was loaded, or read now
/// from beside its URDF for a scenario that was not loaded through [`crate::scenario`].
pub(super) fn description_of(s: &Scenario) -> Result<Cow<'_, RobotDescription>, ExperimentError> {
    Ok(match s.robot_description() {
        Some(robot) => Cow::Borrowed(robot),
        None => Cow::Owned(RobotDescription::beside(&s.robot.urdf)?),
    })
}

impl RobotKinematics {
    /// Prepares the evaluation for `task` on `robot` (its feet and joint groups) with the
    /// given end-effector links (`hands`) and ellipsoid joint groups. For C5 the two
    /// end-effectors must be the robot's right and left hands, in either order: the side of
    /// each comes from the description.
    pub fn new(
        model: Model,
        task: TransferTask,
        robot: &RobotDescription,
        hands: &[String],
        groups: &[String],
    ) -> Result<RobotKinematics, ExperimentError> {
        let feet = robot
            .feet
            .iter()
            .map(|f| model.link_id(f))
            .collect::<Result<Vec<_>, _>>()?;
        let hand_ids = hands
            .iter()
            .map(|h| model.link_id(h))
            .collect::<Result<Vec<_>, _>>()?;
        let (right, left) = match task {
            TransferTask::Sm => (0, 0),
            TransferTask::C5 => {
                let index = |side: Side| {
                    hands
                        .iter()
                        .position(|h| robot.side_of(h) == Some(side))
                        .ok_or_else(|| ExperimentError::MissingHand {
                            side: side.as_str(),
                            file: robot.file.clone(),
                        })
                };
                (index(Side::Right)?, index(Side::Left)?)
            }
        };
        let groups = groups
            .iter()
            .map(|g| {
                g.parse::<JointGroup>()
                    .map_err(|_| ExperimentError::UnknownJointGroup(g.clone()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let columns = robot.joint_groups_columns(&model, &groups)?;
        let nv = model.nv();
        let data = Data::new(&model);
        let evaluation = Evaluation {
            feet: vec![Vector3::zeros(); feet.len()],
            foot_jacobians: vec![Matrix6xX::zeros(nv); feet.len()],
            foot_rotations: vec![UnitQuaternion::identity(); feet.len()],
            hands: vec![Vector3::zeros(); hand_ids.len()],
            hand_jacobians: vec![Matrix6xX::zeros(nv); hand_ids.len()],
            hand_rotations: vec![UnitQuaternion::identity(); hand_ids.len()],
            com: Vector3::zeros(),
            com_jacobian: Matrix3xX::zeros(nv),
            manipulability: Matrix3::zeros(),
            manipulability_jacobian: Matrix6xX::zeros(nv),
            momentum_matrix: Matrix6xX::zeros(nv),
        };
        Ok(RobotKinematics {
            data,
            task,
            configuration: Configuration {
                base_position: Vector3::zeros(),
                base_orientation: UnitQuaternion::identity(),
                joints: DVector::zeros(model.n_joints()),
            },
            force_j: Matrix6xX::zeros(nv),
            momentum: false,
            evaluation,
            feet,
            hands: hand_ids,
            right,
            left,
            columns,
            model,
        })
    }

    /// Also evaluates the centroidal momentum matrix at every step (when `on`).
    pub fn with_momentum(mut self, on: bool) -> RobotKinematics {
        self.momentum = on;
        self
    }

    /// The kinematic model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The forward kinematics of the last [`RobotKinematics::evaluate`] (every link pose).
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// The task whose ellipsoid is evaluated (SM: velocity, C5: dual-arm force).
    pub fn task(&self) -> TransferTask {
        self.task
    }

    /// The Jacobian columns that build the ellipsoid (those of the scenario's
    /// `ellipsoid_joints`), sorted.
    pub fn ellipsoid_columns(&self) -> &[usize] {
        &self.columns
    }

    /// The end-effector links, in the scenario's order.
    pub fn hand_links(&self) -> &[LinkId] {
        &self.hands
    }

    /// The last evaluation.
    pub fn evaluation(&self) -> &Evaluation {
        &self.evaluation
    }

    /// Evaluates every quantity at the configuration the simulator reports (forward
    /// kinematics once, then every Jacobian from it).
    pub fn evaluate(&mut self, state: &RobotState) -> Result<&Evaluation, ExperimentError> {
        let q = &mut self.configuration;
        q.base_position = state.base_pose.translation.vector;
        q.base_orientation = state.base_pose.rotation;
        if q.joints.len() == state.q.len() {
            q.joints.copy_from(&state.q);
        } else {
            q.joints = state.q.clone();
        }
        forward_kinematics(&self.model, &mut self.data, q)?;
        let e = &mut self.evaluation;
        let origin = Vector3::zeros();
        for (f, id) in self.feet.iter().enumerate() {
            point_jacobian(
                &self.model,
                &self.data,
                *id,
                &origin,
                &mut e.foot_jacobians[f],
            );
            let pose = link_pose(&self.data, *id);
            e.feet[f] = pose.translation.vector;
            e.foot_rotations[f] = pose.rotation;
        }
        for (h, id) in self.hands.iter().enumerate() {
            point_jacobian(
                &self.model,
                &self.data,
                *id,
                &origin,
                &mut e.hand_jacobians[h],
            );
            let pose = link_pose(&self.data, *id);
            e.hands[h] = pose.translation.vector;
            e.hand_rotations[h] = pose.rotation;
        }
        e.com = center_of_mass(&self.data);
        com_jacobian(&self.model, &self.data, &mut e.com_jacobian);
        if self.momentum {
            kinematics::centroidal_momentum_matrix(
                &self.model,
                &mut self.data,
                &mut e.momentum_matrix,
            );
        }
        let (right, left) = (self.right, self.left);
        e.manipulability = match self.task {
            TransferTask::Sm => {
                kinematics::manipulability_jacobian(
                    &self.model,
                    self.hands[0],
                    &e.hand_jacobians[0],
                    &self.columns,
                    &mut e.manipulability_jacobian,
                );
                ellipsoid::velocity_manipulability(&e.hand_jacobians[0], &self.columns)
            }
            TransferTask::C5 => {
                let velocity = ellipsoid::dual_arm_manipulability(
                    &e.hand_jacobians[right],
                    &e.hand_jacobians[left],
                    &self.columns,
                );
                kinematics::dual_manipulability_jacobian(
                    &self.model,
                    self.hands[right],
                    &e.hand_jacobians[right],
                    self.hands[left],
                    &e.hand_jacobians[left],
                    &self.columns,
                    &mut self.force_j,
                );
                kinematics::force_manipulability_jacobian(
                    &velocity,
                    &self.force_j,
                    &mut e.manipulability_jacobian,
                )?;
                ellipsoid::force_manipulability(&velocity).map_err(KinematicsError::from)?
            }
        };
        Ok(&self.evaluation)
    }
}
