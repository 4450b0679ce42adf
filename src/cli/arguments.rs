//! What the subcommands share: the algorithm and `--fault` arguments, and default output paths.

use std::path::{Path, PathBuf};

use corral::WorldSpec;
use corral::world::Algorithm;

/// `spec` with the `--fault` entries added (validated like the world's own).
pub(super) fn with_faults(spec: WorldSpec, faults: &[String]) -> anyhow::Result<WorldSpec> {
    Ok(spec.with_fault_entries(faults)?)
}

pub(super) fn parse_algorithm(text: &str) -> Result<Algorithm, String> {
    match text {
        "adaptive" => Ok(Algorithm::Adaptive),
        "rigid" => Ok(Algorithm::Rigid),
        "patrol" => Ok(Algorithm::Patrol),
        "scripted" => Ok(Algorithm::Scripted),
        other => Err(format!(
            "unknown algorithm `{other}` (adaptive, rigid, patrol, scripted)"
        )),
    }
}

pub(super) use corral::experiments::plural;

pub(super) fn world_stem(world: &Path) -> String {
    world
        .file_stem()
        .map_or_else(|| "world".into(), |s| s.to_string_lossy().into_owned())
}

/// Default output directory of `compare` and `sweep`: runs/<kind>-<world stem>.
pub(super) fn default_output(world: &Path, kind: &str) -> PathBuf {
    PathBuf::from("runs").join(format!("{kind}-{}", world_stem(world)))
}

/// Default log path: runs/<world stem>-<algorithm>-seed<N>.mcap.
pub(super) fn default_log_path(world: &Path, algorithm: Algorithm, seed: u64) -> PathBuf {
    PathBuf::from("runs").join(format!(
        "{}-{}-seed{seed}.mcap",
        world_stem(world),
        algorithm.name()
    ))
}
