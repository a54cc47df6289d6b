//! The figures and comparisons of the paper folder, drawn from the jobs' results: figures
//! 4 and 5 of the human analyses, figure 6 of each shipped run, the hierarchies side by
//! side and each sweep's summary, comparison and after-switch rows.

use std::path::Path;

use super::after_switch::AfterSwitchRow;
use super::jobs::Results;
use super::plan::{PaperSweep, run_key};
use super::{Figure6Run, HIERARCHY_RUNS, PaperError, stem, write};
use crate::experiment::sweep::{RunOutcome, SUMMARY_CSV, SweepSummary};
use crate::figures::{AnalysisFigure, ErrorTracesFigure, TransferFigure};
use crate::plot::{PlotError, save_figure};
use crate::trace::compare::{ComparisonTable, LoadedRun};

/// The error of the figure file at `path`.
fn figure_error(path: &Path) -> impl Fn(PlotError) -> PaperError + '_ {
    move |source| PaperError::Figure {
        path: path.to_path_buf(),
        source,
    }
}

/// Figures 4 and 5 under `human/`, from the SM and C5 analyses.
pub fn human_figures(out: &Path, results: &Results) -> Result<(), PaperError> {
    for (task, file) in [("sm", "figure4_sm.svg"), ("c5", "figure5_c5.svg")] {
        let path = out.join("human").join(file);
        let figure = AnalysisFigure {
            analysis: &results.analyses[task],
            stride: 2,
        };
        save_figure(&figure, &path).map_err(figure_error(&path))?;
    }
    Ok(())
}

/// Figure 6 in the folder of each shipped entry of `figure6`.
pub fn figure6(
    out: &Path,
    figure6: &[(Figure6Run, bool)],
    results: &Results,
) -> Result<(), PaperError> {
    for (entry, present) in figure6 {
        if !present {
            continue;
        }
        let key = run_key(stem(entry.file));
        let r = results.report(&key);
        let s = &r.summary;
        let switch = (s.hierarchy == "switching").then_some(s.switch_time);
        let title = format!("{} ({}, {})", s.scenario, s.task, s.hierarchy);
        let path = out.join(&key).join("figure6.svg");
        let figure =
            TransferFigure::new(&r.trace, 8, switch, title).map_err(figure_error(&path))?;
        save_figure(&figure, &path).map_err(figure_error(&path))?;
    }
    Ok(())
}

/// The comparison of `records` in `dir`: `comparison.csv`, `comparison.md` and the error
/// traces `comparison.svg`.
fn compare(dir: &Path, records: &[LoadedRun]) -> Result<ComparisonTable, PaperError> {
    let table = ComparisonTable::new(records);
    write(&dir.join("comparison.csv"), &table.to_csv())?;
    write(&dir.join("comparison.md"), &table.to_markdown())?;
    let path = dir.join("comparison.svg");
    let figure = ErrorTracesFigure::new(records).map_err(figure_error(&path))?;
    save_figure(&figure, &path).map_err(figure_error(&path))?;
    Ok(table)
}

/// The three hierarchies of [`HIERARCHY_RUNS`] compared under `hierarchies/`.
pub fn hierarchy_comparison(out: &Path, results: &Results) -> Result<ComparisonTable, PaperError> {
    let records: Vec<LoadedRun> = HIERARCHY_RUNS
        .iter()
        .map(|f| results.loaded_run(out, &run_key(stem(f))))
        .collect();
    compare(&out.join("hierarchies"), &records)
}

/// A sweep's `summary.csv` and comparison under `sweeps/SWEEP/`, and the after-switch
/// figures of each of its runs.
pub fn sweep_outputs(
    out: &Path,
    ps: &PaperSweep,
    results: &Results,
) -> Result<Vec<AfterSwitchRow>, PaperError> {
    let dir = out.join("sweeps").join(stem(ps.file));
    let outcomes: Vec<RunOutcome> = ps
        .sweep
        .runs
        .iter()
        .map(|spec| RunOutcome {
            spec: spec.clone(),
            summary: Some(results.report(&ps.key(spec)).summary.clone()),
            error: None,
            resumed: false,
        })
        .collect();
    write(
        &dir.join(SUMMARY_CSV),
        &SweepSummary::of(&ps.sweep.param_names, &outcomes).to_csv(),
    )?;
    let records: Vec<LoadedRun> = ps
        .sweep
        .runs
        .iter()
        .map(|s| results.loaded_run(out, &ps.key(s)))
        .collect();
    compare(&dir, &records)?;
    ps.sweep
        .runs
        .iter()
        .map(|spec| {
            let r = results.report(&ps.key(spec));
            AfterSwitchRow::new(&spec.name, &spec.params, &r.trace, &r.summary).map_err(|source| {
                PaperError::AfterSwitch {
                    run: ps.key(spec),
                    source,
                }
            })
        })
        .collect()
}
