//! The desired manipulability profile of a run: learned from demonstrations (with a cache
//! of the model and of its reproduced profile, keyed by the demonstrations and the learning
//! settings), a constant matrix, or a profile file.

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

/// A learned model: the GMM, its YAML text, whether it came from the cache and its cache
/// file (`model-KEY.yaml`, `KEY` the hash of the demonstrations and settings).
struct LearnedModel {
    gmm: Gmm<U3>,
    text: String,
    cached: bool,
    cache_file: PathBuf,
}

/// Learns the GMM of the scenario's demonstrations and actions, or reads it from
/// `cache_dir` when a model with the same key is there.
fn learned_model(s: &Scenario, cache_dir: &Path) -> Result<LearnedModel, ExperimentError> {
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
        return Ok(LearnedModel {
            gmm,
            text,
            cached: true,
            cache_file,
        });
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
    Ok(LearnedModel {
        gmm,
        text,
        cached: false,
        cache_file,
    })
}

/// The GMR reproduction of `model` at `samples` normalized times, read from the cache file
/// beside the model's (`model-KEY.profile-SAMPLES.csv`) when the model came from the cache
/// and the file is there. A computed profile is cached only if its CSV reads back bit for
/// bit (`{:e}` writes the shortest decimal that does), so a cached run gives the same
/// trace as the run that learned.
fn reproduced_profile(model: &LearnedModel, samples: usize) -> Result<Profile, ExperimentError> {
    let file = model
        .cache_file
        .with_extension(format!("profile-{samples}.csv"));
    if model.cached
        && let Ok(profile) = Profile::load(&file)
        && profile.points.len() == samples
    {
        return Ok(profile);
    }
    let profile = Profile::from_gmm(&model.gmm, samples)?;
    let text = profile.to_csv()?;
    if Profile::from_csv(&text, "<profile cache>").is_ok_and(|back| back == profile) {
        // Like the model's, a failure to write the cache does not stop the run.
        let _ = crate::io::write_atomic(&file, text.as_bytes());
    }
    Ok(profile)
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
            let model = learned_model(s, cache_dir)?;
            let profile = reproduced_profile(&model, samples.max(2))?;
            Ok(DesiredProfile {
                profile,
                model_yaml: Some(model.text),
                cached: model.cached,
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

    /// A run that finds its model in the cache reads the reproduced profile from the cache
    /// too, bit for bit the GMR's; a damaged profile file is reproduced and replaced.
    #[test]
    fn the_cached_profile_is_the_reproduced_one_bit_for_bit() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = Scenario::load_with_overrides(
            &root.join("scenarios/sm_prescrewing.yaml"),
            &["learning.em_iterations=3".to_string()],
        )
        .unwrap();
        let cache = tempfile::tempdir().unwrap();
        let learned = desired_profile(&s, 31, cache.path()).unwrap();
        assert!(!learned.cached);
        let files: Vec<_> = std::fs::read_dir(cache.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.to_string_lossy().ends_with(".profile-31.csv"))
            .collect();
        assert_eq!(files.len(), 1, "one profile file in the cache");
        let read = desired_profile(&s, 31, cache.path()).unwrap();
        assert!(read.cached);
        assert_eq!(read.profile, learned.profile);
        // The file is what is read: a damaged one is not used, and it is written again.
        std::fs::write(&files[0], "t,m_xx\n0,oops\n").unwrap();
        let again = desired_profile(&s, 31, cache.path()).unwrap();
        assert_eq!(again.profile, learned.profile);
        assert_eq!(Profile::load(&files[0]).unwrap(), learned.profile);
        // Another sample count is another file, not a resampling of this one.
        let other = desired_profile(&s, 11, cache.path()).unwrap();
        assert_eq!(other.profile.points.len(), 11);
        let gap = (other.profile.points[5].mean - learned.profile.points[15].mean).norm();
        assert!(
            gap < 1e-12,
            "the two reproductions at t = 0.5 differ by {gap:e}"
        );
    }
}
