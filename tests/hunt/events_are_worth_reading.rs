//! The event log narrates instead of flooding: "detects target" once per
//! sighting and never of a captured target, and the shipped hunts log at
//! most 2 events per simulated second per 10 robots.

use std::collections::BTreeMap;
use std::path::Path;

use corral::mission::{EventKind, MissionEvent};
use corral::{Simulation, WorldSpec};

fn events_of(world: &str) -> (Simulation, Vec<MissionEvent>) {
    let spec = WorldSpec::load(Path::new(world)).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let mut events = Vec::new();
    loop {
        let done = sim.step().is_some();
        events.extend(sim.step_events().iter().cloned());
        if done {
            break;
        }
    }
    (sim, events)
}

#[test]
fn detections_are_once_per_sighting_and_never_of_a_captured_target() {
    let (sim, events) = events_of("worlds/two_targets.toml");
    let captured_at: BTreeMap<usize, f64> = sim
        .summary(0.0)
        .targets
        .iter()
        .filter_map(|t| t.capture_time_s.map(|at| (t.id, at)))
        .collect();
    let mut per_pair: BTreeMap<(usize, String), usize> = BTreeMap::new();
    for event in events.iter().filter(|e| e.kind == EventKind::Detection) {
        let target: usize = event.text.rsplit(' ').next().unwrap().parse().unwrap();
        if let Some(&at) = captured_at.get(&target) {
            assert!(
                event.time_s <= at + 1e-9,
                "{} after target {target}'s capture at {at} s",
                event.text
            );
        }
        *per_pair.entry((target, event.text.clone())).or_default() += 1;
    }
    let worst = per_pair.values().max().copied().unwrap_or(0);
    assert!(
        worst <= 4,
        "a hunter detected the same target {worst} times: {per_pair:?}"
    );
}

#[test]
fn shipped_hunts_log_at_most_two_events_per_second_per_ten_robots() {
    for world in [
        "worlds/paper.toml",
        "worlds/two_targets.toml",
        "worlds/obstacles.toml",
        "worlds/border.toml",
    ] {
        let (sim, events) = events_of(world);
        let rate = events.len() as f64 / sim.time_s() / (sim.robot_count() as f64 / 10.0);
        assert!(
            rate <= 2.0,
            "{world}: {} events in {:.1} s for {} robots ({rate:.2} per s per 10 robots)",
            events.len(),
            sim.time_s(),
            sim.robot_count()
        );
    }
}
