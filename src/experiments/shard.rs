//! `--shard I/N`: the I-th (from 0) of N disjoint slices of a trial list.

use crate::error::{CorralError, Result};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
/// Shard `index` of `count`: the trials whose position in the plan is `index` modulo `count`.
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// How many shards the study has.
    pub count: usize,
}

impl Shard {
    /// The whole study as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` with 0 <= I < N.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |problem: String| CorralError::Argument {
            what: format!("--shard {text}"),
            problem,
        };
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 0/4".to_owned()))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{i}` is not a shard index")))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| bad(format!("`{n}` is not a shard count")))?;
        if count == 0 {
            return Err(bad("the shard count must be at least 1".to_owned()));
        }
        if index >= count {
            return Err(bad(format!("the index must lie in 0..{count} (0-based)")));
        }
        Ok(Self { index, count })
    }

    /// Whether the k-th item of the list (seed order) belongs to this shard.
    pub fn contains(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_partition() {
        let s = Shard::parse("1/3").unwrap();
        assert_eq!(s, Shard { index: 1, count: 3 });
        let hits: Vec<usize> = (0..7).filter(|&k| s.contains(k)).collect();
        assert_eq!(hits, vec![1, 4]);
        for bad in ["3/3", "1", "a/2", "1/0", "-1/2", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
