//! Golden directories: `tests/golden/NAME/` holds the stored `trace.csv` (and
//! `summary.json`) of the shipped scenario `scenarios/NAME.yaml`, run with the settings
//! of its `golden.yaml`:
//!
//! ```yaml
//! scenario: scenarios/sm_prescrewing.yaml   # relative to the repository root
//! set:                                      # dotted scenario keys changed for the run
//!   control.duration: 1.5
//! tolerance: {rtol: 1.0e-3, atol: 1.0e-4}  # optional, the defaults of `mantra check`
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::Tolerance;
use crate::trace::error::{TraceError, read_text};

/// The settings file of a golden directory.
pub const GOLDEN_SETTINGS_FILE: &str = "golden.yaml";

/// The settings that made a golden trace.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoldenSettings {
    /// The scenario file, relative to the repository root.
    pub scenario: PathBuf,
    /// Scenario keys (dotted paths) set for the golden run, with their values.
    #[serde(default)]
    pub set: BTreeMap<String, serde_json::Value>,
    /// Tolerances of the check.
    #[serde(default)]
    pub tolerance: Tolerance,
}

impl GoldenSettings {
    /// Reads `DIR/golden.yaml`.
    pub fn read(dir: &Path) -> Result<GoldenSettings, TraceError> {
        let path = dir.join(GOLDEN_SETTINGS_FILE);
        let text = read_text(&path)?;
        let settings: GoldenSettings =
            serde_saphyr::from_str(&text).map_err(|e| TraceError::Json {
                path: path.clone(),
                message: e.to_string(),
            })?;
        settings
            .tolerance
            .validate()
            .map_err(|e| TraceError::Json {
                path,
                message: e.to_string(),
            })?;
        Ok(settings)
    }

    /// Reads `DIR/golden.yaml` when it exists.
    pub fn read_if_present(dir: &Path) -> Result<Option<GoldenSettings>, TraceError> {
        if dir.join(GOLDEN_SETTINGS_FILE).exists() {
            GoldenSettings::read(dir).map(Some)
        } else {
            Ok(None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_parse_with_defaults_and_reject_unknown_keys() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join(GOLDEN_SETTINGS_FILE),
            "scenario: scenarios/sm.yaml\nset:\n  control.duration: 1.5\n  control.hierarchy: switching\n",
        )
        .unwrap();
        let s = GoldenSettings::read(dir.path()).unwrap();
        assert_eq!(s.scenario, PathBuf::from("scenarios/sm.yaml"));
        assert_eq!(s.set["control.duration"], serde_json::json!(1.5));
        assert_eq!(s.set["control.hierarchy"], serde_json::json!("switching"));
        assert_eq!(s.tolerance, Tolerance::DEFAULT);
        std::fs::write(
            dir.path().join(GOLDEN_SETTINGS_FILE),
            "scenario: a.yaml\ntolerances: {rtol: 1}\n",
        )
        .unwrap();
        let e = GoldenSettings::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("golden.yaml") && e.contains("tolerances"), "{e}");
        std::fs::write(
            dir.path().join(GOLDEN_SETTINGS_FILE),
            "scenario: a.yaml\ntolerance: {rtol: -1, atol: 0}\n",
        )
        .unwrap();
        let e = GoldenSettings::read(dir.path()).unwrap_err().to_string();
        assert!(e.contains("rtol = -1 must be finite"), "{e}");
        assert!(
            GoldenSettings::read_if_present(&dir.path().join("none"))
                .unwrap()
                .is_none()
        );
    }
}
