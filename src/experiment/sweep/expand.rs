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
