//! Observers of a run: what a run shows of itself while it runs, and the trait of what
//! watches it. A run takes its observers as rapier's pipeline takes an `EventHandler`:
//! the run calls [`RunObserver::start`] once before its first control step,
//! [`RunObserver::observe`] after every step and [`RunObserver::finish`] once at the end,
//! even after a failure. The Rerun recorder (`record::Recorder`, feature `record`) is
//! one, plugged in by the command line; a notebook or a live plot would be another.

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use nalgebra::Vector3;

use crate::control::{Command, Evaluation};
use crate::kinematics::{Data, Model};
use crate::learning::Profile;
use crate::scenario::Scenario;
use crate::sim::RobotState;
use crate::trace::table::TraceRow;

/// What one control step gives: the command, the joint velocities to send (its joint
/// part), the trace row, and what the step computed on the way (the kinematics at the
/// state, the references).
pub struct ControlStep<'a> {
    /// The controller's command (generalized velocity, priority, held joints).
    pub command: &'a Command,
    /// The joint part of `command.nu`, in the kinematics' joint order.
    pub qdot: &'a [f64],
    /// The trace row of the state the step was given.
    pub row: TraceRow<'a>,
    /// The forward kinematics at the state (every link pose).
    pub data: &'a Data,
    /// The evaluation at the state (the hands, feet and centre of mass, their Jacobians,
    /// the ellipsoid).
    pub evaluation: &'a Evaluation,
    /// The hand reference positions `x_ref(t)` of this step, world, end-effector order.
    pub hand_references: &'a [Vector3<f64>],
    /// The hand goals (the target, or the initial positions for `hold`).
    pub hand_goals: &'a [Vector3<f64>],
    /// The balance task's foot references (the feet at the first state).
    pub feet_references: &'a [Vector3<f64>],
    /// The rate of the hand reference's clock at this step (1: the run's own time;
    /// [`crate::control::TimeScaling`]).
    pub reference_rate: f64,
    /// The hand reference's time at this step, s.
    pub reference_time: f64,
    /// The largest turn of a wheel about the vertical since the first state, rad (its
    /// absolute value; [`crate::control::heading_turn`]).
    pub wheel_turn: f64,
}

/// What an observer is shown before the first control step.
pub struct RunStart<'a> {
    /// The resolved scenario.
    pub scenario: &'a Scenario,
    /// The run's output folder.
    pub out: &'a Path,
    /// The robot's kinematic model.
    pub model: &'a Model,
    /// The evaluation at the first state.
    pub first: &'a Evaluation,
    /// The desired profile.
    pub profile: &'a Profile,
}

/// An observer's error, with the observer's own message.
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// What watches a run, step by step. An error from [`RunObserver::start`] stops the run
/// before its control loop; an error from [`RunObserver::observe`] stops only this
/// observer (it is not called again, the run goes on and writes its outputs, and the
/// error is the run's result, naming [`RunObserver::output`]).
pub trait RunObserver: Send {
    /// The file this observer writes in the run folder (for error messages).
    fn output(&self) -> &str;
    /// Called once, before the first control step.
    fn start(&mut self, run: &RunStart<'_>) -> Result<(), ObserverError>;
    /// Called after every control step with the state it was taken at.
    fn observe(&mut self, state: &RobotState, step: &ControlStep<'_>) -> Result<(), ObserverError>;
    /// Called once after the last step (or the failure that ended the run).
    fn finish(&mut self) -> Result<(), ObserverError>;
}

/// Makes one observer for each run (a sweep makes them for every run it runs).
type MakeObserver = dyn Fn() -> Box<dyn RunObserver> + Send + Sync;

/// The observers of the runs to come: each run gets a fresh one of each (default: none).
#[derive(Clone, Default)]
pub struct Observers {
    makers: Vec<Arc<MakeObserver>>,
}

impl Observers {
    /// These observers and one more, made by `make` for each run.
    pub fn with(mut self, make: impl Fn() -> Box<dyn RunObserver> + Send + Sync + 'static) -> Self {
        self.makers.push(Arc::new(make));
        self
    }

    /// Fresh observers for one run.
    pub fn make(&self) -> Vec<Box<dyn RunObserver>> {
        self.makers.iter().map(|m| m()).collect()
    }
}

impl fmt::Debug for Observers {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Observers({})", self.makers.len())
    }
}
