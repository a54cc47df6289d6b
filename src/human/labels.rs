//! Action-label files: which frames of a recording belong to which action.
//!
//! A label file is CSV with the header `start_frame,end_frame,action` (frames inclusive,
//! frame indices of the recording, action codes of the task), one row per action
//! occurrence, in order; `#` starts a comment.

use std::path::{Path, PathBuf};

use super::task::{Action, CodeError, DemonstratedTask};

/// An action label: frames `start_frame..=end_frame` of a recording belong to `action`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Label {
    /// First frame (inclusive).
    pub start_frame: usize,
    /// Last frame (inclusive).
    pub end_frame: usize,
    /// The action.
    pub action: Action,
}

/// A label file that cannot be used; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum LabelError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A bad label row.
    #[error("{path}: line {line}: {message}")]
    BadLabel {
        /// The label file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads an action-label file and checks it against the task: known codes of the task,
/// `start_frame <= end_frame`, labels in increasing frame order.
pub fn read_labels(path: &Path, task: DemonstratedTask) -> Result<Vec<Label>, LabelError> {
    let text = std::fs::read_to_string(path).map_err(|source| LabelError::Io {
        path: path.into(),
        source,
    })?;
    let bad = |line: usize, message: String| LabelError::BadLabel {
        path: path.into(),
        line,
        message,
    };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers = reader.headers().map_err(|e| bad(1, e.to_string()))?.clone();
    let col = |name: &str| {
        headers.iter().position(|h| h == name).ok_or_else(|| {
            bad(
                1,
                format!("missing column `{name}` (expected start_frame, end_frame, action)"),
            )
        })
    };
    let (cs, ce, ca) = (col("start_frame")?, col("end_frame")?, col("action")?);
    let mut labels: Vec<Label> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            bad(
                e.position().map(|p| p.line() as usize).unwrap_or(0),
                e.to_string(),
            )
        })?;
        let line = record.position().map(|p| p.line() as usize).unwrap_or(0);
        let frame = |c: usize, name: &str| {
            let v = record.get(c).unwrap_or("");
            v.parse::<usize>()
                .map_err(|_| bad(line, format!("{name} = {v:?} is not a frame index")))
        };
        let start_frame = frame(cs, "start_frame")?;
        let end_frame = frame(ce, "end_frame")?;
        let action: Action = record
            .get(ca)
            .unwrap_or("")
            .parse()
            .map_err(|e: CodeError| bad(line, e.to_string()))?;
        if task.action_index(action).is_none() {
            return Err(bad(
                line,
                format!("action {action} is not part of task {task}"),
            ));
        }
        if end_frame < start_frame {
            return Err(bad(
                line,
                format!("end_frame {end_frame} before start_frame {start_frame}"),
            ));
        }
        if let Some(prev) = labels.last()
            && start_frame <= prev.end_frame
        {
            return Err(bad(
                line,
                format!(
                    "starts at frame {start_frame}, inside the previous label (ends at {})",
                    prev.end_frame
                ),
            ));
        }
        labels.push(Label {
            start_frame,
            end_frame,
            action,
        });
    }
    if labels.is_empty() {
        return Err(bad(1, "no labels".into()));
    }
    Ok(labels)
}

/// The text of a label file holding `labels` (the format [`read_labels`] reads).
pub fn label_file(labels: &[Label]) -> String {
    let mut out = String::from("start_frame,end_frame,action\n");
    for l in labels {
        out.push_str(&format!("{},{},{}\n", l.start_frame, l.end_frame, l.action));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    #[test]
    fn label_files_read_back_what_was_written() {
        let labels = [
            Label {
                start_frame: 0,
                end_frame: 40,
                action: Action::Pi,
            },
            Label {
                start_frame: 41,
                end_frame: 90,
                action: Action::Ca,
            },
        ];
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "l.csv", &label_file(&labels));
        assert_eq!(read_labels(&path, DemonstratedTask::C5).unwrap(), labels);
    }

    #[test]
    fn bad_label_files_give_errors_naming_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        // A label file, the task, and the error expected after the file's name.
        let cases = [
            (
                "start_frame,end_frame,action\n0,10,Re\n5,20,Pi\n",
                DemonstratedTask::SM,
                "line 3: starts at frame 5, inside the previous label (ends at 10)",
            ),
            (
                "start_frame,end_frame,action\n0,10,Sc\n",
                DemonstratedTask::C5,
                "line 2: action Sc is not part of task C5",
            ),
            (
                "start_frame,end_frame,action\n9,3,Pi\n",
                DemonstratedTask::C5,
                "line 2: end_frame 3 before start_frame 9",
            ),
            (
                "start_frame,action\n9,Pi\n",
                DemonstratedTask::C5,
                "line 1: missing column `end_frame` (expected start_frame, end_frame, action)",
            ),
            (
                "start_frame,end_frame,action\n",
                DemonstratedTask::C5,
                "line 1: no labels",
            ),
        ];
        for (i, (text, task, message)) in cases.into_iter().enumerate() {
            let bad = write(dir.path(), &format!("bad{i}.csv"), text);
            assert_eq!(
                read_labels(&bad, task).unwrap_err().to_string(),
                format!("{}: {message}", bad.display())
            );
        }
        let missing = dir.path().join("missing.csv");
        assert!(
            read_labels(&missing, DemonstratedTask::C5)
                .unwrap_err()
                .to_string()
                .starts_with(&format!("{}: ", missing.display()))
        );
    }
}
