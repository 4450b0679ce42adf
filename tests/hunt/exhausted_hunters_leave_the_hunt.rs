//! A hunter that spends its energy budget is out of the hunt, and every
//! record says so: its role is `exhausted` in the simulation, the summary
//! and the log (drawn grey), it leads no team, and its energy stops at the
//! budget, crossed at the step it reached it.

use std::path::Path;

use corral::logging::{LogFile, Role, RunRecorder};
use corral::physics::RobotKind;
use corral::{Simulation, WorldSpec};

/// worlds/two_targets.toml: hunters there run out of energy from 43 s on,
/// some as leaders and followers of a hunt still going on.
fn two_targets() -> WorldSpec {
    WorldSpec::load(Path::new("worlds/two_targets.toml")).unwrap()
}

#[test]
fn an_exhausted_hunter_is_out_of_the_hunt_in_the_simulation_and_the_summary() {
    let spec = two_targets();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let mut exhausted_seen = 0;
    while sim.step().is_none() {
        // Targets run out too; a target's role is its capture's.
        for i in (0..sim.robot_count()).filter(|&i| sim.scene.robots[i].kind == RobotKind::Hunter) {
            let Some(at_s) = sim.stats(i).exhausted_at_s else {
                continue;
            };
            exhausted_seen += 1;
            assert_eq!(
                sim.role(i),
                "exhausted",
                "robot {i} at {:.2} s",
                sim.time_s()
            );
            assert!(sim.is_out_of_hunt(i));
            assert!(sim.time_s() >= at_s);
            // The budget is all there was: never more.
            assert!(
                sim.energy_used(i) <= 1.0,
                "robot {i}: {}",
                sim.energy_used(i)
            );
            for target in 0..sim.robot_count() {
                assert_ne!(sim.leader_of(target), Some(i), "an exhausted robot leads");
            }
        }
    }
    assert!(
        exhausted_seen > 0,
        "hunters ran out of energy in this world"
    );
    let summary = sim.summary(0.0);
    let exhausted: Vec<_> = summary
        .robots
        .iter()
        .filter(|r| r.kind == "hunter" && r.energy_exhausted_at_s.is_some())
        .collect();
    assert!(exhausted.len() >= 2, "{exhausted:?}");
    for robot in &exhausted {
        assert_eq!(robot.role, "exhausted", "{robot:?}");
        assert_eq!(
            robot.energy_used_fraction.to_bits(),
            1.0f64.to_bits(),
            "{robot:?}"
        );
    }
    for target in &summary.targets {
        if let Some(leader) = target.leader {
            assert!(summary.robots[leader].energy_exhausted_at_s.is_none());
        }
    }
}

#[test]
fn the_log_draws_exhausted_hunters_as_exhausted_and_caps_their_energy() {
    let spec = two_targets();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.time_s() < 60.0 && sim.step_with(&mut recorder).unwrap().is_none() {}
    let exhausted_at: Vec<(usize, f64)> = (0..sim.robot_count())
        .filter_map(|i| sim.stats(i).exhausted_at_s.map(|t| (i, t)))
        .collect();
    assert!(!exhausted_at.is_empty());
    let log = LogFile::from_bytes("two_targets", recorder.finish(&sim, true).unwrap().unwrap());
    let mut after_exhaustion = 0;
    for (time_ns, state) in log.robot_states().unwrap() {
        assert!(
            state.energy_used <= 1.0,
            "robot {} logs {}",
            state.id,
            state.energy_used
        );
        let time_s = time_ns as f64 * 1e-9;
        if let Some(&(_, at_s)) = exhausted_at.iter().find(|(i, _)| *i == state.id as usize)
            && time_s >= at_s + 1e-6
        {
            after_exhaustion += 1;
            assert_eq!(
                state.role,
                Role::Exhausted,
                "robot {} at {time_s:.2} s",
                state.id
            );
            assert_eq!(state.energy_used, 1.0);
        }
    }
    assert!(after_exhaustion > 0);
}

#[test]
fn a_leader_frees_an_exhausted_members_slot_within_a_message_not_a_silence() {
    // The exhausted hunter's last message reaches its leader within the
    // radio's latency and two control ticks; before it sent one, the leader
    // kept the member, and its slot, for the 5 s a silent member is waited for.
    let spec = two_targets();
    let allowed_s = spec.file.communication.latency_s + 2.5 * spec.file.timing.control_period_s;
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    // Leaders still in the hunt: one whose own energy ran out leads
    // nothing (the log draws no formation for it), whatever its last view.
    let leaders_listing = |sim: &Simulation, member: usize| -> Vec<usize> {
        (0..sim.robot_count())
            .filter(|&leader| !sim.is_out_of_hunt(leader))
            .filter(|&leader| {
                sim.controller(leader).formation_view().is_some_and(|view| {
                    view.members.contains(&member)
                        || view.slots.iter().any(|(_, holder)| *holder == Some(member))
                })
            })
            .collect()
    };
    // Members when they ran out, and when.
    let mut watched: Vec<(usize, f64)> = Vec::new();
    let mut listed_before = vec![false; sim.robot_count()];
    while sim.step().is_none() && sim.time_s() < 120.0 {
        for (i, listed) in listed_before.iter_mut().enumerate() {
            match sim.stats(i).exhausted_at_s {
                None => *listed = !leaders_listing(&sim, i).is_empty(),
                Some(at_s) if *listed && !watched.iter().any(|(w, _)| *w == i) => {
                    watched.push((i, at_s));
                }
                Some(_) => {}
            }
        }
        for &(member, at_s) in &watched {
            let listing = leaders_listing(&sim, member);
            if sim.time_s() > at_s + allowed_s {
                assert!(
                    listing.is_empty(),
                    "at {:.2} s, {:.2} s after hunter {member} ran out, leaders {listing:?} still list it",
                    sim.time_s(),
                    sim.time_s() - at_s
                );
            }
        }
    }
    assert!(
        watched.len() >= 2,
        "members ran out of energy in this world while in a team: {watched:?}"
    );
}
