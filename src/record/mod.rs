//! Rerun recordings of runs (feature `record`): `recording.rrd` in the run folder, one entry
//! per control step on the `sim_time` timeline, written with Rerun's SDK (`re_sdk`) and read back
//! with Rerun's own decoder ([`read_recording`]).
//!
//! Entities (docs/method.md section 11):
//! - `world/robot/<link>`: the link's world pose (forward kinematics of the simulator's
//!   base pose and joints, as the controller computes it) at every step; under it, static,
//!   `collision_<k>`: the shape's frame in the link and the shape (box, capsule, cylinder,
//!   sphere, or the mesh's convex hull);
//! - `world/ground`, `world/props/<name>` (static) and `world/load` (its pose per step);
//! - `world/ellipsoid/reproduced` and `world/ellipsoid/desired`: the ellipsoids
//!   `{c + s M^1/2 u}` at the task's point c (the hand, or the mean of the hands for C5),
//!   with `s` = [`crate::scene::ellipsoid_scale`] of the desired profile and the first
//!   reproduced ellipsoid; their half-axis arrows under `.../axes`;
//! - `world/com` and `world/com/ground` (the centre of mass and its ground projection),
//!   `world/support_polygon` (the convex hull of the wheels' ground projections),
//!   `world/feet/reference` (static), `world/hand/target` (static), `world/hand/reference`
//!   (per step) and `world/hand/reference_path` (static, the whole path);
//! - `plots/<column>`: the trace's `manip_dist`, `pos_err`, `com_err`, `feet_drift`;
//! - `log/priority`: a text entry at the first step and at every change of priority;
//! - `scenario`: the resolved scenario, as a document;
//! - a blueprint: the 3-D view beside the plots, the log and the scenario.
//!
//! The per-step data are buffered and sent as columns every [`CHUNK_STEPS`] steps and at
//! the end (static geometry once), which keeps the cost of recording small.
//!
//! The file name and the Rerun version are known without the feature (a run folder lists
//! its recording, `mantra view` checks the viewer's version); the recorder and the reader
//! need it.

/// The Rerun recording of a run (`mantra run --record`, feature `record`).
pub const RECORDING_FILE: &str = "recording.rrd";
/// The Rerun version recordings are written with; the viewer must be the same version.
pub const RERUN_VERSION: &str = "0.36.3";
/// The command that installs mantra with recording (the `record` feature).
pub const RECORD_INSTALL_COMMAND: &str = "cargo install --path . --features record";

#[cfg(feature = "record")]
mod error;
#[cfg(feature = "record")]
mod read;
#[cfg(feature = "record")]
mod recorder;

#[cfg(feature = "record")]
pub use error::RecordError;
#[cfg(feature = "record")]
use error::rerun_error;
#[cfg(feature = "record")]
pub use read::read_recording;
#[cfg(feature = "record")]
pub use recorder::{CHUNK_STEPS, PLOTTED_COLUMNS, Recorder, TIMELINE};
