use std::path::PathBuf;

use super::*;
use crate::control::{Composition, HierarchyKind};

/// A scenario folder with a tiny URDF that has the two hand links, its description and its
/// postures.
struct Fixture {
    dir: tempfile::TempDir,
}

const URDF: &str = r#"<robot name="tiny">
  <link name="base_link"/>
  <link name="arm1_8"/>
  <link name="arm2_8"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="arm1_8"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="base_link"/><child link="arm2_8"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>"#;

const ROBOT: &str = "postures: postures.yaml
feet: [base_link]
hands: {right: arm2_8, left: arm1_8}
arms: {right: [j2], left: [j1]}
";

const GOOD: &str = "name: test
task: sm
robot:
  urdf: tiny.urdf
control:
  hierarchy: switching
  switch_time: 1.0
  duration: 2.0
  gains:
    position: 2.0
";

impl Fixture {
    fn new() -> Fixture {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("tiny.urdf"), URDF).unwrap();
        std::fs::write(dir.path().join("robot.yaml"), ROBOT).unwrap();
        std::fs::write(dir.path().join("postures.yaml"), "home: {}\n").unwrap();
        Fixture { dir }
    }

    fn path(&self) -> PathBuf {
        self.dir.path().join("scenario.yaml")
    }

    fn load(&self, text: &str) -> Result<Scenario, ScenarioError> {
        std::fs::write(self.path(), text).unwrap();
        Scenario::load(&self.path())
    }

    fn error(&self, text: &str) -> String {
        match self.load(text) {
            Ok(_) => panic!("scenario accepted:\n{text}"),
            Err(e) => e.to_string(),
        }
    }
}

#[test]
fn a_minimal_scenario_gets_the_task_defaults() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    assert_eq!(s.hierarchy(), HierarchyKind::Switching);
    assert_eq!(s.end_effectors(), vec!["arm2_8".to_string()]);
    assert_eq!(s.actions(), vec!["Ca", "Pl", "Fm"]);
    assert_eq!(s.control.damping_threshold, 0.045);
    assert_eq!(s.control.composition, Composition::Recursive);
    assert_eq!(s.desired, Desired::Learned);
    assert_eq!(s.robot.urdf, f.dir.path().join("tiny.urdf"));
    let syn = s.demonstrations.synthetic.as_ref().unwrap();
    assert_eq!(syn.task, Some(TransferTask::Sm));
    assert!(matches!(s.target(), Target::Point(p) if p[2] == 1.15));
}

#[test]
fn the_resolved_copy_reads_back_to_the_same_scenario() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(s, again);
    // Every task default is explicit in the copy.
    let copy = s.to_yaml();
    for key in ["end_effectors", "target", "actions", "ellipsoid_joints"] {
        assert!(copy.contains(key), "{key} missing from\n{copy}");
    }
}

#[test]
fn targets_desired_sources_and_demonstration_files_parse() {
    let f = Fixture::new();
    std::fs::write(f.dir.path().join("demos.csv"), "x").unwrap();
    let s = f
        .load(&format!(
            "{GOOD}  target: [0.7, -0.2, 1.1]\ndesired:\n  constant: [[1, 0, 0], [0, 2, 0], [0, 0, 3]]\n\
             demonstrations:\n  file: demos.csv\n"
        ))
        .unwrap();
    assert_eq!(s.target(), Target::Point([0.7, -0.2, 1.1]));
    assert_eq!(
        s.desired,
        Desired::Constant([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]])
    );
    assert_eq!(
        s.demonstrations.file.as_deref(),
        Some(f.dir.path().join("demos.csv").as_path())
    );
    assert!(s.demonstrations.synthetic.is_none());
    let c5 = f
        .load(
            "name: c\ntask: c5\nrobot: {urdf: tiny.urdf}\nworld: {load: {mass: 5}}\n\
             control: {target: hold, hierarchy: position_first}\n",
        )
        .unwrap();
    assert_eq!(c5.target(), Target::Hold);
    assert_eq!(c5.end_effectors().len(), 2);
    assert_eq!(c5.world.load.as_ref().unwrap().size, [0.3, 0.3, 0.2]);
}

#[test]
fn an_unknown_key_is_named_with_its_line() {
    let f = Fixture::new();
    let msg = f.error(&format!("{GOOD}  swich_time: 2\n"));
    assert!(
        msg.starts_with(&format!("{}:11:", f.path().display())),
        "{msg}"
    );
    assert!(msg.contains("swich_time"), "{msg}");
}

#[test]
fn a_wrong_type_is_named_with_its_line_and_key() {
    let f = Fixture::new();
    let msg = f.error(&GOOD.replace("duration: 2.0", "duration: long"));
    assert!(
        msg.starts_with(&format!("{}:8:", f.path().display())),
        "{msg}"
    );
    assert!(msg.contains("key `control.duration`"), "{msg}");
}

#[test]
fn out_of_range_values_are_rejected_with_line_and_key() {
    let f = Fixture::new();
    let cases = [
        (
            GOOD.replace("duration: 2.0", "duration: -2.0"),
            8,
            "control.duration",
            "positive",
        ),
        (
            GOOD.replace("switch_time: 1.0", "switch_time: 3.0"),
            7,
            "control.switch_time",
            "[0, duration",
        ),
        (
            GOOD.replace("switch_time: 1.0", "switch_time: -0.5"),
            7,
            "control.switch_time",
            "[0, duration",
        ),
        (
            GOOD.replace("position: 2.0", "position: 150.0"),
            10,
            "control.gains.position",
            "below 1",
        ),
        (
            format!("{GOOD}learning:\n  states: 0\n"),
            12,
            "learning.states",
            "at least 1",
        ),
        (
            format!("{GOOD}  end_effectors: [arm2_9]\n"),
            11,
            "control.end_effectors.0",
            "not in the URDF",
        ),
        (
            format!("{GOOD}demonstrations:\n  actions: [Ca, Xx]\n"),
            12,
            "demonstrations.actions.1",
            "not an action",
        ),
        (
            format!("{GOOD}demonstrations:\n  actions: [Fm, Ca]\n"),
            12,
            "demonstrations.actions.1",
            "task's order",
        ),
        (
            format!("{GOOD}physics:\n  step: 0.003\n"),
            12,
            "physics.step",
            "whole multiple",
        ),
        (
            format!("{GOOD}physics:\n  pgs_iterations: 0\n"),
            12,
            "physics.pgs_iterations",
            "at least 1",
        ),
        (
            format!("{GOOD}physics:\n  motor_gains: {{stiffness: 0}}\n"),
            12,
            "physics.motor_gains.stiffness",
            "positive number, got 0",
        ),
        (
            format!("{GOOD}physics:\n  motor_gains: {{stiffness: 4.0e4, damping: -1}}\n"),
            12,
            "physics.motor_gains.damping",
            "zero or positive, got -1",
        ),
        (
            format!("{GOOD}physics:\n  motor_gains: {{stiffness: 1e300}}\n"),
            12,
            "physics.motor_gains.stiffness",
            "at most 1e12",
        ),
        (
            format!("{GOOD}desired:\n  constant: [[1, 0, 0], [0, -2, 0], [0, 0, 3]]\n"),
            12,
            "desired.constant",
            "positive definite",
        ),
        (
            format!("{GOOD}desired:\n  profile: none.csv\n"),
            12,
            "desired.profile",
            "does not exist",
        ),
    ];
    for (text, line, key, what) in cases {
        let msg = f.error(&text);
        let want = format!("{}:{line}: key `{key}`:", f.path().display());
        assert!(msg.starts_with(&want), "want {want}, got {msg}");
        assert!(msg.contains(what), "want {what} in {msg}");
    }
}

#[test]
fn consistency_errors_name_their_key() {
    let f = Fixture::new();
    let c5 = "name: c\ntask: c5\nrobot: {urdf: tiny.urdf}\n";
    assert!(f.error(c5).contains("key `world.load`"));
    let c5_point = format!("{c5}world: {{load: {{mass: 5}}}}\ncontrol: {{target: [1, 0, 1]}}\n");
    assert!(f.error(&c5_point).contains("must be `hold`"));
    let missing_urdf = GOOD.replace("tiny.urdf", "nothing.urdf");
    let msg = f.error(&missing_urdf);
    assert!(msg.contains(":4: key `robot.urdf`: file"), "{msg}");
    let bad_mass = format!("{c5}world: {{load: {{mass: -5}}}}\n");
    assert!(f.error(&bad_mass).contains("key `world.load.mass`"));
    for gravity in ["[0, 0, -1000]", "[0, 0, 9.81]"] {
        let msg = f.error(&format!("{GOOD}world: {{gravity: {gravity}}}\n"));
        assert!(
            msg.contains("key `world.gravity`")
                && msg.contains("is not a gravity the robot can stand in: give at most 100 m/s^2"),
            "{msg}"
        );
    }
    let zero_g = format!("{GOOD}world: {{gravity: [0, 0, 0]}}\n");
    std::fs::write(f.path(), &zero_g).unwrap();
    assert!(
        Scenario::load(&f.path()).is_ok(),
        "zero gravity is a valid experiment"
    );
    let no_task = "name: x\n";
    assert!(f.error(no_task).contains("task"));
    let bad_task = "name: x\ntask: sh\nrobot: {urdf: tiny.urdf}\n";
    let msg = f.error(bad_task);
    assert!(msg.contains(":2:") && msg.contains("key `task`"), "{msg}");
}

#[test]
fn set_key_edits_known_keys_and_refuses_others() {
    let f = Fixture::new();
    std::fs::write(f.path(), GOOD).unwrap();
    let mut value = load_value(&f.path()).unwrap();
    set_key(&mut value, "control.switch_time", serde_json::json!(0.5)).unwrap();
    set_key(
        &mut value,
        "control.gains.manipulability",
        serde_json::json!(7),
    )
    .unwrap();
    set_key(&mut value, "learning.states", serde_json::json!(3)).unwrap();
    set_key(
        &mut value,
        "control.hierarchy",
        serde_json::json!("position_first"),
    )
    .unwrap();
    let s = Scenario::from_value(value.clone(), &f.path()).unwrap();
    assert_eq!(s.control.switch_time, 0.5);
    assert_eq!(s.control.gains.manipulability, 7.0);
    assert_eq!(s.control.gains.position, 2.0);
    assert_eq!(s.learning.states, 3);
    assert_eq!(s.hierarchy(), HierarchyKind::PositionFirst);

    let before = value.clone();
    let err = set_key(
        &mut value,
        "control.gains.manipulabilty",
        serde_json::json!(1),
    )
    .unwrap_err();
    assert!(err.to_string().contains("manipulabilty"), "{err}");
    let err = set_key(&mut value, "control.duration", serde_json::json!("long")).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("scenario key `control.duration`:"),
        "{err}"
    );
    let err = set_key(&mut value, "control.duration.x", serde_json::json!(1)).unwrap_err();
    assert!(err.to_string().contains("not a section"), "{err}");
    assert!(set_key(&mut value, "control..x", serde_json::json!(1)).is_err());
    assert_eq!(value, before);

    // Range checks happen when the value becomes a scenario.
    set_key(&mut value, "control.switch_time", serde_json::json!(9.0)).unwrap();
    let err = Scenario::from_value(value, &f.path()).unwrap_err();
    assert!(
        err.to_string().contains("key `control.switch_time`"),
        "{err}"
    );
}

#[test]
fn the_shipped_scenarios_are_valid() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    for (file, task, hierarchy) in [
        (
            "sm_prescrewing.yaml",
            TransferTask::Sm,
            HierarchyKind::Switching,
        ),
        (
            "sm_position_first.yaml",
            TransferTask::Sm,
            HierarchyKind::PositionFirst,
        ),
        (
            "sm_manipulability_first.yaml",
            TransferTask::Sm,
            HierarchyKind::ManipulabilityFirst,
        ),
        (
            "c5_carrying.yaml",
            TransferTask::C5,
            HierarchyKind::PositionFirst,
        ),
    ] {
        let s = Scenario::load(&dir.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((s.task, s.hierarchy()), (task, hierarchy), "{file}");
    }
    let sm = Scenario::load(&dir.join("sm_prescrewing.yaml")).unwrap();
    assert_eq!(sm.control.switch_time, 1.0);
    assert!(matches!(sm.target(), Target::Point(p) if p[2] == 1.15 && p[0] > 0.3));
    let c5 = Scenario::load(&dir.join("c5_carrying.yaml")).unwrap();
    assert_eq!(c5.world.load.as_ref().map(|l| l.mass), Some(5.0));
    assert_eq!(c5.target(), Target::Hold);
}

#[test]
fn non_finite_numbers_are_refused_with_their_line_and_keep_every_other_line() {
    let f = Fixture::new();
    let file = f.path().display().to_string();
    // A `.nan` is refused with the line of its key.
    let err = f.error(&GOOD.replace("position: 2.0", "position: .nan"));
    assert_eq!(
        err,
        format!("{file}:10: key `control.gains.position`: must be a finite number, got .nan")
    );
    // Variant: an infinity inside a list, reported at its element.
    let err = f.error(&format!("{GOOD}  target: [0.5, -.inf, 1.0]\n"));
    assert_eq!(
        err,
        format!("{file}:11: key `control.target.1`: must be a finite number, got -.inf")
    );
    assert!(
        load_value(&f.path())
            .unwrap_err()
            .to_string()
            .contains(":11: key `control.target.1`")
    );
}

#[test]
fn set_overrides_keep_the_file_lines_and_name_themselves() {
    let f = Fixture::new();
    let file = f.path().display().to_string();
    let load = |text: &str, sets: &[&str]| {
        std::fs::write(f.path(), text).unwrap();
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::load_with_overrides(&f.path(), &sets)
            .unwrap_err()
            .to_string()
    };
    // A `--set` keeps the file's line numbers of the other keys.
    let err = load(
        &GOOD.replace("duration: 2.0", "duration: -2.0"),
        &["learning.states=3"],
    );
    assert_eq!(
        err,
        format!("{file}:8: key `control.duration`: must be a positive number, got -2")
    );
    // Variant: the bad value came from `--set`, which the error names instead of a line.
    let err = load(GOOD, &["learning.states=3", "learning.states=0"]);
    assert_eq!(
        err,
        format!(
            "{file}: key `learning.states` (from `--set learning.states=0`): must be at least 1"
        )
    );
    let err = load(GOOD, &["control.gains.com=-1"]);
    assert_eq!(
        err,
        format!(
            "{file}: key `control.gains.com` (from `--set control.gains.com=-1`): must be zero or positive, got -1"
        )
    );
    // A schema error of the file itself keeps its line under `--set`.
    let err = load(
        &GOOD.replace("duration: 2.0", "duratoin: 2.0"),
        &["learning.states=3"],
    );
    assert!(err.starts_with(&format!("{file}:8:")), "{err}");
    // `.nan` given to `--set` is a non-finite number, not "not YAML".
    let err = load(GOOD, &["control.duration=.nan"]);
    assert_eq!(
        err,
        format!(
            "{file}: --set `control.duration=.nan`: key `control.duration`: must be a finite number, got .nan"
        )
    );
    let err = load(GOOD, &["control.duration"]);
    assert_eq!(
        err,
        format!(
            "{file}: --set `control.duration`: expected KEY=VALUE, for example `control.duration=2.0`"
        )
    );
    let s =
        Scenario::load_with_overrides(&f.path(), &["control.duration=2.5".to_string()]).unwrap();
    assert_eq!(s.control.duration, 2.5);
}

#[test]
fn the_control_step_count_is_capped_by_a_key_that_raises_it() {
    let f = Fixture::new();
    let file = f.path().display().to_string();
    // A duration beyond `control.max_steps` is refused.
    let err = f.error(&GOOD.replace("duration: 2.0", "duration: 1e9"));
    assert_eq!(
        err,
        format!(
            "{file}:8: key `control.duration`: 1000000000 s at a control period of 0.01 s is \
             100000000000 control steps, more than `control.max_steps` = 100000 (memory and \
             time grow with the steps): shorten the run, or raise `control.max_steps` if the \
             machine can hold it"
        )
    );
    // Variant: just above the default fails, and raising the cap accepts it.
    let long = GOOD.replace("duration: 2.0", "duration: 1000.01");
    assert!(f.error(&long).contains("100001 control steps"));
    let raised = long.replace("control:\n", "control:\n  max_steps: 100001\n");
    assert_eq!(f.load(&raised).unwrap().control.max_steps, 100_001);
    assert!(
        f.error(&GOOD.replace("control:\n", "control:\n  max_steps: 0\n"))
            .contains(":6: key `control.max_steps`: must be at least 1")
    );
}

#[test]
fn a_relative_grasp_needs_a_load_and_a_positive_bound() {
    let f = Fixture::new();
    let sm = GOOD.replace("  duration: 2.0\n", "  duration: 2.0\n  grasp: relative\n");
    let e = f.error(&sm);
    assert!(
        e.contains("control.grasp") && e.contains("world.load"),
        "{e}"
    );
    let c5 = "name: c5
task: c5
robot:
  urdf: tiny.urdf
world:
  load: {mass: 5.0}
control:
  grasp: relative
  grasp_bound: 0.0
";
    let e = f.error(c5);
    assert!(e.contains("control.grasp_bound") && e.contains(":9"), "{e}");
    let s = f
        .load(&c5.replace("grasp_bound: 0.0", "grasp_bound: 0.02"))
        .unwrap();
    assert_eq!(s.control.grasp, GraspMode::Relative);
    assert_eq!(s.control.grasp_rotation_bound, 0.3);
    assert_eq!(f.load(GOOD).unwrap().control.grasp, GraspMode::Fixed);
}

#[test]
fn motor_gains_default_to_the_simulator_and_to_critical_damping() {
    let f = Fixture::new();
    let gains = |text: &str| {
        f.load(&format!("{GOOD}{text}"))
            .unwrap()
            .physics
            .motor_gains
    };
    assert_eq!(gains(""), None);
    let only_stiffness = gains("physics:\n  motor_gains: {stiffness: 4.0e4}\n").unwrap();
    assert_eq!(only_stiffness.gains().stiffness, 4.0e4);
    assert_eq!(only_stiffness.gains().damping, 400.0);
    let both = gains("physics:\n  motor_gains: {stiffness: 4.0e4, damping: 100}\n").unwrap();
    assert_eq!(both.gains().damping, 100.0);
    let neither = gains("physics:\n  motor_gains: {}\n").unwrap();
    assert_eq!(neither.gains(), crate::sim::MotorGains::default());
    let msg = f.error(&format!("{GOOD}physics:\n  motor_gains: {{stiffnes: 1}}\n"));
    assert!(msg.contains("stiffnes"), "{msg}");
}

#[test]
fn the_multibody_split_defaults_to_whole_and_an_unknown_one_is_named() {
    use crate::sim::MultibodySplit;
    let f = Fixture::new();
    let split = |text: &str| {
        f.load(&format!("{GOOD}{text}"))
            .unwrap()
            .physics
            .multibody_split
    };
    assert_eq!(split(""), MultibodySplit::Whole);
    let legs = "physics:\n  actuation: motors\n  multibody_split: legs\n";
    assert_eq!(split(legs), MultibodySplit::Legs);
    let msg = f.error(&format!("{GOOD}physics:\n  multibody_split: arms\n"));
    let want = format!("{}:12:", f.path().display());
    assert!(msg.starts_with(&want), "want {want}, got {msg}");
    assert!(msg.contains("key `physics.multibody_split`:"), "{msg}");
    assert!(msg.contains("expected `whole` or `legs`"), "{msg}");
}

#[test]
fn task_damping_replaces_the_threshold_of_its_task_only() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    assert_eq!(
        s.control.damping_thresholds(),
        crate::control::DampingThresholds::uniform(0.045)
    );
    let text = format!("{GOOD}  task_damping:\n    manipulability: 0.1\n");
    let s = f.load(&text).unwrap();
    let t = s.control.damping_thresholds();
    assert_eq!(
        (t.balance, t.position, t.manipulability),
        (0.045, 0.045, 0.1)
    );
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(again.control.damping_thresholds(), t);
    let bad = format!("{GOOD}  task_damping:\n    balance: 0\n");
    assert!(
        f.error(&bad)
            .ends_with("key `control.task_damping.balance`: must be a positive number, got 0"),
        "{}",
        f.error(&bad)
    );
    let unknown = format!("{GOOD}  task_damping:\n    feet: 0.1\n");
    assert!(
        f.error(&unknown).contains("unknown field `feet`"),
        "{}",
        f.error(&unknown)
    );
}

#[test]
fn the_oscillation_guard_reads_its_settings_and_refuses_bad_ones() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    assert_eq!(
        s.control.oscillation_guard,
        crate::control::OscillationSettings::default()
    );
    let text = format!("{GOOD}  oscillation_guard:\n    enabled: false\n    release: 0.5\n");
    let s = f.load(&text).unwrap();
    let g = s.control.oscillation_guard;
    assert_eq!((g.enabled, g.release, g.count), (false, 0.5, 1));
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(again.control.oscillation_guard, g);
    for (yaml, want) in [
        (
            "    count: 0\n",
            "key `control.oscillation_guard.count`: must be at least 1",
        ),
        (
            "    release: -1\n",
            "key `control.oscillation_guard.release`: must be a finite number >= 0, got -1",
        ),
        (
            "    damping: 0\n",
            "key `control.oscillation_guard.damping`: must be a positive number, got 0",
        ),
    ] {
        let bad = format!("{GOOD}  oscillation_guard:\n{yaml}");
        assert!(f.error(&bad).ends_with(want), "{}", f.error(&bad));
    }
}

#[test]
fn the_time_scaling_reads_its_settings_and_refuses_bad_ones() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    assert_eq!(
        s.control.time_scaling,
        crate::control::TimeScalingSettings::default()
    );
    let text = format!("{GOOD}  time_scaling:\n    share: 0.5\n");
    let s = f.load(&text).unwrap();
    let t = s.control.time_scaling;
    assert_eq!((t.enabled, t.share, t.recovery), (true, 0.5, 0.2));
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(again.control.time_scaling, t);
    for (yaml, want) in [
        (
            "    share: 1.5\n",
            "key `control.time_scaling.share`: must be at most 1 (a share of the velocity limits), got 1.5",
        ),
        (
            "    share: 0\n",
            "key `control.time_scaling.share`: must be a positive number, got 0",
        ),
        (
            "    recovery: .nan\n",
            "key `control.time_scaling.recovery`: must be a finite number, got .nan",
        ),
    ] {
        let bad = format!("{GOOD}  time_scaling:\n{yaml}");
        assert!(f.error(&bad).ends_with(want), "{}", f.error(&bad));
    }
    assert!(
        f.error(&format!("{GOOD}  time_scaling:\n    rate: 1\n"))
            .contains("rate"),
        "an unknown key is named"
    );
}

#[test]
fn the_error_clamp_reads_its_distance_and_refuses_a_bad_one() {
    let f = Fixture::new();
    assert_eq!(
        f.load(GOOD).unwrap().control.manipulability_error_clamp,
        1.8
    );
    let s = f
        .load(&format!("{GOOD}  manipulability_error_clamp: 2.5\n"))
        .unwrap();
    assert_eq!(s.control.manipulability_error_clamp, 2.5);
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(again.control.manipulability_error_clamp, 2.5);
    let key = "key `control.manipulability_error_clamp`";
    for (value, want) in [
        ("0", format!("{key}: must be a positive number, got 0")),
        ("-1", format!("{key}: must be a positive number, got -1")),
        (".nan", format!("{key}: must be a finite number, got .nan")),
    ] {
        let bad = format!("{GOOD}  manipulability_error_clamp: {value}\n");
        assert!(f.error(&bad).ends_with(&want), "{}", f.error(&bad));
    }
}

#[test]
fn the_manipulability_yield_reads_its_settings_and_refuses_bad_ones() {
    let f = Fixture::new();
    let s = f.load(GOOD).unwrap();
    assert_eq!(
        s.control.manipulability_yield,
        crate::control::YieldSettings::default()
    );
    let text = format!("{GOOD}  manipulability_yield:\n    enabled: false\n    tolerance: 0.001\n");
    let s = f.load(&text).unwrap();
    let y = s.control.manipulability_yield;
    assert_eq!((y.enabled, y.tolerance, y.recovery), (false, 0.001, 0.2));
    let again = Scenario::from_yaml(&s.to_yaml(), &f.path()).unwrap();
    assert_eq!(again.control.manipulability_yield, y);
    for (yaml, want) in [
        (
            "    tolerance: -1\n",
            "key `control.manipulability_yield.tolerance`: must be a positive number, got -1",
        ),
        (
            "    recovery: 0\n",
            "key `control.manipulability_yield.recovery`: must be a positive number, got 0",
        ),
    ] {
        let bad = format!("{GOOD}  manipulability_yield:\n{yaml}");
        assert!(f.error(&bad).ends_with(want), "{}", f.error(&bad));
    }
    assert!(
        f.error(&format!("{GOOD}  manipulability_yield:\n    share: 1\n"))
            .contains("share"),
        "an unknown key is named"
    );
}
