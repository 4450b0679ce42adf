//! What a `compare` output holds, written last as its completion mark: which world, algorithms, seeds and shard.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{CorralError, Result};
use crate::experiments::shard::Shard;
use crate::files::write_atomically;

/// `shard.json` in a compare output directory. It is written after every
/// other output, in one rename, so a directory without it (a task killed
/// mid-run) is never taken for a finished shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardManifest {
    /// The world file's name and a hash of its text (FNV-1a, 64 bits).
    pub world: String,
    pub world_hash: String,
    pub algorithms: Vec<String>,
    pub seed_base: u64,
    /// Trials per algorithm over all shards.
    pub trials: usize,
    pub shard_index: usize,
    pub shard_count: usize,
    /// Rows this shard's trials.csv holds.
    pub rows: usize,
}

pub const MANIFEST_FILE: &str = "shard.json";

/// FNV-1a over the world file's text: enough to tell two worlds apart.
pub fn world_hash(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{hash:016x}")
}

impl ShardManifest {
    pub fn new(
        world: &str,
        world_text: &str,
        algorithms: &[String],
        seed_base: u64,
        trials: usize,
        shard: Shard,
        rows: usize,
    ) -> Self {
        Self {
            world: world.to_owned(),
            world_hash: world_hash(world_text),
            algorithms: algorithms.to_vec(),
            seed_base,
            trials,
            shard_index: shard.index,
            shard_count: shard.count,
            rows,
        }
    }

    pub fn write(&self, dir: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).expect("manifest serialises") + "\n";
        write_atomically(&dir.join(MANIFEST_FILE), text.as_bytes())
    }

    /// The manifest of `dir`, or `None` when it has none (an unfinished shard).
    pub fn read(dir: &Path) -> Result<Option<Self>> {
        let path = dir.join(MANIFEST_FILE);
        let text = match std::fs::read_to_string(&path) {
            Ok(text) => text,
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(source) => return Err(CorralError::Read { path, source }),
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| CorralError::Argument {
                what: path.display().to_string(),
                problem: format!("not a corral shard manifest: {e}"),
            })
    }

    /// The run the shard belongs to, without the shard's own place in it.
    pub fn run_key(&self) -> (String, String, Vec<String>, u64, usize, usize) {
        (
            self.world.clone(),
            self.world_hash.clone(),
            self.algorithms.clone(),
            self.seed_base,
            self.trials,
            self.shard_count,
        )
    }
}
