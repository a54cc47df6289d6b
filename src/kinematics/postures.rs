//! Configuration files and named postures (YAML).
//!
//! A configuration file (`mantra inspect --q FILE.yaml`) maps actuated joint names to
//! positions (rad or m; joints not named are 0) and may give the base pose:
//!
//! ```yaml
//! j_arm2_4: 1.2
//! torso_yaw: -0.3
//! base: {position: [0.0, 0.0, 0.9], quaternion: [1.0, 0.0, 0.0, 0.0]}   # [w, x, y, z]
//! ```
//!
//! A postures file (`robots/centauro/postures.yaml`) maps posture names to such maps, in
//! order (the first one, `home` for Centauro, is the default posture).

use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::Deserialize;
use serde::de::{MapAccess, Visitor};

use super::configuration::Configuration;
use super::error::KinematicsError;
use super::model::Model;

/// The base entry of a configuration: position and unit quaternion `[w, x, y, z]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct BaseEntry {
    #[serde(default)]
    position: Option<[f64; 3]>,
    #[serde(default)]
    quaternion: Option<[f64; 4]>,
}

/// A configuration as written: joint values in file order and an optional base.
#[derive(Debug, Clone, Default)]
struct Entries {
    joints: Vec<(String, f64)>,
    base: Option<BaseEntry>,
}

impl<'de> Deserialize<'de> for Entries {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Entries, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Entries;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a map from joint names to numbers, with an optional `base`")
            }
            fn visit_unit<E: serde::de::Error>(self) -> Result<Entries, E> {
                Ok(Entries::default())
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entries, A::Error> {
                let mut out = Entries::default();
                while let Some(key) = map.next_key::<String>()? {
                    if key == "base" {
                        out.base = Some(map.next_value()?);
                    } else {
                        let value: f64 = map.next_value()?;
                        out.joints.push((key, value));
                    }
                }
                Ok(out)
            }
        }
        deserializer.deserialize_any(V)
    }
}

/// Postures in file order.
struct PostureList(Vec<(String, Entries)>);

impl<'de> Deserialize<'de> for PostureList {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<PostureList, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = PostureList;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a map from posture names to joint maps")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<PostureList, A::Error> {
                let mut out = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    out.push((key, map.next_value()?));
                }
                Ok(PostureList(out))
            }
        }
        deserializer.deserialize_map(V)
    }
}

fn read_text(path: &Path) -> Result<String, KinematicsError> {
    std::fs::read_to_string(path).map_err(|source| KinematicsError::Io {
        file: path.to_path_buf(),
        source,
    })
}

fn yaml_error(path: &Path, e: impl fmt::Display) -> KinematicsError {
    KinematicsError::Yaml {
        file: path.to_path_buf(),
        message: e.to_string(),
    }
}

fn to_configuration(
    model: &Model,
    entries: &Entries,
    file: &Path,
    context: &str,
) -> Result<Configuration, KinematicsError> {
    let mut q = Configuration::neutral(model);
    for (name, value) in &entries.joints {
        let i = model
            .joint_index(name)
            .ok_or_else(|| KinematicsError::UnknownJoint {
                file: file.to_path_buf(),
                context: context.to_string(),
                joint: name.clone(),
            })?;
        if !value.is_finite() {
            return Err(KinematicsError::NonFiniteValue {
                file: file.to_path_buf(),
                context: context.to_string(),
                joint: name.clone(),
                value: *value,
            });
        }
        q.joints[i] = *value;
    }
    if let Some(base) = &entries.base {
        if let Some(p) = base.position {
            if !p.iter().all(|v| v.is_finite()) {
                return Err(KinematicsError::NonFinitePosition {
                    file: file.to_path_buf(),
                    context: context.to_string(),
                    position: p,
                });
            }
            q.base_position = Vector3::from(p);
        }
        if let Some(w) = base.quaternion {
            let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
            let unit = (norm - 1.0).abs() <= 1e-6;
            if !unit {
                return Err(KinematicsError::NonUnitQuaternion {
                    file: file.to_path_buf(),
                    context: context.to_string(),
                    quaternion: w,
                    norm,
                });
            }
            q.base_orientation =
                UnitQuaternion::from_quaternion(Quaternion::new(w[0], w[1], w[2], w[3]));
        }
    }
    Ok(q)
}

/// Reads a configuration file (joint name -> value, optional `base`) for `model`. Unknown
/// joints, non-finite values and non-unit quaternions are errors naming the file and key.
pub fn read_configuration(model: &Model, path: &Path) -> Result<Configuration, KinematicsError> {
    let text = read_text(path)?;
    let entries: Entries = if text.trim().is_empty() {
        Entries::default()
    } else {
        serde_saphyr::from_str(&text).map_err(|e| yaml_error(path, e))?
    };
    to_configuration(model, &entries, path, "configuration")
}

/// The name of a robot's postures file, in the folder of its URDF.
pub const POSTURES_FILE: &str = "postures.yaml";

/// The named postures of a postures file, in file order.
#[derive(Debug, Clone)]
pub struct Postures {
    file: PathBuf,
    postures: Vec<(String, Entries)>,
}

impl Postures {
    /// The postures file of a robot description: `postures.yaml` in the URDF's folder.
    pub fn file_beside(urdf: &Path) -> PathBuf {
        urdf.parent().unwrap_or(Path::new(".")).join(POSTURES_FILE)
    }

    /// Reads a postures file (posture name -> joint map).
    pub fn read(path: &Path) -> Result<Postures, KinematicsError> {
        let text = read_text(path)?;
        let list: PostureList = serde_saphyr::from_str(&text).map_err(|e| yaml_error(path, e))?;
        Ok(Postures {
            file: path.to_path_buf(),
            postures: list.0,
        })
    }

    /// The file the postures were read from.
    pub fn file(&self) -> &Path {
        &self.file
    }

    /// Posture names in file order.
    pub fn names(&self) -> Vec<&str> {
        self.postures.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// Whether the named posture gives a base pose (`base:` with a position or a quaternion);
    /// `false` for an unknown posture.
    pub fn has_base(&self, name: &str) -> bool {
        self.postures
            .iter()
            .find(|(n, _)| n == name)
            .is_some_and(|(_, e)| {
                e.base
                    .as_ref()
                    .is_some_and(|b| b.position.is_some() || b.quaternion.is_some())
            })
    }

    /// The configuration of a named posture for `model` (joints not named are 0, base at
    /// the origin unless the posture gives one). Errors: unknown posture, unknown joint,
    /// non-finite value, non-unit quaternion, each naming the file and the posture.
    pub fn configuration(
        &self,
        model: &Model,
        name: &str,
    ) -> Result<Configuration, KinematicsError> {
        let (_, entries) = self
            .postures
            .iter()
            .find(|(n, _)| n == name)
            .ok_or_else(|| KinematicsError::UnknownPosture {
                file: self.file.clone(),
                name: name.to_string(),
                available: self.names().iter().map(|s| s.to_string()).collect(),
            })?;
        to_configuration(model, entries, &self.file, &format!("posture `{name}`"))
    }
}

/// One joint of a posture moved to another position (a start posture adjusted before a run).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointChange {
    /// The joint.
    pub joint: String,
    /// Its position in the named posture, rad or m.
    pub from: f64,
    /// Its position at the start of the run.
    pub to: f64,
}
