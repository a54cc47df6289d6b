//! The synthetic participant: the hands' poses over time for each action of a
//! task, from key poses joined by minimum-jerk segments, with trial-to-trial variability,
//! and from them, through the arm model, the manipulability samples.
//!
//! Body: the stature-scaled model of [`super::body`], a trunk that leans forward (pitch
//! about the hip joints) and lowers (knee bend, "squat"), two 7-DoF arms. A key pose gives
//! the trunk and, per hand, either a grasp-centre position in the world (where the task
//! geometry matters: the screw, the table, the shelf) or an arm posture relative to the
//! shoulder (direction of the shoulder-wrist line and elbow flexion: arm hanging, carrying),
//! plus the hand orientation (finger direction f, palm normal p) and the swivel of the elbow
//! about the shoulder-wrist line. The key poses are data: the asset `key_poses.yaml`,
//! read once by [`super::key_poses`]. Between consecutive keys every quantity follows the
//! minimum-jerk phase `s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5`
//! ([`crate::minimum_jerk::minimum_jerk_phase`]): trunk pitch, squat and
//! swivel linearly in s, the shoulder-wrist direction and the hand orientation by slerp,
//! the shoulder-wrist distance linearly (so every intermediate posture is reachable).
//!
//! Variability per trial: every key's hand position is offset by N(0, 1.5 cm) per axis
//! (arm postures: direction by N(0, 3 deg), elbow flexion by N(0, 4 deg)), its hand
//! orientation by a rotation of N(0, 4 deg) per axis, swivel N(0, 5 deg), trunk pitch
//! N(0, 2 deg), squat N(0, 1 cm); each action's duration is its nominal value times
//! exp(N(0, 0.15)), and the keys' times within an action are jittered by N(0, 0.03) of it.
//! The intermediate keys of free-space motions (reaching Re, releasing Rl), which no task
//! constraint holds, vary three times as much in posture and twice as much in timing.
//!
//! The motion is sampled at [`FRAME_RATE`] Hz into [`BodyFrame`]s with action labels, then
//! reduced to demonstrations by the same code as a motion-capture recording
//! ([`super::motion`]).

use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::arm_triangle::ArmPoints;
use super::body::Body;
use super::demonstrations::{Arms, Demonstrations, EllipsoidKind, Frame};
use super::key_poses::{self, KeyPose, Target, shoulder};
use super::labels::Label;
use super::manipulability::ManipulabilityError;
use super::motion::{ArmSelection, BodyFrame, frame_ellipsoid, needed_frames, trial_samples};
use super::task::{Action, DemonstratedTask};
use crate::minimum_jerk::minimum_jerk_phase;
use crate::sides::{Side, Sides};

/// Frames per second of the synthetic motion (that of a typical Xsens recording).
pub const FRAME_RATE: f64 = 60.0;

/// A synthetic participant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Participant {
    /// The task demonstrated.
    pub task: DemonstratedTask,
    /// Stature (m).
    pub stature: f64,
    /// Number of trials (demonstrations).
    pub trials: usize,
    /// Seed of the trial-to-trial variability (ChaCha8).
    pub seed: u64,
}

/// What the demonstrations hold; [`EllipsoidChoice::for_task`] gives the paper's choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EllipsoidChoice {
    /// Velocity or force ellipsoids.
    pub kind: EllipsoidKind,
    /// Right arm, left arm or both (dual arm, neck frame).
    pub arms: ArmSelection,
}

impl EllipsoidChoice {
    /// Screwing tasks: velocity, right arm, shoulder frame; carrying tasks: force, both
    /// arms, neck frame.
    pub fn for_task(task: DemonstratedTask) -> Self {
        if task.is_carrying() {
            EllipsoidChoice {
                kind: EllipsoidKind::Force,
                arms: ArmSelection::Both,
            }
        } else {
            EllipsoidChoice {
                kind: EllipsoidKind::Velocity,
                arms: ArmSelection::Right,
            }
        }
    }
}

/// A synthetic demonstration that cannot be produced.
#[derive(Debug, thiserror::Error)]
pub enum SyntheticError {
    /// Parameters out of range.
    #[error("synthetic participant: {0}")]
    Invalid(String),
    /// The bundled key poses cannot be used (the message names the asset and the fault).
    #[error("synthetic participant: key poses: {0}")]
    KeyPoses(String),
    /// An ellipsoid failed (a singular arm posture).
    #[error("synthetic participant, trial {trial}, frame {frame}: {source}")]
    Ellipsoid {
        /// The trial.
        trial: usize,
        /// The frame.
        frame: usize,
        /// Why.
        source: ManipulabilityError,
    },
}

fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z)
}

/// Standard normal draw (Box-Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A hand key resolved for one trial: shoulder-wrist direction and distance, swivel,
/// hand orientation (all in world axes, for the actual arm side).
#[derive(Debug, Clone, Copy, PartialEq)]
struct HandState {
    direction: Unit<Vector3<f64>>,
    distance: f64,
    swivel: f64,
    orientation: UnitQuaternion<f64>,
}

/// A key resolved for one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ResolvedKey {
    time: f64,
    pitch: f64,
    squat: f64,
    hip_x: f64,
    hands: Sides<HandState>,
}

/// One synthetic trial: resolved keys and action boundaries (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    body: Body,
    keys: Vec<ResolvedKey>,
    /// (action, start time, end time), in order.
    actions: Vec<(Action, f64, f64)>,
}

fn mirror(side: Side, a: Vector3<f64>) -> Vector3<f64> {
    match side {
        Side::Right => a,
        Side::Left => v(a.x, -a.y, a.z),
    }
}

/// The hand orientation `R_hand = [sign f x p, sign p, -f]` of fingers and palm.
fn hand_orientation(side: Side, fingers: Vector3<f64>, palm: Vector3<f64>) -> UnitQuaternion<f64> {
    let f = fingers.normalize();
    let p = (palm - f * f.dot(&palm)).normalize();
    let s = side.sign();
    let m = nalgebra::Matrix3::from_columns(&[s * f.cross(&p), s * p, -f]);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

impl Trial {
    fn resolve(
        body: &Body,
        key: &KeyPose,
        time: f64,
        spread: f64,
        rng: &mut ChaCha8Rng,
    ) -> ResolvedKey {
        let pitch = key.pitch + 2.0 * spread * normal(rng);
        let squat = (key.squat + 0.01 * normal(rng)).max(0.0);
        let hip_x = key.hip_x;
        let hands = Sides::from_fn(|side| {
            let hk = &key.hands[side];
            let wobble = UnitQuaternion::from_scaled_axis(
                v(normal(rng), normal(rng), normal(rng)) * 4f64.to_radians(),
            );
            let orientation =
                wobble * hand_orientation(side, mirror(side, hk.fingers), mirror(side, hk.palm));
            let fingers = -(orientation * Vector3::z());
            let s = shoulder(body, side, pitch, squat, hip_x);
            let (lu, lf) = (body.upper_arm, body.forearm);
            let (min, max) = ((lu - lf).abs() * 1.05, (lu + lf) * 0.998);
            let (direction, distance) = match hk.target {
                Target::Point(p) => {
                    let p = mirror(side, p)
                        + v(normal(rng), normal(rng), normal(rng)) * (0.015 * spread);
                    let w = p - fingers * body.grasp_offset();
                    let d = w - s;
                    (Unit::new_normalize(d), d.norm().clamp(min, max))
                }
                Target::Posture(dir, flexion) => {
                    let tilt = UnitQuaternion::from_scaled_axis(
                        v(normal(rng), normal(rng), 0.0) * (3.0 * spread).to_radians(),
                    );
                    let beta = (flexion + 4.0 * spread * normal(rng))
                        .clamp(2.0, 150.0)
                        .to_radians();
                    let d = (lu * lu + lf * lf + 2.0 * lu * lf * beta.cos()).sqrt();
                    (
                        Unit::new_normalize(tilt * mirror(side, dir)),
                        d.clamp(min, max),
                    )
                }
            };
            HandState {
                direction,
                distance,
                swivel: hk.swivel + 5.0 * spread * normal(rng),
                orientation,
            }
        });
        ResolvedKey {
            time,
            pitch,
            squat,
            hip_x,
            hands,
        }
    }

    fn new(plan: &key_poses::Plan, body: Body, rng: &mut ChaCha8Rng) -> Trial {
        let mut keys = vec![Self::resolve(&body, &plan.start, 0.0, 1.0, rng)];
        let mut actions = Vec::new();
        let mut t0 = 0.0;
        for a in &plan.actions {
            let duration = a.duration * (0.15 * normal(rng)).exp();
            let mut last = 0.0;
            for (i, (frac, key)) in a.keys.iter().enumerate() {
                let via = i + 1 < a.keys.len();
                let (spread, jitter) = if a.free && via {
                    (3.0, 0.06)
                } else {
                    (1.0, 0.03)
                };
                let frac = if via {
                    (frac + jitter * normal(rng)).clamp(last + 0.05, 0.95)
                } else {
                    1.0
                };
                last = frac;
                keys.push(Self::resolve(&body, key, t0 + frac * duration, spread, rng));
            }
            actions.push((a.action, t0, t0 + duration));
            t0 += duration;
        }
        Trial {
            body,
            keys,
            actions,
        }
    }

    /// Duration of the trial (s).
    pub fn duration(&self) -> f64 {
        self.actions.last().map(|a| a.2).unwrap_or(0.0)
    }

    /// Number of frames at `rate` Hz: frames 0..n cover [0, duration].
    pub fn frame_count(&self, rate: f64) -> usize {
        (self.duration() * rate).floor() as usize + 1
    }

    /// The action labels at `rate` Hz: action k covers frames `round(start_k * rate)` to
    /// the next action's first frame minus one (the last action: the last frame).
    pub fn labels(&self, rate: f64) -> Vec<Label> {
        let n = self.frame_count(rate);
        let starts: Vec<usize> = self
            .actions
            .iter()
            .map(|a| (a.1 * rate).round() as usize)
            .collect();
        self.actions
            .iter()
            .enumerate()
            .map(|(k, a)| Label {
                start_frame: starts[k],
                end_frame: if k + 1 < starts.len() {
                    starts[k + 1] - 1
                } else {
                    n - 1
                },
                action: a.0,
            })
            .collect()
    }

    /// The body at time `t` (s), clamped to the trial.
    pub fn body_at(&self, t: f64) -> BodyFrame {
        let t = t.clamp(0.0, self.duration());
        let i = self
            .keys
            .windows(2)
            .position(|w| t <= w[1].time)
            .unwrap_or(self.keys.len().saturating_sub(2));
        let (a, b) = (&self.keys[i], &self.keys[(i + 1).min(self.keys.len() - 1)]);
        let span = b.time - a.time;
        let tau = if span > 0.0 {
            ((t - a.time) / span).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let (s, _) = minimum_jerk_phase(tau);
        let lerp = |x: f64, y: f64| x + s * (y - x);
        let pitch = lerp(a.pitch, b.pitch);
        let squat = lerp(a.squat, b.squat);
        let hip_x = lerp(a.hip_x, b.hip_x);
        let arm = |side: Side| {
            let (ha, hb) = (&a.hands[side], &b.hands[side]);
            let direction = ha.direction.slerp(&hb.direction, s);
            let distance = lerp(ha.distance, hb.distance);
            let swivel = lerp(ha.swivel, hb.swivel).to_radians();
            let orientation = ha.orientation.slerp(&hb.orientation, s);
            let sh = shoulder(&self.body, side, pitch, squat, hip_x);
            ArmPoints {
                shoulder: sh,
                elbow: elbow_position(&self.body, side, sh, direction, distance, swivel),
                wrist: sh + direction.into_inner() * distance,
                hand_rotation: orientation.to_rotation_matrix(),
            }
        };
        BodyFrame {
            trunk_rotation: Rotation3::from_axis_angle(&Vector3::y_axis(), pitch.to_radians()),
            arm_points: Sides::from_fn(arm),
        }
    }

    /// The body at frame `frame` of a `rate` Hz recording.
    pub fn frame(&self, frame: usize, rate: f64) -> BodyFrame {
        self.body_at(frame as f64 / rate)
    }

    /// The body at every frame of a `rate` Hz recording, frames 0 to
    /// [`frame_count`](Self::frame_count) - 1.
    pub fn frames(&self, rate: f64) -> impl ExactSizeIterator<Item = BodyFrame> + '_ {
        (0..self.frame_count(rate)).map(move |f| self.frame(f, rate))
    }
}

/// The elbow on the circle of the shoulder-wrist line: at distance L_u from the shoulder
/// and L_f from the wrist, turned by `swivel` from the reference direction (backward,
/// outward and down: `(-1, -0.5 sign, -1)` made orthogonal to the line).
fn elbow_position(
    body: &Body,
    side: Side,
    shoulder: Vector3<f64>,
    direction: Unit<Vector3<f64>>,
    distance: f64,
    swivel: f64,
) -> Vector3<f64> {
    let (a, b, d) = (body.upper_arm, body.forearm, distance);
    let n = direction.into_inner();
    let cos_g = ((a * a + d * d - b * b) / (2.0 * a * d)).clamp(-1.0, 1.0);
    let centre = shoulder + n * a * cos_g;
    let radius = a * (1.0 - cos_g * cos_g).sqrt();
    let reference = v(-1.0, -0.5 * side.sign(), -1.0);
    let mut r = reference - n * n.dot(&reference);
    if r.norm() < 1e-6 {
        r = v(0.0, -side.sign(), 0.0) - n * n.dot(&v(0.0, -side.sign(), 0.0));
    }
    let r = r.normalize();
    let r2 = side.sign() * n.cross(&r);
    centre + radius * (swivel.cos() * r + swivel.sin() * r2)
}

/// The statures the synthetic participant's body proportions cover, m (open interval).
pub const STATURE_RANGE: (f64, f64) = (1.2, 2.3);

/// Whether the participant's body proportions cover `stature` (m): inside [`STATURE_RANGE`].
pub fn stature_is_covered(stature: f64) -> bool {
    stature > STATURE_RANGE.0 && stature < STATURE_RANGE.1
}

/// The trials of a participant, drawn in order from one ChaCha8 stream seeded with `seed`.
pub fn trials(participant: &Participant) -> Result<Vec<Trial>, SyntheticError> {
    let (low, high) = STATURE_RANGE;
    if !stature_is_covered(participant.stature) {
        return Err(SyntheticError::Invalid(format!(
            "stature {} m is outside {low}..{high} m",
            participant.stature
        )));
    }
    if participant.trials == 0 {
        return Err(SyntheticError::Invalid(
            "at least one trial is needed".into(),
        ));
    }
    let body = Body::from_stature(participant.stature);
    let plan = key_poses::bundled()
        .map_err(SyntheticError::KeyPoses)?
        .plan(participant.task, &body);
    let mut rng = ChaCha8Rng::seed_from_u64(participant.seed);
    Ok((0..participant.trials)
        .map(|_| Trial::new(&plan, body, &mut rng))
        .collect())
}

/// The participant's demonstrations with the paper's ellipsoid for the task
/// ([`EllipsoidChoice::for_task`]).
pub fn demonstrate(
    participant: &Participant,
    samples_per_action: usize,
) -> Result<Demonstrations, SyntheticError> {
    demonstrate_with(
        participant,
        samples_per_action,
        EllipsoidChoice::for_task(participant.task),
    )
}

/// The participant's demonstrations: every trial sampled at [`FRAME_RATE`], each action
/// subsampled to `samples_per_action` frames, ellipsoids as `output` says.
pub fn demonstrate_with(
    participant: &Participant,
    samples_per_action: usize,
    output: EllipsoidChoice,
) -> Result<Demonstrations, SyntheticError> {
    if samples_per_action == 0 {
        return Err(SyntheticError::Invalid(
            "samples per action must be at least 1".into(),
        ));
    }
    let mut samples = Vec::new();
    for (trial, tr) in trials(participant)?.iter().enumerate() {
        let frames = needed_frames(&tr.labels(FRAME_RATE), samples_per_action);
        let ellipsoids = frames
            .iter()
            .map(|&(_, f)| {
                frame_ellipsoid(output.kind, output.arms, &tr.frame(f, FRAME_RATE)).map_err(
                    |source| SyntheticError::Ellipsoid {
                        trial,
                        frame: f,
                        source,
                    },
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        samples.extend(trial_samples(trial, &frames, ellipsoids));
    }
    let frame = match output.arms.arms() {
        Arms::Single => Frame::Shoulder,
        Arms::Dual => Frame::Neck,
    };
    let mut d = Demonstrations::new(
        output.kind,
        output.arms.arms(),
        frame,
        participant.task,
        samples,
    );
    d.provenance = vec![
        ("source".into(), "synthetic participant".into()),
        (
            "arm".into(),
            match output.arms {
                ArmSelection::Right => "right",
                ArmSelection::Left => "left",
                ArmSelection::Both => "both",
            }
            .into(),
        ),
        ("stature".into(), participant.stature.to_string()),
        ("trials".into(), participant.trials.to_string()),
        ("seed".into(), participant.seed.to_string()),
        ("samples_per_action".into(), samples_per_action.to_string()),
    ];
    Ok(d)
}
