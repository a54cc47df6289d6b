//! The plain configuration of a simulated world: physics settings, actuation, the load and
//! the static props. Every field has a default, so a scenario file only names what it changes.

use serde::{Deserialize, Serialize};

use super::error::SimError;
use crate::robot::RobotDescription;
use crate::sides::{Side, Sides};

/// How the robot's actuated joints follow the joint-velocity command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Actuation {
    /// The joints are prescribed: over every control period of length `T` a joint moves
    /// exactly `q <- q + T qdot_cmd` (the command clamped so that `q` stays inside its URDF
    /// limits), as a fixed multibody joint whose frame is rewritten every physics step, so
    /// Rapier's multibody has only the 6 DoF of its free root. The base follows the
    /// articulated robot's momentum balance and the contacts see the joint motion
    /// (`docs/method.md` 9.4). The base and the load are dynamic and answer contacts and
    /// gravity. Trade-off: 0.08 ms per 2 ms physics step against 0.48 ms for motors (2026-12-18),
    /// but no joint compliance and no torque limits.
    #[default]
    Kinematic,
    /// The joints are dynamic and driven by Rapier joint motors that track the integrated
    /// command: target position `q_ref <- q_ref + h qdot_cmd` at every physics step `h`
    /// (clamped to the limits), target velocity `qdot_cmd`, motor force bounded by the URDF
    /// effort limit. Gravity and the load really load the joints.
    Motors,
}

impl Actuation {
    /// The mode's name in scenario files (`kinematic`, `motors`).
    pub fn as_str(self) -> &'static str {
        match self {
            Actuation::Kinematic => "kinematic",
            Actuation::Motors => "motors",
        }
    }
}

/// How [`Actuation::Motors`] cuts the robot into Rapier multibodies (a scenario's
/// `physics.multibody_split`; ignored in kinematic mode, whose robot is one rigid body).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MultibodySplit {
    /// The whole robot is one multibody of reduced coordinates: every joint is exact (no
    /// gap between the links), but Rapier's mass matrix update costs links x DoF^2, the most
    /// of the 0.48 ms of a 2 ms physics step (41 DoF, 2026-12-18).
    #[default]
    Whole,
    /// The trunk (base, torso, arms, head) is one multibody and every leg another one with a
    /// free root, each leg held to the base at its hip joint by an impulse joint that carries
    /// the hip's motor (same gains, same effort limit) and limits. The multibodies are
    /// smaller (21 DoF and 4 x 10, 61 in all, instead of one of 41), so a physics step costs
    /// a third; but the hips are solved iteratively and open by a small gap between their
    /// two frames ([`super::World::joint_gap`], 0.05 mm), and the legs' acceleration-based
    /// motors, scaled by a leg's own inertia instead of the whole robot's, sag more under
    /// the weight. Not the default: `docs/method.md` 8.2 has the figures.
    Legs,
}

/// Gains of the joint motors used by [`Actuation::Motors`] (a scenario's `physics.motor_gains`).
///
/// Rapier's acceleration-based motor model is used: the motor is an implicit (soft-constraint)
/// spring-damper that asks for the joint acceleration `stiffness (q_ref - q) + damping
/// (qdot_ref - qdot)`, scaled by the joint's effective inertia (the inverse of the diagonal of
/// the multibody's inverse mass matrix), so the same gains suit light wrist and heavy hip
/// joints; the motor torque is clamped to the URDF effort limit.
///
/// The defaults, `stiffness = w^2` and `damping = 2 w` with `w = 316 rad/s` (critical
/// damping), keep the standing robot within 0.6 mm of its start (largest joint sag 1.3 mrad,
/// at the knees): at `w = 100 rad/s` (stiffness 1e4, damping 200) the legs sag 13 mrad and the base
/// drops 2.8 mm. The implicit motor stays stable at `w h = 0.63` (h = 2 ms, one substep).
/// No gravity feed-forward is added: at these gains the sag it would remove is already below
/// the standing tolerances, and the feet's share of the load is not known in advance.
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
            stiffness: 1.0e5,
            damping: 632.0,
        }
    }
}

/// The box carried between the two hands (paper task C5): a uniform box of the given mass and
/// size, centred between the hands, its axes those of the base (yaw only), attached to both
/// hands by fixed joints at start (a tight grasp). In a scenario file (`world.load`) the mass
/// is required, the size and the friction have the defaults below.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadConfig {
    /// Mass in kg (> 0; 5 kg in [`LoadConfig::default`], the paper's C5).
    pub mass: f64,
    /// Full edge lengths along the load's x, y, z axes in m (each > 0; default 0.30 x 0.30 x
    /// 0.20 m).
    #[serde(default = "default_load_size")]
    pub size: [f64; 3],
    /// Coulomb friction coefficient of the load's surface against the ground and the props
    /// (default 0.8).
    #[serde(default = "default_surface_friction")]
    pub friction: f64,
}

fn default_load_size() -> [f64; 3] {
    [0.30, 0.30, 0.20]
}

/// The friction coefficient of the load's and the props' surfaces unless a file gives one.
fn default_surface_friction() -> f64 {
    0.8
}

impl Default for LoadConfig {
    fn default() -> Self {
        Self {
            mass: 5.0,
            size: default_load_size(),
            friction: default_surface_friction(),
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
    /// Rotation about the world z axis, rad (default 0).
    #[serde(default)]
    pub yaw: f64,
    /// Full edge lengths, m (each > 0).
    pub size: [f64; 3],
    /// Coulomb friction coefficient of its surface (default 0.8).
    #[serde(default = "default_surface_friction")]
    pub friction: f64,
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
/// radius [`RobotLinks::wheel_radius`] at the link origin) and the two hands. The default names
/// none; [`SimConfig::for_robot`] takes them from the robot's description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct RobotLinks {
    /// Wheel links, in the order of [`super::RobotState::foot_forces`]. Their joints to the
    /// legs are always frozen (wheels locked).
    pub feet: Vec<String>,
    /// Wheel radius, m; `None` takes it from the wheel link's URDF collision cylinder or sphere.
    pub wheel_radius: Option<f64>,
    /// The right and the left hand link (`None` for a robot without two hands).
    pub hands: Option<Sides<String>>,
}

impl From<&RobotDescription> for RobotLinks {
    /// The feet, the wheel radius and (when the robot has both) the hands of the description.
    fn from(robot: &RobotDescription) -> RobotLinks {
        let hands = match (robot.hand(Side::Right), robot.hand(Side::Left)) {
            (Some(right), Some(left)) => Some(Sides::new(right.to_string(), left.to_string())),
            _ => None,
        };
        RobotLinks {
            feet: robot.feet.clone(),
            wheel_radius: robot.wheel_radius,
            hands,
        }
    }
}

/// The pose the floating base starts in: position of the base link origin (m) and unit
/// quaternion `[w, x, y, z]`, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BasePose {
    /// Position of the base link origin, m.
    pub position: [f64; 3],
    /// Orientation as a unit quaternion `[w, x, y, z]`.
    pub quaternion: [f64; 4],
}

/// Everything that defines a simulated world besides the URDF and the initial posture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// Gravity vector in world coordinates, m/s^2.
    pub gravity: [f64; 3],
    /// Whether the world has the ground plane z = 0. Without it nothing touches the robot
    /// (with zero gravity its momentum is then conserved: the momentum tests use this).
    pub ground: bool,
    /// Where the base starts. `None` puts it level at x = y = 0, at the height where the
    /// lowest wheel just touches the ground.
    pub base_pose: Option<BasePose>,
    /// Friction coefficient between the wheels and the ground (the ground and the wheel
    /// colliders both carry it, so their average is this value).
    pub ground_friction: f64,
    /// Physics step h, s.
    pub physics_step: f64,
    /// Control period T, s: one [`super::World::step`] advances T; it must be a whole
    /// multiple of the physics step.
    pub control_period: f64,
    /// Rapier solver iterations per physics step (`num_solver_iterations`): each one is a
    /// substep of `h / n` that recomputes and factorizes the dense multibody mass matrix, about
    /// 80 % of the cost of a step, so the step time grows almost linearly with it. Default 1:
    /// the standing, carrying and transfer tests keep their accuracy with one substep and
    /// [`SimConfig::pgs_iterations`] sweeps inside it.
    pub solver_iterations: usize,
    /// Projected Gauss-Seidel sweeps over the constraints (contacts, motors, the load's joints)
    /// inside every substep (`num_internal_pgs_iterations`, at least 1). They reuse the
    /// substep's factorized mass matrix, so they are cheap; with one substep, 4 sweeps make
    /// the motors and contacts converge (read-back joint velocities of the standing robot below
    /// 0.005 rad/s instead of up to 0.2 rad/s with 1 sweep).
    pub pgs_iterations: usize,
    /// Constraint sweeps without position correction after every substep
    /// (`num_internal_stabilization_iterations`; 0 leaves the biased velocities).
    pub stabilization_iterations: usize,
    /// Solve friction in the position-correcting (biased) pass too, not only in the
    /// stabilization pass (`friction_in_bias_pass`; Rapier's default is off). Off, the
    /// positions are integrated with velocities solved without friction, so wherever the legs
    /// push sideways on the ground (joint motors holding the four legs against each other
    /// through the ground) the feet slide a little at every step: standing 10 s in motor mode,
    /// the base crept 22 mm with Rapier's solver defaults and 10 cm at the default settings.
    /// On, it stays within 0.6 mm. Standing in kinematic mode drifts under 0.1 mm with it and
    /// 0.3 mm without (4 solver iterations) in 10 s.
    pub friction_in_bias_pass: bool,
    /// How the joints follow the command.
    pub actuation: Actuation,
    /// Motor gains for [`Actuation::Motors`].
    pub motor_gains: MotorGains,
    /// How [`Actuation::Motors`] cuts the robot into multibodies.
    pub multibody_split: MultibodySplit,
    /// Actuated joints held at their initial value (fixed in the physics, their command
    /// ignored, their read-back velocity zero). The wheel joints are always added. The
    /// default is none; [`SimConfig::for_robot`] takes the description's `frozen_joints`.
    pub frozen_joints: Vec<String>,
    /// Merge links attached by fixed joints (and frozen joints) into one rigid body each:
    /// fewer links in the multibody, same dynamics.
    pub merge_fixed_links: bool,
    /// Named robot links: feet and hands (none by default; see [`SimConfig::for_robot`]).
    pub links: RobotLinks,
    /// The optional carried box.
    pub load: Option<LoadConfig>,
    /// Static boxes: tables and shelves.
    pub props: Vec<BoxProp>,
    /// Fall detection limits.
    pub fall: FallLimits,
    /// How far a joint may leave its URDF range before the run stops with a joint-limit
    /// error, rad or m. Kinematic joints never leave it (their command is clamped). In
    /// [`Actuation::Motors`] the bounds are Rapier's multibody joint limits, soft constraints
    /// that push an overshooting joint back within a few steps: a PD motor stopping at a bound
    /// overshoots it (1.6 mrad measured on the shoulder of the straight-legged reach), which
    /// is a saturation, not a failure. Default 0.01 rad (0.57 deg).
    pub joint_limit_tolerance: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            gravity: [0.0, 0.0, -9.81],
            ground: true,
            base_pose: None,
            ground_friction: 1.0,
            physics_step: 0.002,
            control_period: 0.01,
            solver_iterations: 1,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            friction_in_bias_pass: true,
            actuation: Actuation::Kinematic,
            motor_gains: MotorGains::default(),
            multibody_split: MultibodySplit::Whole,
            frozen_joints: Vec::new(),
            merge_fixed_links: true,
            links: RobotLinks::default(),
            load: None,
            props: Vec::new(),
            fall: FallLimits::default(),
            joint_limit_tolerance: 1.0e-2,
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
    /// The default settings for `robot`: its feet, hands and frozen joints.
    pub fn for_robot(robot: &RobotDescription) -> SimConfig {
        SimConfig {
            frozen_joints: robot.frozen_joints.clone(),
            links: RobotLinks::from(robot),
            ..SimConfig::default()
        }
    }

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
        if let Some(base) = &self.base_pose {
            for (i, p) in base.position.iter().enumerate() {
                finite(&format!("base_pose.position[{i}]"), *p)?;
            }
            for (i, w) in base.quaternion.iter().enumerate() {
                finite(&format!("base_pose.quaternion[{i}]"), *w)?;
            }
            let norm = base.quaternion.iter().map(|w| w * w).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-6 {
                return Err(SimError::InvalidConfig {
                    key: "base_pose.quaternion".to_string(),
                    message: format!("must be a unit quaternion [w, x, y, z], its norm is {norm}"),
                });
            }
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
        if self.pgs_iterations == 0 {
            return Err(SimError::InvalidConfig {
                key: "pgs_iterations".to_string(),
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
