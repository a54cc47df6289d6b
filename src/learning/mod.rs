//! Learning a time-driven manipulability profile: GMM on R x S++ and GMR with parallel
//! transport (method.md section 5), generic over the SPD dimension D.
//!
//! ```
//! use mantra::learning::{Gmm, GmmSettings, Gmr, Profile, TimedSample, TrainingData};
//! use nalgebra::Matrix3;
//!
//! // Three demonstrations of an ellipsoid that stretches along x and shrinks along z.
//! let demos: Vec<Vec<TimedSample<nalgebra::U3>>> = (0..3)
//!     .map(|trial| {
//!         (0..20)
//!             .map(|i| {
//!                 let t = i as f64 / 19.0;
//!                 let s = 1.0 + 0.01 * trial as f64;
//!                 let m = Matrix3::from_diagonal(&nalgebra::Vector3::new(s + t, 2.0, 3.0 - t));
//!                 TimedSample { t, m }
//!             })
//!             .collect()
//!     })
//!     .collect();
//! let data = TrainingData::new(demos);
//! let gmm = Gmm::fit(&data, &GmmSettings::new(4))?; // k-bins, then 10 EM iterations
//! let mut gmr = Gmr::new(&gmm)?;
//! let out = gmr.regress(0.5)?; // M_hat(0.5) and its covariance
//! assert!((out.mean[(0, 0)] - 1.51).abs() < 0.05 && (out.mean[(2, 2)] - 2.5).abs() < 0.05);
//! let profile = Profile::from_gmm(&gmm, 11)?; // 11 points over [0, 1], as `mantra reproduce`
//! assert_eq!(profile.points.len(), 11);
//! # Ok::<(), mantra::learning::LearnError>(())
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
