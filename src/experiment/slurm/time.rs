//! Durations in Slurm's formats: the `--time` limit of the jobs and the `--timeout` of
//! `--wait`.

use std::fmt;
use std::time::Duration;

use super::SlurmError;

/// A Slurm time limit, `D-HH:MM:SS`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SlurmTime {
    /// Days.
    pub days: u32,
    /// Hours (any number when there are no days, below 24 after `D-`).
    pub hours: u32,
    /// Minutes, below 60.
    pub minutes: u32,
    /// Seconds, below 60.
    pub seconds: u32,
}

impl SlurmTime {
    /// Parses `HH:MM:SS` or `D-HH:MM:SS` (minutes and seconds two digits each).
    pub fn parse(text: &str) -> Result<SlurmTime, SlurmError> {
        let bad = || SlurmError::Time(text.to_string());
        let number = |s: &str, max_len: usize| -> Result<u32, SlurmError> {
            if s.is_empty() || s.len() > max_len || !s.bytes().all(|b| b.is_ascii_digit()) {
                return Err(bad());
            }
            s.parse().map_err(|_| bad())
        };
        let (days, clock) = match text.split_once('-') {
            Some((d, c)) => (Some(number(d, 3)?), c),
            None => (None, text),
        };
        let parts: Vec<&str> = clock.split(':').collect();
        let [h, m, s] = parts.as_slice() else {
            return Err(bad());
        };
        let hours = number(h, if days.is_some() { 2 } else { 4 })?;
        let (minutes, seconds) = (number(m, 2)?, number(s, 2)?);
        if m.len() != 2 || s.len() != 2 || minutes >= 60 || seconds >= 60 {
            return Err(bad());
        }
        if days.is_some() && hours >= 24 {
            return Err(bad());
        }
        let time = SlurmTime {
            days: days.unwrap_or(0),
            hours,
            minutes,
            seconds,
        };
        if time.days == 0 && hours == 0 && minutes == 0 && seconds == 0 {
            return Err(bad());
        }
        Ok(time)
    }
}

impl SlurmTime {
    /// The time limit as a duration.
    pub fn duration(&self) -> Duration {
        Duration::from_secs(
            ((u64::from(self.days) * 24 + u64::from(self.hours)) * 60 + u64::from(self.minutes))
                * 60
                + u64::from(self.seconds),
        )
    }
}

/// Parses the `--timeout` of `--wait`: `N` followed by `s`, `m`, `h` or `d` (`90s`, `45m`,
/// `2h`, `1d`), or a Slurm time `HH:MM:SS` / `D-HH:MM:SS`; more than zero.
pub fn parse_timeout(text: &str) -> Result<Duration, SlurmError> {
    let bad = || SlurmError::Timeout(text.to_string());
    if let Ok(time) = SlurmTime::parse(text) {
        return Ok(time.duration());
    }
    let unit = match text.chars().last() {
        Some('s') => 1,
        Some('m') => 60,
        Some('h') => 3600,
        Some('d') => 86_400,
        _ => return Err(bad()),
    };
    let number = &text[..text.len() - 1];
    if number.is_empty() || number.len() > 9 || !number.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let n: u64 = number.parse().map_err(|_| bad())?;
    if n == 0 {
        return Err(bad());
    }
    Ok(Duration::from_secs(n * unit))
}

impl fmt::Display for SlurmTime {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.days > 0 {
            write!(f, "{}-", self.days)?;
        }
        write!(
            f,
            "{:02}:{:02}:{:02}",
            self.hours, self.minutes, self.seconds
        )
    }
}
