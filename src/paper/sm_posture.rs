//! What claims S5 and S6 measure of the SM run's posture, with the joints taken from the
//! robot's description (`robot.yaml`, never named here): the torso joint whose rotation S5
//! measures, and the yaw of the forearm of S6, from the elbow of the hand's arm to the hand.

use std::path::PathBuf;

use crate::kinematics::{self, BaseKind, Configuration, KinematicsError, Model};
use crate::scenario::Scenario;
use crate::trace::{Trace, TraceError};

/// Why the SM run's posture could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum PostureError {
    /// The scenario was not loaded with its robot's description.
    #[error("the scenario has no robot description")]
    NoDescription,
    /// The description's `torso` names no joint.
    #[error("{}: `torso` names no joint: claim S5 measures the first", .file.display())]
    NoTorso {
        /// The description file.
        file: PathBuf,
    },
    /// The end-effector is no hand of the description, or its arm names no joint.
    #[error("{}: `{hand}` is no hand link with arm joints (`hands`, `arms`): claim S6 measures its forearm", .file.display())]
    NoArm {
        /// The description file.
        file: PathBuf,
        /// The end-effector link.
        hand: String,
    },
    /// The elbow joint is no actuated joint of the model.
    #[error("no joint {0} in the model")]
    NotInModel(String),
    /// The trace lacks a joint or base-pose column.
    #[error(transparent)]
    Trace(#[from] TraceError),
    /// The model could not be built or evaluated.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// The joints and the hand of the SM run that claims S5 and S6 measure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SmJoints {
    /// The torso joint whose rotation S5 measures: the first of the description's `torso`
    /// (a yaw about the vertical; Centauro's only torso joint).
    pub torso: String,
    /// The elbow: the middle joint of the hand's arm in the description's `arms` (the
    /// fourth of a seven-joint arm: three at the shoulder, the elbow, three at the wrist).
    pub elbow: String,
    /// The hand: the scenario's first end-effector.
    pub hand: String,
}

impl SmJoints {
    /// The joints of `scenario`'s robot, from its description.
    pub fn of(scenario: &Scenario) -> Result<SmJoints, PostureError> {
        let description = scenario
            .robot_description()
            .ok_or(PostureError::NoDescription)?;
        let file = || description.file.clone();
        let torso = description
            .torso
            .first()
            .ok_or_else(|| PostureError::NoTorso { file: file() })?;
        let hand = scenario
            .end_effectors()
            .into_iter()
            .next()
            .unwrap_or_default();
        let arm = description
            .side_of(&hand)
            .map_or(&[][..], |side| description.arm(side));
        let Some(elbow) = arm.get(arm.len() / 2) else {
            return Err(PostureError::NoArm { file: file(), hand });
        };
        Ok(SmJoints {
            torso: torso.clone(),
            elbow: elbow.clone(),
            hand,
        })
    }

    /// The trace column of the torso joint (`q_NAME`).
    pub fn torso_column(&self) -> String {
        format!("q_{}", self.torso)
    }
}

/// The forearm's yaw (see [`forearm_yaw`]) at the first and the last row of the trace of
/// a run of `scenario`.
pub fn forearm_yaws(
    scenario: &Scenario,
    joints: &SmJoints,
    trace: &Trace,
) -> Result<(f64, f64), PostureError> {
    let model = Model::from_urdf_file(&scenario.robot.urdf, BaseKind::Floating)?;
    let last = trace.len().saturating_sub(1);
    Ok((
        forearm_yaw(&model, joints, trace, 0)?,
        forearm_yaw(&model, joints, trace, last)?,
    ))
}

/// The yaw about the vertical, in the base frame, of the forearm (elbow joint to hand
/// link origin) at row `row` of a trace with the joint and base-pose columns.
fn forearm_yaw(
    model: &Model,
    joints: &SmJoints,
    trace: &Trace,
    row: usize,
) -> Result<f64, PostureError> {
    let col = |name: &str| trace.numbers(name).map(|v| v[row]);
    let positions: Vec<f64> = model
        .joint_names()
        .iter()
        .map(|n| col(&format!("q_{n}")))
        .collect::<Result<_, _>>()?;
    let orientation = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        col("base_qw")?,
        col("base_qx")?,
        col("base_qy")?,
        col("base_qz")?,
    ));
    let q = Configuration {
        base_position: nalgebra::Vector3::new(col("base_x")?, col("base_y")?, col("base_z")?),
        base_orientation: orientation,
        joints: nalgebra::DVector::from_vec(positions),
    };
    let mut data = kinematics::Data::new(model);
    kinematics::forward_kinematics(model, &mut data, &q)?;
    let elbow = model
        .joint_index(&joints.elbow)
        .ok_or_else(|| PostureError::NotInModel(joints.elbow.clone()))?;
    let hand = model.link_id(&joints.hand)?;
    let forearm = kinematics::link_pose(&data, hand).translation.vector - data.origin[elbow];
    let local = orientation.inverse() * forearm;
    Ok(local.y.atan2(local.x))
}
