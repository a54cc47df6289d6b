//! The desired manipulability profile of a run: learned from demonstrations (with a model
//! cache keyed by the demonstrations and the learning settings), a constant matrix, or a
//! profile file.

use std::path::{Path, PathBuf};

use nalgebra::{Matrix3, Matrix6, U3};

use super::error::ExperimentError;
use crate::human::{self, Demonstrations};
use crate::learning::{Gmm, GmmSettings, Profile, ProfilePoint};
use crate::scenario::{Desired, Scenario, TransferTask};

/// The desired profile and, when learned, the model text.
pub struct DesiredProfile {
    /// The profile over normalized time.
    pub profile: Profile,
    /// The learned model (YAML), for `desired: learned`.
    pub model_yaml: Option<String>,
    /// Whether the model came from the cache.
    pub cached: bool,
}

/// 64-bit FNV-1a hash: a stable cache key (the standard library's hasher may change
/// between Rust versions).
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn human_task(task: TransferTask) -> human::DemonstratedTask {
    match task {
        TransferTask::Sm => human::DemonstratedTask::SM,
        TransferTask::C5 => human::DemonstratedTask::C5,
    }
}

/// The demonstrations of a scenario and the text that identifies them for the cache.
fn demonstrations(s: &Scenario) -> Result<(Demonstrations, String), ExperimentError> {
    let d = &s.demonstrations;
    if let Some(file) = &d.file {
        let demos = Demonstrations::read(file)?;
        return Ok((demos.clone(), demos.to_csv()));
    }
    let syn = d.synthetic.clone().unwrap_or_default();
    let participant = human::synthetic::Participant {
        task: human_task(syn.task.unwrap_or(s.task)),
        stature: syn.stature,
        trials: syn.trials,
        seed: syn.seed,
    };
    let demos = human::synthetic::demonstrate(&participant, syn.samples)?;
    let csv = demos.to_csv();
    Ok((demos, csv))
}

/// Learns the GMM of the scenario's demonstrations and actions, or reads it from
/// `cache_dir` when a model with the same key is there.
fn learned_model(
    s: &Scenario,
    cache_dir: &Path,
) -> Result<(Gmm<U3>, String, bool), ExperimentError> {
    let (demos, identity) = demonstrations(s)?;
    let actions = s.actions();
    let settings = GmmSettings {
        iterations: s.learning.em_iterations,
        ..GmmSettings::new(s.learning.states)
    };
    let key_text = format!(
        "mantra-model-v1\nactions: {}\nstates: {}\niterations: {}\n{identity}",
        actions.join(","),
        settings.states,
        settings.iterations
    );
    let cache_file: PathBuf =
        cache_dir.join(format!("model-{:016x}.yaml", fnv1a(key_text.as_bytes())));
    if let Ok(gmm) = Gmm::<U3>::load(&cache_file) {
        let text = gmm.to_yaml()?;
        return Ok((gmm, text, true));
    }
    let chosen: Vec<human::Action> = actions
        .iter()
        .filter_map(|a| human::Action::ALL.into_iter().find(|x| x.code() == a))
        .collect();
    let data = demos
        .training_data(Some(&chosen))
        .map_err(ExperimentError::TrainingData)?;
    let gmm = Gmm::fit(&data, &settings)?;
    let text = gmm.to_yaml()?;
    // The cache is an optimization: a failure to write it does not stop the run.
    let _ = crate::io::write_atomic(&cache_file, text.as_bytes());
    Ok((gmm, text, false))
}

/// The desired profile of a scenario, sampled at `samples` equally spaced normalized
/// times for a learned model.
pub fn desired_profile(
    s: &Scenario,
    samples: usize,
    cache_dir: &Path,
) -> Result<DesiredProfile, ExperimentError> {
    match &s.desired {
        Desired::Learned => {
            let (gmm, text, cached) = learned_model(s, cache_dir)?;
            let profile = Profile::from_gmm(&gmm, samples.max(2))?;
            Ok(DesiredProfile {
                profile,
                model_yaml: Some(text),
                cached,
            })
        }
        Desired::Constant(rows) => {
            let m = Matrix3::from_fn(|i, j| rows[i][j]);
            let point = |t| ProfilePoint {
                t,
                mean: m,
                covariance: Matrix6::zeros(),
            };
            Ok(DesiredProfile {
                profile: Profile {
                    points: vec![point(0.0), point(1.0)],
                },
                model_yaml: None,
                cached: false,
            })
        }
        Desired::Profile(path) => Ok(DesiredProfile {
            profile: Profile::load(path)?,
            model_yaml: None,
            cached: false,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cache_key_hash_is_fnv1a() {
        // Published FNV-1a 64 test vectors.
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }
}
