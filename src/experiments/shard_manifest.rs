//! What a `compare` output holds, written last as its completion mark: the study's provenance and the shard.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{CorralError, Result};
use crate::experiments::contender_order::ContenderOrder;
use crate::experiments::shard::Shard;
use crate::experiments::trial_result::TrialResult;
use crate::files::{read_regular_text, write_atomically};
use crate::provenance::Provenance;

/// The most trials per algorithm a run (and so a manifest) may hold.
pub const MAX_TRIALS: usize = 1_000_000;

/// `shard.json` in a compare output directory. It is written after every
/// other output, in one rename, so a directory without it (a task killed
/// mid-run) is never taken for a finished shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardManifest {
    /// The study the shard belongs to: world, contenders, seeds, faults, build.
    pub provenance: Provenance,
    /// The shard's index, from 0.
    pub shard_index: usize,
    /// How many shards the study has.
    pub shard_count: usize,
    /// Rows this shard's trials.csv holds.
    pub rows: usize,
}

/// The manifest's file name in a compare output directory.
pub const MANIFEST_FILE: &str = "shard.json";

impl ShardManifest {
    /// The manifest of `shard` of the study `provenance` describes, holding `rows` trials.
    pub fn new(provenance: Provenance, shard: Shard, rows: usize) -> Self {
        Self {
            provenance,
            shard_index: shard.index,
            shard_count: shard.count,
            rows,
        }
    }

    /// Write it as `dir/shard.json`, atomically.
    pub fn write(&self, dir: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).expect("manifest serialises") + "\n";
        write_atomically(&dir.join(MANIFEST_FILE), text.as_bytes())
    }

    /// The manifest of `dir`, or `None` when it has none (an unfinished
    /// shard). Its counts are checked before anything is sized by them.
    pub fn read(dir: &Path) -> Result<Option<Self>> {
        let path = dir.join(MANIFEST_FILE);
        if std::fs::symlink_metadata(&path).is_err() {
            return Ok(None);
        }
        let text = read_regular_text(&path)?;
        let bad = |problem: String| CorralError::Argument {
            what: path.display().to_string(),
            problem,
        };
        let manifest: Self = serde_json::from_str(&text)
            .map_err(|e| bad(format!("not a corral shard manifest: {e}")))?;
        let study = &manifest.provenance;
        if study.trials == 0 || study.trials > MAX_TRIALS {
            return Err(bad(format!(
                "trials {} is outside 1..={MAX_TRIALS}",
                study.trials
            )));
        }
        if manifest.shard_count == 0 || manifest.shard_count > study.trials {
            return Err(bad(format!(
                "shard_count {} is outside 1..={} (its trials)",
                manifest.shard_count, study.trials
            )));
        }
        if manifest.shard_index >= manifest.shard_count {
            return Err(bad(format!(
                "shard_index {} is not below shard_count {}",
                manifest.shard_index, manifest.shard_count
            )));
        }
        if let Err(error) = ContenderOrder::new(&study.algorithms, Some(&study.reference)) {
            return Err(bad(format!("its contenders: {error}")));
        }
        if study.seed_base.checked_add(study.trials as u64).is_none() {
            return Err(bad(format!("seed_base {} overflows", study.seed_base)));
        }
        Ok(Some(manifest))
    }

    /// The shard this manifest describes.
    pub fn shard(&self) -> Shard {
        Shard {
            index: self.shard_index,
            count: self.shard_count,
        }
    }

    /// Check that `rows`, read from `file`, are exactly this shard's: its
    /// world, its algorithms, each of its seeds once per algorithm and no
    /// other (every value finite, which parsing already ensures). Errors
    /// name the file and the row.
    pub fn check_rows(&self, rows: &[TrialResult], file: &Path) -> Result<()> {
        let bad = |what: String, problem: String| CorralError::Argument { what, problem };
        let shard = self.shard();
        let study = &self.provenance;
        let mut seen = std::collections::BTreeSet::new();
        for (k, row) in rows.iter().enumerate() {
            let at = format!("{}: row {}", file.display(), k + 2);
            if row.world != study.world {
                return Err(bad(
                    at,
                    format!("world `{}`, not the shard's `{}`", row.world, study.world),
                ));
            }
            if !study.algorithms.contains(&row.algorithm) {
                return Err(bad(
                    at,
                    format!(
                        "algorithm `{}` is not one of {}",
                        row.algorithm,
                        study.algorithms.join(", ")
                    ),
                ));
            }
            let offset = row.seed.checked_sub(study.seed_base).map(|o| o as usize);
            if !offset.is_some_and(|o| o < study.trials && shard.contains(o)) {
                return Err(bad(
                    at,
                    format!(
                        "seed {} is not one of shard {}/{}'s seeds (from {}, {} trials)",
                        row.seed, self.shard_index, self.shard_count, study.seed_base, study.trials
                    ),
                ));
            }
            if !seen.insert((row.algorithm.clone(), row.seed)) {
                return Err(bad(
                    at,
                    format!("{} seed {} appears twice", row.algorithm, row.seed),
                ));
            }
        }
        let expected =
            (0..study.trials).filter(|&k| shard.contains(k)).count() * study.algorithms.len();
        if rows.len() != expected || self.rows != expected {
            return Err(bad(
                file.display().to_string(),
                format!(
                    "{} rows (manifest: {}), but shard {}/{} of {} trials x {} algorithms has {expected}",
                    rows.len(),
                    self.rows,
                    self.shard_index,
                    self.shard_count,
                    study.trials,
                    study.algorithms.len()
                ),
            ));
        }
        Ok(())
    }

    /// The contenders in their order, with the reference.
    pub fn order(&self) -> ContenderOrder {
        ContenderOrder::new(
            &self.provenance.algorithms,
            Some(&self.provenance.reference),
        )
        .expect("checked when read")
    }
}
