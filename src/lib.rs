//! mantra: an experiment harness for human-to-robot manipulability transfer.
//!
//! The Centauro robot reproduces manipulability-ellipsoid profiles learned from human
//! demonstrations (GMM/GMR on the SPD manifold) while keeping its balance, in a Rapier
//! physics world. The mathematics and the conventions are stated in `docs/method.md` (the
//! "method.md section N" of the doc comments), with the module that implements each part.
//!
//! Modules follow the architecture: [`spd`] (the SPD manifold), [`sides`] (right and left), [`ellipsoid`]
//! (manipulability ellipsoids of plain Jacobians), [`minimum_jerk`] (the minimum-jerk
//! profile), [`kinematics`] (the controller's own model), [`robot`] (the robot's
//! `robot.yaml`: its feet, hands and joint groups), [`sim`] (the Rapier world),
//! [`learning`] (GMM/GMR), [`human`] (human arm model and demonstrations), [`control`]
//! (tasks and hierarchies), [`scenario`]
//! (YAML schema), [`experiment`] (runs and sweeps), [`trace`] (outputs and comparisons),
//! [`io`] (atomic file output), [`plot`] (figures and the bundled font), [`paper`] (the
//! paper's results in one folder) and [`cli`] (the command line).

#![warn(missing_docs)]

pub mod attainable;
pub mod cli;
pub mod control;
pub mod ellipsoid;
pub mod experiment;
pub mod figures;
pub mod human;
pub mod io;
pub mod kinematics;
pub mod learning;
pub mod minimum_jerk;
pub mod observe;
pub mod paper;
pub mod plot;
pub mod record;
pub mod robot;
pub mod scenario;
pub mod scene;
pub mod sides;
pub mod sim;
pub mod spd;
pub mod trace;
