//! The desired manipulability profile: GMR outputs at N times equally spaced over [0, 1]
//! (both ends included), each with its conditional covariance, and its CSV file.
//!
//! CSV columns: `t, m_xx, m_xy, m_xz, m_yy, m_yz, m_zz` (the ellipsoid), then the 21
//! unique entries `c_11, c_12, ..., c_16, c_22, ..., c_66` of the 6 x 6 Mandel conditional
//! covariance (row-major upper triangle; Mandel order `[xx, yy, zz, s xy, s yz, s xz]`).

use std::path::Path;

use nalgebra::{Matrix3, Matrix6, U3};

use super::LearnError;
use super::gmm::Gmm;
use super::gmr::Gmr;
use crate::spd;

/// One point of a profile.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfilePoint {
    /// Normalized time in [0, 1].
    pub t: f64,
    /// The desired ellipsoid `M_hat(t)`.
    pub mean: Matrix3<f64>,
    /// Its conditional covariance (Mandel 6 x 6, tangent space at `mean`).
    pub covariance: Matrix6<f64>,
}

/// A desired manipulability profile of 3 x 3 ellipsoids over normalized time.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The points, in increasing time.
    pub points: Vec<ProfilePoint>,
}

/// The CSV header of a profile file.
pub fn profile_header() -> Vec<String> {
    let mut h: Vec<String> = ["t", "m_xx", "m_xy", "m_xz", "m_yy", "m_yz", "m_zz"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for i in 1..=6 {
        for j in i..=6 {
            h.push(format!("c_{i}{j}"));
        }
    }
    h
}

impl Profile {
    /// GMR of `gmm` at `n >= 2` times `t_i = i / (n - 1)`, queried in increasing order (each
    /// query starts from the previous output).
    pub fn from_gmm(gmm: &Gmm<U3>, n: usize) -> Result<Self, LearnError> {
        if n < 2 {
            return Err(LearnError::BadSetting {
                name: "samples",
                reason: format!("a profile needs at least 2 samples, got {n}"),
            });
        }
        let mut gmr = Gmr::new(gmm)?;
        let points = (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                let r = gmr.regress(t)?;
                Ok(ProfilePoint {
                    t,
                    mean: r.mean,
                    covariance: Matrix6::from_fn(|a, b| r.covariance[(a, b)]),
                })
            })
            .collect::<Result<_, LearnError>>()?;
        Ok(Profile { points })
    }

    /// The desired ellipsoid of a reproduction of duration `duration` at time `time`:
    /// `M_hat(time / duration)`, geodesic interpolation between the two neighbouring points,
    /// clamped to the ends.
    pub fn at(&self, time: f64, duration: f64) -> Result<Matrix3<f64>, LearnError> {
        let bad = |reason: String| LearnError::BadSetting {
            name: "time",
            reason,
        };
        if self.points.is_empty() {
            return Err(bad("the profile is empty".into()));
        }
        if !(time.is_finite() && duration.is_finite() && duration > 0.0) {
            return Err(bad(format!("time {time} over duration {duration}")));
        }
        let s = (time / duration).clamp(self.points[0].t, self.points[self.points.len() - 1].t);
        let i = self
            .points
            .partition_point(|p| p.t <= s)
            .clamp(1, self.points.len().max(2) - 1);
        if self.points.len() == 1 {
            return Ok(self.points[0].mean);
        }
        let (a, b) = (&self.points[i - 1], &self.points[i]);
        let w = if b.t > a.t {
            (s - a.t) / (b.t - a.t)
        } else {
            0.0
        };
        spd::geodesic(&a.mean, &b.mean, w.clamp(0.0, 1.0)).map_err(|source| LearnError::Spd {
            context: format!("profile at t = {s}"),
            source,
        })
    }

    /// The profile as CSV text (header then one row per point, full precision).
    pub fn to_csv(&self) -> Result<String, LearnError> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let err = |e: csv::Error| LearnError::ProfileFile {
            path: "<profile>".into(),
            row: 0,
            reason: e.to_string(),
        };
        w.write_record(profile_header()).map_err(err)?;
        for p in &self.points {
            let m = &p.mean;
            let mut row = vec![
                p.t,
                m[(0, 0)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 1)],
                m[(1, 2)],
                m[(2, 2)],
            ];
            for i in 0..6 {
                for j in i..6 {
                    row.push(p.covariance[(i, j)]);
                }
            }
            w.write_record(row.iter().map(|x| format!("{x:e}")))
                .map_err(err)?;
        }
        let bytes = w.into_inner().map_err(|e| LearnError::ProfileFile {
            path: "<profile>".into(),
            row: 0,
            reason: e.to_string(),
        })?;
        String::from_utf8(bytes).map_err(|e| LearnError::ProfileFile {
            path: "<profile>".into(),
            row: 0,
            reason: e.to_string(),
        })
    }

    /// Parses a profile CSV; `path` names it in errors, which give the file line. Checks the
    /// header, numbers, times in [0, 1] increasing, SPD ellipsoids.
    pub fn from_csv(text: &str, path: &str) -> Result<Self, LearnError> {
        let bad = |row: usize, reason: String| LearnError::ProfileFile {
            path: path.into(),
            row,
            reason,
        };
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header: Vec<String> = r
            .headers()
            .map_err(|e| bad(1, e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        if header != profile_header() {
            return Err(bad(
                1,
                format!("header must be {}", profile_header().join(",")),
            ));
        }
        let mut points: Vec<ProfilePoint> = Vec::new();
        for (i, record) in r.records().enumerate() {
            let line = i + 2;
            let record = record.map_err(|e| bad(line, e.to_string()))?;
            let mut v = Vec::with_capacity(28);
            for (field, name) in record.iter().zip(profile_header()) {
                let x: f64 = field
                    .parse()
                    .map_err(|_| bad(line, format!("{name} = {field:?} is not a number")))?;
                if !x.is_finite() {
                    return Err(bad(line, format!("{name} = {x} is not finite")));
                }
                v.push(x);
            }
            if v.len() != 28 {
                return Err(bad(line, format!("{} fields, expected 28", record.len())));
            }
            let t = v[0];
            if !(0.0..=1.0).contains(&t) || points.last().is_some_and(|p| p.t >= t) {
                return Err(bad(line, format!("t = {t} must increase within [0, 1]")));
            }
            let mean = Matrix3::new(v[1], v[2], v[3], v[2], v[4], v[5], v[3], v[5], v[6]);
            spd::check_spd(&mean).map_err(|e| bad(line, format!("ellipsoid: {e}")))?;
            let mut covariance = Matrix6::zeros();
            let mut k = 7;
            for a in 0..6 {
                for b in a..6 {
                    covariance[(a, b)] = v[k];
                    covariance[(b, a)] = v[k];
                    k += 1;
                }
            }
            points.push(ProfilePoint {
                t,
                mean,
                covariance,
            });
        }
        if points.is_empty() {
            return Err(bad(2, "the profile has no row".into()));
        }
        Ok(Profile { points })
    }

    /// Writes the profile CSV atomically ([`crate::io::write_atomic`]).
    pub fn save(&self, path: &Path) -> Result<(), LearnError> {
        let text = self.to_csv()?;
        crate::io::write_atomic(path, text.as_bytes()).map_err(|e| LearnError::ProfileFile {
            path: path.to_path_buf(),
            row: 0,
            reason: e.to_string(),
        })
    }

    /// Reads a profile CSV file.
    pub fn load(path: &Path) -> Result<Self, LearnError> {
        let text = std::fs::read_to_string(path).map_err(|e| LearnError::ProfileFile {
            path: path.to_path_buf(),
            row: 0,
            reason: e.to_string(),
        })?;
        Self::from_csv(&text, &path.display().to_string())
    }
}
