//! The YAML scenario schema, its validation and the setting of keys by dotted path.
//!
//! A scenario file describes one transfer experiment (`scenarios/README.md` documents every
//! key). [`Scenario::load`] parses it (serde-saphyr, unknown keys rejected), fills in the
//! task-dependent defaults, resolves relative paths against the scenario file's folder and
//! validates every value before anything runs. Errors name the file, the line and the key.
//!
//! Sweeps edit a parsed scenario as a generic value: [`load_value`], [`set_key`] (a dotted
//! path such as `control.switch_time`, checked against the schema) and
//! [`Scenario::from_value`].

mod error;
mod keys;
mod schema;
mod validate;

use std::path::{Path, PathBuf};

pub use error::ScenarioError;
pub use schema::{
    Actuation, Composition, ControlConfig, DemonstrationsConfig, Desired, Gains, HierarchyKind,
    LearningConfig, LoadConfig, OutputConfig, PhysicsConfig, PropConfig, RobotConfig, Scenario,
    SyntheticConfig, Target, Task, WorldConfig,
};

use keys::KeyLines;

impl Scenario {
    /// Reads, resolves and validates the scenario file at `path`.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            file: path.to_path_buf(),
            source,
        })?;
        Scenario::from_yaml(&text, path)
    }

    /// Parses, resolves and validates scenario text; `path` names the file in errors and
    /// is the base of relative paths (its folder).
    pub fn from_yaml(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let lines = KeyLines::parse(text);
        let scenario: Scenario = serde_saphyr::from_str(text)
            .map_err(|err| ScenarioError::from_yaml(path, &lines, &err))?;
        scenario.finish(path, &lines)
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
                message: err.to_string(),
            })?;
        scenario.finish(path, &KeyLines::default())
    }

    fn finish(mut self, path: &Path, lines: &KeyLines) -> Result<Scenario, ScenarioError> {
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        self.resolve(&base);
        validate::validate(&self, path, lines)?;
        Ok(self)
    }

    /// Fills in the task-dependent defaults and makes every path absolute (relative paths
    /// are taken from `base`, the scenario file's folder). Idempotent.
    fn resolve(&mut self, base: &Path) {
        let task = self.task;
        let control = &mut self.control;
        control.hierarchy.get_or_insert(task.default_hierarchy());
        control
            .end_effectors
            .get_or_insert_with(|| task.default_end_effectors());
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
        let absolute = |p: &Path| -> PathBuf {
            if p.is_absolute() {
                p.to_path_buf()
            } else {
                base.join(p)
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
        self.control
            .end_effectors
            .clone()
            .unwrap_or_else(|| self.task.default_end_effectors())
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
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
        file: path.to_path_buf(),
        source,
    })?;
    let lines = KeyLines::parse(&text);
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
