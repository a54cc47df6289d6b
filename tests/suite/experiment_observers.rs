//! A run's observers see every control step the trace has, in order, with the state and
//! the kinematics of that step; an observer that fails loses the run none of its outputs,
//! and the run's error names the observer's file.

use std::path::Path;
use std::sync::{Arc, Mutex};

use mantra::experiment::{self, ExperimentError, RunOptions};
use mantra::observe::{ControlStep, ObserverError, Observers, RunObserver, RunStart};
use mantra::scenario::Scenario;
use mantra::sim::RobotState;

/// What the test observer saw: the start's joint count, then per step its time, the base's
/// x and the first hand's x from the step's own evaluation; whether it finished.
#[derive(Default)]
struct Seen {
    joints: usize,
    steps: Vec<(f64, f64, f64)>,
    finished: bool,
}

struct Watcher {
    seen: Arc<Mutex<Seen>>,
    fail_at: Option<usize>,
}

impl RunObserver for Watcher {
    fn output(&self) -> &str {
        "watcher.txt"
    }

    fn start(&mut self, run: &RunStart<'_>) -> Result<(), ObserverError> {
        self.seen.lock().unwrap().joints = run.model.joints().len();
        Ok(())
    }

    fn observe(&mut self, state: &RobotState, step: &ControlStep<'_>) -> Result<(), ObserverError> {
        let mut seen = self.seen.lock().unwrap();
        if Some(seen.steps.len()) == self.fail_at {
            return Err(format!("refused the step at t = {:.2} s", step.row.t).into());
        }
        let x = state.base_pose.translation.vector.x;
        seen.steps.push((step.row.t, x, step.evaluation.hands[0].x));
        Ok(())
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        self.seen.lock().unwrap().finished = true;
        Ok(())
    }
}

fn scenario() -> Scenario {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Scenario::load_with_overrides(
        &root.join("scenarios/sm_position_first.yaml"),
        &[
            "control.duration=0.3".to_string(),
            "control.switch_time=0.1".to_string(),
        ],
    )
    .unwrap()
}

fn options(dir: &Path, seen: &Arc<Mutex<Seen>>, fail_at: Option<usize>) -> RunOptions {
    let seen = seen.clone();
    RunOptions {
        out: dir.join("run"),
        joints: true,
        progress: false,
        cache_dir: Some(dir.join("cache")),
        observers: Observers::default().with(move || {
            Box::new(Watcher {
                seen: seen.clone(),
                fail_at,
            })
        }),
    }
}

#[test]
fn an_observer_sees_every_traced_step_with_its_state_and_kinematics() {
    let dir = tempfile::tempdir().unwrap();
    let seen = Arc::new(Mutex::new(Seen::default()));
    let report = experiment::run(&scenario(), &options(dir.path(), &seen, None)).unwrap();
    let seen = seen.lock().unwrap();
    assert!(seen.finished);
    let trace = &report.trace;
    assert_eq!(seen.steps.len(), trace.len());
    assert_eq!(seen.steps.len(), 31);
    let t = trace.times();
    let base_x = trace.numbers("base_x").unwrap();
    for (k, (ts, x, _)) in seen.steps.iter().enumerate() {
        assert_eq!(*ts, t[k], "step {k}");
        assert_eq!(*x, base_x[k], "step {k}");
    }
    // The hand moves towards the target: the evaluation is that of each step's state.
    let hand_x: Vec<f64> = seen.steps.iter().map(|s| s.2).collect();
    assert!(hand_x.windows(2).any(|w| w[0] != w[1]));
    assert_eq!(
        seen.joints,
        trace.column_names().filter(|c| c.starts_with("q_")).count()
    );
}

#[test]
fn a_failed_observer_loses_no_output_and_its_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let seen = Arc::new(Mutex::new(Seen::default()));
    let options = options(dir.path(), &seen, Some(5));
    let err = experiment::run(&scenario(), &options).unwrap_err();
    assert!(matches!(err, ExperimentError::Observer { .. }));
    assert_eq!(
        err.to_string(),
        format!(
            "{}: refused the step at t = 0.05 s",
            options.out.join("watcher.txt").display()
        )
    );
    let seen = seen.lock().unwrap();
    // Not called again after its error, and not finished.
    assert_eq!(seen.steps.len(), 5);
    assert!(!seen.finished);
    // The run itself completed, and wrote everything.
    let trace = std::fs::read_to_string(options.out.join("trace.csv")).unwrap();
    assert_eq!(trace.lines().count(), 1 + 31);
    let summary = std::fs::read_to_string(options.out.join("summary.json")).unwrap();
    assert!(summary.contains("\"status\": \"completed\""), "{summary}");
}
