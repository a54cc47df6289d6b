//! `mantra reach-map` on a two-target sweep: a target within the arm's reach is reported
//! reachable and its run is judged by its balance figures; a target 1.4 m to the right of
//! the shoulder (the arm reaches 0.81 m, the torso's yaw moves the shoulder by less than
//! 0.3 m) is reported unreachable, not dropped; bad input gives the exact errors.

use crate::common::{mantra, scenarios};

fn s(p: &std::path::Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_reach_map_reports_unreachable_targets_and_the_balance_of_the_others() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("map.yaml");
    let base = scenarios().join("sm_prescrewing.yaml");
    std::fs::write(
        &sweep,
        format!(
            "base: {}\nvariants:\n  - {{control.hierarchy: position_first, control.duration: 1.0, \
             control.reach_time: 0.6}}\ngrid:\n  control.target: [[0.6, -0.25, 1.05], [0.25, -1.6, 1.1]]\n",
            base.display()
        ),
    )
    .unwrap();
    let out = dir.path().join("out");
    let (code, _, err) = mantra(&["sweep", s(&sweep), "-j", "2", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let (code, stdout, err) = mantra(&["reach-map", s(&out), "--starts", "4"]);
    assert_eq!(code, 0, "{err}");
    // Two cells, one reachable; the reachable one completed within the kinematic bounds.
    assert!(
        stdout.contains("| home | kinematic | position_first | 2 | 1 | 1 | 1 |"),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(out.join("reach_map.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2, "{csv}");
    let by_y = |y: &str| {
        rows.iter()
            .find(|r| r[5] == y)
            .unwrap_or_else(|| panic!("{csv}"))
    };
    let (near, far) = (by_y("-0.25"), by_y("-1.6"));
    assert_eq!(
        (near[7], near[8], near[13]),
        ("true", "true", "true"),
        "{csv}"
    );
    assert_eq!(far[7], "false", "{csv}");
    // The far run still completed; its hand stops short by at least the distance the arm
    // cannot cover.
    let hand: f64 = far[12].parse().unwrap();
    assert!(hand > 0.3, "{csv}");
    let svg = std::fs::read_to_string(out.join("reach_map.svg")).unwrap();
    assert!(svg.contains("home, kinematic, position_first"));
    assert!(out.join("reach_map.md").is_file());
}

#[test]
fn reach_map_of_a_folder_that_is_no_sweep_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = mantra(&["reach-map", s(dir.path())]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains(s(dir.path())), "{err}");
    let (code, _, err) = mantra(&["reach-map", s(dir.path()), "--starts", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("invalid value '0' for '--starts <STARTS>': must be at least 1"),
        "{err}"
    );
    let (code, _, err) = mantra(&["reach-map", s(dir.path()), "--shoulder-height", "nan"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains(
            "invalid value 'nan' for '--shoulder-height <SHOULDER_HEIGHT>': must be a finite number, got NaN"
        ),
        "{err}"
    );
}
