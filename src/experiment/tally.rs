//! What a run counts over its control steps for its summary, beyond the trace's own
//! statistics: the top level's residual, the raised damping, the yield of the
//! manipulability task, the slowed hand reference and the wheels' headings.

use crate::observe::ControlStep;
use crate::trace::summary::Summary;
use crate::trace::top_level::TopLevelAccumulator;
use crate::trace::{RaisedDamping, SlowedReference, WheelHeading, YieldedManipulability};

/// The summary figures of a run, step by step.
pub(super) struct RunTally {
    top_level: TopLevelAccumulator,
    raised: Option<RaisedDamping>,
    slowed: Option<SlowedReference>,
    yielded: Option<YieldedManipulability>,
    heading: WheelHeading,
}

impl RunTally {
    /// A tally of no step.
    pub(super) fn new() -> RunTally {
        RunTally {
            top_level: TopLevelAccumulator::default(),
            raised: None,
            slowed: None,
            yielded: None,
            heading: WheelHeading {
                max_turn: 0.0,
                unheld_steps: 0,
            },
        }
    }

    /// Counts one control step.
    pub(super) fn push(&mut self, step: &ControlStep<'_>) {
        let (command, t) = (step.command, step.row.t);
        self.top_level
            .push(command.top_residual, command.top_residual_alone);
        let weight = command.raised_damping;
        if weight > 0.0 {
            let r = self.raised.get_or_insert(RaisedDamping {
                steps: 0,
                full_steps: 0,
                first_t: t,
            });
            r.steps += 1;
            r.full_steps += usize::from(weight >= 1.0);
        }
        let scale = command.manipulability_scale;
        if scale < 1.0 {
            let y = self.yielded.get_or_insert(YieldedManipulability {
                steps: 0,
                left_out: 0,
                first_t: t,
            });
            y.steps += 1;
            y.left_out += usize::from(scale == 0.0);
        }
        let heading = &mut self.heading;
        heading.max_turn = heading.max_turn.max(step.wheel_turn);
        heading.unheld_steps += usize::from(command.heading_rate_left > 1e-9);
        if step.reference_rate < 1.0 {
            let s = self.slowed.get_or_insert(SlowedReference {
                steps: 0,
                min_rate: 1.0,
                first_t: t,
                final_lag: 0.0,
            });
            s.steps += 1;
            s.min_rate = s.min_rate.min(step.reference_rate);
        }
        if let Some(s) = self.slowed.as_mut() {
            s.final_lag = t - step.reference_time;
        }
    }

    /// `summary` with the tally's figures.
    pub(super) fn into_summary(self, summary: Summary) -> Summary {
        summary
            .with_top_level(self.top_level.finish())
            .with_raised_damping(self.raised)
            .with_slowed_reference(self.slowed)
            .with_yielded_manipulability(self.yielded)
            .with_wheel_heading(Some(self.heading))
    }
}
