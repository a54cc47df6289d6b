//! The scenario schema: every key of a scenario file, with its default.
//!
//! Every struct rejects unknown keys. Task-dependent defaults (end-effectors, target,
//! actions) are `None` in a file that omits them and are filled in by
//! [`Scenario::resolve`](super::Scenario), so that the resolved copy written next to a
//! run names every setting explicitly. `scenarios/README.md` documents the keys.

use std::fmt;
use std::path::PathBuf;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use crate::control::{
    Composition, DampingThresholds, HierarchyKind, OscillationSettings, TimeScalingSettings,
    YieldSettings,
};
use crate::robot::RobotDescription;
use crate::sides::Side;
use crate::sim::{Actuation, BoxProp, LoadConfig, MotorGains, MultibodySplit};

/// The default of `control.max_steps`: 100 000 control steps (1000 s at 100 Hz).
pub const MAX_CONTROL_STEPS: u64 = 100_000;

/// A complete scenario: one transfer experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name, used in outputs and in the default output directory.
    pub name: String,
    /// The task being transferred: `sm` (pre-screwing at 1.15 m) or `c5` (carrying 5 kg).
    pub task: TransferTask,
    /// The robot description and its initial posture.
    #[serde(default)]
    pub robot: RobotConfig,
    /// The physical world: ground, load, props.
    #[serde(default)]
    pub world: WorldConfig,
    /// Where the demonstrations come from and which actions are learned.
    #[serde(default)]
    pub demonstrations: DemonstrationsConfig,
    /// GMM learning settings.
    #[serde(default)]
    pub learning: LearningConfig,
    /// The controller: hierarchy, timing, gains, end-effectors, target.
    #[serde(default)]
    pub control: ControlConfig,
    /// The source of the desired manipulability profile.
    #[serde(default)]
    pub desired: Desired,
    /// Physics settings.
    #[serde(default)]
    pub physics: PhysicsConfig,
    /// Where the outputs go.
    #[serde(default)]
    pub output: OutputConfig,
    /// The robot's description (`robot.yaml` beside the URDF), read when the scenario is
    /// loaded; not part of the file.
    #[serde(skip)]
    pub(super) description: Option<RobotDescription>,
}

/// The transfer task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TransferTask {
    /// Pre-screwing at medium height (right arm, velocity manipulability).
    Sm,
    /// Dual-arm carrying of a 5 kg load (force manipulability, hands held).
    C5,
}

impl TransferTask {
    /// The name used in files (`sm`, `c5`).
    pub fn as_str(self) -> &'static str {
        match self {
            TransferTask::Sm => "sm",
            TransferTask::C5 => "c5",
        }
    }

    /// Default end-effector links of `robot`: the right hand for SM, the right then the
    /// left hand for C5 (the hands the robot's description lacks are left out).
    pub fn default_end_effectors(self, robot: &RobotDescription) -> Vec<String> {
        let sides: &[Side] = match self {
            TransferTask::Sm => &[Side::Right],
            TransferTask::C5 => &[Side::Right, Side::Left],
        };
        sides
            .iter()
            .filter_map(|&side| robot.hand(side).map(str::to_string))
            .collect()
    }

    /// Default actions learned from (method.md section 5): Ca, Pl, Fm for SM; Pi, Ca for C5.
    pub fn default_actions(self) -> Vec<String> {
        let names: &[&str] = match self {
            TransferTask::Sm => &["Ca", "Pl", "Fm"],
            TransferTask::C5 => &["Pi", "Ca"],
        };
        names.iter().map(|s| s.to_string()).collect()
    }

    /// Default target: a point in front of the robot at the SM screwing height (1.15 m),
    /// inside the right hand's workspace, for SM; `hold` for C5.
    pub fn default_target(self) -> Target {
        match self {
            TransferTask::Sm => Target::Point([0.75, -0.25, 1.15]),
            TransferTask::C5 => Target::Hold,
        }
    }

    /// Default hierarchy: switching for SM, position first for C5.
    pub fn default_hierarchy(self) -> HierarchyKind {
        match self {
            TransferTask::Sm => HierarchyKind::Switching,
            TransferTask::C5 => HierarchyKind::PositionFirst,
        }
    }

    /// Default joint groups of the ellipsoid: torso and right arm for SM, torso and both
    /// arms for C5.
    pub fn default_ellipsoid_groups(self) -> Vec<String> {
        let names: &[&str] = match self {
            TransferTask::Sm => &["torso", "right_arm"],
            TransferTask::C5 => &["torso", "right_arm", "left_arm"],
        };
        names.iter().map(|s| s.to_string()).collect()
    }
}

impl fmt::Display for TransferTask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `robot:` the description and its initial posture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotConfig {
    /// URDF file, relative to the scenario file; its folder holds the robot's description
    /// `robot.yaml` ([`crate::robot`]).
    pub urdf: PathBuf,
    /// Named posture from the postures file the description names.
    pub posture: String,
}

impl Default for RobotConfig {
    fn default() -> Self {
        RobotConfig {
            urdf: PathBuf::from("../robots/centauro/centauro.urdf"),
            posture: "home".to_string(),
        }
    }
}

/// `world:` ground, load and props.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldConfig {
    /// Gravity in world coordinates, m/s^2.
    pub gravity: [f64; 3],
    /// Whether there is a ground plane at z = 0 (without it, nothing holds the robot: with
    /// zero gravity it floats and its momentum is conserved).
    pub ground: bool,
    /// Coulomb friction coefficient of the ground.
    pub ground_friction: f64,
    /// The load gripped between the two hands (C5), or none.
    pub load: Option<LoadConfig>,
    /// Static boxes (tables, shelves).
    pub props: Vec<BoxProp>,
}

impl Default for WorldConfig {
    fn default() -> Self {
        WorldConfig {
            gravity: [0.0, 0.0, -9.81],
            ground: true,
            ground_friction: 1.0,
            load: None,
            props: Vec::new(),
        }
    }
}

/// `demonstrations:` where they come from and which actions are learned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct DemonstrationsConfig {
    /// A synthetic participant (the default when `file` is not given).
    pub synthetic: Option<SyntheticConfig>,
    /// A demonstrations CSV file, relative to the scenario file.
    pub file: Option<PathBuf>,
    /// The actions learned from, in the task's order (default per task).
    pub actions: Option<Vec<String>>,
}

/// A synthetic participant's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticConfig {
    /// The task demonstrated (default: the scenario's task).
    #[serde(default)]
    pub task: Option<TransferTask>,
    /// Number of trials.
    #[serde(default = "default_trials")]
    pub trials: usize,
    /// Random seed.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The participant's stature in m.
    #[serde(default = "default_stature")]
    pub stature: f64,
    /// Ellipsoids kept per action and trial (equally spaced).
    #[serde(default = "default_samples")]
    pub samples: usize,
}

fn default_trials() -> usize {
    5
}
fn default_seed() -> u64 {
    1
}
fn default_stature() -> f64 {
    1.75
}
fn default_samples() -> usize {
    20
}

impl Default for SyntheticConfig {
    fn default() -> Self {
        SyntheticConfig {
            task: None,
            trials: default_trials(),
            seed: default_seed(),
            stature: default_stature(),
            samples: default_samples(),
        }
    }
}

/// `learning:` GMM settings (method.md section 5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearningConfig {
    /// Number of Gaussian states K.
    pub states: usize,
    /// EM iterations.
    pub em_iterations: usize,
}

impl Default for LearningConfig {
    fn default() -> Self {
        LearningConfig {
            states: 5,
            em_iterations: 10,
        }
    }
}

/// How the two hands hold a gripped load (`control.grasp`, method.md section 6.11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum GraspMode {
    /// Both hands held at their initial positions and orientations (12 rows).
    #[default]
    Fixed,
    /// The hands keep their relative pose (6 rows) while their common point and orientation
    /// may move within `control.grasp_bound` and `control.grasp_rotation_bound` of their
    /// start.
    Relative,
}

impl GraspMode {
    /// The name used in files (`fixed`, `relative`).
    pub fn as_str(self) -> &'static str {
        match self {
            GraspMode::Fixed => "fixed",
            GraspMode::Relative => "relative",
        }
    }
}

/// `control.gains:` proportional gains, 1/s.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Gains {
    /// End-effector position gain K_x.
    pub position: f64,
    /// Manipulability gain K_M.
    pub manipulability: f64,
    /// Centre-of-mass gain K_com (5: at 7 and above the straight-legged stance rocks in
    /// motors mode, docs/method.md 8.16).
    pub com: f64,
    /// Foot position gain K_f (5, with K_com).
    pub feet: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            position: 2.0,
            manipulability: 3.0,
            com: 5.0,
            feet: 5.0,
        }
    }
}

/// `control.task_damping:` damping thresholds of single tasks, each replacing
/// `control.damping_threshold` for its level (absent: that value).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TaskDamping {
    /// The top level (the balance task and what joins it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub balance: Option<f64>,
    /// The hand task.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<f64>,
    /// The manipulability task.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub manipulability: Option<f64>,
}

/// `control:` the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlConfig {
    /// Hierarchy (default per task: switching for SM, position first for C5).
    pub hierarchy: Option<HierarchyKind>,
    /// Switching time in s (used by `switching`), within [0, duration].
    pub switch_time: f64,
    /// Duration of the reproduction in s.
    pub duration: f64,
    /// Control period in s.
    pub period: f64,
    /// Gains.
    pub gains: Gains,
    /// Damped least squares: damping switches on below this smallest singular value.
    pub damping_threshold: f64,
    /// Per task, a threshold that replaces `damping_threshold` for that task's level.
    pub task_damping: TaskDamping,
    /// More damping for the manipulability task while the command oscillates
    /// (`control.oscillation_guard:`, method.md 6.14).
    pub oscillation_guard: OscillationSettings,
    /// The hand reference's clock slows down while the command nears the joints' velocity
    /// limits (`control.time_scaling:`, method.md 6.16).
    pub time_scaling: TimeScalingSettings,
    /// The manipulability task, while it is the lowest level, yields where it would raise
    /// the balance's or the hand task's residual (`control.manipulability_yield:`,
    /// method.md 6.17).
    pub manipulability_yield: YieldSettings,
    /// The affine-invariant distance `d_max` beyond which the manipulability task's error is
    /// clamped to that length (`K_M min(1, d_max / d) e_M`); a value above every distance
    /// of the run (e.g. 100) turns the clamp off.
    pub manipulability_error_clamp: f64,
    /// Priority composition.
    pub composition: Composition,
    /// End-effector links (default per task: the right hand of the robot's description for
    /// SM, its right and left hands for C5).
    pub end_effectors: Option<Vec<String>>,
    /// Target: a point `[x, y, z]` in the world frame, or `hold` (default per task).
    pub target: Option<Target>,
    /// Duration of the minimum-jerk path from the initial hand position to the target, s
    /// (default: 0.6 of the time from the path's start, the switch for `switching` and 0
    /// otherwise, to the end of the run).
    pub reach_time: Option<f64>,
    /// Joint groups whose Jacobian columns build the ellipsoid (default per task).
    pub ellipsoid_joints: Option<Vec<String>>,
    /// Balance also holds each wheel's rotation about the horizontal axes (no rolling).
    pub no_rolling: bool,
    /// The robot's steering joints (robot.yaml `steering`) keep every wheel's heading.
    pub hold_wheel_heading: bool,
    /// Balance also holds the base orientation.
    pub hold_base_orientation: bool,
    /// Balance also holds the base height.
    pub hold_base_height: bool,
    /// The most control steps (`duration / period`) a run may take: its trace and its
    /// desired profile are held in memory, one entry per step.
    pub max_steps: u64,
    /// How the hands hold a gripped load: `fixed` or `relative`.
    pub grasp: GraspMode,
    /// With a `relative` grasp: how far the hands' common point may move from its start
    /// along each world axis, m.
    pub grasp_bound: f64,
    /// With a `relative` grasp: how far the hands' common orientation may turn from its
    /// start about each world axis, rad.
    pub grasp_rotation_bound: f64,
}

impl Default for ControlConfig {
    fn default() -> Self {
        ControlConfig {
            hierarchy: None,
            switch_time: 1.0,
            duration: 3.0,
            period: 0.01,
            gains: Gains::default(),
            damping_threshold: 0.045,
            task_damping: TaskDamping::default(),
            oscillation_guard: OscillationSettings::default(),
            time_scaling: TimeScalingSettings::default(),
            manipulability_yield: YieldSettings::default(),
            manipulability_error_clamp: 1.8,
            composition: Composition::Recursive,
            end_effectors: None,
            target: None,
            reach_time: None,
            ellipsoid_joints: None,
            no_rolling: true,
            hold_wheel_heading: true,
            hold_base_orientation: true,
            hold_base_height: true,
            max_steps: MAX_CONTROL_STEPS,
            grasp: GraspMode::Fixed,
            grasp_bound: 0.05,
            grasp_rotation_bound: 0.3,
        }
    }
}

impl ControlConfig {
    /// The damping threshold of each task's level: `task_damping`'s, else
    /// `damping_threshold`.
    pub fn damping_thresholds(&self) -> DampingThresholds {
        let or = |t: Option<f64>| t.unwrap_or(self.damping_threshold);
        DampingThresholds {
            balance: or(self.task_damping.balance),
            position: or(self.task_damping.position),
            manipulability: or(self.task_damping.manipulability),
        }
    }
}

/// The position target of the end-effector(s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Keep the initial hand positions.
    Hold,
    /// Move the (single) end-effector to this world point.
    Point([f64; 3]),
}

impl Serialize for Target {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Target::Hold => serializer.serialize_str("hold"),
            Target::Point(p) => p.serialize(serializer),
        }
    }
}

impl<'de> Deserialize<'de> for Target {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct TargetVisitor;
        impl<'de> Visitor<'de> for TargetVisitor {
            type Value = Target;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("`hold` or a point [x, y, z]")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Target, E> {
                if v == "hold" {
                    Ok(Target::Hold)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Target, A::Error> {
                let mut p = [0.0; 3];
                for (i, slot) in p.iter_mut().enumerate() {
                    *slot = seq
                        .next_element()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<f64>()?.is_some() {
                    return Err(de::Error::invalid_length(4, &self));
                }
                Ok(Target::Point(p))
            }
        }
        deserializer.deserialize_any(TargetVisitor)
    }
}

/// `desired:` the source of the desired manipulability profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Desired {
    /// GMR of the model learned from the demonstrations (default).
    #[default]
    Learned,
    /// A constant 3 x 3 SPD matrix (rows).
    Constant([[f64; 3]; 3]),
    /// A profile CSV as `mantra reproduce` writes, relative to the scenario file.
    Profile(PathBuf),
}

/// `physics:` simulator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsConfig {
    /// Physics time step in s; the control period must be a whole multiple of it.
    pub step: f64,
    /// Actuation mode.
    pub actuation: Actuation,
    /// Rapier solver iterations per physics step (the simulator's default when absent).
    pub solver_iterations: Option<usize>,
    /// Projected Gauss-Seidel sweeps per solver iteration (the simulator's default when
    /// absent).
    pub pgs_iterations: Option<usize>,
    /// Solve friction in the position-correcting pass too (the simulator's default when
    /// absent).
    pub friction_in_bias_pass: Option<bool>,
    /// Actuated joints held at their initial value (the `frozen_joints` of the robot's
    /// description when absent; wheels are always locked).
    pub frozen_joints: Option<Vec<String>>,
    /// Gains of the joint motors in motors mode (the simulator's when absent; ignored in
    /// kinematic mode).
    pub motor_gains: Option<MotorGainsConfig>,
    /// How motors mode cuts the robot into multibodies (ignored in kinematic mode).
    pub multibody_split: MultibodySplit,
}

/// `physics.motor_gains:` the joint motors' gains ([`crate::sim::MotorGains`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct MotorGainsConfig {
    /// Position gain `w^2`, 1/s^2 (the simulator's, `1e5`, when absent).
    pub stiffness: Option<f64>,
    /// Velocity gain, 1/s (critical damping `2 sqrt(stiffness)` when absent).
    pub damping: Option<f64>,
}

impl MotorGainsConfig {
    /// The gains: a missing stiffness is the simulator's default, a missing damping the
    /// critical one for the stiffness given, `2 sqrt(stiffness)` (the simulator's default
    /// when neither is given).
    pub fn gains(&self) -> MotorGains {
        let default = MotorGains::default();
        match self.stiffness {
            None => MotorGains {
                stiffness: default.stiffness,
                damping: self.damping.unwrap_or(default.damping),
            },
            Some(stiffness) => MotorGains {
                stiffness,
                damping: self.damping.unwrap_or(2.0 * stiffness.sqrt()),
            },
        }
    }
}

impl Default for PhysicsConfig {
    fn default() -> Self {
        PhysicsConfig {
            step: 0.002,
            actuation: Actuation::Kinematic,
            solver_iterations: None,
            pgs_iterations: None,
            friction_in_bias_pass: None,
            frozen_joints: None,
            motor_gains: None,
            multibody_split: MultibodySplit::Whole,
        }
    }
}

/// `output:` where a run writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Output directory, relative to the scenario file (default `results/NAME` under the current folder).
    pub directory: Option<PathBuf>,
}
