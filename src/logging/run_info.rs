//! What a run log says about itself before the first message: the metadata record and the world file.

use std::collections::BTreeMap;

use crate::simulation::Simulation;

/// What a run log says about itself before the first message.
#[derive(Debug, Clone, PartialEq)]
pub struct RunInfo {
    /// The `corral` metadata record: seed, algorithm, world path, version, build...
    pub metadata: BTreeMap<String, String>,
    /// Name and text of the world file, attached verbatim.
    pub world_name: String,
    /// The world file's text, embedded as an attachment.
    pub world_text: String,
}

/// Which build writes logs: `enhanced-determinism` (the same bits on every
/// machine) or `default` (bit-identical only on the machine that ran it).
pub fn build_name() -> &'static str {
    if cfg!(feature = "enhanced-determinism") {
        "enhanced-determinism"
    } else {
        "default"
    }
}

/// The metadata a log opens with.
pub fn run_info(sim: &Simulation) -> RunInfo {
    let spec = &sim.spec;
    let mut metadata = BTreeMap::new();
    metadata.insert("seed".to_owned(), sim.seed.to_string());
    metadata.insert("algorithm".to_owned(), sim.algorithm_name.clone());
    metadata.insert("world".to_owned(), spec.path.display().to_string());
    metadata.insert(
        "corral_version".to_owned(),
        env!("CARGO_PKG_VERSION").to_owned(),
    );
    metadata.insert(
        "log_rate_hz".to_owned(),
        spec.file.logging.rate_hz.to_string(),
    );
    metadata.insert("physics_dt_s".to_owned(), spec.dt_s().to_string());
    metadata.insert("build".to_owned(), build_name().to_owned());
    let provenance = crate::provenance::RunProvenance::of(sim);
    metadata.insert(
        "git_commit".to_owned(),
        provenance
            .git_commit
            .clone()
            .unwrap_or_else(|| "not built from git".to_owned()),
    );
    metadata.insert(
        "build_features".to_owned(),
        if provenance.build_features.is_empty() {
            "default".to_owned()
        } else {
            provenance.build_features.join("+")
        },
    );
    metadata.insert("world_hash".to_owned(), provenance.world_hash.clone());
    metadata.insert(
        "faults".to_owned(),
        serde_json::to_string(&provenance.faults).expect("strings serialise"),
    );
    metadata.insert(
        "command_line".to_owned(),
        serde_json::to_string(&provenance.command_line).expect("strings serialise"),
    );
    // The run's time limit, which `--duration` may have changed from the world file's.
    metadata.insert(
        "max_time_s".to_owned(),
        spec.file.timing.max_time_s.to_string(),
    );
    RunInfo {
        metadata,
        world_name: spec.name(),
        world_text: spec.source.clone(),
    }
}
