//! Shards: deterministic, disjoint slices of a sweep's runs (run `k` in shard `k mod N`).

use super::SweepError;

/// A slice `index / count` of a sweep (0-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This slice, `0 <= index < count`.
    pub index: usize,
    /// Number of slices.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N`.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard(text.to_string());
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether run `k` belongs to this slice (`k mod count == index`).
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index
    }

    /// The summary file of this shard.
    pub fn summary_file(&self) -> String {
        format!("summary.shard-{}-of-{}.csv", self.index, self.count)
    }
}
