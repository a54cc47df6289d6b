//! Xsens MVNX motion capture input (and output, [`mvnx_document`], for tests and benchmarks).
//!
//! An MVNX file is XML: `<subject frameRate=..>`, its `<segments>` list (`<segment
//! label=".." id=".."/>`, in the order their data appear in every frame), then
//! `<frames>` of `<frame index=".." type="normal">` (frames of other types - identity,
//! tpose - are calibration frames and are skipped) carrying `<orientation>` (w x y z per
//! segment) and `<position>` (x y z per segment) in the recording's frame, z up. The upper
//! arm's origin is the shoulder joint, the forearm's the elbow, the hand's the wrist; the
//! T8 segment gives the heading of the shoulder and neck frames.
//!
//! The file is streamed (quick-xml, buffered): only the frames that the labels'
//! subsampling needs are decoded. The labels come from a label file ([`super::labels`]).

use std::collections::{BTreeMap, BTreeSet};
use std::io::BufRead;
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};
use quick_xml::Reader;
use quick_xml::events::Event;

use crate::sides::Sides;

use super::arm_triangle::ArmPoints;
use super::demonstrations::{Demonstrations, EllipsoidKind, Frame};
use super::labels::Label;
use super::manipulability::ManipulabilityError;
use super::motion::{ArmSelection, BodyFrame, frame_ellipsoid, needed_frames, trial_samples};
use super::task::{Action, DemonstratedTask};

/// Segment labels read from an MVNX file.
pub const SEGMENTS: [&str; 7] = [
    "T8",
    "RightUpperArm",
    "RightForeArm",
    "RightHand",
    "LeftUpperArm",
    "LeftForeArm",
    "LeftHand",
];

/// What can be wrong with a recording or a label file; every variant but
/// [`MvnxError::Argument`] names the file.
#[derive(Debug, thiserror::Error)]
pub enum MvnxError {
    /// An argument of the reading that cannot be used.
    #[error("{0}")]
    Argument(String),
    /// The file is empty, not XML, or XML without an `<mvnx>` root element.
    #[error("{path}: not an MVNX recording: {reason}")]
    NotMvnx {
        /// The file.
        path: PathBuf,
        /// What was found instead.
        reason: String,
    },
    /// The file could not be opened or read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Malformed XML.
    #[error(
        "{path}: XML error {}: {message}",
        frame_or(*last_frame, "after frame", "before the first frame")
    )]
    Xml {
        /// The file.
        path: PathBuf,
        /// The last complete frame.
        last_frame: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// The file ends before `</mvnx>`.
    #[error(
        "{path}: truncated: the file ends {} ({}); the recording is incomplete, export it again",
        frame_or(*frame, "inside frame", "before </mvnx>"),
        frame_or(*last_frame, "last complete frame", "no complete frame")
    )]
    Truncated {
        /// The file.
        path: PathBuf,
        /// The frame being read when the file ended (None: outside the frames).
        frame: Option<usize>,
        /// The last complete frame.
        last_frame: Option<usize>,
    },
    /// A segment the analysis needs is not in the segment list.
    #[error("{path}: segment {segment} missing from the segment list")]
    MissingSegment {
        /// The file.
        path: PathBuf,
        /// The segment.
        segment: &'static str,
    },
    /// Frame data that cannot be used.
    #[error("{path}: frame {frame}: {message}")]
    BadFrame {
        /// The file.
        path: PathBuf,
        /// The frame.
        frame: usize,
        /// What is wrong.
        message: String,
    },
    /// A label refers to frames the recording does not have.
    #[error(
        "{path}: label {action} ({start}..={end}) goes beyond the last frame {last_frame} of {recording}"
    )]
    LabelBeyondEnd {
        /// The label file.
        path: PathBuf,
        /// The recording.
        recording: String,
        /// The action.
        action: Action,
        /// Its first frame.
        start: usize,
        /// Its last frame.
        end: usize,
        /// The recording's last frame.
        last_frame: usize,
    },
    /// The ellipsoid of a frame failed.
    #[error("{path}: frame {frame}: {source}")]
    Ellipsoid {
        /// The recording.
        path: PathBuf,
        /// The frame.
        frame: usize,
        /// Why.
        source: ManipulabilityError,
    },
}

/// `{some} N` when a frame is known, else `none`: where in a recording an error was found
/// (`after frame N` / `before the first frame`, `inside frame N` / `before </mvnx>`, `last
/// complete frame N` / `no complete frame`).
fn frame_or(frame: Option<usize>, some: &str, none: &str) -> String {
    match frame {
        Some(frame) => format!("{some} {frame}"),
        None => none.to_string(),
    }
}

/// The frames of a recording that were asked for, and its last frame index.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// Decoded frames, by index.
    pub frames: BTreeMap<usize, BodyFrame>,
    /// Index of the last normal frame.
    pub last_frame: Option<usize>,
}

fn attr(e: &quick_xml::events::BytesStart<'_>, name: &str) -> Option<String> {
    e.try_get_attribute(name)
        .ok()
        .flatten()
        .map(|a| a.value.into_owned())
}

/// Streams an MVNX file and decodes the frames in `wanted` (segments of [`SEGMENTS`]).
pub fn read_capture<R: BufRead>(
    source: R,
    path: &Path,
    wanted: &BTreeSet<usize>,
    arms: ArmSelection,
) -> Result<Capture, MvnxError> {
    let mut reader = Reader::from_reader(source);
    reader.config_mut().trim_text(true);
    let mut buf = Vec::new();
    let mut state = CaptureReader::new(path, wanted, arms);
    loop {
        let event = reader
            .read_event_into(&mut buf)
            .map_err(|e| MvnxError::Xml {
                path: path.into(),
                last_frame: state.last_frame,
                message: e.to_string(),
            })?;
        match event {
            Event::Start(e) | Event::Empty(e)
                if e.name().as_ref() == "segment" && state.in_segments =>
            {
                state.labels.push(attr(&e, "label").unwrap_or_default());
            }
            Event::Start(e) => state.start(&e)?,
            Event::Text(t) => state.text(&t)?,
            Event::End(e) => state.end(e.name().as_ref())?,
            Event::Eof => break,
            _ => {}
        }
        buf.clear();
    }
    state.finish(reader.buffer_position())
}

/// Where the reading of an MVNX file is, event by event: the segment list read so far,
/// the frame being read and the frames decoded.
struct CaptureReader<'a> {
    /// The file, for errors.
    path: &'a Path,
    /// The frames to decode.
    wanted: &'a BTreeSet<usize>,
    /// The indices into [`SEGMENTS`] of the segments the arms need.
    required: Vec<usize>,
    /// The labels of the segment list, in file order.
    labels: Vec<String>,
    /// Inside `<segments>`.
    in_segments: bool,
    /// Position in the segment list of every segment of [`SEGMENTS`] (`usize::MAX`: absent
    /// and not required), once the list is read.
    slots: Option<[usize; 7]>,
    /// The normal frame being read: (index, decode it).
    frame: Option<(usize, bool)>,
    /// Inside `<orientation>` or `<position>`.
    field: Option<&'static str>,
    /// The orientation values of the frame being decoded.
    orientation: Vec<f64>,
    /// The position values of the frame being decoded.
    position: Vec<f64>,
    /// Values counted in the current frame (every normal frame, decoded or not):
    /// orientation, position.
    counts: [usize; 2],
    /// The last complete normal frame.
    last_frame: Option<usize>,
    /// The decoded frames.
    frames: BTreeMap<usize, BodyFrame>,
    /// `<mvnx>` was opened.
    root: bool,
    /// `</mvnx>` was read.
    closed: bool,
}

impl<'a> CaptureReader<'a> {
    /// Before the first event; `arms` chooses the segments that must be present: T8 and
    /// the arms' upper arm, forearm and hand.
    fn new(path: &'a Path, wanted: &'a BTreeSet<usize>, arms: ArmSelection) -> Self {
        let required: Vec<usize> = match arms {
            ArmSelection::Right => vec![0, 1, 2, 3],
            ArmSelection::Left => vec![0, 4, 5, 6],
            ArmSelection::Both => (0..7).collect(),
        };
        CaptureReader {
            path,
            wanted,
            required,
            labels: Vec::new(),
            in_segments: false,
            slots: None,
            frame: None,
            field: None,
            orientation: Vec::new(),
            position: Vec::new(),
            counts: [0, 0],
            last_frame: None,
            frames: BTreeMap::new(),
            root: false,
            closed: false,
        }
    }

    /// An opening tag (other than a `<segment>` of the list): a normal frame starts with
    /// its index, which must be a non-negative integer; other frame types are skipped.
    fn start(&mut self, e: &quick_xml::events::BytesStart<'_>) -> Result<(), MvnxError> {
        match e.name().as_ref() {
            "mvnx" => self.root = true,
            "segments" => self.in_segments = true,
            "frame" => {
                let normal = attr(e, "type").is_none_or(|t| t == "normal");
                if normal {
                    let raw = attr(e, "index").unwrap_or_default();
                    let index = raw.parse::<usize>().map_err(|_| MvnxError::BadFrame {
                        path: self.path.into(),
                        frame: self.last_frame.map_or(0, |f| f + 1),
                        message: format!("index {raw:?} is not a frame index"),
                    })?;
                    self.frame = Some((index, self.wanted.contains(&index)));
                    self.orientation.clear();
                    self.position.clear();
                    self.counts = [0, 0];
                }
            }
            "orientation" => self.field = Some("orientation"),
            "position" => self.field = Some("position"),
            _ => {}
        }
        Ok(())
    }

    /// Text inside a field of a normal frame: its values are counted, and kept when the
    /// frame is decoded, each a finite number.
    fn text(&mut self, t: &str) -> Result<(), MvnxError> {
        if let (Some(name), Some(_)) = (self.field, self.frame) {
            self.counts[usize::from(name == "position")] += t.split_ascii_whitespace().count();
        }
        if let (Some(name), Some((index, true))) = (self.field, self.frame) {
            let target = if name == "orientation" {
                &mut self.orientation
            } else {
                &mut self.position
            };
            for tok in t.split_ascii_whitespace() {
                target.push(
                    tok.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| MvnxError::BadFrame {
                            path: self.path.into(),
                            frame: index,
                            message: format!("{name}: {tok:?} is not a finite number"),
                        })?,
                );
            }
        }
        Ok(())
    }

    /// A closing tag: the end of the segment list, of a field, of a frame or of the file.
    fn end(&mut self, name: &str) -> Result<(), MvnxError> {
        match name {
            "segments" => {
                self.in_segments = false;
                self.slots = Some(self.segment_slots()?);
            }
            "orientation" | "position" => self.field = None,
            "frame" => self.end_frame()?,
            "mvnx" => self.closed = true,
            _ => {}
        }
        Ok(())
    }

    /// The position in the segment list of every segment of [`SEGMENTS`]; a required
    /// segment absent is refused, the others absent get `usize::MAX`.
    fn segment_slots(&self) -> Result<[usize; 7], MvnxError> {
        let mut s = [0usize; 7];
        for (k, name) in SEGMENTS.iter().enumerate() {
            match self.labels.iter().position(|l| l == name) {
                Some(i) => s[k] = i,
                None if self.required.contains(&k) => {
                    return Err(MvnxError::MissingSegment {
                        path: self.path.into(),
                        segment: name,
                    });
                }
                None => s[k] = usize::MAX,
            }
        }
        Ok(s)
    }

    /// The end of a normal frame: it must come after the segment list and carry 4
    /// orientation and 3 position values per segment of the list; it is decoded when
    /// wanted, and becomes the last complete frame.
    fn end_frame(&mut self) -> Result<(), MvnxError> {
        let Some((index, decode)) = self.frame.take() else {
            return Ok(());
        };
        let s = self.slots.ok_or_else(|| MvnxError::BadFrame {
            path: self.path.into(),
            frame: index,
            message: "frames before the segment list".into(),
        })?;
        let n = self.labels.len();
        for (k, (name, per)) in [("orientation", 4), ("position", 3)]
            .into_iter()
            .enumerate()
        {
            if self.counts[k] != per * n {
                return Err(MvnxError::BadFrame {
                    path: self.path.into(),
                    frame: index,
                    message: format!(
                        "{name} has {} values, but the {n} segments need {} \
                         ({per} per segment): the frame does not match the \
                         segment list",
                        self.counts[k],
                        per * n
                    ),
                });
            }
        }
        if decode {
            let body = body_frame(
                self.path,
                index,
                &s,
                &self.required,
                &self.orientation,
                &self.position,
            )?;
            self.frames.insert(index, body);
        }
        self.last_frame = Some(index);
        Ok(())
    }

    /// After the last event (`bytes_read` into the file): the file must have had an
    /// `<mvnx>` root, closed, and a segment list.
    fn finish(self, bytes_read: u64) -> Result<Capture, MvnxError> {
        if !self.root {
            let reason = if bytes_read == 0 {
                "the file is empty".to_string()
            } else {
                "no <mvnx> root element (is it XML exported by MVN Analyze?)".to_string()
            };
            return Err(MvnxError::NotMvnx {
                path: self.path.into(),
                reason,
            });
        }
        if !self.closed {
            return Err(MvnxError::Truncated {
                path: self.path.into(),
                frame: self.frame.map(|f| f.0),
                last_frame: self.last_frame,
            });
        }
        if self.slots.is_none() {
            return Err(MvnxError::MissingSegment {
                path: self.path.into(),
                segment: SEGMENTS[0],
            });
        }
        Ok(Capture {
            frames: self.frames,
            last_frame: self.last_frame,
        })
    }
}

fn body_frame(
    path: &Path,
    index: usize,
    slots: &[usize; 7],
    required: &[usize],
    o: &[f64],
    p: &[f64],
) -> Result<BodyFrame, MvnxError> {
    let bad = |message: String| MvnxError::BadFrame {
        path: path.into(),
        frame: index,
        message,
    };
    let get = |k: usize| -> Result<(Rotation3<f64>, Vector3<f64>), MvnxError> {
        let i = slots[k];
        if 4 * i + 4 > o.len() || 3 * i + 3 > p.len() {
            return Err(bad(format!(
                "segment {} has no data ({} orientation and {} position values)",
                SEGMENTS[k],
                o.len(),
                p.len()
            )));
        }
        let q = Quaternion::new(o[4 * i], o[4 * i + 1], o[4 * i + 2], o[4 * i + 3]);
        if q.norm() < 1e-9 {
            return Err(bad(format!("segment {}: zero quaternion", SEGMENTS[k])));
        }
        Ok((
            UnitQuaternion::from_quaternion(q).to_rotation_matrix(),
            Vector3::new(p[3 * i], p[3 * i + 1], p[3 * i + 2]),
        ))
    };
    let mut seg = [(Rotation3::identity(), Vector3::zeros()); 7];
    for &k in required {
        seg[k] = get(k)?;
    }
    let arm = |u: usize| ArmPoints {
        shoulder: seg[u].1,
        elbow: seg[u + 1].1,
        wrist: seg[u + 2].1,
        hand_rotation: seg[u + 2].0,
    };
    let (right, left) = if required.contains(&1) && required.contains(&4) {
        (arm(1), arm(4))
    } else if required.contains(&1) {
        (arm(1), arm(1))
    } else {
        (arm(4), arm(4))
    };
    Ok(BodyFrame {
        trunk_rotation: seg[0].0,
        arm_points: Sides::new(right, left),
    })
}

/// Demonstrations from recordings (one trial each, in order) and their labels: every
/// labelled action subsampled to `samples_per_action` frames, ellipsoids of `kind` for
/// `arms` (single arm: shoulder frame, both: neck frame).
pub fn demonstrations_from_mvnx(
    recordings: &[(PathBuf, PathBuf, Vec<Label>)],
    task: DemonstratedTask,
    kind: EllipsoidKind,
    arms: ArmSelection,
    samples_per_action: usize,
) -> Result<Demonstrations, MvnxError> {
    if samples_per_action == 0 {
        return Err(MvnxError::Argument(
            "samples per action must be at least 1, got 0".into(),
        ));
    }
    let mut samples = Vec::new();
    for (trial, (path, label_path, labels)) in recordings.iter().enumerate() {
        let needed = needed_frames(labels, samples_per_action);
        let wanted: BTreeSet<usize> = needed.iter().map(|&(_, f)| f).collect();
        let file = std::fs::File::open(path).map_err(|source| MvnxError::Io {
            path: path.clone(),
            source,
        })?;
        let rec = read_capture(
            std::io::BufReader::with_capacity(1 << 16, file),
            path,
            &wanted,
            arms,
        )?;
        let last = rec.last_frame.unwrap_or(0);
        for l in labels {
            if rec.last_frame.is_none_or(|lf| l.end_frame > lf) {
                return Err(MvnxError::LabelBeyondEnd {
                    path: label_path.clone(),
                    recording: path.display().to_string(),
                    action: l.action,
                    start: l.start_frame,
                    end: l.end_frame,
                    last_frame: last,
                });
            }
        }
        let mut ellipsoids = Vec::with_capacity(needed.len());
        for &(_, f) in &needed {
            let body = rec.frames.get(&f).ok_or_else(|| MvnxError::BadFrame {
                path: path.clone(),
                frame: f,
                message: "frame missing from the recording (indices not contiguous)".into(),
            })?;
            ellipsoids.push(frame_ellipsoid(kind, arms, body).map_err(|source| {
                MvnxError::Ellipsoid {
                    path: path.clone(),
                    frame: f,
                    source,
                }
            })?);
        }
        samples.extend(trial_samples(trial, &needed, ellipsoids));
    }
    let frame = if arms == ArmSelection::Both {
        Frame::Neck
    } else {
        Frame::Shoulder
    };
    let mut d = Demonstrations::new(kind, arms.arms(), frame, task, samples);
    d.provenance.push(("source".into(), "mvnx".into()));
    for (trial, (path, label_path, _)) in recordings.iter().enumerate() {
        d.provenance.push((
            format!("trial {trial}"),
            format!("{} (labels {})", path.display(), label_path.display()),
        ));
    }
    d.provenance
        .push(("samples_per_action".into(), samples_per_action.to_string()));
    Ok(d)
}

/// An MVNX document of body frames 0, 1, ... at `rate` Hz (segments Pelvis, T8, the
/// arms; positions and orientations of every frame, the pelvis 0.5 m below the middle of
/// the shoulders), which [`read_capture`] reads back: recordings for tests and
/// benchmarks.
pub fn mvnx_document(frames: impl ExactSizeIterator<Item = BodyFrame>, rate: f64) -> String {
    // The pelvis first, a segment the reader skips.
    let names: Vec<&str> = std::iter::once("Pelvis").chain(SEGMENTS).collect();
    let mut out = String::with_capacity(frames.len() * 700);
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<mvnx version=\"4\">\n");
    out.push_str(&format!(
        "<subject label=\"mantra\" frameRate=\"{rate}\" segmentCount=\"{}\">\n<segments>\n",
        names.len()
    ));
    for (i, n) in names.iter().enumerate() {
        out.push_str(&format!("<segment label=\"{n}\" id=\"{}\"/>\n", i + 1));
    }
    out.push_str(
        "</segments>\n<frames>\n<frame time=\"0\" index=\"-1\" type=\"identity\">\n</frame>\n",
    );
    for (f, b) in frames.enumerate() {
        let poses: [(Rotation3<f64>, Vector3<f64>); 8] = [
            (
                b.trunk_rotation,
                (b.arm_points.right.shoulder + b.arm_points.left.shoulder) / 2.0
                    - Vector3::new(0.0, 0.0, 0.5),
            ),
            (
                b.trunk_rotation,
                (b.arm_points.right.shoulder + b.arm_points.left.shoulder) / 2.0,
            ),
            (Rotation3::identity(), b.arm_points.right.shoulder),
            (Rotation3::identity(), b.arm_points.right.elbow),
            (b.arm_points.right.hand_rotation, b.arm_points.right.wrist),
            (Rotation3::identity(), b.arm_points.left.shoulder),
            (Rotation3::identity(), b.arm_points.left.elbow),
            (b.arm_points.left.hand_rotation, b.arm_points.left.wrist),
        ];
        out.push_str(&format!(
            "<frame time=\"{}\" index=\"{f}\" type=\"normal\">\n<orientation>",
            (f as f64 / rate * 1000.0).round()
        ));
        for (r, _) in &poses {
            let q = UnitQuaternion::from_rotation_matrix(r);
            out.push_str(&format!("{} {} {} {} ", q.w, q.i, q.j, q.k));
        }
        out.push_str("</orientation>\n<position>");
        for (_, p) in &poses {
            out.push_str(&format!("{} {} {} ", p.x, p.y, p.z));
        }
        out.push_str("</position>\n</frame>\n");
    }
    out.push_str("</frames>\n</subject>\n</mvnx>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::human::labels::{label_file, read_labels};
    use crate::human::synthetic::{FRAME_RATE, Participant, Trial, demonstrate, trials};

    fn recording(trial: &Trial) -> String {
        mvnx_document(trial.frames(FRAME_RATE), FRAME_RATE)
    }

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn mvnx_of_the_synthetic_participant_gives_its_demonstrations() {
        for task in [DemonstratedTask::SM, DemonstratedTask::C5] {
            let p = Participant {
                task,
                stature: 1.68,
                trials: 2,
                seed: 9,
            };
            let expected = demonstrate(&p, 6).unwrap();
            let dir = tempfile::tempdir().unwrap();
            let mut recs = Vec::new();
            for (i, tr) in trials(&p).unwrap().iter().enumerate() {
                let m = write(dir.path(), &format!("t{i}.mvnx"), &recording(tr));
                let l = write(
                    dir.path(),
                    &format!("t{i}.csv"),
                    &label_file(&tr.labels(FRAME_RATE)),
                );
                let labels = read_labels(&l, task).unwrap();
                recs.push((m, l, labels));
            }
            let arms = if task == DemonstratedTask::C5 {
                ArmSelection::Both
            } else {
                ArmSelection::Right
            };
            let got = demonstrations_from_mvnx(&recs, task, expected.kind, arms, 6).unwrap();
            assert_eq!(got.samples.len(), expected.samples.len());
            assert_eq!(
                (got.kind, got.arms, got.frame),
                (expected.kind, expected.arms, expected.frame)
            );
            for (g, e) in got.samples.iter().zip(&expected.samples) {
                assert_eq!((g.trial, g.action, g.t), (e.trial, e.action, e.t));
                let scale = e.m.norm();
                assert!(
                    (g.m - e.m).norm() < 1e-9 * scale,
                    "{task} {:?} {:?}",
                    g.m,
                    e.m
                );
            }
        }
    }

    #[test]
    fn damaged_recordings_give_errors_naming_file_and_frame() {
        let p = Participant {
            task: DemonstratedTask::SM,
            stature: 1.75,
            trials: 1,
            seed: 3,
        };
        let tr = &trials(&p).unwrap()[0];
        let dir = tempfile::tempdir().unwrap();
        let text = recording(tr);
        let labels_path = write(dir.path(), "l.csv", &label_file(&tr.labels(FRAME_RATE)));
        let labels = read_labels(&labels_path, DemonstratedTask::SM).unwrap();
        let run = |name: &str, body: &str| {
            let m = write(dir.path(), name, body);
            demonstrations_from_mvnx(
                &[(m, labels_path.clone(), labels.clone())],
                DemonstratedTask::SM,
                EllipsoidKind::Velocity,
                ArmSelection::Right,
                5,
            )
            .unwrap_err()
            .to_string()
        };
        // Truncated inside frame 100.
        let cut = text.find("index=\"100\"").unwrap() + 40;
        let msg = run("cut.mvnx", &text[..cut]);
        assert!(msg.ends_with("cut.mvnx: truncated: the file ends inside frame 100 (last complete frame 99); the recording is incomplete, export it again"), "{msg}");
        // A frame with fewer values than its segments need (every
        // later coordinate used to shift); frame 37 is not one of the sampled frames.
        let segments = text.matches("<segment ").count();
        let frame = text.find("index=\"37\"").unwrap();
        let at = frame + text[frame..].find("<position>").unwrap() + "<position>".len();
        let space = at + text[at..].find(' ').unwrap() + 1;
        let fewer = format!("{}{}", &text[..at], &text[space..]);
        let msg = run("fewer.mvnx", &fewer);
        assert!(
            msg.ends_with(&format!(
                "fewer.mvnx: frame 37: position has {} values, but the {segments} segments need {} (3 per segment): the frame does not match the segment list",
                3 * segments - 1,
                3 * segments
            )),
            "{msg}"
        );
        // Variant: one orientation value too many in the first frame.
        let msg = run(
            "more.mvnx",
            &text.replacen("<orientation>", "<orientation>1 ", 1),
        );
        assert!(
            msg.ends_with(&format!(
                "more.mvnx: frame 0: orientation has {} values, but the {segments} segments need {} (4 per segment): the frame does not match the segment list",
                4 * segments + 1,
                4 * segments
            )),
            "{msg}"
        );
        // Empty and non-XML files.
        let msg = run("empty.mvnx", "");
        assert!(
            msg.ends_with("empty.mvnx: not an MVNX recording: the file is empty"),
            "{msg}"
        );
        let msg = run("text.mvnx", "frame,x,y\n1,2,3\n");
        assert!(
            msg.ends_with("text.mvnx: not an MVNX recording: no <mvnx> root element (is it XML exported by MVN Analyze?)"),
            "{msg}"
        );
        // Zero samples per action.
        let err = demonstrations_from_mvnx(
            &[(
                dir.path().join("cut.mvnx"),
                labels_path.clone(),
                labels.clone(),
            )],
            DemonstratedTask::SM,
            EllipsoidKind::Velocity,
            ArmSelection::Right,
            0,
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "samples per action must be at least 1, got 0"
        );
        // A missing segment.
        let msg = run(
            "noseg.mvnx",
            &text.replace("label=\"RightForeArm\"", "label=\"RightForearm2\""),
        );
        assert!(
            msg.ends_with("noseg.mvnx: segment RightForeArm missing from the segment list"),
            "{msg}"
        );
        // A label beyond the last frame: drop the last 30 frames.
        let last = tr.frame_count(FRAME_RATE) - 1;
        let keep = text.find(&format!("index=\"{}\"", last - 29)).unwrap();
        let start = text[..keep].rfind("<frame ").unwrap();
        let short = format!("{}</frames>\n</subject>\n</mvnx>\n", &text[..start]);
        let msg = run("short.mvnx", &short);
        assert!(
            msg.contains(&format!(
                "l.csv: label Rl ({}..={last}) goes beyond the last frame {}",
                labels[6].start_frame,
                last - 30
            )),
            "{msg}"
        );
        assert!(msg.contains("short.mvnx"), "{msg}");
        // A non-numeric coordinate in a needed frame.
        let msg = run(
            "nan.mvnx",
            &text.replacen("<position>", "<position>abc ", 1),
        );
        assert!(
            msg.contains("nan.mvnx: frame 0: position: \"abc\" is not a finite number"),
            "{msg}"
        );
    }
}
