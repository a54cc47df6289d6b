//! The adapter from demonstrations to the learning's training data (method.md section
//! 5.6): one sample sequence per trial, the chosen actions, the file lines for errors.

use nalgebra::U3;

use super::{Action, Demonstrations, DemonstrationsError};
use crate::learning::{TimedSample, TrainingData};

impl Demonstrations {
    /// The training set of the demonstrations: with `actions = Some(list)` only the
    /// samples of those actions, kept in the task's order, with time renormalized to [0, 1]
    /// over the subset ([`Demonstrations::select_actions`], method.md section 5.6); with
    /// `None` every sample as it is. One demonstration per trial, in file order; the file
    /// lines are kept for error messages.
    pub fn training_data(
        &self,
        actions: Option<&[Action]>,
    ) -> Result<TrainingData<U3>, DemonstrationsError> {
        let selected = match actions {
            Some(list) => self.select_actions(list)?,
            None => self.clone(),
        };
        let chosen: Vec<String> = selected
            .actions()
            .iter()
            .map(|a| a.code().to_string())
            .collect();
        let trials = selected.trials();
        let mut demonstrations = vec![Vec::new(); trials.len()];
        let mut lines = vec![Vec::new(); trials.len()];
        for (i, s) in selected.samples.iter().enumerate() {
            let k = trials.iter().position(|&t| t == s.trial).unwrap_or(0);
            demonstrations[k].push(TimedSample { t: s.t, m: s.m });
            let line = selected
                .origin
                .as_ref()
                .and_then(|o| o.lines.get(i).copied());
            lines[k].push(line.unwrap_or(0));
        }
        let source = selected.origin.as_ref().map(|o| o.path.clone());
        Ok(TrainingData {
            demonstrations,
            actions: chosen,
            source: source.clone(),
            lines: if source.is_some() { lines } else { Vec::new() },
        })
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix3, Vector3};

    use super::super::{Arms, DemonstratedTask, EllipsoidKind, Frame, Sample};
    use super::*;
    use crate::learning::{Gmm, GmmSettings};
    use crate::spd;

    #[test]
    fn demonstrations_give_the_chosen_actions_in_task_order_with_renormalized_time() {
        let a = Matrix3::from_diagonal(&Vector3::new(0.2, 0.05, 0.02));
        let b = Matrix3::from_diagonal(&Vector3::new(0.03, 0.12, 0.3));
        let actions = Action::ALL;
        let mut samples = Vec::new();
        for trial in 1..=2 {
            for (i, &action) in actions.iter().enumerate() {
                for j in 0..2 {
                    let k = 2 * i + j;
                    let t = k as f64 / 13.0;
                    samples.push(Sample {
                        trial,
                        action,
                        t,
                        m: spd::geodesic(&a, &b, t).unwrap(),
                    });
                }
            }
        }
        let demos = Demonstrations::new(
            EllipsoidKind::Velocity,
            Arms::Single,
            Frame::Shoulder,
            DemonstratedTask::SM,
            samples,
        );
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("demos.csv");
        demos.write(&path).unwrap();
        let demos = Demonstrations::read(&path).unwrap();
        let chosen = [Action::Fm, Action::Ca, Action::Pl];
        let data = demos.training_data(Some(&chosen)).unwrap();
        assert_eq!(data.actions, vec!["Ca", "Pl", "Fm"]);
        assert_eq!(data.demonstrations.len(), 2);
        let times: Vec<f64> = data.demonstrations[1].iter().map(|s| s.t).collect();
        let expected: Vec<f64> = (0..6).map(|i| i as f64 / 5.0).collect();
        assert!(
            times
                .iter()
                .zip(&expected)
                .all(|(x, y)| (x - y).abs() < 1e-12),
            "{times:?}"
        );
        // The first kept sample of trial 1 is its first Ca sample, index 4 of the trial.
        assert!(spd::distance(&data.demonstrations[0][0].m, &demos.samples[4].m).unwrap() < 1e-9);
        // Errors name the file line of the sample.
        let mut bad = data.clone();
        bad.demonstrations[1][2].m = -Matrix3::<f64>::identity();
        let err = Gmm::fit(&bad, &GmmSettings::new(2))
            .unwrap_err()
            .to_string();
        let line = data.lines[1][2];
        assert!(line > 0);
        assert!(
            err.starts_with(&format!(
                "{}: line {line} (demonstration 1, sample 2): matrix is not positive definite",
                path.display()
            )),
            "{err}"
        );
        let all = demos.training_data(None).unwrap();
        assert_eq!(all.len(), 28);
    }
}
