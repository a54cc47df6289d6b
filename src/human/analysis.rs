//! Manipulability statistics per action and subsample index across trials (paper
//! section IV): Frechet mean ellipsoid, covariance tensor in Mandel form in the
//! tangent space of the mean, the standard deviation along the vertical axis (square root
//! of the covariance's m_zz diagonal element, method.md section 2), and the mean and
//! standard deviation (unbiased) of det and cond across trials.

use std::path::PathBuf;

use nalgebra::{DMatrix, Matrix3};
use rayon::prelude::*;

use super::demonstrations::{Arms, Demonstrations, DemonstrationsError, EllipsoidKind, Frame};
use super::task::{Action, DemonstratedTask};
use crate::spd::{self, SpdError};

/// Index of m_zz in the Mandel vector `[m11, m22, m33, s m12, s m23, s m13]`.
pub const MANDEL_ZZ: usize = 2;

/// Statistics of one subsample index of one action, across trials.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleStats {
    /// The action.
    pub action: Action,
    /// The subsample index within the action (0-based).
    pub sample: usize,
    /// Frechet mean ellipsoid.
    pub mean: Matrix3<f64>,
    /// Covariance tensor (6 x 6, Mandel) in the tangent space at the mean.
    pub covariance: DMatrix<f64>,
    /// `sqrt(covariance[m_zz, m_zz])`.
    pub std_vertical: f64,
    /// Mean of det across trials.
    pub det_mean: f64,
    /// Standard deviation of det across trials (N - 1).
    pub det_std: f64,
    /// Mean of cond across trials.
    pub cond_mean: f64,
    /// Standard deviation of cond across trials (N - 1).
    pub cond_std: f64,
}

/// The statistics of a demonstration set.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Velocity or force ellipsoids.
    pub kind: EllipsoidKind,
    /// Single or dual arm.
    pub arms: Arms,
    /// Their frame.
    pub frame: Frame,
    /// The task.
    pub task: DemonstratedTask,
    /// Number of trials.
    pub trials: usize,
    /// One entry per action and subsample index, in task order.
    pub stats: Vec<SampleStats>,
}

/// Why an analysis failed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The trials do not line up.
    #[error(transparent)]
    Demonstrations(#[from] DemonstrationsError),
    /// Fewer than two trials: no covariance.
    #[error("{}: {trials} trial(s); the statistics across trials need at least 2", path.display())]
    TooFewTrials {
        /// The file.
        path: PathBuf,
        /// Trials found.
        trials: usize,
    },
    /// An SPD operation failed on one group of samples.
    #[error("{}: action {action}, sample {sample}: {source}", path.display())]
    Spd {
        /// The file.
        path: PathBuf,
        /// The action.
        action: Action,
        /// The subsample index.
        sample: usize,
        /// Why.
        source: SpdError,
    },
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}

/// The statistics of one group of aligned samples (one per trial).
pub fn group_stats(
    action: Action,
    sample: usize,
    group: &[Matrix3<f64>],
) -> Result<SampleStats, SpdError> {
    let mean = spd::frechet_mean(group)?;
    let covariance = spd::covariance_tensor(group, &mean)?;
    let dets = group.iter().map(spd::det).collect::<Result<Vec<_>, _>>()?;
    let conds = group.iter().map(spd::cond).collect::<Result<Vec<_>, _>>()?;
    let (det_mean, det_std) = mean_std(&dets);
    let (cond_mean, cond_std) = mean_std(&conds);
    Ok(SampleStats {
        action,
        sample,
        mean,
        std_vertical: covariance[(MANDEL_ZZ, MANDEL_ZZ)].max(0.0).sqrt(),
        covariance,
        det_mean,
        det_std,
        cond_mean,
        cond_std,
    })
}

/// The statistics of every action and subsample index (groups computed in parallel).
pub fn analyze(demos: &Demonstrations) -> Result<Analysis, AnalysisError> {
    let alignment = demos.alignment()?;
    let path = demos
        .origin
        .as_ref()
        .map(|o| o.path.clone())
        .unwrap_or_else(|| PathBuf::from("<demonstrations in memory>"));
    if alignment.trials.len() < 2 {
        return Err(AnalysisError::TooFewTrials {
            path,
            trials: alignment.trials.len(),
        });
    }
    let mut groups = Vec::new();
    let mut offset = 0;
    for &(action, n) in &alignment.actions {
        for j in 0..n {
            let group: Vec<Matrix3<f64>> = alignment
                .indices
                .iter()
                .map(|idx| demos.samples[idx[offset + j]].m)
                .collect();
            groups.push((action, j, group));
        }
        offset += n;
    }
    let stats = groups
        .par_iter()
        .map(|(action, j, group)| {
            group_stats(*action, *j, group).map_err(|source| AnalysisError::Spd {
                path: path.clone(),
                action: *action,
                sample: *j,
                source,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Analysis {
        kind: demos.kind,
        arms: demos.arms,
        frame: demos.frame,
        task: demos.task,
        trials: alignment.trials.len(),
        stats,
    })
}

/// The columns of `stats.csv`: action, sample, the mean's six entries, std_vertical,
/// det and cond statistics, then the 21 upper-triangle entries `c_ij` (i <= j, 1-based) of
/// the Mandel covariance.
pub fn stats_columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "action",
        "sample",
        "mean_m_xx",
        "mean_m_xy",
        "mean_m_xz",
        "mean_m_yy",
        "mean_m_yz",
        "mean_m_zz",
        "std_vertical",
        "det_mean",
        "det_std",
        "cond_mean",
        "cond_std",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 1..=6 {
        for j in i..=6 {
            c.push(format!("c_{i}{j}"));
        }
    }
    c
}

impl Analysis {
    /// `stats.csv`: header comments (kind, arms, frame, task, trials), then one row per
    /// action and subsample index with the columns of [`stats_columns`].
    pub fn stats_csv(&self) -> String {
        let mut out = format!(
            "# kind: {}\n# arms: {}\n# frame: {}\n# task: {}\n# trials: {}\n{}\n",
            self.kind,
            self.arms,
            self.frame,
            self.task,
            self.trials,
            stats_columns().join(",")
        );
        for s in &self.stats {
            let m = &s.mean;
            let mut row = vec![
                s.action.to_string(),
                s.sample.to_string(),
                m[(0, 0)].to_string(),
                m[(0, 1)].to_string(),
                m[(0, 2)].to_string(),
                m[(1, 1)].to_string(),
                m[(1, 2)].to_string(),
                m[(2, 2)].to_string(),
                s.std_vertical.to_string(),
                s.det_mean.to_string(),
                s.det_std.to_string(),
                s.cond_mean.to_string(),
                s.cond_std.to_string(),
            ];
            for i in 0..6 {
                for j in i..6 {
                    row.push(s.covariance[(i, j)].to_string());
                }
            }
            out.push_str(&row.join(","));
            out.push('\n');
        }
        out
    }

    /// The statistics of one action, in subsample order.
    pub fn action_stats(&self, action: Action) -> Vec<&SampleStats> {
        self.stats.iter().filter(|s| s.action == action).collect()
    }

    /// One summary per action, in task order.
    pub fn summaries(&self) -> Vec<ActionSummary> {
        let mut actions: Vec<Action> = Vec::new();
        for s in &self.stats {
            if !actions.contains(&s.action) {
                actions.push(s.action);
            }
        }
        actions
            .into_iter()
            .map(|a| {
                let st = self.action_stats(a);
                let n = st.len() as f64;
                let avg =
                    |f: &dyn Fn(&SampleStats) -> f64| st.iter().map(|s| f(s)).sum::<f64>() / n;
                let log_det: Vec<f64> = st.iter().map(|s| s.det_mean.ln()).collect();
                let log_cond: Vec<f64> = st.iter().map(|s| s.cond_mean.ln()).collect();
                let mid = st[st.len() / 2];
                let eig = mid.mean.symmetric_eigen();
                let imax = eig.eigenvalues.imax();
                let axis = eig.eigenvectors.column(imax).into_owned();
                let axis = if axis
                    .iter()
                    .fold(0.0f64, |m, v| if v.abs() > m.abs() { *v } else { m })
                    < 0.0
                {
                    -axis
                } else {
                    axis
                };
                ActionSummary {
                    action: a,
                    samples: st.len(),
                    std_vertical: avg(&|s| s.std_vertical),
                    det_mean: avg(&|s| s.det_mean),
                    cond_mean: avg(&|s| s.cond_mean),
                    log_det_spread: mean_std(&log_det).1,
                    log_cond_spread: mean_std(&log_cond).1,
                    main_axis: [axis[0], axis[1], axis[2]],
                }
            })
            .collect()
    }
}

/// Per-action summary for the terminal.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionSummary {
    /// The action.
    pub action: Action,
    /// Subsamples per trial.
    pub samples: usize,
    /// Mean over the subsamples of std_vertical.
    pub std_vertical: f64,
    /// Mean over the subsamples of det_mean.
    pub det_mean: f64,
    /// Mean over the subsamples of cond_mean.
    pub cond_mean: f64,
    /// Standard deviation over the subsamples of ln(det_mean): how much the volume
    /// changes along the action.
    pub log_det_spread: f64,
    /// Standard deviation over the subsamples of ln(cond_mean).
    pub log_cond_spread: f64,
    /// Unit main axis of the mean ellipsoid at the middle subsample (sign: largest
    /// component positive).
    pub main_axis: [f64; 3],
}

/// The per-action summaries as a text table.
pub fn summary_table(analysis: &Analysis) -> String {
    let mut out = format!(
        "task {} - {} manipulability, {} arm, {} frame, {} trials\n",
        analysis.task, analysis.kind, analysis.arms, analysis.frame, analysis.trials
    );
    out.push_str(&format!(
        "{:<6} {:>7} {:>12} {:>10} {:>12} {:>12} {:>12}  {}\n",
        "action",
        "samples",
        "det",
        "cond",
        "std_vert",
        "sd ln det",
        "sd ln cond",
        "main axis (mid)"
    ));
    for s in analysis.summaries() {
        out.push_str(&format!(
            "{:<6} {:>7} {:>12.4e} {:>10.2} {:>12.4} {:>12.3} {:>12.3}  ({:+.2}, {:+.2}, {:+.2})\n",
            s.action.code(),
            s.samples,
            s.det_mean,
            s.cond_mean,
            s.std_vertical,
            s.log_det_spread,
            s.log_cond_spread,
            s.main_axis[0],
            s.main_axis[1],
            s.main_axis[2]
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::human::demonstrations::{Sample, normalized_times};
    use std::path::Path;

    /// Demonstrations of C5's force ellipsoid, both arms, in the neck frame.
    fn c5_force(samples: Vec<Sample>) -> Demonstrations {
        Demonstrations::new(
            EllipsoidKind::Force,
            Arms::Dual,
            Frame::Neck,
            DemonstratedTask::C5,
            samples,
        )
    }

    #[test]
    fn statistics_of_known_groups() {
        // Two trials of Pi (2 samples), diagonal matrices: the Frechet mean of commuting
        // matrices is the geometric mean; the covariance of their logs is known.
        let t = normalized_times(2);
        let diag =
            |a: f64, b: f64, c: f64| Matrix3::from_diagonal(&nalgebra::Vector3::new(a, b, c));
        let mut samples = Vec::new();
        for (trial, zz) in [(0, 1.0), (1, 4.0)] {
            for (j, &t) in t.iter().enumerate() {
                samples.push(Sample {
                    trial,
                    action: Action::Pi,
                    t,
                    m: diag(2.0, 3.0 + j as f64, zz),
                });
            }
        }
        let d = c5_force(samples);
        let a = analyze(&d).unwrap();
        assert_eq!(a.stats.len(), 2);
        let s = &a.stats[0];
        assert!((s.mean - diag(2.0, 3.0, 2.0)).amax() < 1e-9);
        // Log at the mean X of commuting matrices: X log(X^-1 S); zz = 2 ln(1/2), 2 ln 2:
        // covariance (4 ln2^2 + 4 ln2^2) / (2 - 1).
        let ln2 = 2f64.ln();
        assert!((s.std_vertical - (8.0 * ln2 * ln2).sqrt()).abs() < 1e-9);
        assert!(s.covariance[(0, 0)].abs() < 1e-12);
        assert!((s.det_mean - (6.0 + 24.0) / 2.0).abs() < 1e-9);
        assert!((s.det_std - 162f64.sqrt()).abs() < 1e-9);
        // cond: 3 / 1 and 4 / 2.
        assert!((s.cond_mean - 2.5).abs() < 1e-12);
        assert!((s.cond_std - 0.5f64.sqrt()).abs() < 1e-12);
        let csv = a.stats_csv();
        let header = csv.lines().nth(5).unwrap();
        assert!(header.starts_with("action,sample,mean_m_xx,mean_m_xy,mean_m_xz,mean_m_yy,mean_m_yz,mean_m_zz,std_vertical,det_mean,det_std,cond_mean,cond_std,c_11,c_12,"));
        assert!(header.ends_with(",c_56,c_66"));
        assert_eq!(header.split(',').count(), 13 + 21);
        assert!(csv.lines().nth(6).unwrap().starts_with("Pi,0,"));
        assert!(summary_table(&a).contains("Pi"));
    }

    #[test]
    fn one_trial_is_not_enough() {
        let samples = vec![Sample {
            trial: 0,
            action: Action::Pi,
            t: 0.0,
            m: Matrix3::identity(),
        }];
        let d = c5_force(samples);
        let text = d.to_csv();
        let read = Demonstrations::parse(&text, Path::new("one.csv")).unwrap();
        assert_eq!(
            analyze(&read).unwrap_err().to_string(),
            "one.csv: 1 trial(s); the statistics across trials need at least 2"
        );
    }
}
