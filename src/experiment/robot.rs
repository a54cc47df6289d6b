//! The controller's view of the robot at one control step: the kinematic quantities the
//! tasks need, computed with [`crate::kinematics`] from the state the simulator reports.

use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6xX, UnitQuaternion, Vector3};

use super::error::ExperimentError;
use crate::kinematics::{
    self, Configuration, Data, JointGroup, LinkId, Model, center_of_mass, com_jacobian,
    forward_kinematics, link_pose, point_jacobian,
};
use crate::scenario::Task;
use crate::sim::RobotState;

/// Names of the foot (wheel) links, in the simulator's foot order.
pub const FEET: [&str; 4] = ["wheel_1", "wheel_2", "wheel_3", "wheel_4"];

/// The kinematic model, its workspace and the links and columns a run uses.
pub struct RobotKinematics {
    model: Model,
    data: Data,
    task: Task,
    feet: Vec<LinkId>,
    hands: Vec<LinkId>,
    columns: Vec<usize>,
    foot_j: Vec<Matrix6xX<f64>>,
    hand_j: Vec<Matrix6xX<f64>>,
    com_j: Matrix3xX<f64>,
    manip_j: Matrix6xX<f64>,
    force_j: Matrix6xX<f64>,
    hand_orientations: bool,
}

/// What one evaluation gives the controller (Jacobians as dense 6+n-column matrices).
pub struct Evaluation {
    /// Foot contact points (wheel centres), world.
    pub feet: Vec<Vector3<f64>>,
    /// Point Jacobians (6 x (6 + n), linear rows first) of the foot contact points.
    pub foot_jacobians: Vec<DMatrix<f64>>,
    /// Hand positions, world, in the scenario's end-effector order.
    pub hands: Vec<Vector3<f64>>,
    /// Linear Jacobians of the hands.
    pub hand_jacobians: Vec<DMatrix<f64>>,
    /// Hand orientations, world.
    pub hand_rotations: Vec<UnitQuaternion<f64>>,
    /// Angular Jacobians of the hands (rows 4-6 of their point Jacobians); empty unless
    /// [`RobotKinematics::set_hand_orientations`] asked for them.
    pub hand_angular_jacobians: Vec<DMatrix<f64>>,
    /// Whole-body centre of mass.
    pub com: Vector3<f64>,
    /// Its Jacobian (3 x (6 + n)).
    pub com_jacobian: DMatrix<f64>,
    /// The robot's ellipsoid: velocity manipulability of the right hand (SM) or dual-arm
    /// force manipulability (C5).
    pub manipulability: Matrix3<f64>,
    /// Its manipulability Jacobian (6 x (6 + n), Mandel rows).
    pub manipulability_jacobian: DMatrix<f64>,
}

fn group(name: &str) -> Option<JointGroup> {
    JointGroup::ALL.into_iter().find(|g| g.name() == name)
}

fn linear_rows(j: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, j.ncols(), |r, c| j[(r, c)])
}

fn angular_rows(j: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, j.ncols(), |r, c| j[(3 + r, c)])
}

fn dense6(j: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, j.ncols(), |r, c| j[(r, c)])
}

impl RobotKinematics {
    /// Prepares the evaluation for `task` with the given hand links and ellipsoid joint
    /// groups.
    pub fn new(
        model: Model,
        task: Task,
        hands: &[String],
        groups: &[String],
    ) -> Result<RobotKinematics, ExperimentError> {
        let kin = |e: kinematics::KinematicsError| ExperimentError::Kinematics {
            message: e.to_string(),
        };
        let feet = FEET
            .iter()
            .map(|f| model.link_id(f))
            .collect::<Result<Vec<_>, _>>()
            .map_err(kin)?;
        let hand_ids = hands
            .iter()
            .map(|h| model.link_id(h))
            .collect::<Result<Vec<_>, _>>()
            .map_err(kin)?;
        let groups = groups
            .iter()
            .map(|g| {
                group(g).ok_or_else(|| ExperimentError::Kinematics {
                    message: format!("unknown joint group `{g}`"),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let columns = kinematics::joint_groups_columns(&model, &groups).map_err(kin)?;
        let nv = model.nv();
        let data = Data::new(&model);
        Ok(RobotKinematics {
            data,
            task,
            foot_j: vec![Matrix6xX::zeros(nv); feet.len()],
            hand_j: vec![Matrix6xX::zeros(nv); hand_ids.len()],
            com_j: Matrix3xX::zeros(nv),
            manip_j: Matrix6xX::zeros(nv),
            force_j: Matrix6xX::zeros(nv),
            hand_orientations: true,
            feet,
            hands: hand_ids,
            columns,
            model,
        })
    }

    /// Whether [`RobotKinematics::evaluate`] fills the hands' angular Jacobians (on by
    /// default; only an orientation hold uses them).
    pub fn set_hand_orientations(&mut self, needed: bool) {
        self.hand_orientations = needed;
    }

    /// The kinematic model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Evaluates every quantity at the configuration the simulator reports.
    pub fn evaluate(&mut self, state: &RobotState) -> Result<Evaluation, ExperimentError> {
        let kin = |e: kinematics::KinematicsError| ExperimentError::Kinematics {
            message: e.to_string(),
        };
        let q = Configuration {
            base_position: state.base_pose.translation.vector,
            base_orientation: state.base_pose.rotation,
            joints: state.q.clone(),
        };
        forward_kinematics(&self.model, &mut self.data, &q).map_err(kin)?;
        let origin = Vector3::zeros();
        let mut feet = Vec::with_capacity(self.feet.len());
        for (f, id) in self.feet.iter().enumerate() {
            point_jacobian(&self.model, &self.data, *id, &origin, &mut self.foot_j[f]);
            feet.push(link_pose(&self.data, *id).translation.vector);
        }
        let mut hands = Vec::with_capacity(self.hands.len());
        let mut hand_rotations = Vec::with_capacity(self.hands.len());
        for (h, id) in self.hands.iter().enumerate() {
            point_jacobian(&self.model, &self.data, *id, &origin, &mut self.hand_j[h]);
            let pose = link_pose(&self.data, *id);
            hands.push(pose.translation.vector);
            hand_rotations.push(pose.rotation);
        }
        let com = center_of_mass(&self.data);
        com_jacobian(&self.model, &self.data, &mut self.com_j);
        let manipulability = match self.task {
            Task::Sm => {
                kinematics::manipulability_jacobian(
                    &self.model,
                    self.hands[0],
                    &self.hand_j[0],
                    &self.columns,
                    &mut self.manip_j,
                );
                kinematics::velocity_manipulability(&self.hand_j[0], &self.columns)
            }
            Task::C5 => {
                let velocity = kinematics::dual_velocity_manipulability(
                    &self.hand_j[1],
                    &self.hand_j[0],
                    &self.columns,
                );
                kinematics::dual_manipulability_jacobian(
                    &self.model,
                    self.hands[1],
                    &self.hand_j[1],
                    self.hands[0],
                    &self.hand_j[0],
                    &self.columns,
                    &mut self.force_j,
                );
                kinematics::force_manipulability_jacobian(
                    &velocity,
                    &self.force_j,
                    &mut self.manip_j,
                )
                .map_err(kin)?;
                kinematics::force_manipulability(&velocity).map_err(kin)?
            }
        };
        Ok(Evaluation {
            feet,
            foot_jacobians: self.foot_j.iter().map(dense6).collect(),
            hands,
            hand_jacobians: self.hand_j.iter().map(linear_rows).collect(),
            hand_rotations,
            hand_angular_jacobians: if self.hand_orientations {
                self.hand_j.iter().map(angular_rows).collect()
            } else {
                Vec::new()
            },
            com,
            com_jacobian: DMatrix::from_fn(3, self.com_j.ncols(), |r, c| self.com_j[(r, c)]),
            manipulability,
            manipulability_jacobian: dense6(&self.manip_j),
        })
    }
}
