//! The paper's qualitative claims (method.md sections 4.8 and 7), each evaluated on the
//! runs and statistics that `mantra paper` produces: a measured figure and a verdict
//! against a stated criterion. Nothing here holds a result; every figure is computed from
//! the traces and the statistics passed in.

use nalgebra::{Matrix3, Vector3};

use crate::human::Action;
use crate::human::analysis::{Analysis, SampleStats};
use crate::trace::{AttainableSummary, Summary, Trace, TraceError};

/// Where a claim's figure is shown in the paper folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Section {
    /// Figures 4 and 5: the human statistics per action.
    Human,
    /// Figure 6 of the SM transfer (switching hierarchy).
    SmTransfer,
    /// Figure 6 of the C5 transfer (fixed grasp, and the relative one when shipped).
    C5Transfer,
    /// The three SM hierarchies side by side.
    Hierarchies,
}

/// One claim of the paper with its measured figure and verdict.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Short identifier (`H1`, `S1`, ...).
    pub id: &'static str,
    /// Where the claim comes from.
    pub source: &'static str,
    /// The claim, in the paper's words as far as possible.
    pub statement: &'static str,
    /// How mantra decides it.
    pub criterion: String,
    /// The measured figures, as text.
    pub measured: String,
    /// Whether the criterion is met.
    pub holds: bool,
    /// The figure the claim belongs to.
    pub section: Section,
}

/// The trace columns a claim needs are missing or malformed.
#[derive(Debug, thiserror::Error)]
#[error("claim {claim}: {source}")]
pub struct ClaimError {
    /// The claim.
    pub claim: &'static str,
    /// The trace error.
    #[source]
    pub source: TraceError,
}

fn column<'a>(trace: &'a Trace, name: &str, claim: &'static str) -> Result<&'a [f64], ClaimError> {
    trace
        .numbers(name)
        .map_err(|source| ClaimError { claim, source })
}

/// Value of a column at time `t`, linearly interpolated between the rows around it
/// (clamped to the first and last rows).
pub fn value_at(times: &[f64], values: &[f64], t: f64) -> f64 {
    match times.iter().position(|&x| x >= t) {
        None => *values.last().expect("a trace with rows"),
        Some(0) => values[0],
        Some(k) => {
            let w = (t - times[k - 1]) / (times[k] - times[k - 1]);
            values[k - 1] + w * (values[k] - values[k - 1])
        }
    }
}

/// Largest and mean value of a column over the rows at or after `t` (the last row when no
/// row is that late).
pub fn after(times: &[f64], values: &[f64], t: f64) -> (f64, f64) {
    let k = times
        .iter()
        .position(|&x| x >= t - 1e-9)
        .unwrap_or(values.len() - 1);
    let tail = &values[k..];
    let max = tail.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (max, tail.iter().sum::<f64>() / tail.len() as f64)
}

/// The share of the reduction of the manipulability distance obtained before the switch
/// that is lost again afterwards: `(max_{t >= t_s} d - d(t_s)) / (d(0) - d(t_s))`. 0 means
/// the distance never rises above its value at the switch, 1 that it climbs back to its
/// initial value (infinite when nothing was gained before the switch).
pub fn lost_share(d0: f64, d_switch: f64, d_max_after: f64) -> f64 {
    let gained = d0 - d_switch;
    if gained <= 0.0 {
        return f64::INFINITY;
    }
    (d_max_after - d_switch).max(0.0) / gained
}

/// "Still tracked accurately after the switch": at most this share of the reduction
/// obtained before the switch may be lost afterwards ([`lost_share`]).
pub const TRACKED_AFTER_SWITCH: f64 = 0.5;
/// A hand that ends within this distance of its target has reached it (m).
pub const REACHED: f64 = 0.02;
/// "The position error grows a little" before the switch: by at most this share of its
/// initial value.
pub const A_LITTLE: f64 = 0.25;
/// "The robot turns its torso": the torso yaw changes by at least this angle (rad, 5 deg).
pub const TORSO_TURN: f64 = 5.0 * std::f64::consts::PI / 180.0;
/// "Tracking is only partial" in C5: the manipulability task removes less than this share
/// of the mean distance of the untracked run.
pub const PARTIAL: f64 = 0.5;
/// A nearly isotropic ellipsoid has a condition number (largest over smallest
/// eigenvalue) below this value (axis ratio below 2).
pub const NEARLY_ISOTROPIC: f64 = 4.0;
/// An axis "along" a coordinate direction has that component above this value (within
/// about 25 degrees).
pub const ALIGNED: f64 = 0.9;

fn eigen(m: &Matrix3<f64>) -> (f64, f64, Vector3<f64>, Vector3<f64>) {
    let e = m.symmetric_eigen();
    let (imin, imax) = (e.eigenvalues.imin(), e.eigenvalues.imax());
    (
        e.eigenvalues[imin],
        e.eigenvalues[imax],
        e.eigenvectors.column(imin).into_owned(),
        e.eigenvectors.column(imax).into_owned(),
    )
}

fn mean_of(st: &[&SampleStats], f: impl Fn(&SampleStats) -> f64) -> f64 {
    st.iter().map(|s| f(s)).sum::<f64>() / st.len() as f64
}

fn std_of(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0).max(1.0)).sqrt()
}

/// Fraction of `stats` for which `test` holds, as `k/n`.
fn count(stats: &[&SampleStats], test: impl Fn(&SampleStats) -> bool) -> (usize, usize) {
    (stats.iter().filter(|s| test(s)).count(), stats.len())
}

/// Where the human claims come from.
const HUMAN_SOURCE: &str = "sec. IV-C (method.md 4.8)";
/// The SM actions of claims H1 and H4: reaching (Re) and releasing (Rl).
const FREE: [Action; 2] = [Action::Re, Action::Rl];
/// The other SM actions, against which H1 and H4 compare them.
const OTHERS: [Action; 5] = [Action::Pi, Action::Ca, Action::Pl, Action::Fm, Action::Sc];

/// The claims of the human analysis (paper sec. IV-C, method.md section 4.8) on the SM and
/// C5 statistics. Both analyses must hold every action of their task.
pub fn human_claims(sm: &Analysis, c5: &Analysis) -> Vec<Claim> {
    vec![h1(sm), h2(sm), h3(sm), h4(sm), h5(c5), h6(c5)]
}

/// H1: Re and Rl narrow along the vertical and vary most.
fn h1(sm: &Analysis) -> Claim {
    let share = |a| mean_of(&sm.action_stats(a), |s| s.mean[(2, 2)] / s.mean.trace());
    let var = |a| mean_of(&sm.action_stats(a), |s| s.std_vertical);
    let share_free = FREE.map(share).into_iter().fold(0.0, f64::max);
    let share_other = OTHERS.map(share).into_iter().fold(f64::INFINITY, f64::min);
    let var_free = FREE.map(var).into_iter().fold(f64::INFINITY, f64::min);
    let var_other = OTHERS.map(var).into_iter().fold(0.0, f64::max);
    Claim {
        id: "H1",
        source: HUMAN_SOURCE,
        statement: "SM: the Re and Rl ellipsoids are narrow along the vertical (the arm hangs \
                    along the body) and vary most",
        criterion: "largest vertical share m_zz/tr(M) of Re, Rl below the smallest of the \
                    other actions, and their smallest mean vertical standard deviation above \
                    the others' largest"
            .into(),
        measured: format!(
            "vertical share {share_free:.3} (Re, Rl) vs {share_other:.3} (others); vertical \
             std {var_free:.4} vs {var_other:.4}"
        ),
        holds: share_free < share_other && var_free > var_other,
        section: Section::Human,
    }
}

/// H2: Fm and Sc short along the hand axis (forward).
fn h2(sm: &Analysis) -> Claim {
    let fine: Vec<&SampleStats> = [Action::Fm, Action::Sc]
        .into_iter()
        .flat_map(|a| sm.action_stats(a))
        .collect();
    let (k, n) = count(&fine, |s| eigen(&s.mean).2[0].abs() > ALIGNED);
    Claim {
        id: "H2",
        source: HUMAN_SOURCE,
        statement: "SM: during Fm and Sc the velocity ellipsoid shrinks along the hand axis \
                    (forward) and stretches in the plane orthogonal to it",
        criterion: format!("every Fm, Sc sample has its shortest axis along x (|v_x| > {ALIGNED})"),
        measured: format!("{k}/{n} samples"),
        holds: n > 0 && k == n,
        section: Section::Human,
    }
}

/// H3: Ca closest to isotropic.
fn h3(sm: &Analysis) -> Claim {
    let cond = |a| mean_of(&sm.action_stats(a), |s| s.cond_mean);
    let ca = cond(Action::Ca);
    let other_min = Action::ALL
        .into_iter()
        .filter(|&a| a != Action::Ca)
        .map(cond)
        .fold(f64::INFINITY, f64::min);
    Claim {
        id: "H3",
        source: HUMAN_SOURCE,
        statement: "SM: the Ca ellipsoid is closer to isotropic",
        criterion: "mean condition number of Ca below every other action's".into(),
        measured: format!("cond {ca:.2} (Ca) vs at least {other_min:.2} (others)"),
        holds: ca < other_min,
        section: Section::Human,
    }
}

/// H4: det and cond nearly constant except during Re and Rl.
fn h4(sm: &Analysis) -> Claim {
    let spread = |a, f: fn(&SampleStats) -> f64| {
        let v: Vec<f64> = sm.action_stats(a).iter().map(|s| f(s).ln()).collect();
        std_of(&v)
    };
    let det = |s: &SampleStats| s.det_mean;
    let cnd = |s: &SampleStats| s.cond_mean;
    let mut text = Vec::new();
    let mut holds = true;
    for (name, f) in [("det", det as fn(&SampleStats) -> f64), ("cond", cnd)] {
        let lo_free = FREE
            .map(|a| spread(a, f))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        let hi_other = OTHERS.map(|a| spread(a, f)).into_iter().fold(0.0, f64::max);
        holds &= lo_free > hi_other;
        text.push(format!(
            "sd of ln {name} {lo_free:.3} (Re, Rl, smallest) vs {hi_other:.3} (others, largest)"
        ));
    }
    Claim {
        id: "H4",
        source: HUMAN_SOURCE,
        statement: "SM: det and cond stay nearly constant except during Re and Rl",
        criterion: "the spread of ln det and of ln cond along Re and Rl exceeds that along \
                    every other action"
            .into(),
        measured: text.join("; "),
        holds,
        section: Section::Human,
    }
}

/// H5: C5 force ellipsoid vertical during Ca.
fn h5(c5: &Analysis) -> Claim {
    let ca = c5.action_stats(Action::Ca);
    let (k, n) = count(&ca, |s| eigen(&s.mean).3[2].abs() > ALIGNED);
    Claim {
        id: "H5",
        source: HUMAN_SOURCE,
        statement: "C5: the dual-arm force ellipsoid's main axis is vertical during Ca",
        criterion: format!("every Ca sample has its main axis along z (|v_z| > {ALIGNED})"),
        measured: format!("{k}/{n} samples"),
        holds: n > 0 && k == n,
        section: Section::Human,
    }
}

/// H6: C5 nearly isotropic at the beginning of Pi and during Pl.
fn h6(c5: &Analysis) -> Claim {
    let pi = c5.action_stats(Action::Pi);
    let pl = c5.action_stats(Action::Pl);
    let start: Vec<&SampleStats> = pi[..pi.len().div_ceil(5)].to_vec();
    // Pl begins with the turn from Ca's vertical ellipsoid; "during Pl" is read as after it.
    let placing: Vec<&SampleStats> = pl[pl.len() * 4 / 10..].to_vec();
    let cond_of = |s: &SampleStats| {
        let (lmin, lmax, _, _) = eigen(&s.mean);
        lmax / lmin
    };
    let worst = |st: &[&SampleStats]| st.iter().map(|s| cond_of(s)).fold(0.0, f64::max);
    let (w_pi, w_pl) = (worst(&start), worst(&placing));
    Claim {
        id: "H6",
        source: HUMAN_SOURCE,
        statement: "C5: the force ellipsoid is nearly isotropic at the beginning of Pi and \
                    during Pl",
        criterion: format!(
            "condition number of the mean ellipsoid below {NEARLY_ISOTROPIC} over the first \
             fifth of Pi and over Pl after its first 40 % (the turn from Ca's vertical \
             ellipsoid)"
        ),
        measured: format!("largest cond {w_pi:.2} (start of Pi), {w_pl:.2} (Pl after 40 %)"),
        holds: w_pi < NEARLY_ISOTROPIC && w_pl < NEARLY_ISOTROPIC,
        section: Section::Human,
    }
}

/// What the SM claims need of the switching run: its trace (with the torso joint's
/// column), its switch time and the forearm's horizontal direction at the start and at
/// the end.
pub struct SmRun<'a> {
    /// The trace.
    pub trace: &'a Trace,
    /// The switch time, s.
    pub switch_time: f64,
    /// The column of the torso joint whose rotation claim S5 measures (`q_NAME`, the joint
    /// from the robot's description).
    pub torso_column: &'a str,
    /// The yaw (rad, about the vertical, in the base frame) of the forearm (elbow to hand)
    /// at the first and the last row.
    pub forearm_yaw: (f64, f64),
    /// The run's attainable optimum (`mantra attainable`), when measured.
    pub attainable: Option<&'a AttainableSummary>,
}

/// Whether claim S4 is attainable at all: the distance at the end is at least the best
/// posture's there (`best_at_end`, the hand at the target), so when that is above the most
/// the criterion allows, `d(t_s) + TRACKED_AFTER_SWITCH (d(0) - d(t_s))`, no controller
/// with this reduction before the switch meets it; any controller would need
/// `d(t_s) >= (best - f d(0)) / (1 - f)`.
pub fn s4_attainability(d0: f64, ds: f64, attainable: Option<&AttainableSummary>) -> String {
    let Some(a) = attainable else {
        return "attainable optimum not measured".into();
    };
    let Some(best) = a.best_at_end else {
        return "no posture holds the hand at the target: not attainable".into();
    };
    let f = TRACKED_AFTER_SWITCH;
    let allowed = ds + f * (d0 - ds);
    let bound = a.bound_at_end;
    if best > allowed {
        let needed = (best - f * d0) / (1.0 - f);
        format!(
            "not attainable for this task and profile: best posture at the target d = {best:.3} \
             (fixed-column bound {bound:.3}), above the {allowed:.3} the criterion allows; \
             d(0) {d0:.3}; a controller would need d(t_s) >= {needed:.3}"
        )
    } else {
        format!(
            "attainable: best posture at the target d = {best:.3} (fixed-column bound \
             {bound:.3}) within the {allowed:.3} the criterion allows; d(0) {d0:.3}"
        )
    }
}

/// Claim S4 (`id`) on the trace of a switching run with the hand's target (`statement`
/// names the variant), its figures and whether the optimum makes it attainable.
pub fn s4_claim(
    id: &'static str,
    statement: &'static str,
    trace: &Trace,
    switch_time: f64,
    attainable: Option<&AttainableSummary>,
) -> Result<Claim, ClaimError> {
    let t = trace.times();
    let d = column(trace, "manip_dist", id)?;
    let p = column(trace, "pos_err", id)?;
    let (d0, ds) = (d[0], value_at(t, d, switch_time));
    let p_end = *p.last().expect("rows");
    let d_end = *d.last().expect("rows");
    let (d_max_after, _) = after(t, d, switch_time);
    let lost = lost_share(d0, ds, d_max_after);
    Ok(Claim {
        id,
        source: "sec. V (method.md 7)",
        statement,
        criterion: format!(
            "at most {:.0} % of the reduction of d obtained before the switch is lost after \
             it: (max_(t >= t_s) d - d(t_s)) / (d(0) - d(t_s)) <= {TRACKED_AFTER_SWITCH}, the \
             target reached",
            TRACKED_AFTER_SWITCH * 100.0
        ),
        measured: format!(
            "d: {d0:.3} at 0 s, {ds:.3} at the switch, max {d_max_after:.3} after it, \
             {d_end:.3} at the end: {:.0} % lost; {}",
            100.0 * lost,
            s4_attainability(d0, ds, attainable)
        ),
        holds: lost <= TRACKED_AFTER_SWITCH && p_end < REACHED,
        section: Section::SmTransfer,
    })
}

/// The claims of the SM transfer (paper sec. V, method.md section 7) on the switching run.
pub fn sm_claims(run: &SmRun<'_>) -> Result<Vec<Claim>, ClaimError> {
    let source = "sec. V (method.md 7)";
    let t = run.trace.times();
    let d = column(run.trace, "manip_dist", "S1")?;
    let p = column(run.trace, "pos_err", "S2")?;
    let ts = run.switch_time;
    let (d0, ds) = (d[0], value_at(t, d, ts));
    let (p0, ps) = (p[0], value_at(t, p, ts));
    let p_end = *p.last().expect("rows");
    let q = column(run.trace, run.torso_column, "S5")?;
    let turn = q.last().expect("rows") - q[0];
    let (yaw0, yaw1) = run.forearm_yaw;
    let deg = |x: f64| x.to_degrees();
    Ok(vec![
        Claim {
            id: "S1",
            source,
            statement: "SM: while manipulability leads, the manipulability error decreases",
            criterion: "d(t_s) < d(0)".into(),
            measured: format!("d: {d0:.3} at 0 s, {ds:.3} at the switch ({ts} s)"),
            holds: ds < d0,
            section: Section::SmTransfer,
        },
        Claim {
            id: "S2",
            source,
            statement: "SM: while manipulability leads, the position error grows a little",
            criterion: format!("0 <= pos_err(t_s) - pos_err(0) <= {A_LITTLE} pos_err(0)"),
            measured: format!(
                "pos_err: {p0:.3} m at 0 s, {ps:.3} m at the switch ({:+.1} %)",
                100.0 * (ps - p0) / p0
            ),
            holds: ps >= p0 && ps - p0 <= A_LITTLE * p0,
            section: Section::SmTransfer,
        },
        Claim {
            id: "S3",
            source,
            statement: "SM: after the switch the position error decreases (the hand reaches \
                        the target)",
            criterion: format!("final pos_err < {} cm", REACHED * 100.0),
            measured: format!("pos_err {ps:.3} m at the switch, {p_end:.4} m at the end"),
            holds: p_end < REACHED,
            section: Section::SmTransfer,
        },
        s4_claim(
            "S4",
            "SM: after the switch the robot reaches the target \"while still tracking the \
             desired manipulability accurately\"",
            run.trace,
            ts,
            run.attainable,
        )?,
        Claim {
            id: "S5",
            source,
            statement: "SM: the robot turns its torso instead of only stretching its arm",
            criterion: format!("|torso yaw change| >= {:.0} deg", deg(TORSO_TURN)),
            measured: format!("torso yaw changes by {:+.1} deg", deg(turn)),
            holds: turn.abs() >= TORSO_TURN,
            section: Section::SmTransfer,
        },
        Claim {
            id: "S6",
            source,
            statement: "SM: the (right) hand ends oriented outwards",
            criterion: "the forearm (elbow to hand) turns toward the robot's right: its yaw in \
                        the base frame decreases"
                .into(),
            measured: format!(
                "forearm yaw {:+.1} deg at the start, {:+.1} deg at the end",
                deg(yaw0),
                deg(yaw1)
            ),
            holds: yaw1 < yaw0,
            section: Section::SmTransfer,
        },
    ])
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The attainable optima of the C5 runs, when measured.
#[derive(Debug, Clone, Copy, Default)]
pub struct C5Attainable<'a> {
    /// Of the fixed-grasp run.
    pub fixed: Option<&'a AttainableSummary>,
    /// Of the relative-grasp run.
    pub relative: Option<&'a AttainableSummary>,
}

/// The claims of the C5 transfer (paper sec. V, method.md section 7): the fixed-grasp run
/// against the same run without the manipulability task (`K_M = 0`), and, when shipped,
/// the relative grasp against the fixed one (the paper's proposed remedy).
pub fn c5_claims(
    fixed: &Trace,
    untracked: &Trace,
    relative: Option<&Trace>,
    attainable: C5Attainable<'_>,
) -> Result<Vec<Claim>, ClaimError> {
    let source = "sec. V (method.md 7)";
    let d = column(fixed, "manip_dist", "C1")?;
    let u = column(untracked, "manip_dist", "C1")?;
    let (md, mu) = (mean(d), mean(u));
    let removed = 1.0 - md / mu;
    let mut claims = vec![
        Claim {
            id: "C1",
            source,
            statement: "C5: the posture adapts toward the desired ellipsoids",
            criterion: "mean d below that of the same run without the manipulability task \
                        (K_M = 0)"
                .into(),
            measured: format!("mean d {md:.3} tracked vs {mu:.3} untracked"),
            holds: md < mu,
            section: Section::C5Transfer,
        },
        Claim {
            id: "C2",
            source,
            statement: "C5: with both hands held fixed little redundancy is left, so the \
                        tracking is only partial",
            criterion: format!(
                "the manipulability task removes less than {:.0} % of the untracked mean d",
                PARTIAL * 100.0
            ),
            measured: format!(
                "{:.1} % removed; final d {:.3} (initial {:.3})",
                100.0 * removed,
                d.last().expect("rows"),
                d[0]
            ),
            holds: removed < PARTIAL,
            section: Section::C5Transfer,
        },
    ];
    if let Some(relative) = relative {
        let r = column(relative, "manip_dist", "C3")?;
        let mr = mean(r);
        let gain = 1.0 - mr / md;
        let attainable_mean = |a: Option<&AttainableSummary>| {
            a.and_then(|a| a.mean_best)
                .map_or_else(|| "not measured".to_string(), |m| format!("{m:.3}"))
        };
        claims.push(Claim {
            id: "C3",
            source,
            statement: "C5: \"this issue may be alleviated by allowing the robot to vary the \
                        positions of its end-effector while maintaining a constant distance \
                        between them\": the relative grasp lowers the mean distance",
            criterion: "mean d of the relative grasp below the fixed grasp's".into(),
            measured: format!(
                "mean d {mr:.3} relative vs {md:.3} fixed ({:.1} % lower); attainable mean over \
                 the sampled times (best posture, mantra attainable): {} relative vs {} fixed",
                100.0 * gain,
                attainable_mean(attainable.relative),
                attainable_mean(attainable.fixed),
            ),
            holds: mr < md,
            section: Section::C5Transfer,
        });
    }
    Ok(claims)
}

/// The claim behind the switching hierarchy (paper sec. V, method.md section 6.6): it
/// tracks the desired manipulability better than position first and still reaches the
/// target.
pub fn hierarchy_claims(
    manipulability_first: &Summary,
    switching: &Summary,
    position_first: &Summary,
) -> Result<Vec<Claim>, ClaimError> {
    let missing = |claim| ClaimError {
        claim,
        source: TraceError::Statistics("the summary has no error statistics".into()),
    };
    let d = |s: &Summary| s.manip_dist.ok_or_else(|| missing("R1"));
    let p = |s: &Summary| s.pos_err.ok_or_else(|| missing("R1"));
    let (dm, ds, dp) = (d(manipulability_first)?, d(switching)?, d(position_first)?);
    let (pm, ps, pp) = (p(manipulability_first)?, p(switching)?, p(position_first)?);
    Ok(vec![Claim {
        id: "R1",
        source: "sec. V, eqs. 11-12 (method.md 6.6)",
        statement: "SM: switching from manipulability first to position first tracks the \
                    desired manipulability better than position first and still reaches the \
                    target",
        criterion: format!(
            "mean d of switching below position first's, and final pos_err of switching \
             < {} cm",
            REACHED * 100.0
        ),
        measured: format!(
            "mean d {:.3} manipulability first, {:.3} switching, {:.3} position first; final \
             pos_err {:.4}, {:.4}, {:.4} m",
            dm.mean, ds.mean, dp.mean, pm.final_value, ps.final_value, pp.final_value
        ),
        holds: ds.mean < dp.mean && ps.final_value < REACHED,
        section: Section::Hierarchies,
    }])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_at_interpolates_and_clamps() {
        let t = [0.0, 1.0, 2.0];
        let v = [1.0, 3.0, 7.0];
        assert_eq!(value_at(&t, &v, -1.0), 1.0);
        assert_eq!(value_at(&t, &v, 0.5), 2.0);
        assert_eq!(value_at(&t, &v, 1.5), 5.0);
        assert_eq!(value_at(&t, &v, 9.0), 7.0);
        assert_eq!(after(&t, &v, 1.0), (7.0, 5.0));
    }

    fn attainable(best_at_end: Option<f64>) -> AttainableSummary {
        AttainableSummary {
            free_joints: vec!["j".into()],
            times: 2,
            starts: 1,
            best_at_switch: None,
            run_at_switch: None,
            bound_at_switch: None,
            best_at_end,
            run_at_end: 1.7,
            bound_at_end: 1.06,
            mean_best: best_at_end,
            mean_run: Some(1.7),
            mean_regret: best_at_end.map(|b| 1.7 - b),
            infeasible_at: Vec::new(),
        }
    }

    /// S4's attainability follows the best posture at the target: with d(0) 1.46 and
    /// d(t_s) 0.30 the criterion allows 0.88 at most; a best of 1.406 is above it (a
    /// controller would need d(t_s) >= 2 * 1.406 - 1.46 = 1.352), one of 0.65 within it.
    #[test]
    fn s4_is_attainable_exactly_when_the_best_posture_is_within_the_allowed_distance() {
        let above = s4_attainability(1.46, 0.30, Some(&attainable(Some(1.406))));
        assert_eq!(
            above,
            "not attainable for this task and profile: best posture at the target d = 1.406 \
             (fixed-column bound 1.060), above the 0.880 the criterion allows; d(0) 1.460; a \
             controller would need d(t_s) >= 1.352"
        );
        let within = s4_attainability(1.46, 0.30, Some(&attainable(Some(0.65))));
        assert!(
            within.starts_with("attainable: best posture at the target d = 0.650"),
            "{within}"
        );
        let none = s4_attainability(1.46, 0.30, Some(&attainable(None)));
        assert!(none.ends_with("not attainable"), "{none}");
        assert_eq!(
            s4_attainability(1.46, 0.30, None),
            "attainable optimum not measured"
        );
    }

    #[test]
    fn lost_share_is_zero_when_kept_and_one_when_back_to_the_start() {
        assert_eq!(lost_share(1.5, 0.5, 0.5), 0.0);
        assert_eq!(lost_share(1.5, 0.5, 0.3), 0.0);
        assert!((lost_share(1.5, 0.5, 1.5) - 1.0).abs() < 1e-12);
        assert!(lost_share(1.0, 1.2, 1.3).is_infinite());
    }
}
