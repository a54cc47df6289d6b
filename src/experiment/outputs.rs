//! The files a run writes into its output folder, and their removal before a run starts:
//! a folder never mixes the outputs of two runs (an old `summary.json` marked completed
//! next to the `scenario.yaml` of a run that then failed before its control loop).

use std::path::Path;

use super::error::ExperimentError;

/// The attainable optimum of a run, written into its folder by `mantra attainable`.
pub const ATTAINABLE_FILE: &str = "attainable.csv";

/// The files a run writes (`model.yaml` only when it learns a model, `recording.rrd` only
/// when it records), the figure `mantra plot` draws from them by default and the table
/// `mantra attainable` measures from them.
pub const RUN_OUTPUTS: [&str; 9] = [
    "scenario.yaml",
    "model.yaml",
    "profile.csv",
    "trace.csv",
    "postures.csv",
    "summary.json",
    crate::record::RECORDING_FILE,
    "figure6.svg",
    ATTAINABLE_FILE,
];

/// Removes from `out` every file of [`RUN_OUTPUTS`] an earlier run left there; other files
/// are kept.
pub(crate) fn clear_stale_outputs(out: &Path) -> Result<(), ExperimentError> {
    for name in RUN_OUTPUTS {
        let path = out.join(name);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => return Err(ExperimentError::StaleOutput { path, source }),
        }
    }
    Ok(())
}
