//! Collect: the shard summaries of a sweep folder merged into its `summary.csv`, the runs
//! of a shard that wrote no summary read from their folders.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::manifest::{Manifest, ManifestRun};
use super::{ERROR_FILE, RUNS_FILE, RunOutcome, SUMMARY_CSV, Shard, SweepError, SweepSummary};
use crate::trace::summary::Summary;

/// What [`collect`] merged.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Collected {
    /// Rows written to `summary.csv`.
    pub rows: usize,
    /// Shard summaries that were missing (`summary.shard-I-of-N.csv`), in shard order.
    pub missing_shards: Vec<String>,
    /// Runs of the missing shards without a `summary.json`: marked failed in `summary.csv`.
    pub unfinished_runs: Vec<String>,
    /// Runs of the missing shards whose `summary.json` was read from their folders.
    pub recovered_runs: Vec<String>,
}

impl Collected {
    /// Whether every shard summary was there.
    pub fn is_complete(&self) -> bool {
        self.missing_shards.is_empty()
    }

    /// What is missing, naming the shard files and the runs (empty when complete).
    pub fn missing_message(&self) -> String {
        if self.is_complete() {
            return String::new();
        }
        let mut message = format!(
            "missing shard summaries: {}",
            self.missing_shards.join(", ")
        );
        if !self.unfinished_runs.is_empty() {
            message.push_str(&format!(
                "; runs without a summary (marked failed in summary.csv): {}",
                self.unfinished_runs.join(", ")
            ));
        }
        if !self.recovered_runs.is_empty() {
            message.push_str(&format!(
                "; finished runs of those shards, read from their folders: {}",
                self.recovered_runs.join(", ")
            ));
        }
        message
    }
}

/// The outcome of run `run` of a shard that wrote no summary, from its folder: its
/// `summary.json`, else its `error.txt`, else "did not finish".
fn outcome_from_folder(dir: &Path, run: &ManifestRun, shard: &str) -> RunOutcome {
    let folder = dir.join(&run.name);
    let spec = run.spec();
    if let Ok(summary) = Summary::read(&folder.join("summary.json")) {
        return RunOutcome {
            spec,
            summary: Some(summary),
            error: None,
            resumed: true,
        };
    }
    let error = std::fs::read_to_string(folder.join(ERROR_FILE))
        .unwrap_or_else(|_| format!("did not finish: its shard wrote no {shard}"));
    RunOutcome {
        spec,
        summary: None,
        error: Some(error),
        resumed: false,
    }
}

/// The shard summaries in `dir` by shard index, and the one split `N` they belong to.
fn shard_summaries(
    dir: &Path,
    err: impl Fn(String) -> SweepError,
) -> Result<(BTreeMap<usize, PathBuf>, usize), SweepError> {
    let entries = std::fs::read_dir(dir).map_err(|e| err(format!("cannot read: {e}")))?;
    let mut shards: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut counts = BTreeSet::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some(rest) = name
            .strip_prefix("summary.shard-")
            .and_then(|r| r.strip_suffix(".csv"))
        else {
            continue;
        };
        let Some((i, n)) = rest.split_once("-of-") else {
            continue;
        };
        if let (Ok(i), Ok(n)) = (i.parse::<usize>(), n.parse::<usize>()) {
            counts.insert(n);
            shards.insert(i, entry.path());
        }
    }
    match counts.len() {
        0 => Err(err("no shard summaries (summary.shard-I-of-N.csv)".into())),
        1 => Ok((shards, *counts.iter().next().expect("one"))),
        _ => Err(err(format!(
            "shard summaries of different splits: {counts:?} shards"
        ))),
    }
}

/// Merges the shard summaries of `dir` (`summary.shard-I-of-N.csv`, one N) into
/// `summary.csv`, rows in sweep order.
///
/// When shard summaries are missing (an array task was cancelled, timed out or died) and
/// `dir/runs.json` names the runs, the runs of the missing shards are read from their
/// folders (`summary.json`, else `error.txt`, else "did not finish"): `summary.csv` still
/// holds every run, and the result names what was missing
/// ([`Collected::missing_message`]). Without `runs.json` missing shards are an error.
pub fn collect(dir: &Path) -> Result<Collected, SweepError> {
    let err = |message: String| SweepError::Collect {
        dir: dir.to_path_buf(),
        message,
    };
    let (shards, n) = shard_summaries(dir, err)?;
    let missing: Vec<Shard> = (0..n)
        .filter(|i| !shards.contains_key(i))
        .map(|index| Shard { index, count: n })
        .collect();
    let manifest = Manifest::read(dir);
    let mut collected = Collected {
        rows: 0,
        missing_shards: missing.iter().map(Shard::summary_file).collect(),
        unfinished_runs: Vec::new(),
        recovered_runs: Vec::new(),
    };
    if !missing.is_empty() && manifest.is_none() {
        return Err(err(collected.missing_message()));
    }
    let mut merged: Option<SweepSummary> = None;
    let mut merge = |part: SweepSummary, source: &Path| match &mut merged {
        None => {
            merged = Some(part);
            Ok(())
        }
        Some(first) if first.param_names != part.param_names => Err(err(format!(
            "{} has other columns than the first shard",
            source.display()
        ))),
        Some(first) => {
            first.rows.extend(part.rows);
            Ok(())
        }
    };
    for path in shards.values() {
        merge(SweepSummary::read(path)?, path)?;
    }
    if let Some(manifest) = manifest.as_ref().filter(|_| !missing.is_empty()) {
        let outcomes: Vec<RunOutcome> = manifest
            .runs
            .iter()
            .filter_map(|run| {
                let shard = missing.iter().find(|s| s.contains(run.index))?;
                Some(outcome_from_folder(dir, run, &shard.summary_file()))
            })
            .collect();
        for o in &outcomes {
            match o.summary {
                Some(_) => collected.recovered_runs.push(o.spec.name.clone()),
                None => collected.unfinished_runs.push(o.spec.name.clone()),
            }
        }
        merge(
            SweepSummary::of(&manifest.param_names, &outcomes),
            &dir.join(RUNS_FILE),
        )?;
    }
    let mut summary = merged.expect("a shard or the runs");
    summary.rows.sort_by_key(|r| r.index);
    summary.write(&dir.join(SUMMARY_CSV))?;
    collected.rows = summary.rows.len();
    Ok(collected)
}
