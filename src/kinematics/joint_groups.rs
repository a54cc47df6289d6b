//! Named joint groups: sets of Jacobian columns that a task may use.
//!
//! The groups are defined for Centauro by joint name prefixes (any URDF whose joints follow
//! them gets the same groups):
//! - `right_arm`: `j_arm2_1` .. `j_arm2_7` (prefix `j_arm2_`);
//! - `left_arm`: `j_arm1_1` .. `j_arm1_7` (prefix `j_arm1_`);
//! - `torso`: `torso_yaw` (prefix `torso_`);
//! - `legs`: prefixes `hip_`, `knee_`, `ankle_` and `j_wheel_` (20 leg joints and 4 wheels);
//! - `all`: every actuated joint.
//!
//! The wrist force/torque joints `j_ft_1`, `j_ft_2` (range [0, 0]) and the neck joints
//! belong to no group but `all`. Columns are Jacobian column indices (joint index plus
//! the 6 base columns of a floating base), in coordinate order; the base columns are never
//! part of a group.

use std::fmt;
use std::str::FromStr;

use super::error::KinematicsError;
use super::model::Model;

/// A named joint group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointGroup {
    /// The right arm (`j_arm2_*`).
    RightArm,
    /// The left arm (`j_arm1_*`).
    LeftArm,
    /// The torso yaw (`torso_*`).
    Torso,
    /// The four legs with their wheels.
    Legs,
    /// Every actuated joint.
    All,
}

impl JointGroup {
    /// Every group, in the order of their names in the documentation.
    pub const ALL: [JointGroup; 5] = [
        JointGroup::RightArm,
        JointGroup::LeftArm,
        JointGroup::Torso,
        JointGroup::Legs,
        JointGroup::All,
    ];

    /// The group's name (`right_arm`, `left_arm`, `torso`, `legs`, `all`).
    pub fn name(self) -> &'static str {
        match self {
            JointGroup::RightArm => "right_arm",
            JointGroup::LeftArm => "left_arm",
            JointGroup::Torso => "torso",
            JointGroup::Legs => "legs",
            JointGroup::All => "all",
        }
    }

    fn contains(self, joint: &str) -> bool {
        match self {
            JointGroup::RightArm => joint.starts_with("j_arm2_"),
            JointGroup::LeftArm => joint.starts_with("j_arm1_"),
            JointGroup::Torso => joint.starts_with("torso_"),
            JointGroup::Legs => ["hip_", "knee_", "ankle_", "j_wheel_"]
                .iter()
                .any(|p| joint.starts_with(p)),
            JointGroup::All => true,
        }
    }
}

impl fmt::Display for JointGroup {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for JointGroup {
    type Err = String;

    /// Parses a group name; the error lists the valid names.
    fn from_str(s: &str) -> Result<JointGroup, String> {
        JointGroup::ALL
            .into_iter()
            .find(|g| g.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown joint group `{s}` (known groups: right_arm, left_arm, torso, legs, all)"
                )
            })
    }
}

/// The Jacobian columns of a group's joints in `model`, in coordinate order; an error when
/// the model has none of them.
pub fn joint_group_columns(
    model: &Model,
    group: JointGroup,
) -> Result<Vec<usize>, KinematicsError> {
    let columns: Vec<usize> = model
        .joints()
        .iter()
        .enumerate()
        .filter(|(_, j)| group.contains(&j.name))
        .map(|(i, _)| model.joint_column(i))
        .collect();
    if columns.is_empty() {
        return Err(KinematicsError::JointGroup {
            robot: model.name().to_string(),
            group: group.name().to_string(),
            reason: "selects no joint of this model".to_string(),
        });
    }
    Ok(columns)
}

/// Columns of several groups together (sorted, without repetition).
pub fn joint_groups_columns(
    model: &Model,
    groups: &[JointGroup],
) -> Result<Vec<usize>, KinematicsError> {
    let mut columns = Vec::new();
    for &g in groups {
        columns.extend(joint_group_columns(model, g)?);
    }
    columns.sort_unstable();
    columns.dedup();
    Ok(columns)
}
