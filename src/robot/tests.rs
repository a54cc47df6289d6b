use super::*;

const URDF: &str = r#"<robot name="tiny">
  <link name="base"/>
  <link name="foot"/>
  <link name="hand"/>
  <joint name="leg" type="revolute">
    <parent link="base"/><child link="foot"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="base"/><child link="hand"/>
  </joint>
</robot>"#;

/// A robot folder with the tiny URDF, a postures file and the description `yaml`.
fn folder(yaml: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tiny.urdf"), URDF).unwrap();
    std::fs::write(dir.path().join("postures.yaml"), "home: {}\n").unwrap();
    std::fs::write(dir.path().join(DESCRIPTION_FILE), yaml).unwrap();
    let urdf = dir.path().join("tiny.urdf");
    (dir, urdf)
}

fn error(yaml: &str) -> String {
    let (dir, urdf) = folder(yaml);
    let msg = RobotDescription::beside(&urdf).unwrap_err().to_string();
    msg.replace(&dir.path().display().to_string(), "DIR")
}

#[test]
fn a_description_reads_with_its_sides_and_groups() {
    let (dir, urdf) =
        folder("postures: postures.yaml\nfeet: [foot]\nhands: {right: hand}\nlegs: [leg]\n");
    let robot = RobotDescription::beside(&urdf).unwrap();
    assert_eq!(robot.postures, dir.path().join("postures.yaml"));
    assert_eq!(robot.hand(Side::Right), Some("hand"));
    assert_eq!(robot.hand(Side::Left), None);
    assert_eq!(robot.side_of("hand"), Some(Side::Right));
    assert_eq!(robot.side_of("foot"), None);
    assert!(robot.in_group(JointGroup::Legs, "leg"));
    assert!(!robot.in_group(JointGroup::Torso, "leg"));
    assert!(robot.in_group(JointGroup::All, "leg"));
}

#[test]
fn steering_names_one_free_leg_joint_per_foot() {
    let (_dir, urdf) =
        folder("postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\nsteering: [leg]\n");
    assert_eq!(RobotDescription::beside(&urdf).unwrap().steering, ["leg"]);
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\nsteering: [leg, leg]\n"),
        "DIR/robot.yaml:4: key `steering`: name one joint per foot: 1 foot links, got 2 joints"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\ntorso: [leg]\nsteering: [leg]\n"),
        "DIR/robot.yaml:4: key `steering[0]`: steering joint `leg` is not in `legs`"
    );
    assert_eq!(
        error(
            "postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\nfrozen_joints: [leg]\nsteering: [leg]\n"
        ),
        "DIR/robot.yaml:5: key `steering[0]`: steering joint `leg` is frozen (`frozen_joints`)"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\nsteering: [knee]\n"),
        "DIR/robot.yaml:4: key `steering[0]`: the URDF DIR/tiny.urdf has no joint `knee`"
    );
}

#[test]
fn errors_name_the_file_the_key_and_the_line() {
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nhands: {right: palm}\n"),
        "DIR/robot.yaml:3: key `hands.right`: the URDF DIR/tiny.urdf has no link `palm`"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nlegs:\n  - leg\n  - knee\n"),
        "DIR/robot.yaml:5: key `legs[1]`: the URDF DIR/tiny.urdf has no joint `knee`"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\ntorso: [wrist]\n"),
        "DIR/robot.yaml:3: key `torso[0]`: joint `wrist` of the URDF DIR/tiny.urdf is not actuated (revolute, continuous or prismatic)"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [hand]\nwheels: [leg]\n"),
        "DIR/robot.yaml:3: key `wheels[0]`: wheel joint `leg` does not carry a foot: its child link `foot` is not in `feet`"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: []\n"),
        "DIR/robot.yaml:2: key `feet`: name at least one foot link"
    );
    assert_eq!(
        error("postures: poses.yaml\nfeet: [foot]\n"),
        "DIR/robot.yaml:1: key `postures`: the postures file DIR/poses.yaml does not exist"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nwheel_radius: -0.1\n"),
        "DIR/robot.yaml:3: key `wheel_radius`: must be a finite number > 0, got -0.1"
    );
    // A joint in two groups, or twice in one, at its second mention.
    assert_eq!(
        error(
            "postures: postures.yaml\nfeet: [foot]\n# legs: the leg\nlegs: [leg]\ntorso:\n  - leg\n"
        ),
        "DIR/robot.yaml:6: key `torso[0]`: joint `leg` is already listed as `legs[0]`: a joint belongs to one joint group, once"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\nlegs: [leg, leg]\n"),
        "DIR/robot.yaml:3: key `legs[1]`: joint `leg` is already listed as `legs[0]`: a joint belongs to one joint group, once"
    );
    let unknown = error("postures: postures.yaml\nfeet: [foot]\nhead: [neck]\n");
    assert!(
        unknown.starts_with("DIR/robot.yaml:3:1: unknown field `head`"),
        "{unknown}"
    );
    let missing = error("feet: [foot]\n");
    assert!(
        missing.starts_with("DIR/robot.yaml:") && missing.contains("missing field `postures`"),
        "{missing}"
    );
}

#[test]
fn operational_ranges_read_and_must_fit_the_urdf() {
    let (_dir, urdf) = folder(
        "postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\noperational_ranges:\n  leg: [0.2, 1.0]\n",
    );
    let robot = RobotDescription::beside(&urdf).unwrap();
    let range = robot.operational_range("leg").unwrap();
    assert_eq!((range.lower, range.upper), (0.2, 1.0));
    assert_eq!(robot.operational_range("wrist"), None);
    assert_eq!(
        error(
            "postures: postures.yaml\nfeet: [foot]\nlegs: [leg]\noperational_ranges:\n  leg: [0.2, 1.5]\n"
        ),
        "DIR/robot.yaml:5: key `operational_ranges.leg`: the range [0.2, 1.5] leaves the URDF's range [-1, 1]: an operational range is narrower"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\noperational_ranges:\n  leg: [0.5, 0.2]\n"),
        "DIR/robot.yaml:4: key `operational_ranges.leg`: the range [0.5, 0.2] is empty: its lower end must be below its upper end"
    );
    assert_eq!(
        error("postures: postures.yaml\nfeet: [foot]\noperational_ranges: {knee: [0.1, 0.2]}\n"),
        "DIR/robot.yaml:3: key `operational_ranges.knee`: the URDF DIR/tiny.urdf has no joint `knee`"
    );
}
