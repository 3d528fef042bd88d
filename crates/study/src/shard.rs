//! Deterministic subsets of a study for job arrays (Slurm `--array=1-N`): shard `I/N` takes
//! the trials at positions `I-1, I-1+N, I-1+2N, …` of the study's trial order
//! ([`crate::manifest::Study::jobs`]), so the N shards are disjoint, their union is the study,
//! and their sizes differ by at most one.

use crate::manifest::TrialJob;

/// Shard `index` of `count` (1-based: `1/4` … `4/4`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1 ≤ index ≤ count.
    pub index: usize,
    /// Number of shards, ≥ 1.
    pub count: usize,
}

impl Shard {
    /// Parses `I/N` (1 ≤ I ≤ N); the error says what to give.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || {
            format!(
                "--shard {s}: give I/N with 1 ≤ I ≤ N, e.g. 1/4 (Slurm: --shard $SLURM_ARRAY_TASK_ID/N with --array=1-N)"
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }

    /// Whether the trial at `position` of the study's order belongs to this shard.
    pub fn contains(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }

    /// This shard's trials, in study order.
    pub fn select(&self, jobs: Vec<TrialJob>) -> Vec<TrialJob> {
        jobs.into_iter().enumerate().filter(|(k, _)| self.contains(*k)).map(|(_, j)| j).collect()
    }
}

#[cfg(test)]
#[path = "tests/shard_unit.rs"]
mod tests;
