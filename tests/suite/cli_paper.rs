//! `mantra paper` on its shortened setting (`--quick`): the index shows every item and
//! every file it links exists; the claims' verdicts follow from the runs (recomputed from
//! the written traces, and flipped by changing a trace).

use std::path::{Path, PathBuf};
use std::process::Command;

use mantra::paper::claims::{self, SmRun};
use mantra::paper::sm_posture::SmJoints;
use mantra::scenario::Scenario;
use mantra::trace::Trace;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The targets of the Markdown links and images of `text`: `](TARGET)`.
fn links(text: &str) -> Vec<String> {
    text.split("](")
        .skip(1)
        .filter_map(|rest| rest.split_once(')').map(|(target, _)| target.to_string()))
        .collect()
}

/// A copy of `trace` with `column` replaced by `f(t, old value)`.
fn with_column(trace: &Trace, column: &str, f: impl Fn(f64, f64) -> f64) -> Trace {
    let text = trace.to_csv_string();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let names: Vec<&str> = header.split(',').collect();
    let k = names.iter().position(|n| *n == column).unwrap();
    let mut out = format!("{header}\n");
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(String::from).collect();
        let t: f64 = cells[0].parse().unwrap();
        let v: f64 = cells[k].parse().unwrap();
        cells[k] = f(t, v).to_string();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    Trace::from_csv_str(&out, Path::new("modified.csv")).unwrap()
}

fn claim<'a>(all: &'a [claims::Claim], id: &str) -> &'a claims::Claim {
    all.iter().find(|c| c.id == id).unwrap()
}

/// Claims S5 and S6 measure Centauro's torso yaw and its forearm from the right elbow to
/// the right hand: joints and link that `robot.yaml` names, not the paper's code.
#[test]
fn the_sm_claims_take_the_torso_and_the_elbow_from_the_robot_description() {
    let s = Scenario::load(&root().join("scenarios/sm_prescrewing.yaml")).unwrap();
    let joints = SmJoints::of(&s).unwrap();
    assert_eq!(
        (
            joints.torso.as_str(),
            joints.elbow.as_str(),
            joints.hand.as_str()
        ),
        ("torso_yaw", "j_arm2_4", "arm2_8")
    );
    assert_eq!(joints.torso_column(), "q_torso_yaw");
}

#[test]
#[ignore = "study"]
fn paper_quick_indexes_every_item_and_its_verdicts_follow_from_the_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let o = Command::new(env!("CARGO_BIN_EXE_mantra"))
        .args(["paper", "--quick", "-j", "2", "--repo"])
        .arg(root())
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let index = std::fs::read_to_string(out.join("index.md")).unwrap();
    assert!(index.contains("**Shortened setting**"), "{index}");
    assert!(index.contains("synthetic participant"));
    assert!(
        index.contains("15 trials"),
        "figures 4/5 must use 15 trials"
    );

    // Every item, and every file the index links, is there.
    let mut want = vec![
        "human/figure4_sm.svg".to_string(),
        "human/figure5_c5.svg".to_string(),
        "runs/sm_prescrewing/figure6.svg".to_string(),
        "runs/c5_carrying/figure6.svg".to_string(),
        "hierarchies/comparison.svg".to_string(),
        "sweeps/switch_time/comparison.svg".to_string(),
        "sweeps/sm_after_switch/comparison.svg".to_string(),
        "sweeps/sm_after_switch/after_switch.md".to_string(),
        "claims.csv".to_string(),
    ];
    if root().join("scenarios/c5_carrying_relative.yaml").is_file() {
        want.push("runs/c5_carrying_relative/figure6.svg".into());
    } else {
        assert!(index.contains("`scenarios/c5_carrying_relative.yaml` is not in this repository"));
    }
    let linked = links(&index);
    for w in &want {
        assert!(linked.contains(w), "index.md does not link {w}");
    }
    for l in &linked {
        assert!(
            out.join(l).is_file(),
            "index.md links {l}, which is missing"
        );
    }
    // The sweeps hold every run.
    for (sweep, runs) in [("switch_time", 10), ("sm_after_switch", 17)] {
        let summary =
            std::fs::read_to_string(out.join("sweeps").join(sweep).join("summary.csv")).unwrap();
        assert_eq!(summary.lines().count(), runs + 1, "{sweep}: {summary}");
        assert!(!summary.contains(",failed,"), "{sweep}: {summary}");
    }
    // Every claim of claims.csv is in the index with the same verdict, and the command
    // printed it.
    let csv = std::fs::read_to_string(out.join("claims.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(csv.as_bytes());
    let mut ids = Vec::new();
    for record in reader.records() {
        let r = record.unwrap();
        let (id, measured, holds) = (&r[0], &r[5], &r[6]);
        let row = index
            .lines()
            .find(|l| l.starts_with(&format!("| {id} |")))
            .unwrap_or_else(|| panic!("claim {id} not in the index"));
        assert!(row.ends_with(&format!("| **{holds}** |")), "{row}");
        assert!(stdout.contains(measured), "{id}: {measured} not printed");
        ids.push(id.to_string());
    }
    for id in ["H1", "H6", "S1", "S4", "S6", "C1", "C2", "R1"] {
        assert!(ids.iter().any(|i| i == id), "claim {id} missing: {ids:?}");
    }

    // S1 and S4 recomputed from the written trace: d at 0 and at the switch (0.2 s with
    // the shortened setting) and the largest d after it.
    let trace = Trace::read_csv(&out.join("runs/sm_prescrewing/trace.csv")).unwrap();
    let t = trace.times().to_vec();
    let d = trace.numbers("manip_dist").unwrap().to_vec();
    let switch_time = 0.2;
    let k = t.iter().position(|&x| x >= switch_time - 1e-9).unwrap();
    assert!((t[k] - switch_time).abs() < 1e-9, "a row at the switch");
    let max_after = d[k..].iter().copied().fold(f64::MIN, f64::max);
    let row_of = |id: &str| {
        index
            .lines()
            .find(|l| l.starts_with(&format!("| {id} |")))
            .unwrap()
            .to_string()
    };
    assert!(
        row_of("S1").contains(&format!("{:.3} at 0 s, {:.3} at the switch", d[0], d[k])),
        "{}",
        row_of("S1")
    );
    assert!(row_of("S4").contains(&format!("max {max_after:.3} after it")));
    let s1_holds = d[k] < d[0];
    assert!(row_of("S1").ends_with(&format!("**{}** |", if s1_holds { "yes" } else { "no" })));

    // The verdicts follow the trace: flatten d after the switch at its value there (S4
    // holds if the hand reached the target), raise it above d(0) before the switch (S1
    // fails).
    let run = |trace: &Trace| {
        claims::sm_claims(&SmRun {
            trace,
            switch_time,
            torso_column: "q_torso_yaw",
            forearm_yaw: (0.0, -0.1),
            attainable: None,
        })
        .unwrap()
    };
    let p_end = *trace.numbers("pos_err").unwrap().last().unwrap();
    let flat = with_column(&trace, "manip_dist", |t, v| {
        if t >= switch_time - 1e-9 { d[k] } else { v }
    });
    let flat = with_column(&flat, "pos_err", |_, v| v.min(0.01));
    assert!(
        claim(&run(&flat), "S4").holds,
        "{:?}",
        claim(&run(&flat), "S4")
    );
    let climbing = with_column(&flat, "manip_dist", |t, v| {
        if t >= switch_time - 1e-9 { v + d[0] } else { v }
    });
    assert!(!claim(&run(&climbing), "S4").holds);
    let worse = with_column(&trace, "manip_dist", |t, v| {
        if t > 0.0 && t <= switch_time + 1e-9 {
            2.0 * d[0]
        } else {
            v
        }
    });
    assert!(!claim(&run(&worse), "S1").holds);
    assert_eq!(claim(&run(&trace), "S3").holds, p_end < claims::REACHED);

    // C5: the remedy claim compares the relative grasp with the fixed one.
    let fixed = Trace::read_csv(&out.join("runs/c5_carrying/trace.csv")).unwrap();
    let untracked = Trace::read_csv(&out.join("runs/c5_carrying_untracked/trace.csv")).unwrap();
    let same = claims::c5_claims(&fixed, &untracked, Some(&fixed), Default::default()).unwrap();
    assert!(!claim(&same, "C3").holds);
    let halved = with_column(&fixed, "manip_dist", |_, v| 0.5 * v);
    let better = claims::c5_claims(&fixed, &untracked, Some(&halved), Default::default()).unwrap();
    assert!(claim(&better, "C3").holds, "{:?}", claim(&better, "C3"));
    // Untracked against itself: the posture does not adapt.
    let none = claims::c5_claims(&untracked, &untracked, None, Default::default()).unwrap();
    assert!(!claim(&none, "C1").holds);
    assert!(none.iter().all(|c| c.id != "C3"));
}
