//! The paper's qualitative claims (sec. IV-C, method.md section 4) as assertions on the
//! statistics of the synthetic participant: SM (velocity, right arm, shoulder frame) and
//! C5 (force, both arms, neck frame), 15 trials, 20 samples per action, seed 541.
//!
//! This is a regression test of the synthetic participant, whose trial-to-trial variability
//! was built to show these claims: it guards them against changes of the participant, the
//! arm model and the statistics, and is no evidence for the paper's claims.

use mantra::human::Action;
use mantra::human::DemonstratedTask;
use mantra::human::analysis::{Analysis, SampleStats, analyze};
use mantra::human::synthetic::{Participant, demonstrate};
use nalgebra::Matrix3;

fn analysis(task: DemonstratedTask) -> Analysis {
    let p = Participant {
        task,
        stature: 1.75,
        trials: 15,
        seed: 541,
    };
    analyze(&demonstrate(&p, 20).unwrap()).unwrap()
}

fn eigen(m: &Matrix3<f64>) -> (f64, f64, [f64; 3], [f64; 3]) {
    let e = m.symmetric_eigen();
    let (imin, imax) = (e.eigenvalues.imin(), e.eigenvalues.imax());
    let vmin = e.eigenvectors.column(imin);
    let vmax = e.eigenvectors.column(imax);
    (
        e.eigenvalues[imin],
        e.eigenvalues[imax],
        [vmin[0], vmin[1], vmin[2]],
        [vmax[0], vmax[1], vmax[2]],
    )
}

fn mean_of(st: &[&SampleStats], f: impl Fn(&SampleStats) -> f64) -> f64 {
    st.iter().map(|s| f(s)).sum::<f64>() / st.len() as f64
}

fn spread(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

#[test]
fn sm_reaching_and_releasing_are_narrow_vertically_with_the_largest_variance() {
    let a = analysis(DemonstratedTask::SM);
    let others = [Action::Pi, Action::Ca, Action::Pl, Action::Fm, Action::Sc];
    // Vertical share of the ellipsoid, m_zz / trace, averaged along each action.
    let vertical_share = |act| mean_of(&a.action_stats(act), |s| s.mean[(2, 2)] / s.mean.trace());
    let var = |act| mean_of(&a.action_stats(act), |s| s.std_vertical);
    let peak = |act: Action| {
        a.action_stats(act)
            .iter()
            .map(|s| s.std_vertical)
            .fold(0.0, f64::max)
    };
    for act in [Action::Re, Action::Rl] {
        for o in others {
            assert!(
                vertical_share(act) < vertical_share(o),
                "{act}: vertical share {:.3} vs {o} {:.3}",
                vertical_share(act),
                vertical_share(o)
            );
            assert!(
                var(act) > var(o),
                "{act}: mean std_vertical {:.4} vs {o} {:.4}",
                var(act),
                var(o)
            );
            assert!(
                peak(act) > 1.5 * peak(o),
                "{act}: peak std_vertical {:.4} vs {o} {:.4}",
                peak(act),
                peak(o)
            );
        }
    }
    // With the arm along the body (first samples of Re, last of Rl) the shortest axis is
    // vertical and much shorter than the horizontal ones.
    let re = a.action_stats(Action::Re);
    let rl = a.action_stats(Action::Rl);
    for s in re[..3].iter().chain(rl[rl.len() - 3..].iter()) {
        let (lmin, lmax, vmin, _) = eigen(&s.mean);
        assert!(
            vmin[2].abs() > 0.9,
            "{} {}: minor axis {vmin:?}",
            s.action,
            s.sample
        );
        assert!(
            lmin / lmax < 0.1,
            "{} {}: {lmin} / {lmax}",
            s.action,
            s.sample
        );
    }
}

#[test]
fn sm_fine_manipulation_and_screwing_are_short_along_the_hand_axis() {
    let a = analysis(DemonstratedTask::SM);
    for act in [Action::Fm, Action::Sc] {
        for s in a.action_stats(act) {
            let m = &s.mean;
            let across = m[(1, 1)].min(m[(2, 2)]);
            assert!(
                m[(0, 0)] < 0.5 * across,
                "{act} {}: m_xx {} vs {across}",
                s.sample,
                m[(0, 0)]
            );
            let (_, _, vmin, _) = eigen(m);
            assert!(
                vmin[0].abs() > 0.9,
                "{act} {}: minor axis {vmin:?}",
                s.sample
            );
        }
    }
}

#[test]
fn sm_carrying_is_the_most_isotropic_action() {
    let a = analysis(DemonstratedTask::SM);
    let cond = |act| mean_of(&a.action_stats(act), |s| s.cond_mean);
    for o in Action::ALL.into_iter().filter(|&act| act != Action::Ca) {
        assert!(
            cond(Action::Ca) < 0.8 * cond(o),
            "Ca cond {:.2} vs {o} {:.2}",
            cond(Action::Ca),
            cond(o)
        );
    }
}

#[test]
fn sm_det_and_cond_change_most_during_reaching_and_releasing() {
    let a = analysis(DemonstratedTask::SM);
    let log_spread = |act, f: fn(&SampleStats) -> f64| {
        let v: Vec<f64> = a.action_stats(act).iter().map(|s| f(s).ln()).collect();
        spread(&v)
    };
    for (name, f) in [
        (
            "det",
            (|s: &SampleStats| s.det_mean) as fn(&SampleStats) -> f64,
        ),
        ("cond", |s: &SampleStats| s.cond_mean),
    ] {
        let max_other = [Action::Pi, Action::Ca, Action::Pl, Action::Fm, Action::Sc]
            .into_iter()
            .map(|o| log_spread(o, f))
            .fold(0.0, f64::max);
        for act in [Action::Re, Action::Rl] {
            assert!(
                log_spread(act, f) > 1.5 * max_other,
                "{name}: sd of ln {name} along {act} {:.3} vs at most {max_other:.3} elsewhere",
                log_spread(act, f)
            );
        }
    }
}

#[test]
fn c5_force_ellipsoid_is_vertical_while_carrying_and_nearly_isotropic_when_picking_and_placing() {
    let a = analysis(DemonstratedTask::C5);
    for s in a.action_stats(Action::Ca) {
        let (lmin, lmax, _, vmax) = eigen(&s.mean);
        assert!(vmax[2].abs() > 0.9, "Ca {}: main axis {vmax:?}", s.sample);
        assert!(lmax / lmin > 20.0, "Ca {}: cond {}", s.sample, lmax / lmin);
    }
    let pi = a.action_stats(Action::Pi);
    for s in &pi[..4] {
        let (lmin, lmax, _, _) = eigen(&s.mean);
        assert!(lmax / lmin < 4.0, "Pi {}: cond {}", s.sample, lmax / lmin);
    }
    let pl = a.action_stats(Action::Pl);
    for s in &pl[pl.len() * 4 / 10..] {
        let (lmin, lmax, _, _) = eigen(&s.mean);
        assert!(lmax / lmin < 4.0, "Pl {}: cond {}", s.sample, lmax / lmin);
    }
}
