//! Expansion of a sweep file into its runs: the grid, the variants and the repetitions, in
//! the fixed sweep order, each run named from its parameters and validated as a scenario.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::{DEFAULT_MAX_RUNS, DEFAULT_SEED_KEY, SweepError};
use crate::scenario::{self, Scenario};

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

pub(super) fn value_text(v: &serde_json::Value) -> String {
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
    /// The sweep's name: its file name without the extension (`sweep` when it has none).
    pub fn name(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into())
    }

    /// The default output folder, `results/sweeps/<name>`.
    pub fn default_out(&self) -> PathBuf {
        PathBuf::from("results/sweeps").join(self.name())
    }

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
        let count = file.run_count();
        if count.is_none_or(|n| n > max_runs) {
            return Err(SweepError::TooLarge {
                path: path.to_path_buf(),
                runs: count,
                limit: max_runs,
            });
        }
        for (key, v) in &file.set {
            scenario::set_key(&mut value, key, v.clone())
                .map_err(|e| key_error(path, "set", key, e))?;
        }
        let combos = file.grid_combinations(&value, path)?;
        let variants = file.variants(path)?;
        let seed_key = file
            .seed_key
            .clone()
            .unwrap_or_else(|| DEFAULT_SEED_KEY.to_string());
        let base_seed = file.base_seed(&value, &seed_key, path)?;
        let param_names = file.param_names(&variants, base_seed.map(|_| seed_key.as_str()));
        let seed = base_seed.map(|s| (seed_key.as_str(), s));
        let runs = file.runs(&combos, &variants, seed, &value, path)?;
        let runs = named_runs(&param_names, runs);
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

/// A run's parameters: (dotted key, value) in order.
type Params = Vec<(String, serde_json::Value)>;

/// A key of the sweep file's `section` the scenario schema refuses.
fn key_error(path: &Path, section: &str, key: &str, e: scenario::ScenarioError) -> SweepError {
    SweepError::Key {
        path: path.to_path_buf(),
        section: section.to_string(),
        key: key.to_string(),
        source: Box::new(e),
    }
}

/// A sweep file that leaves something empty, or has nothing to sweep.
fn empty_error(path: &Path, message: String) -> SweepError {
    SweepError::Empty {
        path: path.to_path_buf(),
        message,
    }
}

impl SweepFile {
    /// The number of runs: the grid's combinations times the variants times the
    /// repetitions (`None`: more than `usize::MAX`).
    fn run_count(&self) -> Option<usize> {
        self.grid
            .values()
            .map(Vec::len)
            .chain([self.variants.as_ref().map_or(1, Vec::len), self.repetitions])
            .try_fold(1usize, usize::checked_mul)
    }

    /// The grid's parameter combinations, in sweep order; every grid key has values, and
    /// each value is one the scenario schema accepts on `value`.
    fn grid_combinations(
        &self,
        value: &serde_json::Value,
        path: &Path,
    ) -> Result<Vec<Params>, SweepError> {
        let mut combos: Vec<Params> = vec![Vec::new()];
        for (key, values) in &self.grid {
            if values.is_empty() {
                return Err(empty_error(path, format!("grid key `{key}` has no values")));
            }
            for v in values {
                let mut probe = value.clone();
                scenario::set_key(&mut probe, key, v.clone())
                    .map_err(|e| key_error(path, "grid", key, e))?;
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
        Ok(combos)
    }

    /// The variants (one empty variant when the file gives none); refuses an empty list,
    /// a file with nothing to sweep, and 0 repetitions.
    fn variants(
        &self,
        path: &Path,
    ) -> Result<Vec<BTreeMap<String, serde_json::Value>>, SweepError> {
        let variants = match &self.variants {
            Some(v) if v.is_empty() => {
                return Err(empty_error(path, "`variants` is an empty list".into()));
            }
            Some(v) => v.clone(),
            None => vec![BTreeMap::new()],
        };
        if self.grid.is_empty() && self.variants.is_none() && self.repetitions <= 1 {
            return Err(empty_error(
                path,
                "no `grid`, no `variants` and no `repetitions`: nothing to sweep".into(),
            ));
        }
        if self.repetitions == 0 {
            return Err(empty_error(path, "`repetitions` is 0".into()));
        }
        Ok(variants)
    }

    /// The seed of the first repetition, when the runs repeat: the base scenario's value at
    /// `seed_key` (1 when it has none), checked as a key of the scenario schema.
    fn base_seed(
        &self,
        value: &serde_json::Value,
        seed_key: &str,
        path: &Path,
    ) -> Result<Option<u64>, SweepError> {
        if self.repetitions <= 1 {
            return Ok(None);
        }
        let mut node = value;
        for part in seed_key.split('.') {
            node = node.get(part).unwrap_or(&serde_json::Value::Null);
        }
        let seed = node.as_u64().unwrap_or(1);
        let mut probe = value.clone();
        scenario::set_key(&mut probe, seed_key, serde_json::json!(seed))
            .map_err(|e| key_error(path, "seed_key", seed_key, e))?;
        Ok(Some(seed))
    }

    /// The parameter names in `summary.csv` column order: the grid's keys, the variants'
    /// new keys, then the seed key of repeated runs.
    fn param_names(
        &self,
        variants: &[BTreeMap<String, serde_json::Value>],
        seed_key: Option<&str>,
    ) -> Vec<String> {
        let mut names: Vec<String> = self.grid.keys().cloned().collect();
        for variant in variants {
            for key in variant.keys() {
                if !names.contains(key) {
                    names.push(key.clone());
                }
            }
        }
        if let Some(seed_key) = seed_key
            && !names.iter().any(|n| n == seed_key)
        {
            names.push(seed_key.to_string());
        }
        names
    }

    /// Every run's parameters and scenario, in sweep order: each grid combination, in it
    /// each variant (its keys override the grid's), in it each repetition (with its seed
    /// `(seed key, first seed)` counted up).
    fn runs(
        &self,
        combos: &[Params],
        variants: &[BTreeMap<String, serde_json::Value>],
        seed: Option<(&str, u64)>,
        value: &serde_json::Value,
        path: &Path,
    ) -> Result<Vec<(Params, serde_json::Value)>, SweepError> {
        let mut runs = Vec::new();
        for combo in combos {
            for (vi, variant) in variants.iter().enumerate() {
                for rep in 0..self.repetitions {
                    let mut params = combo.clone();
                    for (k, v) in variant {
                        params.retain(|(pk, _)| pk != k);
                        params.push((k.clone(), v.clone()));
                    }
                    if let Some((seed_key, seed)) = seed {
                        params.retain(|(pk, _)| pk != seed_key);
                        params.push((seed_key.to_string(), serde_json::json!(seed + rep as u64)));
                    }
                    let mut scenario_value = value.clone();
                    for (k, v) in &params {
                        scenario::set_key(&mut scenario_value, k, v.clone())
                            .map_err(|e| key_error(path, &format!("variants[{vi}]"), k, e))?;
                    }
                    runs.push((params, scenario_value));
                }
            }
        }
        Ok(runs)
    }
}

/// The runs with their index and folder name: the index, zero-padded, then each
/// parameter as `key-value` (the key's last part when those are unique).
fn named_runs(param_names: &[String], runs: Vec<(Params, serde_json::Value)>) -> Vec<RunSpec> {
    let short = |key: &str| key.rsplit('.').next().unwrap_or(key).to_string();
    let shorts: Vec<String> = param_names.iter().map(|k| short(k)).collect();
    let unique_short = (0..shorts.len()).all(|i| !shorts[..i].contains(&shorts[i]));
    let width = runs.len().saturating_sub(1).to_string().len().max(3);
    runs.into_iter()
        .enumerate()
        .map(|(index, (params, scenario))| {
            let mut name = format!("{index:0width$}");
            for key in param_names {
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
        .collect()
}
