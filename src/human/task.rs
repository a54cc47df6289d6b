//! The paper's tasks and actions (method.md section 4).
//!
//! Screwing tasks SL, SM, SH (screwing at 0.60, 1.15 and 1.75 m) go through the seven
//! actions reaching Re, picking Pi, carrying Ca, placing Pl, fine manipulation Fm, screwing
//! Sc and releasing Rl; the carrying tasks C5 (5 kg from a 0.55 m table to a 0.20 m shelf)
//! and C10 (10 kg to a 1.10 m shelf) go through Pi, Ca, Pl.
//!
//! Both types read and write as their codes (`"SM"`, `"Ca"`); tasks also accept lower
//! case (`task: sm` in a scenario file).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// One action of a task, named by the paper's two-letter code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum Action {
    /// Reaching for the object (Re).
    Re,
    /// Picking it up (Pi).
    Pi,
    /// Carrying it (Ca).
    Ca,
    /// Placing it (Pl).
    Pl,
    /// Fine manipulation: aligning the screw (Fm).
    Fm,
    /// Screwing (Sc).
    Sc,
    /// Releasing and withdrawing the hand (Rl).
    Rl,
}

impl Action {
    /// All actions, in the order of a screwing task.
    pub const ALL: [Action; 7] = [
        Action::Re,
        Action::Pi,
        Action::Ca,
        Action::Pl,
        Action::Fm,
        Action::Sc,
        Action::Rl,
    ];

    /// The two-letter code (`"Re"`, `"Pi"`, ...).
    pub fn code(self) -> &'static str {
        match self {
            Action::Re => "Re",
            Action::Pi => "Pi",
            Action::Ca => "Ca",
            Action::Pl => "Pl",
            Action::Fm => "Fm",
            Action::Sc => "Sc",
            Action::Rl => "Rl",
        }
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

/// An action or task code that mantra does not know.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodeError {
    /// Not one of Re, Pi, Ca, Pl, Fm, Sc, Rl.
    #[error("unknown action code {0:?} (expected one of Re, Pi, Ca, Pl, Fm, Sc, Rl)")]
    UnknownAction(String),
    /// Not one of SL, SM, SH, C5, C10.
    #[error("unknown task {0:?} (expected one of SL, SM, SH, C5, C10)")]
    UnknownTask(String),
}

impl FromStr for Action {
    type Err = CodeError;

    /// Parses an exact action code (`"Ca"`), surrounding blanks ignored.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let code = s.trim();
        Action::ALL
            .into_iter()
            .find(|a| a.code() == code)
            .ok_or_else(|| CodeError::UnknownAction(code.to_string()))
    }
}

impl TryFrom<String> for Action {
    type Error = CodeError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<Action> for String {
    fn from(a: Action) -> String {
        a.code().to_string()
    }
}

/// One of the paper's five tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(try_from = "String", into = "String")]
pub enum DemonstratedTask {
    /// Screwing low, at 0.60 m.
    SL,
    /// Screwing at middle height, 1.15 m.
    SM,
    /// Screwing high, at 1.75 m.
    SH,
    /// Carrying 5 kg with both hands from a 0.55 m table to a 0.20 m shelf.
    C5,
    /// Carrying 10 kg with both hands from a 0.55 m table to a 1.10 m shelf.
    C10,
}

/// The actions of a screwing task, in order.
const SCREWING_ACTIONS: [Action; 7] = Action::ALL;
/// The actions of a carrying task, in order.
const CARRYING_ACTIONS: [Action; 3] = [Action::Pi, Action::Ca, Action::Pl];

impl DemonstratedTask {
    /// All tasks.
    pub const ALL: [DemonstratedTask; 5] = [
        DemonstratedTask::SL,
        DemonstratedTask::SM,
        DemonstratedTask::SH,
        DemonstratedTask::C5,
        DemonstratedTask::C10,
    ];

    /// The code (`"SL"`, `"SM"`, `"SH"`, `"C5"`, `"C10"`).
    pub fn code(self) -> &'static str {
        match self {
            DemonstratedTask::SL => "SL",
            DemonstratedTask::SM => "SM",
            DemonstratedTask::SH => "SH",
            DemonstratedTask::C5 => "C5",
            DemonstratedTask::C10 => "C10",
        }
    }

    /// The task's actions in the order they are performed.
    pub fn actions(self) -> &'static [Action] {
        if self.is_carrying() {
            &CARRYING_ACTIONS
        } else {
            &SCREWING_ACTIONS
        }
    }

    /// True for the dual-arm carrying tasks C5 and C10.
    pub fn is_carrying(self) -> bool {
        matches!(self, DemonstratedTask::C5 | DemonstratedTask::C10)
    }

    /// Height of the screw above the floor (m) for the screwing tasks.
    pub fn screwing_height(self) -> Option<f64> {
        match self {
            DemonstratedTask::SL => Some(0.60),
            DemonstratedTask::SM => Some(1.15),
            DemonstratedTask::SH => Some(1.75),
            DemonstratedTask::C5 | DemonstratedTask::C10 => None,
        }
    }

    /// (table height, shelf height, load mass in kg) for the carrying tasks.
    pub fn carrying_setup(self) -> Option<(f64, f64, f64)> {
        match self {
            DemonstratedTask::C5 => Some((0.55, 0.20, 5.0)),
            DemonstratedTask::C10 => Some((0.55, 1.10, 10.0)),
            _ => None,
        }
    }

    /// Position of `action` in the task's sequence, `None` when the task has no such action.
    pub fn action_index(self, action: Action) -> Option<usize> {
        self.actions().iter().position(|&a| a == action)
    }
}

impl fmt::Display for DemonstratedTask {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.code())
    }
}

impl FromStr for DemonstratedTask {
    type Err = CodeError;

    /// Parses a task code in any case (`"SM"`, `"sm"`, `"c10"`).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let code = s.trim();
        DemonstratedTask::ALL
            .into_iter()
            .find(|t| t.code().eq_ignore_ascii_case(code))
            .ok_or_else(|| CodeError::UnknownTask(code.to_string()))
    }
}

impl TryFrom<String> for DemonstratedTask {
    type Error = CodeError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        s.parse()
    }
}

impl From<DemonstratedTask> for String {
    fn from(t: DemonstratedTask) -> String {
        t.code().to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip_and_tasks_ignore_case() {
        for a in Action::ALL {
            assert_eq!(a.code().parse::<Action>().unwrap(), a);
        }
        for t in DemonstratedTask::ALL {
            assert_eq!(t.code().parse::<DemonstratedTask>().unwrap(), t);
            assert_eq!(
                t.code().to_lowercase().parse::<DemonstratedTask>().unwrap(),
                t
            );
        }
        assert_eq!(
            "ca".parse::<Action>().unwrap_err().to_string(),
            "unknown action code \"ca\" (expected one of Re, Pi, Ca, Pl, Fm, Sc, Rl)"
        );
        assert_eq!(
            "S1".parse::<DemonstratedTask>().unwrap_err(),
            CodeError::UnknownTask("S1".into())
        );
    }

    #[test]
    fn task_sequences_follow_the_paper() {
        assert_eq!(DemonstratedTask::SM.actions().len(), 7);
        assert_eq!(
            DemonstratedTask::C5.actions(),
            &[Action::Pi, Action::Ca, Action::Pl]
        );
        assert_eq!(DemonstratedTask::SH.screwing_height(), Some(1.75));
        assert_eq!(
            DemonstratedTask::C10.carrying_setup(),
            Some((0.55, 1.10, 10.0))
        );
        assert_eq!(DemonstratedTask::C5.action_index(Action::Fm), None);
        assert_eq!(DemonstratedTask::SM.action_index(Action::Fm), Some(4));
    }

    #[test]
    fn serde_uses_the_codes() {
        let v: Vec<Action> = serde_json::from_str(r#"["Ca","Pl","Fm"]"#).unwrap();
        assert_eq!(v, vec![Action::Ca, Action::Pl, Action::Fm]);
        let t: DemonstratedTask = serde_json::from_str(r#""sm""#).unwrap();
        assert_eq!(t, DemonstratedTask::SM);
        assert_eq!(
            serde_json::to_string(&DemonstratedTask::C5).unwrap(),
            r#""C5""#
        );
        assert!(serde_json::from_str::<Action>(r#""Xx""#).is_err());
    }
}
