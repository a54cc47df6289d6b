//! The robot described by data: `robot.yaml` in the robot's folder, beside its URDF.
//!
//! The file names the links and joints that the simulator, the balance tasks and the
//! ellipsoid give a role (docs/method.md section 1.5):
//!
//! ```yaml
//! postures: postures.yaml          # named postures, first one the default
//! feet: [wheel_1, wheel_2]         # contact links (wheel centres), in foot order
//! wheel_radius: 0.078              # optional: else the foot link's collision cylinder/sphere
//! hands: {right: arm2_8, left: arm1_8}   # each side optional
//! arms: {right: [j_arm2_1], left: [j_arm1_1]}
//! torso: [torso_yaw]
//! legs: [hip_pitch_1, knee_pitch_1]
//! wheels: [j_wheel_1]              # the joints that spin the feet (locked in the simulator)
//! frozen_joints: [neck_yaw]        # actuated joints held at their initial value
//! steering: [ankle_yaw_1]          # optional: per foot, the joint that turns it about the vertical
//! operational_ranges: {knee_pitch_1: [-2.4, -1.0]}   # kept by the controller
//! ```
//!
//! [`RobotDescription::beside`] reads it once, rejects unknown keys, checks every link and
//! joint against the URDF and refuses a joint named twice in the joint groups; errors name
//! the file, the key and the line.
//! The joint groups of the ellipsoid ([`JointGroup`]) are the arms, the torso and the legs
//! with their wheels of the file; `all` is every actuated joint.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::Deserialize;

use crate::kinematics::{KinematicsError, Model};
use crate::sides::{Side, Sides};

mod operational;

pub use operational::OperationalRange;

/// The file name of a robot description, in the folder of the robot's URDF.
pub const DESCRIPTION_FILE: &str = "robot.yaml";

/// An error in a robot description: each names the `robot.yaml` file.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The description or its URDF could not be read.
    #[error("{}: cannot read it: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The YAML does not fit the format (syntax, unknown key, wrong type, missing key).
    #[error("{}:{line}:{column}: {message}", file.display())]
    Parse {
        /// The description file.
        file: PathBuf,
        /// 1-based line (0 when unknown).
        line: u64,
        /// 1-based column (0 when unknown).
        column: u64,
        /// What is wrong.
        message: String,
    },
    /// The URDF beside the description cannot be parsed.
    #[error("{}: cannot parse the URDF: {message}", file.display())]
    Urdf {
        /// The URDF file.
        file: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A value of the description that does not fit the robot (a name the URDF lacks, a
    /// missing file, an empty list).
    #[error("{}{}: key `{key}`: {message}", file.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// The description file.
        file: PathBuf,
        /// 1-based line of the offending value, when found.
        line: Option<u64>,
        /// The key, e.g. `feet[2]` or `hands.right`.
        key: String,
        /// What is wrong.
        message: String,
    },
}

/// `robot.yaml` as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DescriptionFile {
    postures: PathBuf,
    feet: Vec<String>,
    #[serde(default)]
    wheel_radius: Option<f64>,
    #[serde(default)]
    hands: Sides<Option<String>>,
    #[serde(default)]
    arms: Sides<Vec<String>>,
    #[serde(default)]
    torso: Vec<String>,
    #[serde(default)]
    legs: Vec<String>,
    #[serde(default)]
    wheels: Vec<String>,
    #[serde(default)]
    frozen_joints: Vec<String>,
    #[serde(default)]
    steering: Vec<String>,
    #[serde(default)]
    operational_ranges: BTreeMap<String, [f64; 2]>,
}

/// A robot's roles of links and joints, read from its `robot.yaml` and checked against its
/// URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    /// The description file.
    pub file: PathBuf,
    /// The URDF it describes (in the same folder).
    pub urdf: PathBuf,
    /// The postures file (relative names are taken from the folder), first posture default.
    pub postures: PathBuf,
    /// The foot links, in the simulator's foot order: each touches the ground as a ball of
    /// [`RobotDescription::wheel_radius`] at the link origin.
    pub feet: Vec<String>,
    /// Radius of the foot balls, m; `None` takes it from the first foot's URDF collision.
    pub wheel_radius: Option<f64>,
    /// The hand links by side.
    pub hands: Sides<Option<String>>,
    /// The arm joints by side.
    pub arms: Sides<Vec<String>>,
    /// The torso joints.
    pub torso: Vec<String>,
    /// The leg joints (without the wheels).
    pub legs: Vec<String>,
    /// The wheel joints (between a leg and its foot; the simulator locks them).
    pub wheels: Vec<String>,
    /// Actuated joints the simulator holds at their initial value.
    pub frozen_joints: Vec<String>,
    /// Per foot (in foot order), the leg joint that turns the wheel about the vertical
    /// through its centre, which the controller sets so that no wheel's heading turns
    /// (method.md 6.18); empty when the robot names none.
    pub steering: Vec<String>,
    /// Joint ranges narrower than the URDF's that the controller keeps (joint-name order);
    /// a start posture outside them is moved into them before a run.
    pub operational_ranges: Vec<OperationalRange>,
}

/// A named joint group: a set of Jacobian columns that a task may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointGroup {
    /// The right arm (`arms.right`).
    RightArm,
    /// The left arm (`arms.left`).
    LeftArm,
    /// The torso (`torso`).
    Torso,
    /// The legs with their wheels (`legs` and `wheels`).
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

/// The 1-based lines of the whole-word occurrences of `name` in `text` outside comments,
/// once per occurrence (a line that names it twice comes twice).
fn lines_of(text: &str, name: &str) -> Vec<u64> {
    let word = |c: char| c.is_alphanumeric() || c == '_' || c == '-' || c == '.';
    let mut lines = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let code = line.split('#').next().unwrap_or("");
        for (i, _) in code.match_indices(name) {
            let before = code[..i].chars().next_back();
            let after = code[i + name.len()..].chars().next();
            if !before.is_some_and(word) && !after.is_some_and(word) {
                lines.push(k as u64 + 1);
            }
        }
    }
    lines
}

/// The 1-based line where the top-level key of `key` (`feet` of `feet[2]`, `hands` of
/// `hands.right`) is written.
fn key_line(text: &str, key: &str) -> Option<u64> {
    let top = key.split(['.', '[']).next().unwrap_or(key);
    text.lines()
        .position(|line| line.strip_prefix(top).is_some_and(|r| r.starts_with(':')))
        .map(|i| i as u64 + 1)
}

/// The line of the value `name` under `key` (a name may come in several lists: the first
/// line from the key's on), else the key's own line.
fn value_line(text: &str, key: &str, name: Option<&str>) -> Option<u64> {
    name.and_then(|n| {
        let from = key_line(text, key).unwrap_or(0);
        lines_of(text, n).into_iter().find(|&l| l >= from)
    })
    .or_else(|| key_line(text, key))
}

impl RobotDescription {
    /// Reads the `robot.yaml` in the folder of the URDF at `urdf` and checks it against that
    /// URDF: every link a link of the URDF, every joint an actuated (revolute, continuous or
    /// prismatic) joint of it, every wheel joint the joint that carries a foot, the postures
    /// file present, at least one foot, a positive wheel radius.
    pub fn beside(urdf: &Path) -> Result<RobotDescription, RobotError> {
        let folder = urdf.parent().unwrap_or(Path::new("."));
        RobotDescription::read(&folder.join(DESCRIPTION_FILE), urdf)
    }

    /// Reads the description file `file` of the URDF at `urdf` (see
    /// [`RobotDescription::beside`]).
    pub fn read(file: &Path, urdf: &Path) -> Result<RobotDescription, RobotError> {
        let text = std::fs::read_to_string(file).map_err(|source| RobotError::Read {
            file: file.to_path_buf(),
            source,
        })?;
        let raw: DescriptionFile = serde_saphyr::from_str(&text).map_err(|err| {
            let (line, column, message) = crate::io::yaml_error_parts(&err);
            RobotError::Parse {
                file: file.to_path_buf(),
                line,
                column,
                message,
            }
        })?;
        let urdf_text = std::fs::read_to_string(urdf).map_err(|source| RobotError::Read {
            file: urdf.to_path_buf(),
            source,
        })?;
        let robot = urdf_rs::read_from_string(&urdf_text).map_err(|e| RobotError::Urdf {
            file: urdf.to_path_buf(),
            message: e.to_string(),
        })?;
        let folder = file.parent().unwrap_or(Path::new("."));
        let description = RobotDescription {
            file: file.to_path_buf(),
            urdf: urdf.to_path_buf(),
            postures: folder.join(&raw.postures),
            feet: raw.feet,
            wheel_radius: raw.wheel_radius,
            hands: raw.hands,
            arms: raw.arms,
            torso: raw.torso,
            legs: raw.legs,
            wheels: raw.wheels,
            frozen_joints: raw.frozen_joints,
            steering: raw.steering,
            operational_ranges: OperationalRange::from_map(raw.operational_ranges),
        };
        description.check(&text, &robot)?;
        Ok(description)
    }

    /// Checks the description against the URDF `robot` (`text` is the description file,
    /// for the lines of errors); the first problem found is returned.
    fn check(&self, text: &str, robot: &urdf_rs::Robot) -> Result<(), RobotError> {
        self.check_postures_and_feet(text)?;
        self.check_links(text, robot)?;
        let ranged: Vec<String> = self
            .operational_ranges
            .iter()
            .map(|r| r.joint.clone())
            .collect();
        let lists: [(&str, &[String]); 8] = [
            ("arms.right", &self.arms.right),
            ("arms.left", &self.arms.left),
            ("torso", &self.torso),
            ("legs", &self.legs),
            ("wheels", &self.wheels),
            ("frozen_joints", &self.frozen_joints),
            ("steering", &self.steering),
            ("operational_ranges", &ranged),
        ];
        for (key, joints) in lists {
            for (i, joint) in joints.iter().enumerate() {
                let key = if key == "operational_ranges" {
                    format!("{key}.{joint}")
                } else {
                    format!("{key}[{i}]")
                };
                self.check_joint(text, robot, key, i, joint)?;
            }
        }
        self.check_steering(text)?;
        // The lists before `frozen_joints` are the joint groups.
        self.check_one_group_each(text, &lists[..5])
    }

    /// An error of this description at `key`, on the line of `text` where `name` is written
    /// under it (else the key's line).
    fn error_at(&self, text: &str, key: String, name: Option<&str>, message: String) -> RobotError {
        RobotError::Invalid {
            file: self.file.clone(),
            line: value_line(text, &key, name),
            key,
            message,
        }
    }

    /// The postures file exists, at least one foot is named, and the wheel radius, when
    /// given, is positive.
    fn check_postures_and_feet(&self, text: &str) -> Result<(), RobotError> {
        if !self.postures.is_file() {
            return Err(self.error_at(
                text,
                "postures".into(),
                None,
                format!(
                    "the postures file {} does not exist",
                    self.postures.display()
                ),
            ));
        }
        if self.feet.is_empty() {
            return Err(self.error_at(
                text,
                "feet".into(),
                None,
                "name at least one foot link".into(),
            ));
        }
        if let Some(r) = self.wheel_radius
            && !(r.is_finite() && r > 0.0)
        {
            return Err(self.error_at(
                text,
                "wheel_radius".into(),
                None,
                format!("must be a finite number > 0, got {r}"),
            ));
        }
        Ok(())
    }

    /// Every foot and hand is a link of the URDF `robot`.
    fn check_links(&self, text: &str, robot: &urdf_rs::Robot) -> Result<(), RobotError> {
        let mut links: Vec<(String, &str)> = self
            .feet
            .iter()
            .enumerate()
            .map(|(i, f)| (format!("feet[{i}]"), f.as_str()))
            .collect();
        for side in Side::BOTH {
            if let Some(hand) = self.hand(side) {
                links.push((format!("hands.{}", side.as_str()), hand));
            }
        }
        for (key, link) in links {
            if !robot.links.iter().any(|l| l.name == link) {
                return Err(self.error_at(
                    text,
                    key,
                    Some(link),
                    format!("the URDF {} has no link `{link}`", self.urdf.display()),
                ));
            }
        }
        Ok(())
    }

    /// `joint`, the `i`-th of the list at `key`, is an actuated joint of the URDF `robot`;
    /// a wheel joint carries a foot, and an operational range (the `i`-th) fits the joint's
    /// limits.
    fn check_joint(
        &self,
        text: &str,
        robot: &urdf_rs::Robot,
        key: String,
        i: usize,
        joint: &str,
    ) -> Result<(), RobotError> {
        let urdf = self.urdf.display();
        match robot.joints.iter().find(|j| j.name == joint) {
            None => Err(self.error_at(
                text,
                key,
                Some(joint),
                format!("the URDF {urdf} has no joint `{joint}`"),
            )),
            Some(j)
                if !matches!(
                    j.joint_type,
                    urdf_rs::JointType::Revolute
                        | urdf_rs::JointType::Continuous
                        | urdf_rs::JointType::Prismatic
                ) =>
            {
                Err(self.error_at(
                    text,
                    key,
                    Some(joint),
                    format!(
                        "joint `{joint}` of the URDF {urdf} is not actuated (revolute, continuous or prismatic)"
                    ),
                ))
            }
            Some(j) if key.starts_with("wheels") && !self.feet.contains(&j.child.link) => {
                Err(self.error_at(
                    text,
                    key,
                    Some(joint),
                    format!(
                        "wheel joint `{joint}` does not carry a foot: its child link `{}` is not in `feet`",
                        j.child.link
                    ),
                ))
            }
            Some(j) if key.starts_with("operational_ranges") => {
                let range = &self.operational_ranges[i];
                let (lower, upper) = match j.joint_type {
                    urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                    _ => (j.limit.lower, j.limit.upper),
                };
                match range.misfit(lower, upper) {
                    Some(message) => Err(self.error_at(text, key, Some(joint), message)),
                    None => Ok(()),
                }
            }
            Some(_) => Ok(()),
        }
    }

    /// `steering` names one leg joint per foot, none of them frozen (its geometry, an axis
    /// through the wheel's centre, is checked on the kinematic model at the start of a run).
    fn check_steering(&self, text: &str) -> Result<(), RobotError> {
        let invalid = |key: String, message: String| RobotError::Invalid {
            file: self.file.clone(),
            line: key_line(text, "steering"),
            key,
            message,
        };
        if self.steering.is_empty() {
            return Ok(());
        }
        if self.steering.len() != self.feet.len() {
            return Err(invalid(
                "steering".into(),
                format!(
                    "name one joint per foot: {} foot links, got {} joints",
                    self.feet.len(),
                    self.steering.len()
                ),
            ));
        }
        for (i, joint) in self.steering.iter().enumerate() {
            let key = format!("steering[{i}]");
            if !self.legs.contains(joint) {
                return Err(invalid(
                    key,
                    format!("steering joint `{joint}` is not in `legs`"),
                ));
            }
            if self.frozen_joints.contains(joint) {
                return Err(invalid(
                    key,
                    format!("steering joint `{joint}` is frozen (`frozen_joints`)"),
                ));
            }
            if self.steering[..i].contains(joint) {
                return Err(invalid(
                    key,
                    format!("steering joint `{joint}` is named for two feet"),
                ));
            }
        }
        Ok(())
    }

    /// An error of this description at `key`, on the line where `name` is written under it
    /// (read from the file again), for the checks made outside [`RobotDescription::beside`],
    /// on the kinematic model at the start of a run.
    pub fn invalid(&self, key: String, name: &str, message: String) -> RobotError {
        let text = std::fs::read_to_string(&self.file).unwrap_or_default();
        let line = value_line(&text, &key, Some(name));
        RobotError::Invalid {
            file: self.file.clone(),
            line,
            key,
            message,
        }
    }

    /// The operational range of `joint`, if `robot.yaml` gives one.
    pub fn operational_range(&self, joint: &str) -> Option<&OperationalRange> {
        self.operational_ranges.iter().find(|r| r.joint == joint)
    }

    /// Each joint at most once in the joint groups (`arms`, `torso`, `legs`, `wheels`): a
    /// joint named twice, in one group or in two, is refused at its second mention.
    fn check_one_group_each(
        &self,
        text: &str,
        groups: &[(&str, &[String])],
    ) -> Result<(), RobotError> {
        // In the order the file writes them, so that the second mention is the later line.
        let mut groups = groups.to_vec();
        groups.sort_by_key(|(key, _)| key_line(text, key));
        let mut seen: Vec<(&str, String)> = Vec::new();
        for (key, joints) in groups {
            for (i, joint) in joints.iter().enumerate() {
                let here = format!("{key}[{i}]");
                if let Some((_, first)) = seen.iter().find(|(j, _)| j == joint) {
                    // This is the second mention: the first repeat returns.
                    let mentions = lines_of(text, joint);
                    return Err(RobotError::Invalid {
                        file: self.file.clone(),
                        line: mentions.get(1).or(mentions.last()).copied(),
                        key: here,
                        message: format!(
                            "joint `{joint}` is already listed as `{first}`: a joint belongs to one joint group, once"
                        ),
                    });
                }
                seen.push((joint, here));
            }
        }
        Ok(())
    }

    /// The hand link of `side`, if the robot has one.
    pub fn hand(&self, side: Side) -> Option<&str> {
        self.hands[side].as_deref()
    }

    /// The arm joints of `side` (`arms.right` or `arms.left`; empty when the file names
    /// none), in the order the file writes them.
    pub fn arm(&self, side: Side) -> &[String] {
        &self.arms[side]
    }

    /// The side of the hand link `link`, if it is one of the robot's hands.
    pub fn side_of(&self, link: &str) -> Option<Side> {
        Side::BOTH.into_iter().find(|&s| self.hand(s) == Some(link))
    }

    /// Whether `joint` belongs to `group` (`all` holds every joint).
    pub fn in_group(&self, group: JointGroup, joint: &str) -> bool {
        let has = |list: &[String]| list.iter().any(|j| j == joint);
        match group {
            JointGroup::RightArm => has(&self.arms.right),
            JointGroup::LeftArm => has(&self.arms.left),
            JointGroup::Torso => has(&self.torso),
            JointGroup::Legs => has(&self.legs) || has(&self.wheels),
            JointGroup::All => true,
        }
    }

    /// The Jacobian columns (joint index plus the base columns) of a group's joints in
    /// `model`, in coordinate order; an error when the model has none of them.
    pub fn joint_group_columns(
        &self,
        model: &Model,
        group: JointGroup,
    ) -> Result<Vec<usize>, KinematicsError> {
        let columns: Vec<usize> = model
            .joints()
            .iter()
            .enumerate()
            .filter(|(_, j)| self.in_group(group, &j.name))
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
        &self,
        model: &Model,
        groups: &[JointGroup],
    ) -> Result<Vec<usize>, KinematicsError> {
        let mut columns = Vec::new();
        for &g in groups {
            columns.extend(self.joint_group_columns(model, g)?);
        }
        columns.sort_unstable();
        columns.dedup();
        Ok(columns)
    }
}

#[cfg(test)]
mod tests;
