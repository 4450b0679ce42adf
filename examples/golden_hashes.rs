//! The golden scenarios' trajectory hashes, run on N threads at once (as
//! `compare --jobs N` runs runs): `cargo run --release --example golden_hashes -- 2`
//! (add `--features enhanced-determinism` for that build's hashes).
use std::path::Path;

use corral::metrics::TrajectoryHash;
use corral::{Simulation, WorldSpec};

fn main() {
    let jobs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1);
    let mut worlds: Vec<_> = std::fs::read_dir("worlds/golden")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    worlds.sort();
    let hashes: Vec<String> = corral::experiments::run_side_by_side(jobs, &worlds, |world| {
        let spec = WorldSpec::load(Path::new(world))?;
        let mut sim = Simulation::new(&spec, None, None)?;
        let mut hash = TrajectoryHash::new(60);
        let end = (spec.file.timing.max_time_s / spec.dt_s()).round() as u64;
        while sim.steps() < end && sim.step_with(&mut hash)?.is_none() {}
        Ok(hash.hex())
    })
    .unwrap();
    println!("build {} on {jobs} threads", corral::logging::build_name());
    for (world, hash) in worlds.iter().zip(hashes) {
        println!(
            "{:<18} {hash}",
            world.file_stem().unwrap().to_string_lossy()
        );
    }
}
