//! What the SM tracking after the switch depends on: the runs of the after-switch sweep
//! (one factor changed at a time from the shipped run), each reduced to the figures of
//! claim S4 ([`super::claims::lost_share`]), and the report `mantra paper` writes from them.

use super::claims::{REACHED, TRACKED_AFTER_SWITCH, after, lost_share, value_at};
use crate::trace::compare::format_significant;
use crate::trace::{RunStatus, Summary, Trace, TraceError};

/// The after-switch figures of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct AfterSwitchRow {
    /// The run's folder name.
    pub run: String,
    /// The factor changed (the dotted key; `shipped` for the shipped run).
    pub factor: String,
    /// Its value, as text.
    pub value: String,
    /// The switch time, s.
    pub switch_time: f64,
    /// `d(0)`.
    pub d_initial: f64,
    /// `d(t_s)`.
    pub d_switch: f64,
    /// `max_{t >= t_s} d`.
    pub d_max_after: f64,
    /// `mean_{t >= t_s} d`.
    pub d_mean_after: f64,
    /// `d` at the end.
    pub d_final: f64,
    /// Mean of `d` over the run.
    pub d_mean: f64,
    /// The share of the reduction before the switch lost after it.
    pub lost: f64,
    /// Final hand distance to the target, m.
    pub pos_final: f64,
    /// Whether the run completed.
    pub completed: bool,
}

impl AfterSwitchRow {
    /// The figures of a run changed by `params` (dotted key, value; empty for the shipped
    /// run) from its trace and summary.
    pub fn new(
        run: &str,
        params: &[(String, serde_json::Value)],
        trace: &Trace,
        summary: &Summary,
    ) -> Result<AfterSwitchRow, TraceError> {
        let t = trace.times();
        let d = trace.numbers("manip_dist")?;
        let p = trace.numbers("pos_err")?;
        if t.is_empty() {
            return Err(TraceError::Statistics(format!("run {run}: empty trace")));
        }
        let ts = summary.switch_time;
        let d_switch = value_at(t, d, ts);
        let (d_max_after, d_mean_after) = after(t, d, ts);
        let text = |v: &serde_json::Value| match v {
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string().replace(',', ", "),
        };
        let (factor, value) = match params {
            [] => ("shipped".to_string(), String::new()),
            [(k, v)] => (k.clone(), text(v)),
            many => (
                many.iter()
                    .map(|(k, _)| k.as_str())
                    .collect::<Vec<_>>()
                    .join(" + "),
                many.iter()
                    .map(|(_, v)| text(v))
                    .collect::<Vec<_>>()
                    .join(" + "),
            ),
        };
        Ok(AfterSwitchRow {
            run: run.to_string(),
            factor,
            value,
            switch_time: ts,
            d_initial: d[0],
            d_switch,
            d_max_after,
            d_mean_after,
            d_final: *d.last().expect("rows"),
            d_mean: d.iter().sum::<f64>() / d.len() as f64,
            lost: lost_share(d[0], d_switch, d_max_after),
            pos_final: *p.last().expect("rows"),
            completed: summary.status == RunStatus::Completed,
        })
    }

    /// Whether the run reached the target and kept tracking as claim S4 asks.
    pub fn as_described(&self) -> bool {
        self.completed && self.reached() && self.lost <= TRACKED_AFTER_SWITCH
    }

    /// Whether the hand ended within [`REACHED`] of the target.
    pub fn reached(&self) -> bool {
        self.pos_final < REACHED
    }
}

fn percent(x: f64) -> String {
    if x.is_finite() {
        format!("{:.0} %", 100.0 * x)
    } else {
        "no reduction before the switch".to_string()
    }
}

/// The report (Markdown): the table of every run, what each factor changes, which setting
/// comes closest to the paper's description and whether the claim holds on it.
pub fn report(rows: &[AfterSwitchRow]) -> String {
    let f = format_significant;
    let mut out = table(rows);
    let Some(shipped) = rows.iter().find(|r| r.factor == "shipped") else {
        out.push_str("The sweep has no shipped run (a variant `shipped`) to compare with.\n");
        return out;
    };
    out.push_str(&format!(
        "The shipped run loses {} of the reduction obtained before the switch (d {} at the \
         switch, up to {} after it, {} initially) and ends {} m from the target.\n\n",
        percent(shipped.lost),
        f(shipped.d_switch),
        f(shipped.d_max_after),
        f(shipped.d_initial),
        f(shipped.pos_final)
    ));
    out.push_str(&factor_effects(rows));
    out.push_str(&closest(rows, shipped));
    out
}

/// The table of every run, and a blank line.
fn table(rows: &[AfterSwitchRow]) -> String {
    let f = format_significant;
    let mut out = String::new();
    out.push_str(
        "| run | factor | value | d(0) | d(t_s) | max d after t_s | mean d after t_s | final d | \
         lost | final pos_err (m) | status |\n",
    );
    out.push_str("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |\n");
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.run,
            r.factor,
            r.value,
            f(r.d_initial),
            f(r.d_switch),
            f(r.d_max_after),
            f(r.d_mean_after),
            f(r.d_final),
            percent(r.lost),
            f(r.pos_final),
            if r.completed { "completed" } else { "failed" }
        ));
    }
    out.push('\n');
    out
}

/// A run's setting in the text: `` `FACTOR` = VALUE ``, or `shipped` for the shipped run.
fn setting(r: &AfterSwitchRow, shipped: &str) -> String {
    if r.factor == "shipped" {
        shipped.to_string()
    } else {
        format!("`{}` = {}", r.factor, r.value)
    }
}

/// What each factor changes, largest effect first: a line per factor.
fn factor_effects(rows: &[AfterSwitchRow]) -> String {
    let mut factors: Vec<&str> = Vec::new();
    for r in rows {
        if r.factor != "shipped" && !factors.contains(&r.factor.as_str()) {
            factors.push(&r.factor);
        }
    }
    let mut effects: Vec<(f64, String)> = factors
        .iter()
        .map(|factor| factor_effect(factor, rows))
        .collect();
    effects.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = String::from(
        "What each factor changes, largest effect first (shipped run included in every \
         range):\n\n",
    );
    for (_, line) in &effects {
        out.push_str(line);
    }
    out.push('\n');
    out
}

/// The line of `factor` (over its runs and the shipped one) and the size of its effect:
/// the larger of the ranges of the largest d after the switch and of the final d.
fn factor_effect(factor: &str, rows: &[AfterSwitchRow]) -> (f64, String) {
    let f = format_significant;
    let of: Vec<&AfterSwitchRow> = rows
        .iter()
        .filter(|r| r.factor == factor || r.factor == "shipped")
        .collect();
    let range = |g: fn(&AfterSwitchRow) -> f64| {
        let v: Vec<f64> = of.iter().map(|r| g(r)).collect();
        (
            v.iter().copied().fold(f64::INFINITY, f64::min),
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    };
    let (lo, hi) = range(|r| r.d_max_after);
    let (final_lo, final_hi) = range(|r| r.d_final);
    let best = of
        .iter()
        .min_by(|a, b| a.d_max_after.total_cmp(&b.d_max_after))
        .expect("the shipped run at least");
    let values: Vec<String> = of
        .iter()
        .map(|r| {
            let v = if r.factor == "shipped" {
                "shipped"
            } else {
                &r.value
            };
            format!(
                "{v}: max d {}, lost {}, final pos_err {} m",
                f(r.d_max_after),
                percent(r.lost),
                f(r.pos_final)
            )
        })
        .collect();
    let line = format!(
        "- `{factor}`: max d after the switch from {} to {}, final d from {} to {} (lowest \
         max at {}); {}\n",
        f(lo),
        f(hi),
        f(final_lo),
        f(final_hi),
        if best.factor == "shipped" {
            "the shipped value"
        } else {
            &best.value
        },
        values.join("; ")
    );
    ((hi - lo).max(final_hi - final_lo), line)
}

/// The setting closest to the paper's description (reaches the target, lowest mean
/// distance after the switch) against the shipped run, and where claim S4 holds.
fn closest(rows: &[AfterSwitchRow], shipped: &AfterSwitchRow) -> String {
    let f = format_significant;
    let reached: Vec<&AfterSwitchRow> =
        rows.iter().filter(|r| r.completed && r.reached()).collect();
    let Some(best) = reached
        .iter()
        .min_by(|a, b| a.d_mean_after.total_cmp(&b.d_mean_after))
    else {
        return format!(
            "No run of the sweep reaches the target (final pos_err < {} cm): none matches the \
             paper's description.\n",
            REACHED * 100.0
        );
    };
    let mut out = format!(
        "Closest to the paper's description (\"reach the desired end-effector position while \
         still tracking the desired manipulability accurately\"): of the runs that reach the \
         target, the lowest mean d after the switch is that of {}: mean {} after the switch \
         (shipped {}), max {} against {} at the switch ({} of the reduction lost), {} at the \
         end; the hand ends {} m from the target. ",
        setting(best, "the shipped setting"),
        f(best.d_mean_after),
        f(shipped.d_mean_after),
        f(best.d_max_after),
        f(best.d_switch),
        percent(best.lost),
        f(best.d_final),
        f(best.pos_final)
    );
    out.push_str(&described(rows, shipped));
    out
}

/// Which runs meet claim S4 (target reached, at most [`TRACKED_AFTER_SWITCH`] lost), and
/// whether the shipped one does.
fn described(rows: &[AfterSwitchRow], shipped: &AfterSwitchRow) -> String {
    let names: Vec<String> = rows
        .iter()
        .filter(|r| r.as_described())
        .map(|r| setting(r, "the shipped run"))
        .collect();
    if names.is_empty() {
        return format!(
            "No run of the sweep both reaches the target and loses at most {:.0} % of the \
             reduction: claim S4 does not hold in mantra for any setting tried. Whether any \
             controller could meet it: claims S4 and S4r in the index, judged against the \
             best posture at the target (`mantra attainable`).\n",
            TRACKED_AFTER_SWITCH * 100.0
        );
    }
    format!(
        "Claim S4 holds (target reached, at most {:.0} % lost) for: {}.{}\n",
        TRACKED_AFTER_SWITCH * 100.0,
        names.join("; "),
        if shipped.as_described() {
            ""
        } else {
            " It does not hold for the shipped setting."
        }
    )
}
