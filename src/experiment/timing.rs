//! Where a run's wall time goes (`mantra bench run`): the parts its loop and its outputs
//! take, measured with [`std::time::Instant`] around each part. The timing reads clocks
//! only: it changes no number of the run.

use std::time::Instant;

use crate::control::SolveTimes;

/// The wall time of the parts of the control steps a [`super::ControlLoop`] took so far, s.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LoopTimes {
    /// Control steps taken.
    pub steps: u64,
    /// The robot's evaluation: forward kinematics, Jacobians, manipulability and its
    /// Jacobian, centre of mass (and the centroidal momentum matrix when used).
    pub kinematics_s: f64,
    /// The desired ellipsoid of the profile at the step's time (a geodesic between two
    /// regressed points).
    pub desired_s: f64,
    /// The whole [`crate::control::TransferController::step`] (tasks, bounds, solves).
    pub controller_s: f64,
    /// Building the trace row (errors against the references, extra columns).
    pub row_s: f64,
}

/// Seconds since `since`, and resets `since` to now: one clock read per part.
pub(super) fn lap(since: &mut Instant) -> f64 {
    let now = Instant::now();
    let s = now.saturating_duration_since(*since).as_secs_f64();
    *since = now;
    s
}

/// Where the wall time of one [`super::run`] went, s. The parts are disjoint; what they
/// leave of `wall_s` is [`RunTimes::other_s`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunTimes {
    /// The whole run, from clearing the output folder to the last output written.
    pub wall_s: f64,
    /// Reading the model and the postures, building the world and the control loop
    /// (its first evaluation included).
    pub setup_s: f64,
    /// The physics: sending the command and [`crate::sim::World::step`].
    pub physics_s: f64,
    /// The robot's evaluation at every control step ([`LoopTimes::kinematics_s`]).
    pub kinematics_s: f64,
    /// The desired profile: learning (or reading the cached) model and the GMR before the
    /// loop, the profile's ellipsoid at every step.
    pub desired_s: f64,
    /// The controller's step outside its solves: the tasks, the joint bounds, the wheels'
    /// headings.
    pub control_tasks_s: f64,
    /// The first solve of the hierarchy at every step ([`SolveTimes::first_solve_s`]).
    pub control_solve_s: f64,
    /// The re-solves after joints are held at their limits (and the box's, the yield's and
    /// the top level's alone; [`SolveTimes::resolve_s`]).
    pub saturation_s: f64,
    /// Building the trace rows and pushing them onto the trace.
    pub trace_s: f64,
    /// Writing the outputs: the scenario and the profile before the loop, the postures,
    /// the trace and the summary (computed from the trace) after it, the observers' finish.
    pub io_s: f64,
    /// Control steps taken.
    pub steps: u64,
    /// Hierarchy solves (first solves and re-solves).
    pub solves: u64,
    /// Solves beyond the first of each step.
    pub resolves: u64,
}

impl RunTimes {
    /// The parts of the loop from the control loop's and the controller's figures.
    pub(super) fn from_loop(run: LoopTimes, solves: SolveTimes) -> RunTimes {
        let solving = solves.first_solve_s + solves.resolve_s;
        RunTimes {
            kinematics_s: run.kinematics_s,
            desired_s: run.desired_s,
            control_tasks_s: (run.controller_s - solving).max(0.0),
            control_solve_s: solves.first_solve_s,
            saturation_s: solves.resolve_s,
            trace_s: run.row_s,
            steps: run.steps,
            solves: solves.solves,
            resolves: solves.resolves(),
            ..RunTimes::default()
        }
    }

    /// The named parts, in the order `mantra bench run` prints them, `other` last.
    pub fn parts(&self) -> [(&'static str, f64); 10] {
        [
            ("setup", self.setup_s),
            ("physics", self.physics_s),
            ("kinematics", self.kinematics_s),
            ("desired profile", self.desired_s),
            ("control tasks", self.control_tasks_s),
            ("control solve", self.control_solve_s),
            ("saturation", self.saturation_s),
            ("trace", self.trace_s),
            ("I/O", self.io_s),
            ("other", self.other_s()),
        ]
    }

    /// What the parts leave of the wall time (the loop's state readout, tallies, posture
    /// samples, observers, the clocks themselves), at least 0.
    pub fn other_s(&self) -> f64 {
        let parts = self.setup_s
            + self.physics_s
            + self.kinematics_s
            + self.desired_s
            + self.control_tasks_s
            + self.control_solve_s
            + self.saturation_s
            + self.trace_s
            + self.io_s;
        (self.wall_s - parts).max(0.0)
    }
}
