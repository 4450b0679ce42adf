//! Teams and roles: a leader takes the paper's minimum team for the
//! target's location and sends the rest back to patrol; every target shows
//! the role `target` whatever its policy.

use crate::common;

use corral::Simulation;
use corral::logging::Frame;
use corral::metrics::Outcome;
use corral::world::Algorithm;

/// A still target against the bottom border and ten hunters near it.
fn border_with_ten() -> corral::WorldSpec {
    common::world(
        r#"
[hunters]
count = 10
spawn.region_cm = [200.0, 40.0, 400.0, 140.0]
[targets]
count = 1
policy = "still"
spawn.poses = [[300.0, 9.0, 0.0]]
[timing]
max_time_s = 300.0
"#,
    )
}

#[test]
fn a_border_target_among_ten_hunters_gets_the_minimum_team_and_the_rest_patrol() {
    let spec = border_with_ten();
    let mut captured = 0;
    for seed in 1..=4 {
        let mut sim = Simulation::new(&spec, Some(seed), Some(Algorithm::Adaptive)).unwrap();
        // A hunter that sees the target offers itself and is sent back at
        // once when the team is complete: the team may exceed 5 for a few
        // ticks (the time for the leader's release to reach it), never for long.
        let (mut streak, mut longest_streak_s) = (0, 0.0_f64);
        while sim.step().is_none() {
            let team = (0..10)
                .filter(|&i| {
                    sim.controller(i)
                        .hunt_status()
                        .is_some_and(|s| s.target == 10)
                })
                .count();
            streak = if team > 5 { streak + 1 } else { 0 };
            longest_streak_s = longest_streak_s.max(f64::from(streak) * sim.spec.dt_s());
        }
        let summary = sim.summary(0.0);
        captured += usize::from(summary.outcome == Outcome::Captured);
        let team: Vec<usize> = (0..10)
            .filter(|&i| {
                sim.controller(i)
                    .hunt_status()
                    .is_some_and(|s| s.target == 10)
            })
            .collect();
        // The border needs 5 (the adaptive formation's real slots there).
        assert!(team.len() >= 5, "seed {seed}: team {team:?}");
        assert!(
            longest_streak_s < 1.0,
            "seed {seed}: more than 5 in the team for {longest_streak_s} s"
        );
        // The other five are not in the hunt: they patrol.
        for i in (0..10).filter(|i| !team.contains(i)) {
            assert_eq!(
                summary.robots[i].role, "patrolling",
                "seed {seed}: hunter {i}"
            );
        }
    }
    assert!(captured >= 3, "captured {captured} of 4");
}

#[test]
fn every_target_shows_the_target_role_whatever_its_policy() {
    for policy in ["still", "wander", "escape", "scripted"] {
        let spec = common::world(&format!(
            r#"
algorithm = "patrol"
[hunters]
count = 2
[targets]
count = 2
policy = "{policy}"
[scripted]
segments = [{{ duration_s = 5.0, v_cm_s = 10.0 }}]
"#
        ));
        let mut sim = Simulation::new(&spec, Some(1), None).unwrap();
        sim.run_for(1.0);
        let summary = sim.summary(0.0);
        let frame = Frame::capture(&sim);
        for i in [2, 3] {
            assert_eq!(
                summary.robots[i].role, "target",
                "{policy}: summary of robot {i}"
            );
            assert_eq!(
                frame.states.robots[i].role,
                corral::logging::Role::Free,
                "{policy}: logged role of robot {i}"
            );
        }
        assert_eq!(summary.robots[0].role, "patrolling");
    }
}
