//! After a seek Foxglove draws each scene topic's latest message alone: at
//! 200 evenly spaced times of a log, the latest `/robots` and `/labels`
//! messages name every robot once, the latest `/formation` message each
//! formation once, and the latest `/contact_markers` message every contact
//! that started in the second before, also in a run whose leader is
//! stopped by a fault. A swarm draws its robots as points: the latest
//! `/robot_points` message holds every robot once, at its logged position,
//! in one colour per role.

use std::collections::BTreeMap;
use std::path::Path;

use corral::logging::{LogFile, RunRecorder};
use corral::{Simulation, WorldSpec};

/// A whole run of `world` (with `faults` added) as a log in memory.
fn log_of(world: &str, seed: u64, faults: &[&str]) -> (LogFile, usize) {
    let spec = WorldSpec::load(Path::new(world))
        .unwrap()
        .with_fault_entries(&faults.iter().map(|f| (*f).to_owned()).collect::<Vec<_>>())
        .unwrap();
    let mut sim = Simulation::new(&spec, Some(seed), None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let robots = sim.robot_count();
    let bytes = recorder.finish(&sim, false).unwrap().unwrap();
    (LogFile::from_bytes(world, bytes), robots)
}

/// Entity ids of each message on `topic`, by log time.
fn entity_ids(log: &LogFile, topic: &str) -> Vec<(u64, Vec<String>)> {
    log.messages_json(topic)
        .unwrap()
        .into_iter()
        .map(|(t, json)| {
            let ids = json["entities"]
                .as_array()
                .map(|entities| {
                    entities
                        .iter()
                        .map(|e| e["id"].as_str().unwrap().to_owned())
                        .collect()
                })
                .unwrap_or_default();
            (t, ids)
        })
        .collect()
}

/// The latest message at or before `t`.
fn latest(messages: &[(u64, Vec<String>)], t: u64) -> Option<&Vec<String>> {
    messages
        .iter()
        .rev()
        .find(|(time, _)| *time <= t)
        .map(|(_, ids)| ids)
}

fn assert_whole_at_every_sampled_time(log: &LogFile, robots: usize) {
    let robot_messages = entity_ids(log, "/robots");
    let formation_messages = entity_ids(log, "/formation");
    let end = robot_messages
        .last()
        .unwrap()
        .0
        .max(formation_messages.last().map_or(0, |m| m.0));
    let mut every_robot: Vec<String> = (0..robots).map(|i| format!("robot_{i}")).collect();
    every_robot.sort();
    let label_messages = entity_ids(log, "/labels");
    let mut every_label: Vec<String> = (0..robots).map(|i| format!("label_{i}")).collect();
    every_label.sort();
    let marker_messages = entity_ids(log, "/contact_markers");
    let starts: Vec<(u64, String)> = log
        .messages_json("/contacts")
        .unwrap()
        .into_iter()
        .filter(|(_, c)| c["phase"].as_u64().unwrap_or(0) == 0)
        .map(|(t, c)| (t, format!("contact_{}", c["id"].as_u64().unwrap_or(0))))
        .collect();
    assert!(!starts.is_empty(), "{}: no contacts", log.path.display());
    for k in 0..200u64 {
        let t = end * k / 199;
        let mut shown = latest(&robot_messages, t)
            .unwrap_or_else(|| panic!("no /robots message by {t} ns"))
            .clone();
        shown.sort();
        assert_eq!(
            shown,
            every_robot,
            "{}: /robots at {t} ns",
            log.path.display()
        );
        let mut labels = latest(&label_messages, t)
            .unwrap_or_else(|| panic!("no /labels message by {t} ns"))
            .clone();
        labels.sort();
        assert_eq!(
            labels,
            every_label,
            "{}: /labels at {t} ns",
            log.path.display()
        );
        let mut recent: Vec<String> = starts
            .iter()
            .filter(|(start, _)| *start <= t && t < start + 1_000_000_000)
            .map(|(_, id)| id.clone())
            .collect();
        recent.sort();
        let mut drawn: Vec<String> = latest(&marker_messages, t)
            .cloned()
            .unwrap_or_default()
            .into_iter()
            .filter(|id| recent.contains(id))
            .collect();
        drawn.sort();
        assert_eq!(
            drawn,
            recent,
            "{}: contact markers at {t} ns",
            log.path.display()
        );
        if let Some(formations) = latest(&formation_messages, t) {
            let mut unique = formations.clone();
            unique.sort();
            unique.dedup();
            assert_eq!(
                unique.len(),
                formations.len(),
                "{}: a formation twice at {t} ns: {formations:?}",
                log.path.display()
            );
        }
    }
}

#[test]
fn every_robot_and_each_formation_once_after_any_seek() {
    let (log, robots) = log_of("worlds/paper.toml", 3, &[]);
    assert_whole_at_every_sampled_time(&log, robots);
    let (log, robots) = log_of("worlds/two_targets.toml", 1, &[]);
    assert_whole_at_every_sampled_time(&log, robots);
}

#[test]
fn a_stopped_leaders_formation_is_not_drawn_twice() {
    for seed in [1, 3] {
        let (log, robots) = log_of(
            "worlds/paper.toml",
            seed,
            &["kind = \"stop\", robot = \"leader\", at_s = 10"],
        );
        assert_whole_at_every_sampled_time(&log, robots);
    }
}

/// A drawn point: x and y in metres, and its packed colour's bytes.
type Point = (f32, f32, [u8; 4]);

/// Each `/robot_points` message: its log time and its points.
fn points(log: &LogFile) -> Vec<(u64, Vec<Point>)> {
    log.messages("/robot_points")
        .unwrap()
        .into_iter()
        .map(|(t, message)| {
            let stride = message
                .get_field_by_name("point_stride")
                .unwrap()
                .as_u32()
                .unwrap() as usize;
            assert_eq!(stride, 16);
            let data = message.get_field_by_name("data").unwrap();
            let bytes = data.as_bytes().unwrap();
            let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
            let cloud = (0..bytes.len() / stride)
                .map(|k| {
                    let at = k * stride;
                    (
                        f(at),
                        f(at + 4),
                        bytes[at + 12..at + 16].try_into().unwrap(),
                    )
                })
                .collect();
            (t, cloud)
        })
        .collect()
}

#[test]
fn a_swarm_shows_every_robot_as_a_point_in_its_role_colour_after_any_seek() {
    let spec = WorldSpec::load(Path::new("worlds/swarm_hunt.toml")).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.time_s() < 12.0 && sim.step_with(&mut recorder).unwrap().is_none() {}
    let robots = sim.robot_count();
    let log = LogFile::from_bytes("swarm_hunt", recorder.finish(&sim, true).unwrap().unwrap());
    let topics: Vec<String> = log
        .overview()
        .unwrap()
        .channels
        .into_iter()
        .map(|(topic, _, _)| topic)
        .collect();
    for gone in ["/tf", "/robots", "/labels"] {
        assert!(!topics.iter().any(|t| t == gone), "{gone} in {topics:?}");
    }
    let clouds = points(&log);
    let states = log.robot_states().unwrap();
    let end = clouds.last().unwrap().0;
    let mut color_of_role: BTreeMap<i32, [u8; 4]> = BTreeMap::new();
    for k in 0..200u64 {
        let t = end * k / 199;
        let (cloud_t, cloud) = clouds
            .iter()
            .rev()
            .find(|(time, _)| *time <= t)
            .unwrap_or_else(|| panic!("no /robot_points message by {t} ns"));
        assert_eq!(cloud.len(), robots, "points at {t} ns");
        let state: Vec<_> = states
            .iter()
            .filter(|(time, _)| time == cloud_t)
            .map(|(_, robot)| robot)
            .collect();
        assert_eq!(state.len(), robots, "/robot_states at {cloud_t} ns");
        for ((x_m, y_m, color), robot) in cloud.iter().zip(state) {
            assert!(
                (x_m * 100.0 - robot.x_cm).abs() < 1e-2,
                "robot {}",
                robot.id
            );
            assert!(
                (y_m * 100.0 - robot.y_cm).abs() < 1e-2,
                "robot {}",
                robot.id
            );
            let known = color_of_role.entry(robot.role as i32).or_insert(*color);
            assert_eq!(
                known, color,
                "robot {} at {t} ns: one colour per role",
                robot.id
            );
        }
    }
    let colors: Vec<_> = color_of_role.values().collect();
    assert!(colors.len() >= 3, "roles seen: {color_of_role:?}");
    let mut distinct = colors.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(
        distinct.len(),
        colors.len(),
        "a colour per role: {color_of_role:?}"
    );
}
