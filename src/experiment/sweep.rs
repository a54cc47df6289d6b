//! Sweeps: many runs of one base scenario, in parallel, one output folder per run and one
//! `summary.csv` row per run.
//!
//! A sweep file (YAML; paths relative to the sweep file's folder):
//!
//! ```yaml
//! base: ../sm_prescrewing.yaml          # the base scenario
//! set: {control.duration: 2.0}          # keys set for every run (optional)
//! grid:                                 # every combination of these values (optional)
//!   control.switch_time: [0.5, 1.0, 1.5]
//! variants:                             # explicit variants, combined with the grid (optional)
//!   - {control.hierarchy: position_first}
//!   - {control.hierarchy: switching, control.switch_time: 1.0}
//! repetitions: 2                        # runs per combination with seeds base, base+1, ...
//! seed_key: demonstrations.synthetic.seed   # the key the repetitions change (default)
//! ```
//!
//! The runs are the product grid x variants x repetitions, in a fixed order (grid keys in
//! name order, the last key fastest; then variants in file order; then repetitions). Run
//! `k` (0-based) is named `NNN_key-value_...` from its parameters and belongs to shard
//! `k mod N`, so `--shard I/N` slices are deterministic and disjoint. The sweep folder
//! holds `runs.json` (every run's index, name and parameters), so that [`collect`] can
//! name, and still report, the runs of a shard that wrote no summary.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Deserialize;

use super::error::ExperimentError;
use crate::io::write_atomic;
use crate::scenario::{self, Scenario};
use crate::trace::summary::{RunStatus, Summary};

/// The most runs a sweep may have unless the user raises the limit (`--max-runs N`): every
/// run's scenario is built and validated before anything runs.
pub const DEFAULT_MAX_RUNS: usize = 10_000;
/// The default key changed by repetitions.
pub const DEFAULT_SEED_KEY: &str = "demonstrations.synthetic.seed";
/// The merged summary of a sweep.
pub const SUMMARY_CSV: &str = "summary.csv";
/// The parameters of a run, in its folder.
pub const PARAMS_FILE: &str = "params.json";
/// The error of a run that failed before producing a summary, in its folder.
pub const ERROR_FILE: &str = "error.txt";
/// The list of a sweep's runs (index, name, parameters), in the sweep folder: collect
/// reads it to name and report the runs of shards that wrote no summary.
pub const RUNS_FILE: &str = "runs.json";

/// An error of a sweep file, of its expansion, of shards or of collecting.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// The sweep file does not parse (syntax, unknown key, wrong type).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The sweep file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A key of the sweep is not a scenario key, or its value does not fit.
    #[error("{}: {section} key `{key}`: {source}", path.display())]
    Key {
        /// The sweep file.
        path: PathBuf,
        /// `set`, `grid`, `variants[i]` or `seed_key`.
        section: String,
        /// The dotted key.
        key: String,
        /// The scenario module's error.
        source: Box<scenario::ScenarioError>,
    },
    /// The grid or the variants leave nothing to run.
    #[error("{}: empty grid: {message}", path.display())]
    Empty {
        /// The sweep file.
        path: PathBuf,
        /// What is empty.
        message: String,
    },
    /// A run's scenario does not validate (an out-of-range value).
    #[error("{}: run {name}: {source}", path.display())]
    Invalid {
        /// The sweep file.
        path: PathBuf,
        /// The run's name.
        name: String,
        /// The scenario error.
        source: Box<scenario::ScenarioError>,
    },
    /// The sweep has more runs than allowed; counted before anything is expanded.
    #[error(
        "{}: the sweep has {} runs, more than the limit of {limit}: make the grid smaller, or \
         pass `--max-runs {}` to run them all",
        path.display(),
        RunCount(*runs),
        RunCount(*runs)
    )]
    TooLarge {
        /// The sweep file.
        path: PathBuf,
        /// Its number of runs (`None`: more than `usize::MAX`).
        runs: Option<usize>,
        /// The limit in force.
        limit: usize,
    },
    /// A `--shard I/N` that is malformed or out of range.
    #[error("shard `{0}`: expected I/N with 0 <= I < N (for example 0/4)")]
    Shard(String),
    /// Collect found missing or inconsistent shard summaries.
    #[error("{}: {message}", dir.display())]
    Collect {
        /// The sweep output folder.
        dir: PathBuf,
        /// What is missing.
        message: String,
    },
}

/// A run count for messages: the number, or `more than usize::MAX`.
struct RunCount(Option<usize>);

impl std::fmt::Display for RunCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(n) => write!(f, "{n}"),
            None => write!(f, "more than {}", usize::MAX),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    base: PathBuf,
    #[serde(default)]
    set: BTreeMap<String, serde_json::Value>,
    #[serde(default)]
    grid: BTreeMap<String, Vec<serde_json::Value>>,
    #[serde(default)]
    variants: Option<Vec<BTreeMap<String, serde_json::Value>>>,
    #[serde(default = "one")]
    repetitions: usize,
    #[serde(default)]
    seed_key: Option<String>,
}

fn one() -> usize {
    1
}

/// One run of a sweep: its index, its name, the parameters that distinguish it and its
/// scenario (as a generic value, every key set).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// 0-based index in the sweep order.
    pub index: usize,
    /// Folder name, from the index and the parameters.
    pub name: String,
    /// The parameters (dotted key, value) in order.
    pub params: Vec<(String, serde_json::Value)>,
    /// The scenario with every parameter set.
    pub scenario: serde_json::Value,
}

/// An expanded sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The sweep file.
    pub path: PathBuf,
    /// The base scenario file (relative paths of the scenario resolve against it).
    pub base: PathBuf,
    /// The parameter names, in `summary.csv` column order.
    pub param_names: Vec<String>,
    /// The runs in sweep order.
    pub runs: Vec<RunSpec>,
}

/// A slice `index / count` of a sweep (0-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, `0 <= index < count`.
    pub index: usize,
    /// Number of slices.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether run `k` belongs to this slice (`k mod count == index`).
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index
    }

    /// The summary file of this shard.
    pub fn summary_file(&self) -> String {
        format!("summary.shard-{}-of-{}.csv", self.index, self.count)
    }
}

/// One run in `runs.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, Deserialize)]
struct ManifestRun {
    index: usize,
    name: String,
    params: serde_json::Map<String, serde_json::Value>,
}

/// `runs.json`: the sweep file and its runs, enough to report any run without the sweep.
#[derive(Debug, Clone, PartialEq, serde::Serialize, Deserialize)]
struct Manifest {
    sweep: PathBuf,
    param_names: Vec<String>,
    runs: Vec<ManifestRun>,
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

fn value_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn name_part(text: &str) -> String {
    let cleaned: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '.' || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    cleaned.chars().take(40).collect()
}

impl Sweep {
    /// Reads and expands a sweep file of at most [`DEFAULT_MAX_RUNS`] runs (see
    /// [`Sweep::load_with_limit`]).
    pub fn load(path: &Path) -> Result<Sweep, SweepError> {
        Sweep::load_with_limit(path, DEFAULT_MAX_RUNS)
    }

    /// Reads and expands a sweep file; every key is checked against the scenario schema
    /// and every run's scenario is validated before anything runs. The runs are counted
    /// first: a sweep of more than `max_runs` runs is refused before any is expanded.
    pub fn load_with_limit(path: &Path, max_runs: usize) -> Result<Sweep, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::Io {
            path: path.to_path_buf(),
            message: format!("cannot read the sweep: {e}"),
        })?;
        Sweep::from_yaml(&text, path, max_runs)
    }

    /// Expands sweep text like [`Sweep::load_with_limit`]; `path` names the sweep file in
    /// errors, and its folder is where the base scenario's path starts.
    pub fn from_yaml(text: &str, path: &Path, max_runs: usize) -> Result<Sweep, SweepError> {
        let file: SweepFile = serde_saphyr::from_str(text).map_err(|e| SweepError::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let folder = path.parent().unwrap_or(Path::new("."));
        let base = folder.join(&file.base);
        let mut value = scenario::load_value(&base).map_err(|e| SweepError::Io {
            path: path.to_path_buf(),
            message: format!("base scenario: {e}"),
        })?;
        let key_err = |section: &str, key: &str, e: scenario::ScenarioError| SweepError::Key {
            path: path.to_path_buf(),
            section: section.to_string(),
            key: key.to_string(),
            source: Box::new(e),
        };
        let empty = |message: String| SweepError::Empty {
            path: path.to_path_buf(),
            message,
        };
        let count = file
            .grid
            .values()
            .map(Vec::len)
            .chain([file.variants.as_ref().map_or(1, Vec::len), file.repetitions])
            .try_fold(1usize, usize::checked_mul);
        if count.is_none_or(|n| n > max_runs) {
            return Err(SweepError::TooLarge {
                path: path.to_path_buf(),
                runs: count,
                limit: max_runs,
            });
        }
        for (key, v) in &file.set {
            scenario::set_key(&mut value, key, v.clone()).map_err(|e| key_err("set", key, e))?;
        }
        // The grid, as a list of parameter combinations.
        let mut combos: Vec<Vec<(String, serde_json::Value)>> = vec![Vec::new()];
        for (key, values) in &file.grid {
            if values.is_empty() {
                return Err(empty(format!("grid key `{key}` has no values")));
            }
            for v in values {
                let mut probe = value.clone();
                scenario::set_key(&mut probe, key, v.clone())
                    .map_err(|e| key_err("grid", key, e))?;
            }
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push((key.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        let variants = match &file.variants {
            Some(v) if v.is_empty() => return Err(empty("`variants` is an empty list".into())),
            Some(v) => v.clone(),
            None => vec![BTreeMap::new()],
        };
        if file.grid.is_empty() && file.variants.is_none() && file.repetitions <= 1 {
            return Err(empty(
                "no `grid`, no `variants` and no `repetitions`: nothing to sweep".into(),
            ));
        }
        if file.repetitions == 0 {
            return Err(empty("`repetitions` is 0".into()));
        }
        let seed_key = file
            .seed_key
            .clone()
            .unwrap_or_else(|| DEFAULT_SEED_KEY.to_string());
        let base_seed = if file.repetitions > 1 {
            let mut node = &value;
            for part in seed_key.split('.') {
                node = node.get(part).unwrap_or(&serde_json::Value::Null);
            }
            let seed = node.as_u64().unwrap_or(1);
            let mut probe = value.clone();
            scenario::set_key(&mut probe, &seed_key, serde_json::json!(seed))
                .map_err(|e| key_err("seed_key", &seed_key, e))?;
            Some(seed)
        } else {
            None
        };
        let mut runs = Vec::new();
        let mut param_names: Vec<String> = file.grid.keys().cloned().collect();
        for variant in &variants {
            for key in variant.keys() {
                if !param_names.contains(key) {
                    param_names.push(key.clone());
                }
            }
        }
        if base_seed.is_some() && !param_names.contains(&seed_key) {
            param_names.push(seed_key.clone());
        }
        for combo in &combos {
            for (vi, variant) in variants.iter().enumerate() {
                for rep in 0..file.repetitions {
                    let mut params = combo.clone();
                    for (k, v) in variant {
                        params.retain(|(pk, _)| pk != k);
                        params.push((k.clone(), v.clone()));
                    }
                    if let Some(seed) = base_seed {
                        params.retain(|(pk, _)| *pk != seed_key);
                        params.push((seed_key.clone(), serde_json::json!(seed + rep as u64)));
                    }
                    let mut scenario_value = value.clone();
                    for (k, v) in &params {
                        scenario::set_key(&mut scenario_value, k, v.clone())
                            .map_err(|e| key_err(&format!("variants[{vi}]"), k, e))?;
                    }
                    runs.push((params, scenario_value));
                }
            }
        }
        let short = |key: &str| key.rsplit('.').next().unwrap_or(key).to_string();
        let shorts: Vec<String> = param_names.iter().map(|k| short(k)).collect();
        let unique_short = (0..shorts.len()).all(|i| !shorts[..i].contains(&shorts[i]));
        let width = runs.len().saturating_sub(1).to_string().len().max(3);
        let runs: Vec<RunSpec> = runs
            .into_iter()
            .enumerate()
            .map(|(index, (params, scenario))| {
                let mut name = format!("{index:0width$}");
                for key in &param_names {
                    if let Some((_, v)) = params.iter().find(|(k, _)| k == key) {
                        let label = if unique_short {
                            short(key)
                        } else {
                            key.clone()
                        };
                        name.push('_');
                        name.push_str(&name_part(&format!("{label}-{}", value_text(v))));
                    }
                }
                RunSpec {
                    index,
                    name,
                    params,
                    scenario,
                }
            })
            .collect();
        for run in &runs {
            Scenario::from_value(run.scenario.clone(), &base).map_err(|e| SweepError::Invalid {
                path: path.to_path_buf(),
                name: run.name.clone(),
                source: Box::new(e),
            })?;
        }
        Ok(Sweep {
            path: path.to_path_buf(),
            base,
            param_names,
            runs,
        })
    }
}

/// What happened to one run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The run.
    pub spec: RunSpec,
    /// Its summary, when it got one (completed, or failed inside the control loop).
    pub summary: Option<Summary>,
    /// The error of a run that failed before producing a summary.
    pub error: Option<String>,
    /// Whether it was skipped because its outputs were complete (`--resume`).
    pub resumed: bool,
}

/// How to carry out a sweep.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Output folder: one sub-folder per run, and the summary.
    pub out: PathBuf,
    /// Worker threads (at least 1).
    pub jobs: usize,
    /// Skip runs whose `summary.json` exists.
    pub resume: bool,
    /// Only this slice of the runs.
    pub shard: Option<Shard>,
    /// Show a progress bar (on standard error, only on a terminal).
    pub progress: bool,
}

/// Runs the sweep's runs (those of the shard) in parallel with `run_one(spec, dir)`, which
/// writes the run's outputs into `dir` and returns its summary, or an error when the run
/// could not produce one; the sweep writes `dir/summary.json` last (and `dir/error.txt`
/// for an error), so `--resume` skips exactly the runs with a `summary.json`. Failures are
/// recorded, never stop the other runs. Writes `runs.json` (see [`write_manifest`]) first,
/// `summary.csv` (or the shard's summary file) last, and returns the outcomes in sweep
/// order.
pub fn run_sweep<F>(
    sweep: &Sweep,
    options: &SweepOptions,
    run_one: F,
) -> Result<Vec<RunOutcome>, SweepError>
where
    F: Fn(&RunSpec, &Path) -> Result<Summary, ExperimentError> + Sync,
{
    write_manifest(sweep, &options.out)?;
    let selected: Vec<&RunSpec> = sweep
        .runs
        .iter()
        .filter(|r| options.shard.is_none_or(|s| s.contains(r.index)))
        .collect();
    let bar = if options.progress {
        ProgressBar::new(selected.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} [eta {eta}] {msg}")
            .expect("a valid template"),
    );
    let failures = Mutex::new(0usize);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Io {
            path: options.out.clone(),
            message: format!("cannot start the worker threads: {e}"),
        })?;
    let outcomes: Vec<RunOutcome> = pool.install(|| {
        selected
            .par_iter()
            .map(|spec| {
                let dir = options.out.join(&spec.name);
                let summary_path = dir.join("summary.json");
                if options.resume
                    && let Ok(summary) = Summary::read(&summary_path)
                {
                    bar.inc(1);
                    return RunOutcome {
                        spec: (*spec).clone(),
                        summary: Some(summary),
                        error: None,
                        resumed: true,
                    };
                }
                let params: serde_json::Map<String, serde_json::Value> =
                    spec.params.iter().cloned().collect();
                let prepared = std::fs::create_dir_all(&dir)
                    .map_err(|source| ExperimentError::Output {
                        path: dir.clone(),
                        source,
                    })
                    .and_then(|_| {
                        let _ = std::fs::remove_file(dir.join(ERROR_FILE));
                        let path = dir.join(PARAMS_FILE);
                        write_atomic(
                            &path,
                            serde_json::to_string_pretty(&params)
                                .expect("JSON values serialize")
                                .as_bytes(),
                        )
                        .map_err(|source| ExperimentError::Output { path, source })
                    });
                // The summary is (re)written here, last, so that its presence marks a
                // run whose outputs are complete.
                let result = prepared
                    .and_then(|_| run_one(spec, &dir))
                    .and_then(|summary| {
                        summary
                            .write(&summary_path)
                            .map_err(ExperimentError::SummaryFile)
                            .map(|_| summary)
                    });
                let outcome = match result {
                    Ok(summary) => RunOutcome {
                        spec: (*spec).clone(),
                        summary: Some(summary),
                        error: None,
                        resumed: false,
                    },
                    Err(error) => {
                        let error = error.to_string();
                        let _ = write_atomic(&dir.join(ERROR_FILE), error.as_bytes());
                        RunOutcome {
                            spec: (*spec).clone(),
                            summary: None,
                            error: Some(error),
                            resumed: false,
                        }
                    }
                };
                let failed = outcome
                    .summary
                    .as_ref()
                    .is_none_or(|s| s.status == RunStatus::Failed);
                if failed {
                    let mut n = failures.lock().expect("not poisoned");
                    *n += 1;
                    bar.set_message(format!("{n} failed"));
                }
                bar.inc(1);
                outcome
            })
            .collect()
    });
    bar.finish_and_clear();
    let file = match options.shard {
        Some(s) => s.summary_file(),
        None => SUMMARY_CSV.to_string(),
    };
    let path = options.out.join(file);
    write_atomic(&path, summary_csv(&sweep.param_names, &outcomes).as_bytes()).map_err(|e| {
        SweepError::Io {
            path: path.clone(),
            message: e.to_string(),
        }
    })?;
    Ok(outcomes)
}

/// The columns of `summary.csv` after the parameters.
fn summary_columns() -> Vec<String> {
    let mut columns: Vec<String> = ["steps", "wall_time_s", "realtime_factor"]
        .map(String::from)
        .to_vec();
    for name in crate::trace::ERROR_COLUMNS {
        for figure in ["initial", "at_switch", "final", "mean", "max"] {
            columns.push(format!("{name}_{figure}"));
        }
    }
    columns
}

/// `summary.csv`: `index, run, status, error`, the parameters, then the summary figures.
pub fn summary_csv(param_names: &[String], outcomes: &[RunOutcome]) -> String {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["index", "run", "status", "error"]
        .map(String::from)
        .to_vec();
    header.extend(param_names.iter().cloned());
    header.extend(summary_columns());
    writer.write_record(&header).expect("in memory");
    for o in outcomes {
        let mut row = vec![o.spec.index.to_string(), o.spec.name.clone()];
        match &o.summary {
            Some(s) => {
                row.push(match s.status {
                    RunStatus::Completed => "completed".into(),
                    RunStatus::Failed => "failed".into(),
                });
                row.push(s.error.clone().unwrap_or_default());
            }
            None => {
                row.push("failed".into());
                row.push(o.error.clone().unwrap_or_default());
            }
        }
        for name in param_names {
            row.push(
                o.spec
                    .params
                    .iter()
                    .find(|(k, _)| k == name)
                    .map(|(_, v)| value_text(v))
                    .unwrap_or_default(),
            );
        }
        match &o.summary {
            Some(s) => {
                row.extend([
                    s.steps.to_string(),
                    s.wall_time_s.to_string(),
                    s.realtime_factor.to_string(),
                ]);
                for (_, stats) in s.errors() {
                    match stats {
                        Some(e) => row.extend(e.fields().map(|(_, x)| x.to_string())),
                        None => row.extend(std::iter::repeat_n(String::new(), 5)),
                    }
                }
            }
            None => row.extend(std::iter::repeat_n(String::new(), summary_columns().len())),
        }
        writer.write_record(&row).expect("in memory");
    }
    String::from_utf8(writer.into_inner().expect("in memory")).expect("UTF-8")
}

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
    let spec = RunSpec {
        index: run.index,
        name: run.name.clone(),
        params: run
            .params
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect(),
        scenario: serde_json::Value::Null,
    };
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

fn read_records(
    path: &Path,
) -> Result<(csv::StringRecord, Vec<(usize, csv::StringRecord)>), SweepError> {
    let io = |message: String| SweepError::Io {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| io(e.to_string()))?;
    let header = reader.headers().map_err(|e| io(e.to_string()))?.clone();
    let mut rows = Vec::new();
    for (line, record) in reader.records().enumerate() {
        let record = record.map_err(|e| io(format!("row {}: {e}", line + 1)))?;
        let index = record
            .get(0)
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or_else(|| io(format!("row {}: no run index", line + 1)))?;
        rows.push((index, record));
    }
    Ok((header, rows))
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
    let entries = std::fs::read_dir(dir).map_err(|e| err(format!("cannot read: {e}")))?;
    let mut shards: BTreeMap<usize, PathBuf> = BTreeMap::new();
    let mut counts = std::collections::BTreeSet::new();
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
    let n = match counts.len() {
        0 => return Err(err("no shard summaries (summary.shard-I-of-N.csv)".into())),
        1 => *counts.iter().next().expect("one"),
        _ => {
            return Err(err(format!(
                "shard summaries of different splits: {counts:?} shards"
            )));
        }
    };
    let missing: Vec<Shard> = (0..n)
        .filter(|i| !shards.contains_key(i))
        .map(|index| Shard { index, count: n })
        .collect();
    let manifest: Option<Manifest> = std::fs::read_to_string(dir.join(RUNS_FILE))
        .ok()
        .and_then(|text| serde_json::from_str(&text).ok());
    let mut collected = Collected {
        rows: 0,
        missing_shards: missing.iter().map(Shard::summary_file).collect(),
        unfinished_runs: Vec::new(),
        recovered_runs: Vec::new(),
    };
    if !missing.is_empty() && manifest.is_none() {
        return Err(err(collected.missing_message()));
    }
    let mut header: Option<csv::StringRecord> = None;
    let mut check_header = |h: csv::StringRecord, source: &Path| match &header {
        None => {
            header = Some(h);
            Ok(())
        }
        Some(first) if *first != h => Err(err(format!(
            "{} has other columns than the first shard",
            source.display()
        ))),
        Some(_) => Ok(()),
    };
    let mut rows: Vec<(usize, csv::StringRecord)> = Vec::new();
    for path in shards.values() {
        let (h, mut r) = read_records(path)?;
        check_header(h, path)?;
        rows.append(&mut r);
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
        let text = summary_csv(&manifest.param_names, &outcomes);
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let h = reader.headers().expect("in memory").clone();
        check_header(h, &dir.join(RUNS_FILE))?;
        for record in reader.records() {
            let record = record.expect("in memory");
            let index = record[0].parse::<usize>().expect("written above");
            rows.push((index, record));
        }
    }
    rows.sort_by_key(|(i, _)| *i);
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer
        .write_record(header.as_ref().expect("a shard or the runs"))
        .expect("in memory");
    for (_, r) in &rows {
        writer.write_record(r).expect("in memory");
    }
    let path = dir.join(SUMMARY_CSV);
    write_atomic(&path, &writer.into_inner().expect("in memory")).map_err(|e| SweepError::Io {
        path,
        message: e.to_string(),
    })?;
    collected.rows = rows.len();
    Ok(collected)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trace::{Cell, Priority, RunInfo, Trace};

    fn write_sweep(dir: &Path, body: &str) -> PathBuf {
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sm_prescrewing.yaml");
        let path = dir.join("sweep.yaml");
        std::fs::write(&path, format!("base: {}\n{body}", base.display())).unwrap();
        path
    }

    /// A stand-in for `experiment::run`: a summary whose final manip_dist is the switch
    /// time times the seed, failing for switch time 1.5.
    fn fake_run(spec: &RunSpec, dir: &Path) -> Result<Summary, ExperimentError> {
        let switch = spec.scenario["control"]["switch_time"].as_f64().unwrap();
        let seed = spec.scenario["demonstrations"]["synthetic"]["seed"]
            .as_u64()
            .unwrap();
        if switch == 1.5 {
            return Err(ExperimentError::UnknownJointGroup("wings".into()));
        }
        let mut trace = Trace::new(&[
            "t",
            "priority",
            "manip_dist",
            "pos_err",
            "com_err",
            "feet_drift",
        ])
        .unwrap();
        for k in 0..3 {
            let x = switch * seed as f64 * (k + 1) as f64;
            let mut cells = vec![Cell::Number(k as f64), Cell::Priority(Priority::Position)];
            cells.extend([x, 0.0, 0.0, 0.0].map(Cell::Number));
            trace.push_row(&cells).unwrap();
        }
        std::fs::write(dir.join("ran"), "").unwrap();
        let info = RunInfo {
            scenario: "x".into(),
            task: "sm".into(),
            hierarchy: "switching".into(),
            switch_time: switch,
        };
        Summary::from_trace(info, &trace, 1.0, 2.0, None).map_err(|source| ExperimentError::Trace {
            path: dir.join("summary.json"),
            source,
        })
    }

    fn options(out: &Path, shard: Option<Shard>, resume: bool) -> SweepOptions {
        SweepOptions {
            out: out.to_path_buf(),
            jobs: 2,
            resume,
            shard,
            progress: false,
        }
    }

    #[test]
    fn grid_variants_and_repetitions_expand_in_order_with_names() {
        let dir = tempfile::tempdir().unwrap();
        let path = write_sweep(
            dir.path(),
            "set: {control.duration: 2.0}\ngrid:\n  control.switch_time: [0.5, 1.0]\n\
             variants:\n  - {control.gains.manipulability: 2}\n  - {control.gains.manipulability: 5}\n\
             repetitions: 2\n",
        );
        let sweep = Sweep::load(&path).unwrap();
        assert_eq!(sweep.runs.len(), 8);
        assert_eq!(
            sweep.param_names,
            [
                "control.switch_time",
                "control.gains.manipulability",
                "demonstrations.synthetic.seed"
            ]
        );
        let names: Vec<&str> = sweep.runs.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names[0], "000_switch_time-0.5_manipulability-2_seed-1");
        assert_eq!(names[1], "001_switch_time-0.5_manipulability-2_seed-2");
        assert_eq!(names[2], "002_switch_time-0.5_manipulability-5_seed-1");
        assert_eq!(names[7], "007_switch_time-1.0_manipulability-5_seed-2");
        let r = &sweep.runs[7].scenario;
        assert_eq!(r["control"]["duration"], serde_json::json!(2.0));
        assert_eq!(
            r["control"]["gains"]["manipulability"],
            serde_json::json!(5)
        );
        assert_eq!(
            r["demonstrations"]["synthetic"]["seed"],
            serde_json::json!(2)
        );
    }

    #[test]
    fn shipped_sweeps_expand() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/sweeps");
        let switch = Sweep::load(&dir.join("switch_time.yaml")).unwrap();
        assert_eq!(switch.runs.len(), 10);
        assert_eq!(switch.runs[9].name, "009_switch_time-2.0_seed-2");
        let hierarchies = Sweep::load(&dir.join("hierarchies.yaml")).unwrap();
        assert_eq!(hierarchies.runs.len(), 9);
        assert_eq!(
            hierarchies.runs[2].name,
            "002_manipulability-1.5_hierarchy-switching_switch_time-1.0"
        );
    }

    #[test]
    fn bad_sweeps_are_rejected_before_anything_runs() {
        let dir = tempfile::tempdir().unwrap();
        let err = |body: &str| {
            Sweep::load(&write_sweep(dir.path(), body))
                .unwrap_err()
                .to_string()
        };
        let e = err("grid:\n  control.swtich_time: [0.5]\n");
        assert!(e.contains("grid key `control.swtich_time`"), "{e}");
        let e = err("grid:\n  control.switch_time: []\n");
        assert!(
            e.ends_with("empty grid: grid key `control.switch_time` has no values"),
            "{e}"
        );
        let e = err("variants: []\n");
        assert!(
            e.ends_with("empty grid: `variants` is an empty list"),
            "{e}"
        );
        let e = err("");
        assert!(e.contains("nothing to sweep"), "{e}");
        let e = err("grid:\n  control.switch_time: [-1.0]\n");
        assert!(e.contains("run 000_switch_time--1.0"), "{e}");
        let e = err("grid:\n  control.switch_time: [0.5]\ncolour: red\n");
        assert!(e.contains("colour"), "{e}");
        assert_eq!(
            Shard::parse("2/2").unwrap_err().to_string(),
            "shard `2/2`: expected I/N with 0 <= I < N (for example 0/4)"
        );
        assert!(Shard::parse("a/2").is_err() && Shard::parse("1").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert_eq!(Shard::parse("1/3").unwrap(), Shard { index: 1, count: 3 });
    }

    #[test]
    fn runs_record_failures_resume_and_shards_collect_to_the_same_summary() {
        let dir = tempfile::tempdir().unwrap();
        let path = write_sweep(
            dir.path(),
            "grid:\n  control.switch_time: [0.5, 1.0, 1.5]\nrepetitions: 2\n",
        );
        let sweep = Sweep::load(&path).unwrap();
        let full = dir.path().join("full");
        let outcomes = run_sweep(&sweep, &options(&full, None, false), fake_run).unwrap();
        assert_eq!(outcomes.len(), 6);
        let failed: Vec<&str> = outcomes
            .iter()
            .filter(|o| o.summary.is_none())
            .map(|o| o.spec.name.as_str())
            .collect();
        assert_eq!(
            failed,
            ["004_switch_time-1.5_seed-1", "005_switch_time-1.5_seed-2"]
        );
        let csv = std::fs::read_to_string(full.join(SUMMARY_CSV)).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert!(lines[0].starts_with(
            "index,run,status,error,control.switch_time,demonstrations.synthetic.seed,steps,"
        ));
        // Run 3: switch 1.0, seed 2: manip_dist 2, 4, 6.
        assert!(
            lines[4].starts_with("3,003_switch_time-1.0_seed-2,completed,,1.0,2,3,1,2,"),
            "{}",
            lines[4]
        );
        assert!(lines[4].contains(",2,4,6,4,6,"), "{}", lines[4]);
        assert!(lines[5].starts_with(
            "4,004_switch_time-1.5_seed-1,failed,kinematics: unknown joint group `wings`,1.5,1,,"
        ));
        assert_eq!(
            std::fs::read_to_string(full.join("004_switch_time-1.5_seed-1").join(ERROR_FILE))
                .unwrap(),
            "kinematics: unknown joint group `wings`"
        );
        // Resume: completed runs are skipped (their outputs are kept), failed ones rerun.
        std::fs::remove_file(full.join("000_switch_time-0.5_seed-1/ran")).unwrap();
        let again = run_sweep(&sweep, &options(&full, None, true), fake_run).unwrap();
        assert_eq!(again.iter().filter(|o| o.resumed).count(), 4);
        assert!(!full.join("000_switch_time-0.5_seed-1/ran").exists());
        assert_eq!(
            std::fs::read_to_string(full.join(SUMMARY_CSV)).unwrap(),
            csv
        );
        // Shards 0/2 and 1/2 are disjoint and collect into the same summary.
        let sharded = dir.path().join("sharded");
        let s0 = run_sweep(
            &sweep,
            &options(&sharded, Some(Shard::parse("0/2").unwrap()), false),
            fake_run,
        )
        .unwrap();
        // Shard 1 missing: its runs are named and marked failed, the others reported.
        let partial = collect(&sharded).unwrap();
        assert_eq!(partial.rows, 6);
        assert_eq!(
            partial.missing_message(),
            "missing shard summaries: summary.shard-1-of-2.csv; runs without a summary \
             (marked failed in summary.csv): 001_switch_time-0.5_seed-2, \
             003_switch_time-1.0_seed-2, 005_switch_time-1.5_seed-2"
        );
        let text = std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap();
        let rows: Vec<&str> = text.lines().collect();
        assert_eq!(rows[0], lines[0]);
        for k in [0, 2, 4] {
            assert_eq!(rows[k + 1], lines[k + 1]);
        }
        assert!(rows[2].starts_with(
            "1,001_switch_time-0.5_seed-2,failed,did not finish: its shard wrote no \
             summary.shard-1-of-2.csv,0.5,2,,,"
        ));
        let s1 = run_sweep(
            &sweep,
            &options(&sharded, Some(Shard::parse("1/2").unwrap()), false),
            fake_run,
        )
        .unwrap();
        let i0: Vec<usize> = s0.iter().map(|o| o.spec.index).collect();
        let i1: Vec<usize> = s1.iter().map(|o| o.spec.index).collect();
        assert_eq!((i0, i1), (vec![0, 2, 4], vec![1, 3, 5]));
        let complete = collect(&sharded).unwrap();
        assert_eq!((complete.rows, complete.is_complete()), (6, true));
        assert_eq!(complete.missing_message(), "");
        assert_eq!(
            std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap(),
            csv
        );
        // Shard 1's task died while running run 3: run 1 is read from its folder, run 5
        // keeps its error, run 3 did not finish.
        std::fs::remove_file(sharded.join("summary.shard-1-of-2.csv")).unwrap();
        std::fs::remove_file(sharded.join("003_switch_time-1.0_seed-2/summary.json")).unwrap();
        let died = collect(&sharded).unwrap();
        assert_eq!(died.recovered_runs, ["001_switch_time-0.5_seed-2"]);
        assert_eq!(
            died.unfinished_runs,
            ["003_switch_time-1.0_seed-2", "005_switch_time-1.5_seed-2"]
        );
        assert!(died.missing_message().ends_with(
            "; finished runs of those shards, read from their folders: 001_switch_time-0.5_seed-2"
        ));
        let text = std::fs::read_to_string(sharded.join(SUMMARY_CSV)).unwrap();
        let rows: Vec<&str> = text.lines().collect();
        for k in [0, 1, 2, 4, 5] {
            assert_eq!(rows[k + 1], lines[k + 1], "run {k}");
        }
        assert!(rows[4].starts_with("3,003_switch_time-1.0_seed-2,failed,did not finish"));
        // Without runs.json the runs of a missing shard are unknown: an error.
        std::fs::remove_file(sharded.join(RUNS_FILE)).unwrap();
        let e = collect(&sharded).unwrap_err().to_string();
        assert!(
            e.ends_with("missing shard summaries: summary.shard-1-of-2.csv"),
            "{e}"
        );
        let e = collect(&dir.path().join("full")).unwrap_err().to_string();
        assert!(
            e.ends_with("no shard summaries (summary.shard-I-of-N.csv)"),
            "{e}"
        );
    }
}
