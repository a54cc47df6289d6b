//! Stepping a [`World`]: the joint-velocity command, one control period of physics steps
//! (motor mode here, kinematic mode in `sim/momentum.rs`), and the check after every
//! physics step.

use super::actuation::advance_motor_targets;
use super::config::Actuation;
use super::error::SimError;
use super::failure::{CheckedState, check};
use super::robot::to_iso;
use super::world::{RobotBody, World};

impl World {
    /// Sets the joint-velocity command (kinematics order, one entry per actuated joint),
    /// held until the next call. Entries of frozen joints are ignored. The command is
    /// realized by the next [`World::step`]s: exactly in kinematic mode (clamped so that no
    /// joint leaves its range within a control period), through the joint motors otherwise.
    pub fn send_command(&mut self, qdot: &[f64]) -> Result<(), SimError> {
        let n = self.description.joints.len();
        if qdot.len() != n {
            return Err(SimError::Length {
                what: "joint velocity command".to_string(),
                got: qdot.len(),
                expected: n,
            });
        }
        for (k, (value, joint)) in qdot.iter().zip(&self.description.joints).enumerate() {
            if !value.is_finite() {
                return Err(SimError::NonFiniteInput {
                    what: "joint velocity command".to_string(),
                    index: k,
                    joint: joint.name.clone(),
                    value: *value,
                });
            }
            self.command[k] = if joint.frozen { 0.0 } else { *value };
        }
        Ok(())
    }

    /// Advances one control period (`control_period / physics_step` physics steps) under the
    /// current command. After every physics step the state is checked; the first failure
    /// (non-finite state, fall, joint beyond its limit) stops the run and is returned, naming
    /// the physics step, and every later call returns it again. The world keeps the state
    /// reached at that step.
    pub fn step(&mut self) -> Result<(), SimError> {
        if let Some(failure) = &self.failure {
            return Err(failure.clone().into());
        }
        if self.config.actuation == Actuation::Kinematic {
            return self.step_prescribed();
        }
        let h = self.config.physics_step;
        let velocities = self.command.clone();
        for _ in 0..self.config.substeps() {
            advance_motor_targets(
                self.robot.multibody()?,
                &mut self.physics,
                &self.description.joints,
                &mut self.motor_reference,
                &velocities,
                h,
                self.config.motor_gains,
            );
            self.physics.step();
            self.after_physics_step()?;
        }
        Ok(())
    }

    /// Counts a physics step and checks its state: on the first failure the world keeps it
    /// and returns it.
    pub(super) fn after_physics_step(&mut self) -> Result<(), SimError> {
        self.physics_steps += 1;
        if let RobotBody::Articulated(robot) = &self.robot {
            robot.correct_root_drift(&mut self.physics, self.config.physics_step)?;
            if let Some(gap) = robot.joint_gap(&self.physics) {
                let (max, sum, steps) = self.joint_gaps.unwrap_or((0.0, 0.0, 0));
                self.joint_gaps = Some((max.max(gap), sum + gap, steps + 1));
            }
        }
        let root = &self.physics.bodies[self.root_body()];
        let base = to_iso(root.position());
        let twist_finite = root.linvel().is_finite() && root.angvel().is_finite();
        let (q, qdot) = self.joint_state();
        let snapshot = CheckedState {
            step: self.physics_steps,
            time: self.time(),
            base: &base,
            twist_finite,
            q: &q,
            qdot: &qdot,
        };
        if let Some(failure) = check(
            &snapshot,
            &self.description.joints,
            self.initial_height,
            &self.config.fall,
            self.config.joint_limit_tolerance,
        ) {
            self.failure = Some(failure.clone());
            return Err(failure.into());
        }
        Ok(())
    }
}
