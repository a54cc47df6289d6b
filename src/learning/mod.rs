//! Learning a time-driven manipulability profile: GMM on R x S++ and GMR with parallel
//! transport (method.md section 5), generic over the SPD dimension D.
//!
//! ```ignore
//! let data = TrainingData::from_records(records, Some(&actions))?; // t renormalized
//! let gmm = Gmm::fit(&data, &GmmSettings::new(6))?;               // k-bins + 10 EM
//! gmm.save(path)?;                                                 // YAML model file
//! let mut gmr = Gmr::new(&gmm)?;                                   // stateful queries
//! let out = gmr.regress(0.3)?;                                     // M_hat(0.3), covariance
//! let profile = Profile::from_gmm(&gmm, 100)?;                    // 3 x 3: CSV profile
//! ```

pub mod data;
pub mod error;
pub mod gmm;
pub mod gmr;
pub mod model;
pub mod profile;

pub use data::{TimedSample, TrainingData};
pub use error::LearnError;
pub use gmm::{Component, Gmm, GmmSettings};
pub use gmr::{GMR_ITERATIONS, Gmr, Regression};
pub use model::MODEL_FORMAT;
pub use profile::{Profile, ProfilePoint, profile_header};

#[cfg(test)]
mod tests;
