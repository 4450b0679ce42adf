//! Runs are reproducible: the same world and seed give bit-identical
//! trajectories and energies; another seed gives another spawn; every
//! shipped world loads.

use std::path::Path;

use corral::{Simulation, WorldSpec};

/// Every robot's pose, velocity and energy as raw bits, after every step.
fn trace(spec: &WorldSpec, seed: u64, seconds: f64) -> Vec<u64> {
    let mut sim = Simulation::new(spec, Some(seed), None).unwrap();
    let mut bits = Vec::new();
    for _ in 0..(seconds / spec.dt_s()) as usize {
        sim.step();
        for i in 0..sim.robot_count() {
            let body = sim.scene.body(i);
            let p = body.translation();
            let v = body.linvel();
            bits.extend(
                [p.x, p.y, body.rotation().angle(), v.x, v.y, body.angvel()]
                    .map(|f| u64::from(f.to_bits())),
            );
            bits.push(sim.energy_used(i).to_bits());
        }
    }
    bits
}

#[test]
fn same_world_and_seed_are_bit_identical() {
    for world in ["worlds/paper.toml", "worlds/obstacles.toml"] {
        let spec = WorldSpec::load(Path::new(world)).unwrap();
        let a = trace(&spec, 7, 20.0);
        let b = trace(&spec, 7, 20.0);
        assert_eq!(a.len(), b.len());
        assert!(a == b, "{world}: two runs with seed 7 differ");
    }
}

#[test]
fn different_seed_changes_the_random_spawn() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let first = |seed| {
        let sim = Simulation::new(&spec, Some(seed), None).unwrap();
        let p = sim.scene.body(0).translation();
        (p.x.to_bits(), p.y.to_bits())
    };
    assert_ne!(first(1), first(2));
    assert_eq!(first(3), first(3));
}

#[test]
fn every_world_file_loads_and_spawns() {
    let mut count = 0;
    let golden = std::fs::read_dir("worlds/golden").unwrap();
    for entry in std::fs::read_dir("worlds").unwrap().chain(golden) {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let spec = WorldSpec::load(&path).unwrap_or_else(|e| panic!("{e}"));
            Simulation::new(&spec, None, None).unwrap_or_else(|e| panic!("{e}"));
            count += 1;
        }
    }
    assert!(count >= 16, "found {count} worlds");
}
