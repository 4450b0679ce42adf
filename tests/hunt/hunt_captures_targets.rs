//! The adaptive hunt on real physics: captures in the center, at a border
//! with 5 hunters, in a corner with 3; isolation of two targets; message loss;
//! sightings reach followers within R and not beyond.

use crate::common;

use std::path::Path;

use corral::metrics::Outcome;
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

fn load(path: &str) -> WorldSpec {
    WorldSpec::load(Path::new(path)).unwrap()
}

fn hunt(spec: &WorldSpec, seed: u64) -> Simulation {
    let mut sim = Simulation::new(spec, Some(seed), Some(Algorithm::Adaptive)).unwrap();
    sim.run_to_end(None);
    sim
}

/// The hunters in robot `target`'s hunt (leader and followers) when the run ended.
fn team_of(sim: &Simulation, target: usize) -> Vec<usize> {
    (0..sim.robot_count())
        .filter(|&i| {
            sim.controller(i)
                .hunt_status()
                .is_some_and(|s| s.target == target)
        })
        .collect()
}

#[test]
fn adaptive_captures_a_target_in_the_center() {
    let spec = common::world(
        r#"
[hunters]
count = 8
spawn.region_cm = [150.0, 40.0, 450.0, 240.0]
[targets]
count = 1
policy = "still"
spawn.poses = [[300.0, 140.0, 0.0]]
[timing]
max_time_s = 200.0
"#,
    );
    let sim = hunt(&spec, 3);
    let summary = sim.summary(0.0);
    assert_eq!(summary.outcome, Outcome::Captured, "{}", summary.to_text());
    assert_eq!(team_of(&sim, 8).len(), 8, "the center needs all eight");
    // And the paper's escaping target in the open platform.
    let paper = load("worlds/paper.toml");
    for seed in [1, 2, 3] {
        let sim = hunt(&paper, seed);
        assert_eq!(
            sim.outcome().map(|o| o.0),
            Some(Outcome::Captured),
            "paper seed {seed}"
        );
    }
}

#[test]
fn adaptive_captures_at_a_border_with_five_hunters() {
    let spec = load("worlds/border_team_of_five.toml");
    assert_eq!(spec.file.hunters.count, 5);
    let sim = hunt(&spec, 1);
    let summary = sim.summary(0.0);
    assert_eq!(summary.outcome, Outcome::Captured, "{}", summary.to_text());
    assert_eq!(team_of(&sim, 5).len(), 5, "{:?}", summary.robots);
    assert!(summary.targets[0].leader.is_some());
}

#[test]
fn adaptive_captures_in_a_corner_with_three_hunters() {
    let spec = load("worlds/corner_team_of_three.toml");
    assert_eq!(spec.file.hunters.count, 3);
    let sim = hunt(&spec, 4);
    let summary = sim.summary(0.0);
    assert_eq!(summary.outcome, Outcome::Captured, "{}", summary.to_text());
    assert_eq!(team_of(&sim, 3).len(), 3);
}

#[test]
fn two_targets_get_two_leaders_and_separate_teams() {
    let spec = load("worlds/two_targets.toml");
    let mut sim = Simulation::new(&spec, Some(1), Some(Algorithm::Adaptive)).unwrap();
    let (first, second) = (18, 19);
    let mut both_led_at = None;
    while sim.step().is_none() {
        if both_led_at.is_none()
            && sim.leader_of(first).is_some()
            && sim.leader_of(second).is_some()
        {
            both_led_at = Some(sim.time_s());
            let (a, b) = (team_of(&sim, first), team_of(&sim, second));
            assert!(
                a.iter().all(|h| !b.contains(h)),
                "teams overlap: {a:?} {b:?}"
            );
            assert_ne!(sim.leader_of(first), sim.leader_of(second));
        }
    }
    assert!(both_led_at.is_some(), "both targets got a leader");
    let summary = sim.summary(0.0);
    assert_eq!(summary.outcome, Outcome::Captured, "{}", summary.to_text());
    assert!(
        summary
            .targets
            .iter()
            .all(|t| t.captured && t.capture_time_s.is_some()),
        "{:?}",
        summary.targets
    );
    let (a, b) = (team_of(&sim, first), team_of(&sim, second));
    assert!(a.len() >= 3 && b.len() >= 3, "teams {a:?} {b:?}");
    assert!(a.iter().all(|h| !b.contains(h)));
}

#[test]
fn adaptive_hunt_survives_twenty_percent_message_loss() {
    let mut spec = load("worlds/paper.toml");
    spec.file.communication.drop_probability = 0.2;
    let spec = WorldSpec::from_file(Path::new("paper-lossy.toml"), spec.file).unwrap();
    let mut captured = 0;
    for seed in [1, 2, 3, 4] {
        let sim = hunt(&spec, seed);
        assert!(sim.radio().dropped > 0, "messages were lost");
        let lost = sim.radio().dropped as f64 / sim.radio().sent as f64;
        assert!((0.15..0.25).contains(&lost), "loss rate {lost}");
        captured += usize::from(sim.outcome().map(|o| o.0) == Some(Outcome::Captured));
    }
    assert_eq!(captured, 4);
}

#[test]
fn leader_sighting_reaches_follower_inside_range_and_not_beyond() {
    // r = 33, R = 100. Hunter 0 sees the target; hunter 1 is outside r but
    // inside R of hunter 0; hunter 2 is beyond R of every other hunter.
    let spec = common::world(
        r#"
[arena]
width_cm = 600.0
height_cm = 280.0
[hunters]
count = 3
spawn.poses = [[120.0, 140.0, 0.0], [190.0, 140.0, 0.0], [420.0, 140.0, 0.0]]
[targets]
count = 1
policy = "still"
spawn.poses = [[100.0, 140.0, 0.0]]
[communication]
range_cm = 100.0
latency_s = 0.05
[timing]
max_time_s = 10.0
"#,
    );
    let mut sim = Simulation::new(&spec, Some(1), Some(Algorithm::Adaptive)).unwrap();
    sim.run_for(0.5);
    let status = |i: usize| sim.controller(i).hunt_status();
    assert_eq!(
        status(0).map(|s| (s.target, s.leader)),
        Some((3, None)),
        "hunter 0 leads"
    );
    assert_eq!(
        status(1).map(|s| (s.target, s.leader)),
        Some((3, Some(0))),
        "hunter 1 heard the leader"
    );
    assert_eq!(status(2), None, "hunter 2 is beyond R");
}

#[test]
fn the_summary_names_each_targets_lowest_index_leader() {
    // 100 targets hunted at once: the summary's one pass over the hunters
    // must name the leader `leader_of` finds target by target.
    let spec = load("worlds/swarm_hunt.toml");
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    sim.run_for(15.0);
    let summary = sim.summary(0.0);
    let mut led = 0;
    for target in &summary.targets {
        assert_eq!(
            target.leader,
            sim.leader_of(target.id),
            "target {}",
            target.id
        );
        led += usize::from(target.leader.is_some());
    }
    assert!(
        led >= 10,
        "only {led} of 100 targets have a leader after 15 s"
    );
}
