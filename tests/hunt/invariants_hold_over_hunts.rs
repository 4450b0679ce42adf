//! `--check-invariants` over many hunts: 200 seeded paper hunts per
//! algorithm and 20 per algorithm on the border, corner, obstacle and
//! two-target worlds, with no violation; and the check can fail.

use std::path::Path;

use corral::experiments::run_side_by_side;
use corral::metrics::InvariantCheck;
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

fn violations(world: &str, seeds: u64) -> Vec<String> {
    let spec = WorldSpec::load(Path::new(world)).unwrap();
    let runs: Vec<(Algorithm, u64)> = [Algorithm::Adaptive, Algorithm::Rigid]
        .into_iter()
        .flat_map(|a| (1..=seeds).map(move |s| (a, s)))
        .collect();
    // Side by side on threads of their own, as `compare` runs them (a
    // rayon pool here would nest runs on one stack with `--features
    // parallel`).
    let found = run_side_by_side(2, &runs, |&(algorithm, seed)| {
        let mut sim = Simulation::new(&spec, Some(seed), Some(algorithm)).unwrap();
        let mut check = InvariantCheck::new();
        while sim.step_with(&mut check).unwrap().is_none() && check.violation().is_none() {}
        Ok(check
            .violation()
            .map(|v| format!("{world} {} seed {seed}: {v}", algorithm.name())))
    })
    .unwrap();
    found.into_iter().flatten().collect()
}

#[test]
fn invariants_hold_over_200_paper_hunts_per_algorithm() {
    let found = violations("worlds/paper.toml", 200);
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn invariants_hold_at_borders_corners_obstacles_and_two_targets() {
    let mut found = Vec::new();
    for world in [
        "worlds/border.toml",
        "worlds/corner.toml",
        "worlds/obstacles.toml",
        "worlds/two_targets.toml",
    ] {
        found.extend(violations(world, 20));
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// A robot moved outside the arena is reported with the time, the robot,
/// the quantity, its value and the limit.
#[test]
fn a_robot_outside_the_arena_is_reported() {
    let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
    let mut sim = Simulation::new(&spec, Some(1), None).unwrap();
    let mut check = InvariantCheck::new();
    sim.step_with(&mut check).unwrap();
    assert!(check.violation().is_none());
    // Teleported by the test (the simulator never writes poses): 1 cm past the left wall.
    let handle = sim.scene.robots[2].body;
    let body = sim.scene.world.bodies.get_mut(handle).unwrap();
    body.set_translation(rapier2d::math::Vector::new(-1.0, 75.0), true);
    check.record_now(&sim);
    let violation = check.violation().expect("reported").clone();
    assert_eq!(violation.robot, 2);
    assert!(violation.quantity.contains("arena"), "{violation}");
    assert!(violation.value < violation.limit, "{violation}");
}
