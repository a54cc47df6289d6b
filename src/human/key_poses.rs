//! The synthetic participant's key poses, read once from the asset `key_poses.yaml`
//! (compiled into the binary; its header documents the format), checked, and resolved for
//! a task and a body into the plan that [`super::synthetic`] turns into motion.

use std::collections::BTreeMap;
use std::sync::LazyLock;

use nalgebra::{Rotation3, Unit, Vector3};
use serde::Deserialize;

use super::body::Body;
use super::task::{Action, DemonstratedTask};
use crate::sides::{Side, Sides};

/// The asset's path in the repository, for messages.
pub const ASSET: &str = "src/human/key_poses.yaml";

/// Stature (m) for which `{scaled: x}` lengths of the asset are given.
const REFERENCE_STATURE: f64 = 1.75;

/// Where a hand goes at a key pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Target {
    /// The grasp centre at this world position (m).
    Point(Vector3<f64>),
    /// Shoulder-wrist direction (for the right arm; mirrored for the left) and elbow
    /// flexion (deg).
    Posture(Vector3<f64>, f64),
}

/// One hand at a key pose; vectors for the right hand (the left is the mirror image).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct HandKey {
    /// Where the hand goes.
    pub target: Target,
    /// Finger direction.
    pub fingers: Vector3<f64>,
    /// Palm normal (made orthogonal to the fingers).
    pub palm: Vector3<f64>,
    /// Elbow swivel about the shoulder-wrist line (deg).
    pub swivel: f64,
}

/// Trunk and hands at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct KeyPose {
    /// Forward lean about the hip joints (deg).
    pub pitch: f64,
    /// Lowering of the hips (m).
    pub squat: f64,
    /// Hip position along x (m).
    pub hip_x: f64,
    /// The hands (the left hand's vectors mirrored when built).
    pub hands: Sides<HandKey>,
}

/// An action: nominal duration (s) and key poses at fractions of it (the pose at
/// fraction 0 is the previous action's last).
#[derive(Debug, Clone)]
pub(super) struct ActionPlan {
    /// The action.
    pub action: Action,
    /// Nominal duration (s).
    pub duration: f64,
    /// Free-space motion (reaching, releasing): its intermediate keys vary three times as
    /// much in posture, and twice as much in timing, as the task-constrained ones.
    pub free: bool,
    /// (fraction of the duration, key pose), the last at fraction 1.
    pub keys: Vec<(f64, KeyPose)>,
}

/// A task: the initial pose and the actions.
#[derive(Debug, Clone)]
pub(super) struct Plan {
    /// The initial pose.
    pub start: KeyPose,
    /// The actions, in order.
    pub actions: Vec<ActionPlan>,
}

/// The shoulder joint of `side` for a trunk pose (world): the hip at
/// `(hip_x, 0, hip_height - squat)`, the trunk leaning by `pitch_deg` about y.
pub(super) fn shoulder(
    body: &Body,
    side: Side,
    pitch_deg: f64,
    squat: f64,
    hip_x: f64,
) -> Vector3<f64> {
    let hip = Vector3::new(hip_x, 0.0, body.hip_height - squat);
    let lean = Rotation3::from_axis_angle(&Vector3::y_axis(), pitch_deg.to_radians());
    hip + lean * Vector3::new(0.0, -side.sign() * 0.5 * body.shoulder_width, body.trunk())
}

/// A length of the asset: in m, or `{scaled: x}`, x m for the reference stature.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
enum Length {
    Fixed(f64),
    Scaled { scaled: f64 },
}

impl Length {
    fn at(self, stature: f64) -> f64 {
        match self {
            Length::Fixed(x) => x,
            Length::Scaled { scaled } => scaled * (stature / REFERENCE_STATURE),
        }
    }
}

/// A height: a named level or a number.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum LevelRef {
    Value(f64),
    Name(String),
}

/// A trunk pose, the mean of two, or a choice by heights.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrunkSpec {
    pitch: Option<f64>,
    squat: Option<Length>,
    hip_x: Option<Length>,
    between: Option<[String; 2]>,
    if_lower: Option<[LevelRef; 2]>,
    then: Option<String>,
    #[serde(rename = "else")]
    otherwise: Option<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct CarrySpec {
    trunk: String,
    below_shoulder: f64,
    to: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PostureSpec {
    direction: [f64; 3],
    flexion: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct HeightSpec {
    level: Option<String>,
    #[serde(default)]
    add: Vec<f64>,
    carry: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointSpec {
    forward: f64,
    #[serde(default)]
    dx: f64,
    lateral: Option<f64>,
    dy: Option<f64>,
    y: Option<f64>,
    height: HeightSpec,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct HandSpec {
    posture: Option<PostureSpec>,
    point: Option<PointSpec>,
    fingers: [f64; 3],
    palm: [f64; 3],
    #[serde(default)]
    roll: f64,
    swivel: f64,
}

/// A hand of a key: a named hand of the plan or one written out.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum HandRef {
    Name(String),
    Inline(Box<HandSpec>),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct KeySpec {
    at: Option<f64>,
    trunk: String,
    right: HandRef,
    left: HandRef,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ActionSpec {
    action: Action,
    duration: f64,
    #[serde(default)]
    free: bool,
    keys: Vec<KeySpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanSpec {
    #[serde(default)]
    levels: BTreeMap<String, f64>,
    trunks: BTreeMap<String, TrunkSpec>,
    carry: Option<CarrySpec>,
    hands: BTreeMap<String, HandSpec>,
    start: KeySpec,
    actions: Vec<ActionSpec>,
}

/// The key poses of both kinds of task, as read and checked.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct KeyPoses {
    screwing: PlanSpec,
    carrying: PlanSpec,
}

/// The bundled key poses, parsed and checked once (the message when the asset is broken).
static BUNDLED: LazyLock<Result<KeyPoses, String>> =
    LazyLock::new(|| KeyPoses::parse(include_str!("key_poses.yaml")));

/// The bundled key poses, or why the asset cannot be used.
pub(super) fn bundled() -> Result<&'static KeyPoses, String> {
    BUNDLED.as_ref().map_err(Clone::clone)
}

fn vector(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The heights a task adds to its plan's levels.
fn task_levels(task: DemonstratedTask) -> Vec<(&'static str, f64)> {
    match (task.screwing_height(), task.carrying_setup()) {
        (Some(screw), _) => vec![("screw", screw)],
        (None, Some((table, shelf, _))) => vec![("table", table), ("shelf", shelf)],
        (None, None) => Vec::new(),
    }
}

/// The names of the levels a plan may use: its own and its tasks'.
fn level_names(plan: &PlanSpec, carrying: bool) -> Vec<String> {
    let task = if carrying {
        DemonstratedTask::C5
    } else {
        DemonstratedTask::SM
    };
    plan.levels
        .keys()
        .cloned()
        .chain(task_levels(task).into_iter().map(|(n, _)| n.to_string()))
        .collect()
}

/// `name`, referred to at `at`, is one of the `levels` a plan may use.
fn check_level_name(levels: &[String], name: &str, at: &str) -> Result<(), String> {
    if levels.iter().any(|l| l == name) {
        Ok(())
    } else {
        Err(format!(
            "{at}: unknown level `{name}` (known: {})",
            levels.join(", ")
        ))
    }
}

impl KeyPoses {
    /// Reads and checks key poses in the asset's format; the message names the asset and
    /// the line, or the key, at fault.
    pub(super) fn parse(text: &str) -> Result<KeyPoses, String> {
        let poses: KeyPoses = serde_saphyr::from_str(text).map_err(|e| format!("{ASSET}: {e}"))?;
        poses
            .screwing
            .check(false)
            .map_err(|e| format!("{ASSET}: screwing.{e}"))?;
        poses
            .carrying
            .check(true)
            .map_err(|e| format!("{ASSET}: carrying.{e}"))?;
        Ok(poses)
    }

    /// The plan of `task` for `body`.
    pub(super) fn plan(&self, task: DemonstratedTask, body: &Body) -> Plan {
        let spec = if task.is_carrying() {
            &self.carrying
        } else {
            &self.screwing
        };
        let mut levels = spec.levels.clone();
        for (name, h) in task_levels(task) {
            levels.insert(name.to_string(), h);
        }
        spec.resolve(body, &levels)
    }
}

impl PlanSpec {
    /// Every reference names something that exists, every trunk and hand is of one kind,
    /// keys are in increasing order ending at 1, and the actions are the task's.
    fn check(&self, carrying: bool) -> Result<(), String> {
        let levels = level_names(self, carrying);
        self.check_trunks(&levels)?;
        if let Some(c) = &self.carry {
            self.check_trunk_name(&c.trunk, "carry")?;
            check_level_name(&levels, &c.to, "carry")?;
        }
        for (name, h) in &self.hands {
            self.check_hand(h, &format!("hands.{name}"), &levels)?;
        }
        if self.start.at.is_some() {
            return Err("start: the initial pose has no `at`".into());
        }
        self.check_key(&self.start, "start", &levels)?;
        self.check_actions(carrying, &levels)
    }

    /// `name`, referred to at `at`, is one of the plan's trunks.
    fn check_trunk_name(&self, name: &str, at: &str) -> Result<(), String> {
        if self.trunks.contains_key(name) {
            Ok(())
        } else {
            Err(format!("{at}: unknown trunk `{name}`"))
        }
    }

    /// Every trunk is of one kind (a pose, a blend `between` two trunks, or a choice by
    /// level), names trunks and `levels` that exist, and is not defined through itself.
    fn check_trunks(&self, levels: &[String]) -> Result<(), String> {
        for (name, t) in &self.trunks {
            let at = format!("trunks.{name}");
            let pose = (t.pitch.is_some(), t.squat.is_some(), t.hip_x.is_some());
            let kinds = [
                pose != (false, false, false),
                t.between.is_some(),
                t.if_lower.is_some() || t.then.is_some() || t.otherwise.is_some(),
            ];
            if kinds.iter().filter(|&&k| k).count() != 1 {
                return Err(format!(
                    "{at}: give either pitch, squat and hip_x, or between, or if_lower, then and else"
                ));
            }
            if kinds[0] && pose != (true, true, true) {
                return Err(format!("{at}: pitch, squat and hip_x are all needed"));
            }
            if let Some(pair) = &t.between {
                for n in pair {
                    self.check_trunk_name(n, &at)?;
                }
            }
            if kinds[2] {
                let (Some(cmp), Some(then), Some(otherwise)) = (&t.if_lower, &t.then, &t.otherwise)
                else {
                    return Err(format!("{at}: if_lower, then and else are all needed"));
                };
                for c in cmp {
                    if let LevelRef::Name(n) = c {
                        check_level_name(levels, n, &at)?;
                    }
                }
                self.check_trunk_name(then, &at)?;
                self.check_trunk_name(otherwise, &at)?;
            }
        }
        // No trunk may depend on itself.
        for name in self.trunks.keys() {
            let mut seen = vec![name.as_str()];
            self.trunk_depends(name, &mut seen)
                .map_err(|cycle| format!("trunks.{name}: defined through itself ({cycle})"))?;
        }
        Ok(())
    }

    /// The key pose `k`, at `at`, names a trunk and, for each hand, a hand of the plan or
    /// an inline hand that checks.
    fn check_key(&self, k: &KeySpec, at: &str, levels: &[String]) -> Result<(), String> {
        self.check_trunk_name(&k.trunk, at)?;
        for (side, h) in [("right", &k.right), ("left", &k.left)] {
            match h {
                HandRef::Name(n) if !self.hands.contains_key(n) => {
                    return Err(format!("{at}.{side}: unknown hand `{n}`"));
                }
                HandRef::Name(_) => {}
                HandRef::Inline(spec) => self.check_hand(spec, &format!("{at}.{side}"), levels)?,
            }
        }
        Ok(())
    }

    /// The actions are the task's, in its order, each of a positive duration, with keys
    /// at increasing `at` ending at 1.
    fn check_actions(&self, carrying: bool, levels: &[String]) -> Result<(), String> {
        let expected = if carrying {
            DemonstratedTask::C5.actions()
        } else {
            DemonstratedTask::SM.actions()
        };
        let found: Vec<Action> = self.actions.iter().map(|a| a.action).collect();
        if found != expected {
            return Err(format!(
                "actions: {} do not match the task's {}",
                codes(&found),
                codes(expected)
            ));
        }
        for (i, a) in self.actions.iter().enumerate() {
            let at = format!("actions[{i}] ({})", a.action);
            if !(a.duration > 0.0 && a.duration.is_finite()) {
                return Err(format!("{at}: duration {} s is not positive", a.duration));
            }
            let mut last = 0.0;
            for (j, k) in a.keys.iter().enumerate() {
                let kat = format!("{at}.keys[{j}]");
                let Some(t) = k.at else {
                    return Err(format!("{kat}: `at` is missing"));
                };
                if !(t > last && t <= 1.0) {
                    return Err(format!(
                        "{kat}: at = {t} must follow the previous key ({last}) and be at most 1"
                    ));
                }
                last = t;
                self.check_key(k, &kat, levels)?;
            }
            if last != 1.0 {
                return Err(format!("{at}: the last key must be at 1, not {last}"));
            }
        }
        Ok(())
    }

    fn trunk_depends<'a>(&'a self, name: &str, seen: &mut Vec<&'a str>) -> Result<(), String> {
        let Some(t) = self.trunks.get(name) else {
            return Ok(());
        };
        let next: Vec<&String> = t
            .between
            .iter()
            .flatten()
            .chain(t.then.iter())
            .chain(t.otherwise.iter())
            .collect();
        for n in next {
            if seen.contains(&n.as_str()) {
                return Err(format!("{} -> {n}", seen.join(" -> ")));
            }
            seen.push(n);
            self.trunk_depends(n, seen)?;
            seen.pop();
        }
        Ok(())
    }

    /// The hand `h`, at `at`, is given by a posture or by a point, whose height is a level
    /// of `levels` or a carry height of the plan's `carry`.
    fn check_hand(&self, h: &HandSpec, at: &str, levels: &[String]) -> Result<(), String> {
        match (&h.posture, &h.point) {
            (Some(_), None) => Ok(()),
            (None, Some(p)) => {
                if p.y.is_some() && (p.lateral.is_some() || p.dy.is_some()) {
                    return Err(format!("{at}.point: give y, or lateral and dy, not both"));
                }
                match (&p.height.level, p.height.carry) {
                    (Some(l), None) => check_level_name(levels, l, &format!("{at}.point.height")),
                    (None, Some(_)) if !p.height.add.is_empty() => Err(format!(
                        "{at}.point.height: `add` goes with a level, not with carry"
                    )),
                    (None, Some(_)) if self.carry.is_none() => Err(format!(
                        "{at}.point.height: carry heights need the plan's `carry`"
                    )),
                    (None, Some(_)) => Ok(()),
                    _ => Err(format!("{at}.point.height: give either level or carry")),
                }
            }
            _ => Err(format!("{at}: give either posture or point")),
        }
    }

    fn resolve(&self, body: &Body, levels: &BTreeMap<String, f64>) -> Plan {
        let h = body.stature;
        let level = |l: &LevelRef| match l {
            LevelRef::Value(v) => *v,
            LevelRef::Name(n) => levels[n],
        };
        let trunks: BTreeMap<&str, (f64, f64, f64)> = self
            .trunks
            .keys()
            .map(|n| (n.as_str(), self.trunk(n, body, &level)))
            .collect();
        let carry_height = |frac: f64| {
            let c = self
                .carry
                .as_ref()
                .expect("checked: carry heights need `carry`");
            let t = trunks[c.trunk.as_str()];
            let s = shoulder(body, Side::Right, t.0, t.1, t.2);
            let to = levels[&c.to];
            s.z - c.below_shoulder * h + frac * ((to - s.z) + c.below_shoulder * h)
        };
        let hand = |spec: &HandSpec, trunk: (f64, f64, f64)| {
            let target = match (&spec.posture, &spec.point) {
                (Some(p), _) => Target::Posture(vector(p.direction), p.flexion),
                (None, Some(p)) => {
                    let s = shoulder(body, Side::Right, trunk.0, trunk.1, trunk.2);
                    let x = s.x + (p.forward + p.dx / h) * h;
                    let y = match p.y {
                        Some(y) => y,
                        None => s.y + (p.lateral.unwrap_or(0.0) + p.dy.unwrap_or(0.0) / h) * h,
                    };
                    let z = match (&p.height.level, p.height.carry) {
                        (Some(l), _) => p.height.add.iter().fold(levels[l], |z, a| z + a),
                        (None, Some(f)) => carry_height(f),
                        (None, None) => unreachable!("checked: a height has a level or carry"),
                    };
                    Target::Point(Vector3::new(x, y, z))
                }
                (None, None) => unreachable!("checked: a hand has a posture or a point"),
            };
            let fingers = vector(spec.fingers);
            let palm = if spec.roll == 0.0 {
                vector(spec.palm)
            } else {
                Rotation3::from_axis_angle(&Unit::new_normalize(fingers), spec.roll.to_radians())
                    * vector(spec.palm)
            };
            HandKey {
                target,
                fingers,
                palm,
                swivel: spec.swivel,
            }
        };
        let key = |k: &KeySpec| {
            let t = trunks[k.trunk.as_str()];
            let side = |r: &HandRef| match r {
                HandRef::Name(n) => hand(&self.hands[n], t),
                HandRef::Inline(spec) => hand(spec, t),
            };
            KeyPose {
                pitch: t.0,
                squat: t.1,
                hip_x: t.2,
                hands: Sides::new(side(&k.right), side(&k.left)),
            }
        };
        Plan {
            start: key(&self.start),
            actions: self
                .actions
                .iter()
                .map(|a| ActionPlan {
                    action: a.action,
                    duration: a.duration,
                    free: a.free,
                    keys: a
                        .keys
                        .iter()
                        .map(|k| (k.at.expect("checked: keys have `at`"), key(k)))
                        .collect(),
                })
                .collect(),
        }
    }

    /// (pitch, squat, hip_x) of a checked trunk.
    fn trunk(&self, name: &str, body: &Body, level: &dyn Fn(&LevelRef) -> f64) -> (f64, f64, f64) {
        let t = &self.trunks[name];
        if let Some([a, b]) = &t.between {
            let (a, b) = (self.trunk(a, body, level), self.trunk(b, body, level));
            return ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0, (a.2 + b.2) / 2.0);
        }
        if let (Some([x, y]), Some(then), Some(otherwise)) = (&t.if_lower, &t.then, &t.otherwise) {
            let chosen = if level(x) < level(y) { then } else { otherwise };
            return self.trunk(chosen, body, level);
        }
        let length = |l: Option<Length>| l.map_or(0.0, |l| l.at(body.stature));
        (t.pitch.unwrap_or(0.0), length(t.squat), length(t.hip_x))
    }
}

fn codes(actions: &[Action]) -> String {
    actions
        .iter()
        .map(|a| a.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const BUNDLED_TEXT: &str = include_str!("key_poses.yaml");

    #[test]
    fn the_bundled_asset_reads_and_gives_every_task_its_actions() {
        let poses = bundled().unwrap();
        let body = Body::from_stature(1.75);
        for task in DemonstratedTask::ALL {
            let plan = poses.plan(task, &body);
            let actions: Vec<Action> = plan.actions.iter().map(|a| a.action).collect();
            assert_eq!(actions, task.actions(), "{task}");
            for a in &plan.actions {
                assert_eq!(a.keys.last().unwrap().0, 1.0);
            }
        }
        // The low screw is reached stooping, the others upright.
        let sl = poses.plan(DemonstratedTask::SL, &body);
        let sm = poses.plan(DemonstratedTask::SM, &body);
        assert_eq!(sl.actions[3].keys[1].1.pitch, 40.0);
        assert_eq!(sm.actions[3].keys[1].1.pitch, 3.0);
        // The carrying hands hold the box's sides; the screw point is at the screw height.
        let c5 = poses.plan(DemonstratedTask::C5, &body);
        match c5.start.hands.right.target {
            Target::Point(p) => assert_eq!((p.y, p.z), (-0.15, 0.55 + 0.10)),
            t => panic!("{t:?}"),
        }
        match sm.actions[3].keys[1].1.hands.right.target {
            Target::Point(p) => assert_eq!(p.z, 1.15),
            t => panic!("{t:?}"),
        }
    }

    #[test]
    fn a_malformed_asset_gives_an_error_naming_the_asset_and_the_fault() {
        let err = KeyPoses::parse("screwing: [1, 2\n").unwrap_err();
        assert!(err.starts_with(ASSET), "{err}");
        let err = KeyPoses::parse("screwing: {}\ncarrying: {}\n").unwrap_err();
        assert!(
            err.starts_with(ASSET) && err.contains("missing field"),
            "{err}"
        );
        // The bundled asset with one fault, and the message expected in the error.
        let cases = [
            (
                "right: pick_pressed",
                "right: pik",
                "screwing.actions[1] (Pi).keys[0].right: unknown hand `pik`",
            ),
            (
                "between: [pick, screw]",
                "between: [pick, mid]",
                "screwing.trunks.mid: defined through itself (mid -> mid)",
            ),
            (
                "{at: 0.6, trunk: pick",
                "{at: 0.3, trunk: pick",
                "screwing.actions[1] (Pi).keys[1]: at = 0.3 must follow the previous key (0.35) and be at most 1",
            ),
            (
                "level: shelf",
                "level: shelve",
                "carrying.hands.place_above.point.height: unknown level `shelve` (known: table, shelf)",
            ),
            (
                "- action: Fm",
                "- action: Sc",
                "screwing.actions: Re Pi Ca Pl Sc Sc Rl do not match the task's Re Pi Ca Pl Fm Sc Rl",
            ),
        ];
        for (from, to, message) in cases {
            assert!(BUNDLED_TEXT.contains(from), "{from}");
            let err = KeyPoses::parse(&BUNDLED_TEXT.replacen(from, to, 1)).unwrap_err();
            assert_eq!(err, format!("{ASSET}: {message}"));
        }
    }
}
