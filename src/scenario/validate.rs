//! Range and consistency checks of a resolved scenario, before anything runs.

use std::path::Path;

use super::KeyOrigins;
use super::error::ScenarioError;
use super::schema::{Desired, GraspMode, Scenario, Target, TransferTask};
use crate::human::synthetic::{STATURE_RANGE, stature_is_covered};
use crate::robot::{JointGroup, RobotDescription};
use crate::sides::Side;

/// The largest motor gain a scenario may give (`physics.motor_gains`): the physics engine
/// computes in single precision, and a gain of 1e300 reaches it as infinity (the run then
/// fails at its first control step with a joint far past its limit).
const MAX_MOTOR_GAIN: f64 = 1e12;

/// The actions of each task, in the task's order (method.md section 4).
pub fn task_actions(task: TransferTask) -> &'static [&'static str] {
    match task {
        TransferTask::Sm => &["Re", "Pi", "Ca", "Pl", "Fm", "Sc", "Rl"],
        TransferTask::C5 => &["Pi", "Ca", "Pl"],
    }
}

struct Checker<'a> {
    file: &'a Path,
    origins: &'a KeyOrigins,
}

impl Checker<'_> {
    fn err(&self, key: &str, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid {
            file: self.file.to_path_buf(),
            line: self.origins.line_of(key),
            key: key.to_string(),
            set_by: self.origins.set_by(key).map(str::to_string),
            message: message.into(),
        }
    }

    fn positive(&self, key: &str, v: f64) -> Result<(), ScenarioError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.err(key, format!("must be a positive number, got {v}")))
        }
    }

    fn non_negative(&self, key: &str, v: f64) -> Result<(), ScenarioError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.err(key, format!("must be zero or positive, got {v}")))
        }
    }

    fn finite(&self, key: &str, v: &[f64]) -> Result<(), ScenarioError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(self.err(key, "must be finite numbers"))
        }
    }

    fn exists(&self, key: &str, path: &Path) -> Result<(), ScenarioError> {
        if path.is_file() {
            Ok(())
        } else {
            Err(self.err(key, format!("file {} does not exist", path.display())))
        }
    }
}

/// Checks the name and the robot of a scenario whose paths are resolved: the URDF, read,
/// and the robot's description beside it, read and checked against it.
pub(super) fn robot(
    s: &Scenario,
    file: &Path,
    origins: &KeyOrigins,
) -> Result<(urdf_rs::Robot, RobotDescription), ScenarioError> {
    let c = Checker { file, origins };
    if s.name.trim().is_empty() || s.name.contains(['/', '\\']) {
        return Err(c.err("name", "must be a non-empty name without path separators"));
    }
    c.exists("robot.urdf", &s.robot.urdf)?;
    let robot = urdf_rs::read_file(&s.robot.urdf)
        .map_err(|e| c.err("robot.urdf", format!("cannot read the URDF: {e}")))?;
    let description =
        RobotDescription::beside(&s.robot.urdf).map_err(|source| ScenarioError::Robot {
            file: file.to_path_buf(),
            line: origins.line_of("robot.urdf"),
            set_by: origins.set_by("robot.urdf").map(str::to_string),
            source: Box::new(source),
        })?;
    Ok((robot, description))
}

/// The largest gravity magnitude a scenario may give, m/s^2 (about 10 g; Jupiter's surface
/// gravity is 24.8).
const MAX_GRAVITY: f64 = 100.0;

/// One group of checks of a resolved scenario on its URDF robot.
type SectionCheck = fn(&Checker, &Scenario, &urdf_rs::Robot) -> Result<(), ScenarioError>;

/// The checks of a resolved scenario, section by section, in the order their errors are
/// reported: the first failing check names the scenario's error.
const CHECKS: &[SectionCheck] = &[
    robot_posture,
    world,
    demonstrations_source,
    demonstrations_actions,
    learning,
    control_timing,
    control_gains,
    control_damping,
    control_scaling,
    control_hands,
    control_grasp,
    control_target,
    control_ellipsoid_joints,
    desired,
    physics_solver,
    physics_motor_gains,
    physics_frozen_joints,
    physics_step_divides_period,
];

/// Checks every value of a resolved scenario on its URDF `robot`; the first problem found
/// is returned.
pub(super) fn validate(
    s: &Scenario,
    robot: &urdf_rs::Robot,
    file: &Path,
    origins: &KeyOrigins,
) -> Result<(), ScenarioError> {
    let c = Checker { file, origins };
    CHECKS.iter().try_for_each(|check| check(&c, s, robot))
}

/// `robot.posture` names a posture.
fn robot_posture(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    if s.robot.posture.trim().is_empty() {
        return Err(c.err("robot.posture", "must name a posture"));
    }
    Ok(())
}

/// `world`: a gravity the robot can stand in, frictions, the load's and the props' sizes,
/// and a load for task c5.
fn world(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    c.finite("world.gravity", &s.world.gravity)?;
    let g = s.world.gravity;
    let magnitude = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    if magnitude > MAX_GRAVITY || g[2] > 0.0 {
        return Err(c.err(
            "world.gravity",
            format!(
                "{g:?} m/s^2 is not a gravity the robot can stand in: give at most {MAX_GRAVITY} m/s^2 (Earth's is [0, 0, -9.81]), pointing down or sideways (z <= 0)"
            ),
        ));
    }
    c.non_negative("world.ground_friction", s.world.ground_friction)?;
    if let Some(load) = &s.world.load {
        c.positive("world.load.mass", load.mass)?;
        for v in load.size {
            c.positive("world.load.size", v)?;
        }
        c.non_negative("world.load.friction", load.friction)?;
    }
    for (i, prop) in s.world.props.iter().enumerate() {
        c.finite(&format!("world.props.{i}.position"), &prop.position)?;
        c.finite(&format!("world.props.{i}.yaw"), &[prop.yaw])?;
        for v in prop.size {
            c.positive(&format!("world.props.{i}.size"), v)?;
        }
        c.non_negative(&format!("world.props.{i}.friction"), prop.friction)?;
    }
    if s.task == TransferTask::C5 && s.world.load.is_none() {
        return Err(c.err("world.load", "task c5 carries a load: give `world.load`"));
    }
    Ok(())
}

/// `demonstrations`: either a file that exists or a synthetic participant of a covered
/// stature demonstrating the scenario's task, not both.
fn demonstrations_source(
    c: &Checker,
    s: &Scenario,
    _: &urdf_rs::Robot,
) -> Result<(), ScenarioError> {
    let d = &s.demonstrations;
    match (&d.synthetic, &d.file) {
        (Some(_), Some(_)) => {
            return Err(c.err(
                "demonstrations",
                "give either `synthetic` or `file`, not both",
            ));
        }
        (None, Some(file)) => c.exists("demonstrations.file", file)?,
        (Some(syn), None) => {
            if syn.trials == 0 {
                return Err(c.err("demonstrations.synthetic.trials", "must be at least 1"));
            }
            let (low, high) = STATURE_RANGE;
            if !stature_is_covered(syn.stature) {
                return Err(c.err(
                    "demonstrations.synthetic.stature",
                    format!(
                        "must be a stature the synthetic participant covers, inside {low}..{high} m, got {}",
                        syn.stature
                    ),
                ));
            }
            if let Some(task) = syn.task
                && task != s.task
            {
                return Err(c.err(
                    "demonstrations.synthetic.task",
                    format!("demonstrates {task} but the scenario's task is {}", s.task),
                ));
            }
        }
        (None, None) => {}
    }
    Ok(())
}

/// `demonstrations.actions`: at least one action of the task, distinct and in the task's
/// order.
fn demonstrations_actions(
    c: &Checker,
    s: &Scenario,
    _: &urdf_rs::Robot,
) -> Result<(), ScenarioError> {
    let known = task_actions(s.task);
    let actions = s.actions();
    if actions.is_empty() {
        return Err(c.err("demonstrations.actions", "at least one action is needed"));
    }
    let mut last = None;
    for (i, a) in actions.iter().enumerate() {
        let key = format!("demonstrations.actions.{i}");
        let pos = known.iter().position(|k| k == a).ok_or_else(|| {
            c.err(
                &key,
                format!(
                    "`{a}` is not an action of task {} (one of {})",
                    s.task,
                    known.join(", ")
                ),
            )
        })?;
        if last.is_some_and(|l| pos <= l) {
            return Err(c.err(
                &key,
                format!(
                    "actions must be distinct and in the task's order ({})",
                    known.join(", ")
                ),
            ));
        }
        last = Some(pos);
    }
    Ok(())
}

/// `learning.states`: at least one state.
fn learning(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    if s.learning.states == 0 {
        return Err(c.err("learning.states", "must be at least 1"));
    }
    Ok(())
}

/// `control` timing: a positive duration and period, a switch time inside the run, and no
/// more control steps than `control.max_steps`.
fn control_timing(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let ctl = &s.control;
    c.positive("control.duration", ctl.duration)?;
    c.positive("control.period", ctl.period)?;
    if !(ctl.switch_time.is_finite() && (0.0..=ctl.duration).contains(&ctl.switch_time)) {
        return Err(c.err(
            "control.switch_time",
            format!(
                "must lie in [0, duration = {}], got {}",
                ctl.duration, ctl.switch_time
            ),
        ));
    }
    if ctl.period > ctl.duration {
        return Err(c.err("control.period", "is longer than the duration"));
    }
    if ctl.max_steps == 0 {
        return Err(c.err("control.max_steps", "must be at least 1"));
    }
    let steps = (ctl.duration / ctl.period).round();
    if steps > ctl.max_steps as f64 {
        return Err(c.err(
            "control.duration",
            format!(
                "{} s at a control period of {} s is {steps:.0} control steps, more than \
                 `control.max_steps` = {} (memory and time grow with the steps): shorten the \
                 run, or raise `control.max_steps` if the machine can hold it",
                ctl.duration, ctl.period, ctl.max_steps
            ),
        ));
    }
    Ok(())
}

/// `control.gains`: each gain zero or positive, and small enough on the control period for
/// the error to converge.
fn control_gains(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let ctl = &s.control;
    let gains = [
        ("control.gains.position", ctl.gains.position),
        ("control.gains.manipulability", ctl.gains.manipulability),
        ("control.gains.com", ctl.gains.com),
        ("control.gains.feet", ctl.gains.feet),
    ];
    for (key, k) in gains {
        c.non_negative(key, k)?;
    }
    for (key, k) in gains {
        if k * ctl.period >= 1.0 {
            return Err(c.err(
                key,
                format!(
                    "gain x period = {:.3} must stay below 1 (about 0.1-0.3), or the error diverges",
                    k * ctl.period
                ),
            ));
        }
    }
    Ok(())
}

/// `control` damping: the damping threshold, the tasks' damping and the oscillation guard.
fn control_damping(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let ctl = &s.control;
    c.positive("control.damping_threshold", ctl.damping_threshold)?;
    for (key, value) in [
        ("control.task_damping.balance", ctl.task_damping.balance),
        ("control.task_damping.position", ctl.task_damping.position),
        (
            "control.task_damping.manipulability",
            ctl.task_damping.manipulability,
        ),
    ] {
        if let Some(t) = value {
            c.positive(key, t)?;
        }
    }
    let guard = &ctl.oscillation_guard;
    c.positive("control.oscillation_guard.reversal", guard.reversal)?;
    c.positive("control.oscillation_guard.damping", guard.damping)?;
    if guard.count == 0 {
        return Err(c.err(
            "control.oscillation_guard.count",
            "must be at least 1".to_string(),
        ));
    }
    if !(guard.release >= 0.0 && guard.release.is_finite()) {
        return Err(c.err(
            "control.oscillation_guard.release",
            format!("must be a finite number >= 0, got {}", guard.release),
        ));
    }
    Ok(())
}

/// `control` scaling: the time scaling's share of the velocity limits, the manipulability
/// yield, the manipulability error clamp and the reach time.
fn control_scaling(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let ctl = &s.control;
    let scaling = &ctl.time_scaling;
    c.positive("control.time_scaling.share", scaling.share)?;
    if scaling.share > 1.0 {
        return Err(c.err(
            "control.time_scaling.share",
            format!(
                "must be at most 1 (a share of the velocity limits), got {}",
                scaling.share
            ),
        ));
    }
    c.positive("control.time_scaling.recovery", scaling.recovery)?;
    let yielding = &ctl.manipulability_yield;
    c.positive("control.manipulability_yield.tolerance", yielding.tolerance)?;
    c.positive("control.manipulability_yield.recovery", yielding.recovery)?;
    c.positive(
        "control.manipulability_error_clamp",
        ctl.manipulability_error_clamp,
    )?;
    if let Some(t) = ctl.reach_time {
        c.positive("control.reach_time", t)?;
    }
    Ok(())
}

/// `control.end_effectors`: one link of the URDF per hand the task uses (the hands the
/// robot's description names, for c5), two different links for two hands.
fn control_hands(c: &Checker, s: &Scenario, robot: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let effectors = s.end_effectors();
    let sides: &[Side] = match s.task {
        TransferTask::Sm => &[Side::Right],
        TransferTask::C5 => &[Side::Right, Side::Left],
    };
    let wanted = sides.len();
    if let Some(description) = s.robot_description() {
        for side in sides {
            let name = side.as_str();
            match description.hand(*side) {
                None if effectors.len() != wanted => {
                    return Err(c.err(
                        "control.end_effectors",
                        format!(
                            "task {} uses the {name} hand, but the robot's description {} names none (`hands.{name}`): name it there, or give `control.end_effectors`",
                            s.task,
                            description.file.display()
                        ),
                    ));
                }
                Some(hand)
                    if s.task == TransferTask::C5 && !effectors.iter().any(|e| e == hand) =>
                {
                    return Err(c.err(
                        "control.end_effectors",
                        format!(
                            "task c5 holds the load with the right and the left hand: `{hand}`, the {name} hand of {}, is not an end-effector",
                            description.file.display()
                        ),
                    ));
                }
                _ => {}
            }
        }
    }
    if effectors.len() != wanted {
        return Err(c.err(
            "control.end_effectors",
            format!(
                "task {} needs {wanted} end-effector(s), got {}",
                s.task,
                effectors.len()
            ),
        ));
    }
    for (i, link) in effectors.iter().enumerate() {
        if !robot.links.iter().any(|l| &l.name == link) {
            return Err(c.err(
                &format!("control.end_effectors.{i}"),
                format!(
                    "link `{link}` is not in the URDF {}",
                    s.robot.urdf.display()
                ),
            ));
        }
    }
    if effectors.len() == 2 && effectors[0] == effectors[1] {
        return Err(c.err("control.end_effectors", "the two hands must differ"));
    }
    Ok(())
}

/// `control` grasp: its bounds, and a `relative` grasp only of a load held by two hands.
fn control_grasp(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let ctl = &s.control;
    c.positive("control.grasp_bound", ctl.grasp_bound)?;
    c.non_negative("control.grasp_rotation_bound", ctl.grasp_rotation_bound)?;
    if ctl.grasp == GraspMode::Relative && (s.world.load.is_none() || s.end_effectors().len() != 2)
    {
        return Err(c.err(
            "control.grasp",
            "a `relative` grasp needs a `world.load` gripped by two hands (task c5)",
        ));
    }
    Ok(())
}

/// `control.target`: a finite point, or `hold` for task c5.
fn control_target(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    match s.target() {
        Target::Hold => {}
        Target::Point(p) => {
            c.finite("control.target", &p)?;
            if s.task == TransferTask::C5 {
                return Err(c.err(
                    "control.target",
                    "task c5 holds both hands: the target must be `hold`",
                ));
            }
        }
    }
    Ok(())
}

/// `control.ellipsoid_joints`: at least one joint group, each a known one.
fn control_ellipsoid_joints(
    c: &Checker,
    s: &Scenario,
    _: &urdf_rs::Robot,
) -> Result<(), ScenarioError> {
    let groups = s.ellipsoid_joints();
    if groups.is_empty() {
        return Err(c.err("control.ellipsoid_joints", "name at least one joint group"));
    }
    for (i, group) in groups.iter().enumerate() {
        if group.parse::<JointGroup>().is_err() {
            let names: Vec<&str> = JointGroup::ALL.iter().map(|g| g.name()).collect();
            return Err(c.err(
                &format!("control.ellipsoid_joints.{i}"),
                format!(
                    "unknown joint group `{group}` (one of {})",
                    names.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// `desired`: a constant that is a symmetric positive definite matrix, or a profile file
/// that exists.
fn desired(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    match &s.desired {
        Desired::Learned => {}
        Desired::Constant(m) => {
            let flat: Vec<f64> = m.iter().flatten().copied().collect();
            c.finite("desired.constant", &flat)?;
            let mat = nalgebra::Matrix3::from_row_slice(&flat);
            if (mat - mat.transpose()).abs().max() > 1e-9 * mat.abs().max().max(1.0) {
                return Err(c.err("desired.constant", "must be a symmetric matrix"));
            }
            if mat.cholesky().is_none() {
                return Err(c.err("desired.constant", "must be positive definite"));
            }
        }
        Desired::Profile(p) => c.exists("desired.profile", p)?,
    }
    Ok(())
}

/// `physics` solver: a positive step and at least one iteration of each solver given.
fn physics_solver(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    c.positive("physics.step", s.physics.step)?;
    if s.physics.pgs_iterations == Some(0) {
        return Err(c.err("physics.pgs_iterations", "must be at least 1"));
    }
    if s.physics.solver_iterations == Some(0) {
        return Err(c.err("physics.solver_iterations", "must be at least 1"));
    }
    Ok(())
}

/// `physics.motor_gains`: a positive stiffness and a non-negative damping, each at most
/// [`MAX_MOTOR_GAIN`].
fn physics_motor_gains(c: &Checker, s: &Scenario, _: &urdf_rs::Robot) -> Result<(), ScenarioError> {
    let Some(gains) = &s.physics.motor_gains else {
        return Ok(());
    };
    let at_most = |key: &str, v: f64| {
        if v > MAX_MOTOR_GAIN {
            Err(c.err(
                key,
                format!(
                    "must be at most {MAX_MOTOR_GAIN:e} (the physics engine computes in \
                     single precision), got {v}"
                ),
            ))
        } else {
            Ok(())
        }
    };
    if let Some(k) = gains.stiffness {
        c.positive("physics.motor_gains.stiffness", k)?;
        at_most("physics.motor_gains.stiffness", k)?;
    }
    if let Some(d) = gains.damping {
        c.non_negative("physics.motor_gains.damping", d)?;
        at_most("physics.motor_gains.damping", d)?;
    }
    Ok(())
}

/// `physics.frozen_joints`: joints of the URDF.
fn physics_frozen_joints(
    c: &Checker,
    s: &Scenario,
    robot: &urdf_rs::Robot,
) -> Result<(), ScenarioError> {
    for (i, joint) in s.physics.frozen_joints.iter().flatten().enumerate() {
        if !robot.joints.iter().any(|j| &j.name == joint) {
            return Err(c.err(
                &format!("physics.frozen_joints.{i}"),
                format!(
                    "joint `{joint}` is not in the URDF {}",
                    s.robot.urdf.display()
                ),
            ));
        }
    }
    Ok(())
}

/// `physics.step`: the control period is a whole multiple of it.
fn physics_step_divides_period(
    c: &Checker,
    s: &Scenario,
    _: &urdf_rs::Robot,
) -> Result<(), ScenarioError> {
    let ratio = s.control.period / s.physics.step;
    if ratio < 0.999_999 || (ratio - ratio.round()).abs() > 1e-6 {
        return Err(c.err(
            "physics.step",
            format!(
                "the control period {} s must be a whole multiple of the physics step {} s",
                s.control.period, s.physics.step
            ),
        ));
    }
    Ok(())
}
