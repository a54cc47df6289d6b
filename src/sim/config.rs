//! The plain configuration of a simulated world: physics settings, actuation, the load and
//! the static props. Every field has a default, so a scenario file only names what it changes.

use serde::{Deserialize, Serialize};

use super::error::SimError;

/// How the robot's actuated joints follow the joint-velocity command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Actuation {
    /// The joints are Rapier kinematic multibody joints: over every control period of length
    /// `T` a joint moves exactly `q <- q + T qdot_cmd` (the command clamped so that `q` stays
    /// inside its URDF limits). The base and the load are dynamic and answer contacts and
    /// gravity.
    #[default]
    Kinematic,
    /// The joints are dynamic and driven by Rapier joint motors that track the integrated
    /// command: target position `q_ref <- q_ref + h qdot_cmd` at every physics step `h`
    /// (clamped to the limits), target velocity `qdot_cmd`, motor force bounded by the URDF
    /// effort limit. Gravity and the load really load the joints.
    Motors,
}

/// Gains of the joint motors used by [`Actuation::Motors`].
///
/// Rapier's acceleration-based motor model is used: the motor asks for the joint
/// acceleration `stiffness (q_ref - q) + damping (qdot_ref - qdot)` (scaled by the joint's
/// effective inertia, so the same gains suit light wrist and heavy hip joints), within the
/// effort limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorGains {
    /// Position gain, 1/s^2.
    pub stiffness: f64,
    /// Velocity gain, 1/s.
    pub damping: f64,
}

impl Default for MotorGains {
    fn default() -> Self {
        Self {
            stiffness: 1.0e4,
            damping: 2.0e2,
        }
    }
}

/// The box carried between the two hands (paper task C5): a uniform box of the given mass and
/// size, centred between the hands, its axes those of the base (yaw only), attached to both
/// hands by fixed joints at start (a tight grasp).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LoadConfig {
    /// Mass in kg (> 0).
    pub mass: f64,
    /// Full edge lengths along the load's x, y, z axes in m (each > 0).
    pub size: [f64; 3],
    /// Friction coefficient of the load's surface against the ground and the props.
    pub friction: f64,
}

impl Default for LoadConfig {
    fn default() -> Self {
        Self {
            mass: 5.0,
            size: [0.30, 0.30, 0.20],
            friction: 0.8,
        }
    }
}

/// A static box (a table or a shelf): centre position, yaw about the world z axis and size.
/// The top face is at height `position[2] + size[2] / 2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxProp {
    /// A name for error messages and readout.
    pub name: String,
    /// Centre of the box in world coordinates, m.
    pub position: [f64; 3],
    /// Rotation about the world z axis, rad.
    #[serde(default)]
    pub yaw: f64,
    /// Full edge lengths, m (each > 0).
    pub size: [f64; 3],
    /// Friction coefficient of its surface.
    #[serde(default = "default_prop_friction")]
    pub friction: f64,
}

fn default_prop_friction() -> f64 {
    0.8
}

/// Limits beyond which the base is considered fallen and the run stops.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FallLimits {
    /// Largest allowed drop of the base origin below its initial height, m.
    pub max_height_drop: f64,
    /// Largest allowed rise of the base origin above its initial height, m.
    pub max_height_rise: f64,
    /// Largest allowed tilt (angle between the base z axis and the world z axis), degrees.
    pub max_tilt_deg: f64,
}

impl Default for FallLimits {
    fn default() -> Self {
        Self {
            max_height_drop: 0.25,
            max_height_rise: 0.25,
            max_tilt_deg: 20.0,
        }
    }
}

/// The robot links the simulator gives a role: the feet (wheels, each a ball-shaped contact of
/// radius [`RobotLinks::wheel_radius`] at the link origin) and the two hands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotLinks {
    /// Wheel links, in the order of [`super::RobotState::foot_forces`]. Their joints to the
    /// legs are always frozen (wheels locked).
    pub feet: Vec<String>,
    /// Wheel radius, m; `None` takes it from the wheel link's URDF collision cylinder or sphere.
    pub wheel_radius: Option<f64>,
    /// The left and the right hand link (`None` for a robot without hands).
    pub hands: Option<[String; 2]>,
}

impl Default for RobotLinks {
    fn default() -> Self {
        Self {
            feet: (1..=4).map(|i| format!("wheel_{i}")).collect(),
            wheel_radius: None,
            hands: Some(["arm1_8".to_string(), "arm2_8".to_string()]),
        }
    }
}

/// Everything that defines a simulated world besides the URDF and the initial posture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Gravity vector in world coordinates, m/s^2.
    pub gravity: [f64; 3],
    /// Friction coefficient between the wheels and the ground (the ground and the wheel
    /// colliders both carry it, so their average is this value).
    pub ground_friction: f64,
    /// Physics step h, s.
    pub physics_step: f64,
    /// Control period T, s: one [`super::World::step`] advances T; it must be a whole
    /// multiple of the physics step.
    pub control_period: f64,
    /// Rapier solver iterations per physics step (each one a substep that recomputes the
    /// multibody mass matrix: the main cost of a step).
    pub solver_iterations: usize,
    /// How the joints follow the command.
    pub actuation: Actuation,
    /// Motor gains for [`Actuation::Motors`].
    pub motor_gains: MotorGains,
    /// Actuated joints held at their initial value (fixed in the physics, their command
    /// ignored, their read-back velocity zero). The wheel joints are always added.
    pub frozen_joints: Vec<String>,
    /// Merge links attached by fixed joints (and frozen joints) into one rigid body each:
    /// fewer links in the multibody, same dynamics.
    pub merge_fixed_links: bool,
    /// Named robot links: feet and hands.
    pub links: RobotLinks,
    /// The optional carried box.
    pub load: Option<LoadConfig>,
    /// Static boxes: tables and shelves.
    pub props: Vec<BoxProp>,
    /// Fall detection limits.
    pub fall: FallLimits,
    /// Tolerance on joint limits before a run stops with a joint-limit error, rad or m.
    pub joint_limit_tolerance: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            gravity: [0.0, 0.0, -9.81],
            ground_friction: 1.0,
            physics_step: 0.002,
            control_period: 0.01,
            solver_iterations: 4,
            actuation: Actuation::Kinematic,
            motor_gains: MotorGains::default(),
            frozen_joints: [
                "neck_yaw",
                "neck_pitch",
                "neck_velodyne",
                "j_ft_1",
                "j_ft_2",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            merge_fixed_links: true,
            links: RobotLinks::default(),
            load: None,
            props: Vec::new(),
            fall: FallLimits::default(),
            joint_limit_tolerance: 1.0e-3,
        }
    }
}

fn positive(key: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidConfig {
            key: key.to_string(),
            message: format!("must be a finite number > 0, got {value}"),
        })
    }
}

fn non_negative(key: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidConfig {
            key: key.to_string(),
            message: format!("must be a finite number >= 0, got {value}"),
        })
    }
}

fn finite(key: &str, value: f64) -> Result<(), SimError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::InvalidConfig {
            key: key.to_string(),
            message: format!("must be finite, got {value}"),
        })
    }
}

impl SimConfig {
    /// Number of physics steps per control period, `round(T / h)`.
    pub fn substeps(&self) -> usize {
        (self.control_period / self.physics_step).round() as usize
    }

    /// Checks every number of the configuration (the robot-dependent checks, such as link
    /// names, are made when the world is built). Errors name the offending key, e.g.
    /// `load.mass`.
    pub fn validate(&self) -> Result<(), SimError> {
        for (i, g) in self.gravity.iter().enumerate() {
            finite(&format!("gravity[{i}]"), *g)?;
        }
        non_negative("ground_friction", self.ground_friction)?;
        positive("physics_step", self.physics_step)?;
        positive("control_period", self.control_period)?;
        let ratio = self.control_period / self.physics_step;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-6 * ratio {
            return Err(SimError::InvalidConfig {
                key: "control_period".to_string(),
                message: format!(
                    "must be a whole multiple of physics_step ({} s), got {} s",
                    self.physics_step, self.control_period
                ),
            });
        }
        if self.solver_iterations == 0 {
            return Err(SimError::InvalidConfig {
                key: "solver_iterations".to_string(),
                message: "must be at least 1".to_string(),
            });
        }
        non_negative("motor_gains.stiffness", self.motor_gains.stiffness)?;
        non_negative("motor_gains.damping", self.motor_gains.damping)?;
        if let Some(r) = self.links.wheel_radius {
            positive("links.wheel_radius", r)?;
        }
        if let Some(load) = &self.load {
            positive("load.mass", load.mass)?;
            for (i, s) in load.size.iter().enumerate() {
                positive(&format!("load.size[{i}]"), *s)?;
            }
            non_negative("load.friction", load.friction)?;
        }
        for (k, prop) in self.props.iter().enumerate() {
            let key = |field: &str| format!("props[{k}] ({}).{field}", prop.name);
            for (i, p) in prop.position.iter().enumerate() {
                finite(&key(&format!("position[{i}]")), *p)?;
            }
            finite(&key("yaw"), prop.yaw)?;
            for (i, s) in prop.size.iter().enumerate() {
                positive(&key(&format!("size[{i}]")), *s)?;
            }
            non_negative(&key("friction"), prop.friction)?;
        }
        positive("fall.max_height_drop", self.fall.max_height_drop)?;
        positive("fall.max_height_rise", self.fall.max_height_rise)?;
        positive("fall.max_tilt_deg", self.fall.max_tilt_deg)?;
        non_negative("joint_limit_tolerance", self.joint_limit_tolerance)?;
        Ok(())
    }
}
