//! What made a result: corral's version, commit and build, the world and the changes applied to it, the contenders and the seeds.

use serde::{Deserialize, Serialize};

/// FNV-1a over the world file's text: enough to tell two worlds apart.
pub fn world_hash(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// The commit corral was built from (`-dirty` when its tree had changes,
/// `-unknown` when git could not say, `unknown` when git could not name
/// the commit), or `None` when it was not built from a git checkout (set
/// by build.rs through [`crate::commit_stamp::commit_stamp`]).
pub fn git_commit() -> Option<&'static str> {
    option_env!("CORRAL_GIT_COMMIT").filter(|c| !c.is_empty())
}

/// The cargo features this build has that change results or their speed.
pub fn build_features() -> Vec<String> {
    let mut features = Vec::new();
    if cfg!(feature = "enhanced-determinism") {
        features.push("enhanced-determinism".to_owned());
    }
    if cfg!(feature = "parallel") {
        features.push("parallel".to_owned());
    }
    features
}

/// What made one run: this build, the world (path, hash of the text that
/// ran, with the faults it holds after `--fault`), the algorithm and seed,
/// and the command line. `corral run --summary-json` writes it beside the
/// summary, and a log's `corral` metadata holds the same keys.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunProvenance {
    /// corral's version.
    pub corral_version: String,
    /// The commit corral was built from, if known.
    pub git_commit: Option<String>,
    /// Cargo features of the build.
    pub build_features: Vec<String>,
    /// The world file, as given.
    pub world_path: String,
    /// FNV-1a hash of the world file's text ([`world_hash`]).
    pub world_hash: String,
    /// The run's `[[faults]]` entries (the world's and `--fault`'s), as TOML.
    pub faults: Vec<String>,
    /// The hunters' contender.
    pub algorithm: String,
    /// The run's seed.
    pub seed: u64,
    /// The command line.
    pub command_line: Vec<String>,
}

impl RunProvenance {
    /// The record of `sim`, started by this process.
    pub fn of(sim: &crate::Simulation) -> Self {
        let spec = &sim.spec;
        Self {
            corral_version: env!("CARGO_PKG_VERSION").to_owned(),
            git_commit: git_commit().map(str::to_owned),
            build_features: build_features(),
            world_path: spec.path.display().to_string(),
            world_hash: world_hash(&spec.source),
            faults: spec
                .file
                .faults
                .iter()
                .map(|f| {
                    toml::to_string(f)
                        .map(|t| t.trim().replace('\n', ", "))
                        .unwrap_or_default()
                })
                .collect(),
            algorithm: sim.algorithm_name.clone(),
            seed: sim.seed,
            command_line: std::env::args_os()
                .map(|a| a.to_string_lossy().into_owned())
                .collect(),
        }
    }
}

/// Everything that determines a study's results, recorded in every
/// output of `compare`, `sweep` and `merge`, so a result says how it was
/// made and two results can say how they differ. It holds nothing that
/// depends on where or how the work was split (paths, shards, command
/// lines): merged shards carry the same record as one unsharded run.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// corral's version.
    pub corral_version: String,
    /// See [`git_commit`].
    pub git_commit: Option<String>,
    /// See [`build_features`].
    pub build_features: Vec<String>,
    /// The world file's name and a hash of the text that ran (FNV-1a, 64 bits).
    pub world: String,
    /// FNV-1a hash of the world file's text ([`world_hash`]).
    pub world_hash: String,
    /// `--fault` entries added to the world's own, as given.
    pub faults: Vec<String>,
    /// World keys changed on the command line (`--set key=value`).
    pub overrides: Vec<String>,
    /// The contenders in the order given, and the one the others are paired against.
    pub algorithms: Vec<String>,
    /// The contender every other is paired against.
    pub reference: String,
    /// Trials per contender use seeds `seed_base .. seed_base + trials`.
    pub seed_base: u64,
    /// Trials per contender.
    pub trials: usize,
}

/// `items` joined with "; ", or "none".
fn list(items: &[String]) -> String {
    if items.is_empty() {
        "none".to_owned()
    } else {
        items.join("; ")
    }
}

impl Provenance {
    /// This build's record of a study of `world` (its name and the text that ran).
    pub fn of_this_build(world: &str, world_text: &str) -> Self {
        Self {
            corral_version: env!("CARGO_PKG_VERSION").to_owned(),
            git_commit: git_commit().map(str::to_owned),
            build_features: build_features(),
            world: world.to_owned(),
            world_hash: world_hash(world_text),
            faults: Vec::new(),
            overrides: Vec::new(),
            algorithms: Vec::new(),
            reference: String::new(),
            seed_base: 0,
            trials: 0,
        }
    }

    /// The record on one line, for a figure's description.
    pub fn one_line(&self) -> String {
        format!(
            "corral {} ({}, features: {}); world {} (hash {}); faults: {}; overrides: {}; contenders {} (reference {}); seeds {} .. {}",
            self.corral_version,
            self.git_commit.as_deref().map_or_else(
                || "not built from git".to_owned(),
                |c| format!("commit {c}")
            ),
            if self.build_features.is_empty() {
                "default".to_owned()
            } else {
                self.build_features.join("+")
            },
            self.world,
            self.world_hash,
            list(&self.faults),
            list(&self.overrides),
            self.algorithms.join(", "),
            self.reference,
            self.seed_base,
            self.seed_base
                .saturating_add(self.trials as u64)
                .saturating_sub(1),
        )
    }

    /// How `other` differs from this record, one line per field, in words
    /// (empty when they are the same study).
    pub fn differences(&self, other: &Self) -> Vec<String> {
        let mut lines = Vec::new();
        let mut field = |name: &str, mine: String, theirs: String| {
            if mine != theirs {
                lines.push(format!("{name}: {mine} -> {theirs}"));
            }
        };
        field(
            "corral version",
            self.corral_version.clone(),
            other.corral_version.clone(),
        );
        let commit = |c: &Option<String>| c.clone().unwrap_or_else(|| "not from git".to_owned());
        field(
            "commit",
            commit(&self.git_commit),
            commit(&other.git_commit),
        );
        field(
            "build features",
            list(&self.build_features),
            list(&other.build_features),
        );
        field("world", self.world.clone(), other.world.clone());
        field(
            "world file hash",
            self.world_hash.clone(),
            other.world_hash.clone(),
        );
        field("faults", list(&self.faults), list(&other.faults));
        field("overrides", list(&self.overrides), list(&other.overrides));
        field(
            "contenders",
            self.algorithms.join(", "),
            other.algorithms.join(", "),
        );
        field("reference", self.reference.clone(), other.reference.clone());
        let seeds = |p: &Self| {
            format!(
                "{} .. {}",
                p.seed_base,
                p.seed_base
                    .saturating_add(p.trials as u64)
                    .saturating_sub(1)
            )
        };
        field("seeds", seeds(self), seeds(other));
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_each_changed_field_and_nothing_else() {
        let mut a = Provenance::of_this_build("paper.toml", "x = 1");
        a.seed_base = 1;
        a.trials = 10;
        assert!(a.differences(&a.clone()).is_empty());
        let mut b = a.clone();
        b.faults
            .push("kind = \"stop\", robot = \"leader\", at_s = 10".to_owned());
        b.world_hash = "0".repeat(16);
        let lines = b.differences(&a);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[0].starts_with("world file hash: 0000"), "{lines:?}");
        assert!(lines[1].starts_with("faults: kind = \"stop\""), "{lines:?}");
        assert!(lines[1].ends_with("-> none"), "{lines:?}");
    }
}
