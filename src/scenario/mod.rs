//! The YAML scenario schema, its validation and the setting of keys by dotted path.
//!
//! A scenario file describes one transfer experiment (`scenarios/README.md` documents every
//! key). [`Scenario::load`] parses it (serde-saphyr, unknown keys rejected), fills in the
//! task-dependent defaults, resolves relative paths against the scenario file's folder and
//! validates every value before anything runs. Errors name the file, the line and the key.
//!
//! [`Scenario::load_with_overrides`] applies command-line `--set KEY=VALUE` overrides to the
//! file; its errors still name the file's line of every key written there, and say which
//! key's value came from `--set`. No key accepts a non-finite number (`.nan`, `.inf`).
//!
//! Sweeps edit a parsed scenario as a generic value: [`load_value`], [`set_key`] (a dotted
//! path such as `control.switch_time`, checked against the schema) and
//! [`Scenario::from_value`].

mod error;
mod keys;
mod schema;
mod validate;

use std::path::{Path, PathBuf};

use crate::control::HierarchyKind;
use crate::robot::RobotDescription;

pub use error::ScenarioError;
pub use schema::{
    ControlConfig, DemonstrationsConfig, Desired, Gains, GraspMode, LearningConfig,
    MAX_CONTROL_STEPS, MotorGainsConfig, OutputConfig, PhysicsConfig, RobotConfig, Scenario,
    SyntheticConfig, Target, TaskDamping, TransferTask, WorldConfig,
};

use keys::KeyLines;

/// Where the keys of a scenario come from: the lines of its file, and the `--set`
/// overrides applied after it (dotted key, the override as given).
#[derive(Debug, Default, Clone)]
struct KeyOrigins {
    lines: KeyLines,
    overrides: Vec<(String, String)>,
}

impl KeyOrigins {
    /// The override that gave `key` its value: one of `key` itself or of an enclosing
    /// section, or of a key inside `key` when `key` is not written in the file.
    fn set_by(&self, key: &str) -> Option<&str> {
        let under = |inner: &str, outer: &str| {
            inner.len() > outer.len()
                && inner.starts_with(outer)
                && inner.as_bytes()[outer.len()] == b'.'
        };
        self.overrides
            .iter()
            .rev()
            .find(|(set, _)| {
                set == key || under(key, set) || (under(set, key) && !self.lines.contains(key))
            })
            .map(|(_, item)| item.as_str())
    }

    /// The line of `key` in the file, unless its value came from an override.
    fn line_of(&self, key: &str) -> Option<u64> {
        match self.set_by(key) {
            Some(_) => None,
            None => self.lines.line_of(key),
        }
    }
}

fn read_text(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        file: path.to_path_buf(),
        source,
    })
}

/// The key lines of scenario text, refusing a non-finite number with its line and key.
fn key_lines(text: &str, path: &Path) -> Result<KeyLines, ScenarioError> {
    let lines = KeyLines::parse(text);
    match ScenarioError::non_finite(path, &lines) {
        Some(err) => Err(err),
        None => Ok(lines),
    }
}

/// Parses one `--set KEY=VALUE` override into its key and its (YAML) value.
fn parse_override(path: &Path, item: &str) -> Result<(String, serde_json::Value), ScenarioError> {
    let bad = |message: String| ScenarioError::Set {
        file: path.to_path_buf(),
        item: item.to_string(),
        message,
    };
    let (key, text) = item
        .split_once('=')
        .ok_or_else(|| bad("expected KEY=VALUE, for example `control.duration=2.0`".into()))?;
    let key = key.trim();
    if let Some((inner, _, number)) = KeyLines::parse(text).non_finite() {
        let at = if inner.is_empty() {
            format!("key `{key}`")
        } else {
            format!("key `{key}.{inner}`")
        };
        return Err(bad(format!("{at}: must be a finite number, got {number}")));
    }
    let value = serde_saphyr::from_str(text).map_err(|e| {
        bad(format!(
            "the value is not YAML ({}); quote a string value, for example `name=\"my run\"`",
            e.without_snippet()
        ))
    })?;
    Ok((key.to_string(), value))
}

impl Scenario {
    /// Reads, resolves and validates the scenario file at `path`.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        Scenario::from_yaml(&read_text(path)?, path)
    }

    /// Reads the scenario file at `path`, applies the `overrides` (`KEY=VALUE`, the key a
    /// dotted path, the value YAML, in order), then resolves and validates the result.
    /// Errors name the file's line of every key written there, and the override of every
    /// key whose value came from one.
    pub fn load_with_overrides(
        path: &Path,
        overrides: &[String],
    ) -> Result<Scenario, ScenarioError> {
        Scenario::from_yaml_with_overrides(&read_text(path)?, path, overrides)
    }

    /// Scenario text with `overrides` applied, like [`Scenario::load_with_overrides`];
    /// `path` names the file in errors and is the base of relative paths (its folder).
    pub fn from_yaml_with_overrides(
        text: &str,
        path: &Path,
        overrides: &[String],
    ) -> Result<Scenario, ScenarioError> {
        if overrides.is_empty() {
            return Scenario::from_yaml(text, path);
        }
        let lines = key_lines(text, path)?;
        // The file alone must fit the schema: its errors then carry their lines.
        serde_saphyr::from_str::<Scenario>(text)
            .map_err(|err| ScenarioError::from_yaml(path, &lines, &err))?;
        let mut value: serde_json::Value = serde_saphyr::from_str(text)
            .map_err(|err| ScenarioError::from_yaml(path, &lines, &err))?;
        let mut origins = KeyOrigins {
            lines,
            overrides: Vec::new(),
        };
        for item in overrides {
            let (key, new) = parse_override(path, item)?;
            set_key(&mut value, &key, new).map_err(|e| ScenarioError::Set {
                file: path.to_path_buf(),
                item: item.clone(),
                message: match e {
                    ScenarioError::Key { message, .. } => message,
                    other => other.to_string(),
                },
            })?;
            origins.overrides.push((key, item.clone()));
        }
        // `set_key` checked the schema after every override.
        let scenario: Scenario =
            serde_json::from_value(value).map_err(|err| ScenarioError::Invalid {
                file: path.to_path_buf(),
                line: None,
                key: String::new(),
                set_by: None,
                message: err.to_string(),
            })?;
        scenario.finish(path, &origins)
    }

    /// Parses, resolves and validates scenario text; `path` names the file in errors and
    /// is the base of relative paths (its folder).
    pub fn from_yaml(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let lines = key_lines(text, path)?;
        let scenario: Scenario = serde_saphyr::from_str(text)
            .map_err(|err| ScenarioError::from_yaml(path, &lines, &err))?;
        scenario.finish(
            path,
            &KeyOrigins {
                lines,
                overrides: Vec::new(),
            },
        )
    }

    /// Builds a scenario from a generic value (see [`load_value`] and [`set_key`]), then
    /// resolves and validates it like [`Scenario::load`]; `path` is the scenario file the
    /// value came from (errors carry no line numbers here).
    pub fn from_value(value: serde_json::Value, path: &Path) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario =
            serde_json::from_value(value).map_err(|err| ScenarioError::Invalid {
                file: path.to_path_buf(),
                line: None,
                key: String::new(),
                set_by: None,
                message: err.to_string(),
            })?;
        scenario.finish(path, &KeyOrigins::default())
    }

    fn finish(mut self, path: &Path, origins: &KeyOrigins) -> Result<Scenario, ScenarioError> {
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        self.resolve(&base);
        let (urdf, robot) = validate::robot(&self, path, origins)?;
        if self.control.end_effectors.is_none() {
            self.control.end_effectors = Some(self.task.default_end_effectors(&robot));
        }
        self.description = Some(robot);
        validate::validate(&self, &urdf, path, origins)?;
        Ok(self)
    }

    /// Fills in the task-dependent defaults but the end-effectors (which come from the
    /// robot's description) and makes every path absolute (relative paths are taken from
    /// `base`, the scenario file's folder, itself taken from the current folder).
    /// Idempotent.
    fn resolve(&mut self, base: &Path) {
        let task = self.task;
        let control = &mut self.control;
        control.hierarchy.get_or_insert(task.default_hierarchy());
        control.target.get_or_insert(task.default_target());
        control
            .ellipsoid_joints
            .get_or_insert_with(|| task.default_ellipsoid_groups());
        let demos = &mut self.demonstrations;
        demos.actions.get_or_insert_with(|| task.default_actions());
        if demos.file.is_none() {
            let synthetic = demos.synthetic.get_or_insert_with(SyntheticConfig::default);
            synthetic.task.get_or_insert(task);
        }
        // Absolute from the file system's root, so that a run folder's `scenario.yaml`
        // names the same files from any current folder.
        let absolute = |p: &Path| -> PathBuf {
            if p.is_absolute() {
                p.to_path_buf()
            } else {
                let joined = base.join(p);
                std::path::absolute(&joined).unwrap_or(joined)
            }
        };
        self.robot.urdf = absolute(&self.robot.urdf);
        if let Some(file) = &self.demonstrations.file {
            self.demonstrations.file = Some(absolute(file));
        }
        if let Desired::Profile(p) = &self.desired {
            self.desired = Desired::Profile(absolute(p));
        }
        if let Some(dir) = &self.output.directory {
            self.output.directory = Some(absolute(dir));
        }
    }

    /// The hierarchy (resolved).
    pub fn hierarchy(&self) -> HierarchyKind {
        self.control
            .hierarchy
            .unwrap_or(self.task.default_hierarchy())
    }

    /// The end-effector links (resolved).
    pub fn end_effectors(&self) -> Vec<String> {
        match (&self.control.end_effectors, &self.description) {
            (Some(links), _) => links.clone(),
            (None, Some(robot)) => self.task.default_end_effectors(robot),
            (None, None) => Vec::new(),
        }
    }

    /// The robot's description (`robot.yaml` beside the URDF), read and checked against the
    /// URDF when the scenario was loaded; `None` only for a scenario deserialized without
    /// [`Scenario::load`], [`Scenario::from_yaml`] or [`Scenario::from_value`].
    pub fn robot_description(&self) -> Option<&RobotDescription> {
        self.description.as_ref()
    }

    /// The target (resolved).
    pub fn target(&self) -> Target {
        self.control.target.unwrap_or(self.task.default_target())
    }

    /// The joint groups used for the ellipsoid (resolved).
    pub fn ellipsoid_joints(&self) -> Vec<String> {
        self.control
            .ellipsoid_joints
            .clone()
            .unwrap_or_else(|| self.task.default_ellipsoid_groups())
    }

    /// The actions learned from (resolved).
    pub fn actions(&self) -> Vec<String> {
        self.demonstrations
            .actions
            .clone()
            .unwrap_or_else(|| self.task.default_actions())
    }

    /// The output directory: `output.directory`, or `results/NAME` under the current folder.
    pub fn output_directory(&self) -> PathBuf {
        self.output
            .directory
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join(&self.name))
    }

    /// The resolved scenario as YAML (every default explicit, absolute paths).
    pub fn to_yaml(&self) -> String {
        // Serializing plain data to a String cannot fail.
        serde_saphyr::to_string(self).unwrap_or_default()
    }
}

/// Reads a scenario file as a generic value (no defaults filled in, no validation), for
/// editing with [`set_key`] and turning into a [`Scenario`] with [`Scenario::from_value`].
pub fn load_value(path: &Path) -> Result<serde_json::Value, ScenarioError> {
    let text = read_text(path)?;
    let lines = key_lines(&text, path)?;
    serde_saphyr::from_str(&text).map_err(|err| ScenarioError::from_yaml(path, &lines, &err))
}

/// Sets the scenario key at the dotted path `key` (for example `control.switch_time` or
/// `control.gains.manipulability`) to `new`, creating the enclosing sections when the file
/// left them to their defaults. The edited value must still fit the schema (known keys,
/// right types), otherwise the error names the key and the value is left unchanged. Range
/// checks (a negative time, ...) happen in [`Scenario::from_value`].
pub fn set_key(
    value: &mut serde_json::Value,
    key: &str,
    new: serde_json::Value,
) -> Result<(), ScenarioError> {
    let bad = |message: String| ScenarioError::Key {
        key: key.to_string(),
        message,
    };
    if key.is_empty() || key.split('.').any(str::is_empty) {
        return Err(bad(
            "a dotted key path such as `control.switch_time` is expected".into(),
        ));
    }
    let mut edited = value.clone();
    let mut node = &mut edited;
    let parts: Vec<&str> = key.split('.').collect();
    for (i, part) in parts.iter().enumerate() {
        if node.is_null() {
            *node = serde_json::Value::Object(serde_json::Map::new());
        }
        let map = node.as_object_mut().ok_or_else(|| {
            bad(format!(
                "`{}` is not a section with keys",
                parts[..i].join(".")
            ))
        })?;
        if i + 1 == parts.len() {
            map.insert(part.to_string(), new.clone());
            break;
        }
        node = map
            .entry(part.to_string())
            .or_insert(serde_json::Value::Null);
    }
    serde_json::from_value::<Scenario>(edited.clone()).map_err(|err| bad(err.to_string()))?;
    *value = edited;
    Ok(())
}

#[cfg(test)]
mod tests;
