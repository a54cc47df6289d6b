//! Every figure mantra draws, on top of [`crate::plot`] (the `Figure` trait, SVG and PNG
//! rendering, the bundled font): the paper's figures 4 and 5 ([`human`]), figure 6
//! ([`transfer`]) with its posture snapshots ([`snapshot`]), the error traces of runs side
//! by side ([`error_traces`]) and the reach map ([`reach_map`]). The data they draw come
//! from below (`human::analysis`, `trace`, `scene`); nothing below draws.

use plotters::chart::ChartContext;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;

use crate::plot::PlotError;

pub mod error_traces;
pub mod human;
pub mod reach_map;
pub mod snapshot;
pub mod transfer;

pub use error_traces::{ErrorTracesFigure, series_color};
pub use human::AnalysisFigure;
pub use reach_map::ReachMapFigure;
pub use snapshot::{Panel, Snapshots, View, ViewFrame};
pub use transfer::{TransferFigure, switch_time_of};

/// A chart with `f64` coordinates on both axes, as every panel of these figures is.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

impl From<crate::trace::TraceError> for PlotError {
    /// A trace column a figure needs is missing or unreadable.
    fn from(error: crate::trace::TraceError) -> Self {
        PlotError::Input(Box::new(error))
    }
}
