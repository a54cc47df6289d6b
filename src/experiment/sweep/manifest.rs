//! The run manifest `runs.json`: every run's index, name and parameters, written into the
//! sweep folder before anything runs, so that collect can name and report the runs of a
//! shard that wrote no summary without the sweep file.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::{RUNS_FILE, RunSpec, Sweep, SweepError};
use crate::io::write_atomic;

/// One run in `runs.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct ManifestRun {
    pub(super) index: usize,
    pub(super) name: String,
    params: serde_json::Map<String, serde_json::Value>,
}

impl ManifestRun {
    /// The run as a [`RunSpec`] without its scenario (`null`): what a summary row needs.
    pub(super) fn spec(&self) -> RunSpec {
        RunSpec {
            index: self.index,
            name: self.name.clone(),
            params: self
                .params
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect(),
            scenario: serde_json::Value::Null,
        }
    }
}

/// `runs.json`: the sweep file and its runs, enough to report any run without the sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Manifest {
    sweep: PathBuf,
    pub(super) param_names: Vec<String>,
    pub(super) runs: Vec<ManifestRun>,
}

impl Manifest {
    fn of(sweep: &Sweep) -> Manifest {
        Manifest {
            sweep: sweep.path.clone(),
            param_names: sweep.param_names.clone(),
            runs: sweep
                .runs
                .iter()
                .map(|r| ManifestRun {
                    index: r.index,
                    name: r.name.clone(),
                    params: r.params.iter().cloned().collect(),
                })
                .collect(),
        }
    }

    /// `dir/runs.json`, when it is there and parses.
    pub(super) fn read(dir: &Path) -> Option<Manifest> {
        let text = std::fs::read_to_string(dir.join(RUNS_FILE)).ok()?;
        serde_json::from_str(&text).ok()
    }
}

/// Writes `dir/runs.json` (the sweep's runs) unless the same list is there already, so
/// that shards started after it (the array tasks of `--slurm`) never write it.
pub fn write_manifest(sweep: &Sweep, dir: &Path) -> Result<(), SweepError> {
    let path = dir.join(RUNS_FILE);
    let text = serde_json::to_string_pretty(&Manifest::of(sweep)).expect("JSON values serialize");
    if std::fs::read_to_string(&path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    write_atomic(&path, text.as_bytes()).map_err(|e| SweepError::Io {
        path,
        message: e.to_string(),
    })
}
