//! `summary.json`: what one run did, in a few figures.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::error::{TraceError, read_text, write_text};
use super::table::{ERROR_COLUMNS, Trace};
use super::top_level::TopLevelResidual;
use crate::kinematics::JointChange;

/// Statistics of one error column over a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    /// The value at the first row.
    pub initial: f64,
    /// The value at the switch time, linearly interpolated between the two rows around it
    /// (the first value before the first row, the last value after the last row).
    pub at_switch: f64,
    /// The value at the last row.
    #[serde(rename = "final")]
    pub final_value: f64,
    /// The mean over the rows, `1/N sum_n e_n` (rows are equally spaced control steps).
    pub mean: f64,
    /// The largest value, `max_n e_n`.
    pub max: f64,
}

impl ErrorStats {
    /// Computes the statistics of `values` sampled at `times` (same length, at least one
    /// sample, finite, times strictly increasing).
    pub fn from_column(
        times: &[f64],
        values: &[f64],
        switch_time: f64,
    ) -> Result<ErrorStats, TraceError> {
        let stat_err = |m: String| TraceError::Statistics(m);
        if times.len() != values.len() {
            return Err(stat_err(format!(
                "{} times for {} values",
                times.len(),
                values.len()
            )));
        }
        let (Some(&initial), Some(&final_value)) = (values.first(), values.last()) else {
            return Err(stat_err("no samples".to_string()));
        };
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(stat_err(format!("value {} is not finite", i + 1)));
        }
        if !switch_time.is_finite() {
            return Err(stat_err(format!("switch time {switch_time} is not finite")));
        }
        if let Some(i) = times.iter().position(|t| !t.is_finite()) {
            return Err(stat_err(format!("time {} is not finite", i + 1)));
        }
        if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(stat_err(format!("time {} does not increase", i + 2)));
        }
        let at_switch = match times.iter().position(|&t| t >= switch_time) {
            None => final_value,
            Some(0) => initial,
            Some(k) => {
                let (t0, t1) = (times[k - 1], times[k]);
                let w = (switch_time - t0) / (t1 - t0);
                values[k - 1] + w * (values[k] - values[k - 1])
            }
        };
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(ErrorStats {
            initial,
            at_switch,
            final_value,
            mean,
            max,
        })
    }

    /// The five figures with their names, in file order.
    pub fn fields(&self) -> [(&'static str, f64); 5] {
        [
            ("initial", self.initial),
            ("at_switch", self.at_switch),
            ("final", self.final_value),
            ("mean", self.mean),
            ("max", self.max),
        ]
    }
}

/// Whether a run went to its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The run reached its duration.
    Completed,
    /// The run stopped with an error (see `error` and `failed_step`).
    Failed,
}

/// What a run is, for its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The scenario name.
    pub scenario: String,
    /// The task (`sm` or `c5`).
    pub task: String,
    /// The hierarchy (`manipulability_first`, `position_first` or `switching`).
    pub hierarchy: String,
    /// The switch time (s).
    pub switch_time: f64,
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq)]
pub struct EarlyStop {
    /// The error message.
    pub error: String,
    /// The control step at which it happened (0-based), when known.
    pub step: Option<usize>,
}

/// The control steps whose manipulability task had the oscillation guard's raised damping
/// (`control::OscillationGuard`, method.md 6.14).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RaisedDamping {
    /// Steps with a weight above 0.
    pub steps: usize,
    /// Steps at the full weight (those that followed an oscillating one).
    pub full_steps: usize,
    /// Time of the first such step, s.
    pub first_t: f64,
}

/// The control steps whose hand reference ran slower than the run's time
/// (`control::TimeScaling`, method.md 6.16).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlowedReference {
    /// Steps with a rate below 1.
    pub steps: usize,
    /// The smallest rate of the run.
    pub min_rate: f64,
    /// Time of the first such step, s.
    pub first_t: f64,
    /// How far the reference's clock was behind the run's time at the last step, s.
    pub final_lag: f64,
}

/// The control steps whose manipulability task yielded to the levels above it
/// (`control::ManipulabilityYield`, method.md 6.17).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct YieldedManipulability {
    /// Steps with a scale below 1.
    pub steps: usize,
    /// Steps at which the task was left out (scale 0).
    pub left_out: usize,
    /// Time of the first such step, s.
    pub first_t: f64,
}

/// How far apart the two frames of the joints that join the robot's multibodies came over
/// a run (motors mode with `physics.multibody_split: legs`, method.md 8.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointGap {
    /// The largest distance between a cut joint's two frames after any physics step, m.
    pub max_m: f64,
    /// Its mean over the physics steps, m.
    pub mean_m: f64,
}

/// How far the wheels turned about the vertical (method.md 6.18).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WheelHeading {
    /// The largest turn of any wheel from its heading at the first state, rad.
    pub max_turn: f64,
    /// Steps at which a steering joint's bound left part of a wheel's heading rate (0 when
    /// no steering joint holds the headings).
    pub unheld_steps: usize,
}

/// The content of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// The scenario name.
    pub scenario: String,
    /// The task (`sm` or `c5`).
    pub task: String,
    /// The hierarchy.
    pub hierarchy: String,
    /// The switch time (s).
    pub switch_time: f64,
    /// Number of control steps recorded (trace rows).
    pub steps: usize,
    /// Wall-clock time of the simulation loop (s).
    pub wall_time_s: f64,
    /// Simulated time over wall time.
    pub realtime_factor: f64,
    /// Part of the wall time spent in the physics step (s), when the run measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physics_time_s: Option<f64>,
    /// Part of the wall time spent in kinematics, control and tracing (s): the wall time
    /// minus the physics time, when the run measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_time_s: Option<f64>,
    /// Completed or failed.
    pub status: RunStatus,
    /// The error of a failed run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The control step at which a failed run stopped.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failed_step: Option<usize>,
    /// Statistics of the manipulability distance (absent when the trace has no rows).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub manip_dist: Option<ErrorStats>,
    /// Statistics of the hand position error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pos_err: Option<ErrorStats>,
    /// Statistics of the horizontal CoM error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub com_err: Option<ErrorStats>,
    /// Statistics of the feet drift.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub feet_drift: Option<ErrorStats>,
    /// The top level's residual, alone and with the lower levels, when the run measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub top_level: Option<TopLevelResidual>,
    /// When the oscillation guard raised the manipulability task's damping (absent when it
    /// never did).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub raised_damping: Option<RaisedDamping>,
    /// When the hand reference ran slower than the run's time (absent when it never did).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slowed_reference: Option<SlowedReference>,
    /// When the manipulability task yielded to the levels above it (absent when it never
    /// did).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yielded_manipulability: Option<YieldedManipulability>,
    /// How far the wheels turned about the vertical, when the run measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_heading: Option<WheelHeading>,
    /// The gap of the joints between the robot's multibodies (absent when the robot is one
    /// multibody or one rigid body).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_gap: Option<JointGap>,
    /// The joints of the named start posture that the run moved into the robot's
    /// operational ranges, with the leg joints re-solved with them (absent when none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub start_posture_changes: Vec<JointChange>,
    /// The attainable optimum of the run's ellipsoid, when `mantra attainable` measured it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attainable: Option<AttainableSummary>,
}

/// What `mantra attainable` found (method.md section 13): over the joints that build the
/// ellipsoid, the smallest distance to the desired ellipsoid at sampled times of the run,
/// against the run's own distance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttainableSummary {
    /// The joints varied (the ellipsoid's joints, frozen ones left out).
    pub free_joints: Vec<String>,
    /// The number of sampled times.
    pub times: usize,
    /// The number of optimizer starts per time (the run's posture among them).
    pub starts: usize,
    /// At the switch (when the run has one inside it): the best distance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub best_at_switch: Option<f64>,
    /// At the switch: the run's distance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_at_switch: Option<f64>,
    /// At the switch: the fixed-column lower bound.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound_at_switch: Option<f64>,
    /// At the last traced state: the best distance (absent when no posture met the hands'
    /// references there).
    pub best_at_end: Option<f64>,
    /// At the end: the run's distance.
    pub run_at_end: f64,
    /// At the end: the fixed-column lower bound.
    pub bound_at_end: f64,
    /// Mean of the best distance over the feasible sampled times (absent when none is).
    pub mean_best: Option<f64>,
    /// Mean of the run's distance over the same times.
    pub mean_run: Option<f64>,
    /// Mean regret, run's distance minus the best, over the same times.
    pub mean_regret: Option<f64>,
    /// Sampled times at which no posture met the hands' references (no best distance).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub infeasible_at: Vec<f64>,
}

impl Summary {
    /// The summary with the attainable optimum added (or replaced).
    pub fn with_attainable(mut self, attainable: AttainableSummary) -> Summary {
        self.attainable = Some(attainable);
        self
    }

    /// The summary of a run from its trace (complete, or up to the failure), the wall time
    /// and the simulated time (realtime factor = simulated / wall). The physics/control
    /// split is left unknown; [`Summary::with_time_split`] adds it.
    pub fn from_trace(
        info: RunInfo,
        trace: &Trace,
        wall_time_s: f64,
        simulated_time_s: f64,
        failure: Option<EarlyStop>,
    ) -> Result<Summary, TraceError> {
        let mut stats = [None; 4];
        if !trace.is_empty() {
            for (slot, name) in stats.iter_mut().zip(ERROR_COLUMNS) {
                *slot = Some(
                    ErrorStats::from_column(trace.times(), trace.numbers(name)?, info.switch_time)
                        .map_err(|e| TraceError::Statistics(format!("column `{name}`: {e}")))?,
                );
            }
        }
        let [manip_dist, pos_err, com_err, feet_drift] = stats;
        let (status, error, failed_step) = match failure {
            None => (RunStatus::Completed, None, None),
            Some(f) => (RunStatus::Failed, Some(f.error), f.step),
        };
        Ok(Summary {
            scenario: info.scenario,
            task: info.task,
            hierarchy: info.hierarchy,
            switch_time: info.switch_time,
            steps: trace.len(),
            wall_time_s,
            realtime_factor: simulated_time_s / wall_time_s.max(1e-9),
            physics_time_s: None,
            control_time_s: None,
            status,
            error,
            failed_step,
            manip_dist,
            pos_err,
            com_err,
            feet_drift,
            top_level: None,
            raised_damping: None,
            slowed_reference: None,
            yielded_manipulability: None,
            wheel_heading: None,
            joint_gap: None,
            start_posture_changes: Vec::new(),
            attainable: None,
        })
    }

    /// The summary with the start posture's changes.
    pub fn with_start_changes(mut self, changes: Vec<JointChange>) -> Summary {
        self.start_posture_changes = changes;
        self
    }

    /// The summary with the oscillation guard's record.
    pub fn with_raised_damping(mut self, raised: Option<RaisedDamping>) -> Summary {
        self.raised_damping = raised;
        self
    }

    /// The summary with the manipulability yield's record.
    pub fn with_yielded_manipulability(
        mut self,
        yielded: Option<YieldedManipulability>,
    ) -> Summary {
        self.yielded_manipulability = yielded;
        self
    }

    /// The summary with the wheels' heading record.
    pub fn with_wheel_heading(mut self, heading: Option<WheelHeading>) -> Summary {
        self.wheel_heading = heading;
        self
    }

    /// The summary with the gap of the joints between the robot's multibodies.
    pub fn with_joint_gap(mut self, gap: Option<JointGap>) -> Summary {
        self.joint_gap = gap;
        self
    }

    /// The summary with the reference clock's record.
    pub fn with_slowed_reference(mut self, slowed: Option<SlowedReference>) -> Summary {
        self.slowed_reference = slowed;
        self
    }

    /// The summary with the top level's residual statistics.
    pub fn with_top_level(mut self, top_level: Option<TopLevelResidual>) -> Summary {
        self.top_level = top_level;
        self
    }

    /// The summary with the wall time split into physics (`physics_time_s`, clamped to the
    /// wall time) and the rest (`control_time_s = wall_time_s - physics_time_s`).
    pub fn with_time_split(mut self, physics_time_s: f64) -> Summary {
        let physics = physics_time_s.clamp(0.0, self.wall_time_s);
        self.physics_time_s = Some(physics);
        self.control_time_s = Some(self.wall_time_s - physics);
        self
    }

    /// The statistics of each error column, in [`ERROR_COLUMNS`] order.
    pub fn errors(&self) -> [(&'static str, Option<&ErrorStats>); 4] {
        [
            (ERROR_COLUMNS[0], self.manip_dist.as_ref()),
            (ERROR_COLUMNS[1], self.pos_err.as_ref()),
            (ERROR_COLUMNS[2], self.com_err.as_ref()),
            (ERROR_COLUMNS[3], self.feet_drift.as_ref()),
        ]
    }

    /// Pretty JSON text of the summary.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a summary always serializes");
        s.push('\n');
        s
    }

    /// Writes `summary.json` atomically.
    pub fn write(&self, path: &Path) -> Result<(), TraceError> {
        write_text(path, &self.to_json())
    }

    /// Reads a `summary.json` file.
    pub fn read(path: &Path) -> Result<Summary, TraceError> {
        let text = read_text(path)?;
        serde_json::from_str(&text).map_err(|e| TraceError::Json {
            path: path.to_path_buf(),
            message: e.to_string(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::table::{Cell, Priority, STANDARD_COLUMNS};

    #[test]
    fn statistics_match_a_hand_computation() {
        let times = [0.0, 0.5, 1.0, 1.5, 2.0];
        let values = [4.0, 3.0, 1.0, 2.0, 0.5];
        let s = ErrorStats::from_column(&times, &values, 0.75).unwrap();
        assert_eq!(s.initial, 4.0);
        assert_eq!(s.final_value, 0.5);
        // Halfway between 0.5 (3.0) and 1.0 (1.0).
        assert_eq!(s.at_switch, 2.0);
        assert_eq!(s.mean, (4.0 + 3.0 + 1.0 + 2.0 + 0.5) / 5.0);
        assert_eq!(s.max, 4.0);
        // On a sample, before the first one and after the last one.
        assert_eq!(
            ErrorStats::from_column(&times, &values, 1.5)
                .unwrap()
                .at_switch,
            2.0
        );
        assert_eq!(
            ErrorStats::from_column(&times, &values, -1.0)
                .unwrap()
                .at_switch,
            4.0
        );
        assert_eq!(
            ErrorStats::from_column(&times, &values, 9.0)
                .unwrap()
                .at_switch,
            0.5
        );
        let one = ErrorStats::from_column(&[0.3], &[7.0], 1.0).unwrap();
        assert_eq!(one.fields().map(|f| f.1), [7.0; 5]);
    }

    #[test]
    fn statistics_reject_bad_series() {
        let e = |t: &[f64], v: &[f64]| ErrorStats::from_column(t, v, 0.0).unwrap_err().to_string();
        assert_eq!(e(&[], &[]), "error statistics: no samples");
        assert_eq!(e(&[0.0], &[]), "error statistics: 1 times for 0 values");
        assert_eq!(
            e(&[0.0, 1.0], &[1.0, f64::NAN]),
            "error statistics: value 2 is not finite"
        );
        assert_eq!(
            e(&[0.0, 0.0], &[1.0, 1.0]),
            "error statistics: time 2 does not increase"
        );
    }

    fn trace() -> Trace {
        // The time, the priority and the error columns.
        let mut trace = Trace::new(&STANDARD_COLUMNS[..6]).unwrap();
        for k in 0..4 {
            let t = 0.1 * (k + 1) as f64;
            let x = k as f64;
            trace
                .push_row(&[
                    Cell::Number(t),
                    Cell::Priority(Priority::Position),
                    Cell::Number(3.0 - x),
                    Cell::Number(x * x),
                    Cell::Number(0.01),
                    Cell::Number(0.001 * x),
                ])
                .unwrap();
        }
        trace
    }

    fn info() -> RunInfo {
        RunInfo {
            scenario: "sm_prescrewing".into(),
            task: "sm".into(),
            hierarchy: "switching".into(),
            switch_time: 0.25,
        }
    }

    #[test]
    fn summary_json_round_trip_and_keys() {
        let s = Summary::from_trace(info(), &trace(), 0.2, 0.4, None).unwrap();
        assert_eq!(s.steps, 4);
        assert_eq!(s.realtime_factor, 2.0);
        assert_eq!(s.status, RunStatus::Completed);
        let pos = s.pos_err.unwrap();
        assert_eq!((pos.initial, pos.final_value, pos.max), (0.0, 9.0, 9.0));
        assert_eq!(pos.mean, 14.0 / 4.0);
        // 0.25 is halfway between rows at 0.2 (1) and 0.3 (4).
        assert!((pos.at_switch - 2.5).abs() < 1e-12);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.json");
        s.write(&path).unwrap();
        assert_eq!(Summary::read(&path).unwrap(), s);
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        for key in [
            "scenario",
            "task",
            "hierarchy",
            "switch_time",
            "steps",
            "wall_time_s",
            "realtime_factor",
            "status",
            "manip_dist",
            "pos_err",
            "com_err",
            "feet_drift",
        ] {
            assert!(keys.contains(&key), "missing {key}");
        }
        assert!(!keys.contains(&"error"));
        assert_eq!(json["status"], "completed");
        assert_eq!(json["pos_err"]["final"], 9.0);
    }

    #[test]
    fn failed_summary_records_error_and_step() {
        let failure = EarlyStop {
            error: "step 57: the robot fell".into(),
            step: Some(57),
        };
        let empty = Trace::new(&["t", "manip_dist"]).unwrap();
        let s = Summary::from_trace(info(), &empty, 1.0, 0.0, Some(failure)).unwrap();
        assert_eq!(s.status, RunStatus::Failed);
        assert!(s.manip_dist.is_none());
        let json = s.to_json();
        assert!(json.contains("\"status\": \"failed\""));
        assert!(json.contains("\"error\": \"step 57: the robot fell\""));
        assert!(json.contains("\"failed_step\": 57"));
        // A trace with rows but without an error column cannot be summarized.
        let mut partial = Trace::new(&["t", "manip_dist"]).unwrap();
        partial
            .push_row(&[Cell::Number(0.0), Cell::Number(1.0)])
            .unwrap();
        let e = Summary::from_trace(info(), &partial, 1.0, 0.0, None).unwrap_err();
        assert_eq!(e.to_string(), "trace has no column `pos_err`");
    }

    #[test]
    fn reading_a_bad_summary_names_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.json");
        std::fs::write(&path, "{\"scenario\": 3}").unwrap();
        let e = Summary::read(&path).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: ", path.display())), "{e}");
        assert!(e.contains("line 1"), "{e}");
    }
}
