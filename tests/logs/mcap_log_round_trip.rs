//! A run's MCAP log read back: protobuf channels with their schemas, what is
//! sent how often, poses identical to the simulation's, plotted quantities
//! within their quantization step, and every layout plot backed by a field.

use crate::common;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use corral::logging::{ArenaExtent, LogFile, RunRecorder, foxglove_layout, plotted_paths, time_ns};
use corral::{Simulation, WorldSpec};

fn temp(name: &str) -> PathBuf {
    common::scratch_dir("mcap").join(name)
}

/// (log time, robot) -> (pose bits, [speed, omega, energy]).
type Truth = BTreeMap<(u64, u32), ([u32; 3], [f64; 3])>;

fn record_truth(sim: &Simulation, truth: &mut Truth) {
    for i in 0..sim.robot_count() {
        let body = sim.scene.body(i);
        let p = body.translation();
        let pose = [p.x, p.y, body.rotation().angle()];
        let plotted = [
            f64::from(body.linvel().length()),
            f64::from(body.angvel()),
            sim.energy_used(i),
        ];
        truth.insert(
            (time_ns(sim.time_s()), i as u32),
            (pose.map(f32::to_bits), plotted),
        );
    }
}

fn counts(bytes: &[u8]) -> BTreeMap<String, (String, u64)> {
    let summary = mcap::Summary::read(bytes).unwrap().expect("summary");
    let stats = summary.stats.expect("statistics");
    let mut counts = BTreeMap::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "protobuf", "{}", channel.topic);
        assert_eq!(channel.message_encoding, "protobuf", "{}", channel.topic);
        let count = stats
            .channel_message_counts
            .get(&channel.id)
            .copied()
            .unwrap_or(0);
        counts.insert(channel.topic.clone(), (schema.name.clone(), count));
    }
    counts
}

#[test]
fn log_has_protobuf_channels_exact_poses_and_quantized_plots() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let path = temp("round-trip.mcap");
    let mut sim = Simulation::new(&spec, Some(2), None).unwrap();
    let mut recorder = RunRecorder::to_file(&path, &sim).unwrap();
    // The simulation's own values at every logged frame (30 Hz at dt 1/60: every 2 steps).
    let mut truth = Truth::new();
    record_truth(&sim, &mut truth);
    for _ in 0..20_000 {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
        if sim.steps().is_multiple_of(2) {
            record_truth(&sim, &mut truth);
        }
    }
    // The recorder closes with a frame at the last step too.
    if !sim.steps().is_multiple_of(2) {
        record_truth(&sim, &mut truth);
    }
    assert!(recorder.finish(&sim, false).unwrap().is_none());
    let frames = (truth.len() / sim.robot_count()) as u64;
    let seconds = sim.time_s();

    let bytes = std::fs::read(&path).unwrap();
    let counts = counts(&bytes);
    for (topic, schema) in [
        ("/arena", "foxglove.SceneUpdate"),
        ("/robots", "foxglove.SceneUpdate"),
        ("/formation", "foxglove.SceneUpdate"),
        ("/contact_markers", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/events", "foxglove.Log"),
        ("/metrics", "corral.Metrics"),
        ("/robot_states", "corral.RobotStates"),
        ("/contacts", "corral.Contact"),
    ] {
        assert_eq!(
            counts.get(topic).map(|c| c.0.as_str()),
            Some(schema),
            "{topic}"
        );
    }
    for topic in ["/tf", "/metrics", "/robot_states"] {
        assert_eq!(counts[topic].1, frames, "{topic}");
    }
    // The scenery once a second; robot entities once a second and on role changes, never every frame.
    let refreshes = (seconds.floor() as u64) + 1;
    assert_eq!(counts["/arena"].1, refreshes);
    assert!(counts["/robots"].1 >= refreshes && counts["/robots"].1 < frames / 4);

    let log = LogFile::open(&path).unwrap();
    let overview = log.overview().unwrap();
    assert!(
        overview.library.contains("foxglove-sdk"),
        "{}",
        overview.library
    );
    assert_eq!(overview.metadata["corral"]["seed"], "2");
    assert_eq!(log.world().unwrap().1, spec.source);
    assert_eq!(overview.end_ns, time_ns(seconds));

    let states = log.robot_states().unwrap();
    assert_eq!(states.len() as u64, frames * sim.robot_count() as u64);
    let speed_step = 2f64.powi(-10);
    for (time, state) in states {
        let (pose, plotted) = truth
            .get(&(time, state.id))
            .unwrap_or_else(|| panic!("no truth at {time} for {}", state.id));
        assert_eq!(
            [state.x_cm, state.y_cm, state.heading_rad].map(f32::to_bits),
            *pose,
            "robot {} at {time}",
            state.id
        );
        let logged = [
            f64::from(state.speed_cm_s),
            f64::from(state.omega_rad_s),
            state.energy_used,
        ];
        for ((value, truth), step) in
            logged
                .iter()
                .zip(plotted)
                .zip([speed_step, speed_step, 2f64.powi(-24)])
        {
            // Half a step of quantization plus the f32 the value is held in.
            let tolerance = 0.5 * step + truth.abs() * f64::from(f32::EPSILON);
            assert!(
                (value - truth).abs() <= tolerance,
                "robot {} at {time}: logged {value}, simulated {truth}",
                state.id
            );
        }
    }
}

#[test]
fn memory_and_file_logs_are_the_same_bytes() {
    let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
    let path = temp("tiny.mcap");
    let run = |to_file: bool| {
        let mut sim = Simulation::new(&spec, Some(4), None).unwrap();
        let mut recorder = if to_file {
            RunRecorder::to_file(&path, &sim).unwrap()
        } else {
            RunRecorder::to_memory(&sim).unwrap()
        };
        for _ in 0..300 {
            sim.step_with(&mut recorder).unwrap();
        }
        match recorder.finish(&sim, false).unwrap() {
            Some(bytes) => bytes,
            None => std::fs::read(&path).unwrap(),
        }
    };
    let (memory, file) = (run(false), run(true));
    assert!(memory == file, "the two logs differ");
    let log = LogFile::from_bytes("tiny", memory);
    let robots = log.messages_json("/robots").unwrap();
    let entities = robots[0].1["entities"].as_array().unwrap();
    assert_eq!(entities.len(), 5, "the first update holds every robot");
    assert_eq!(entities[0]["id"], "robot_0");
    assert_eq!(entities[0]["frame_id"], "robot_0");
    assert_eq!(entities[0]["frame_locked"], true);
    let tf = log.messages_json("/tf").unwrap();
    assert_eq!(tf.len(), 151);
    assert_eq!(
        tf[10].1["transforms"].as_array().unwrap().len(),
        10,
        "a robot frame and a label frame each"
    );
    let outcome = &log.overview().unwrap().metadata["corral.outcome"];
    assert!(outcome.contains_key("outcome"));
}

/// A recorder dropped mid-run (an error unwinding `corral run`) still lets
/// the logger thread drain and completes the file.
#[test]
fn a_log_dropped_without_finish_is_complete_and_readable() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let path = temp("dropped.mcap");
    let mut sim = Simulation::new(&spec, Some(3), None).unwrap();
    let mut recorder = RunRecorder::to_file(&path, &sim).unwrap();
    for _ in 0..600 {
        sim.step_with(&mut recorder).unwrap();
    }
    drop(recorder);
    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("a finished file has a summary");
    let states = LogFile::open(&path).unwrap().robot_states().unwrap();
    // Every frame up to the last step reached the file: 301 frames of 11 robots.
    assert_eq!(states.len(), 301 * sim.robot_count());
    assert_eq!(states.last().unwrap().0, time_ns(sim.time_s()));
    assert!(summary.stats.unwrap().message_count > 0);
}

#[test]
fn every_contact_is_logged_at_its_start_and_end_with_a_marker() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut sim = Simulation::new(&spec, Some(3), Some(corral::world::Algorithm::Rigid)).unwrap();
    sim.scene.keep_contact_history();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    for _ in 0..3600 {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
    }
    let log = LogFile::from_bytes("contacts", recorder.finish(&sim, false).unwrap().unwrap());
    let records = sim.scene.contact_history().expect("kept");
    assert!(records.len() > 3, "a hunt has contacts: {}", records.len());
    let messages = log.messages_json("/contacts").unwrap();
    let starts = messages.iter().filter(|(_, m)| m["phase"] == 0).count();
    assert_eq!(starts, records.len());
    let closed = messages
        .iter()
        .filter(|(_, m)| m["phase"] == 1 || m["phase"] == 2)
        .count();
    assert_eq!(
        closed,
        records.len(),
        "every contact is closed or reported open"
    );
    for (time, message) in &messages {
        let id = message["id"].as_u64().unwrap() as usize;
        let record = &records[id];
        assert_eq!(message["robot"].as_u64().unwrap() as usize, record.robot);
        assert_eq!(
            message["impact_speed_cm_s"].as_f64().unwrap(),
            record.impact_speed_cm_s
        );
        let logged_at_s = *time as f64 * 1e-9;
        match message["phase"].as_u64().unwrap() {
            0 => assert!((logged_at_s - record.start_s).abs() < 1e-6),
            1 => {
                // Logged when it closes: once it has not touched again for
                // the rejoin time; its duration says when it ended.
                let end_s = record.end_s.unwrap();
                let rejoin_s = corral::physics::CONTACT_REJOIN_S;
                assert!(
                    logged_at_s >= end_s - 1e-6 && logged_at_s <= end_s + rejoin_s + 0.02,
                    "contact {id} ended at {end_s} s, logged at {logged_at_s} s"
                );
                assert!(
                    (record.start_s + message["duration_s"].as_f64().unwrap() - end_s).abs() < 1e-9
                );
                assert_eq!(
                    message["total_impulse_n_s"].as_f64().unwrap(),
                    record.total_impulse_n_s
                );
            }
            _ => assert!(record.end_s.is_none()),
        }
    }
    let markers = log.messages_json("/contact_markers").unwrap();
    assert_eq!(markers.len(), records.len());
    let first = &markers[0].1["entities"][0];
    assert_eq!(first["lifetime"], "1s", "{first}");
    let x_m = first["spheres"][0]["pose"]["position"]["x"]
        .as_f64()
        .unwrap();
    assert!((x_m - records[0].point_cm.x * 0.01).abs() < 1e-12, "{x_m}");
}

/// Follow a plot path's fields (`.robots[:]{id==0}.energy_used`,
/// `{phase==0}.impact_speed_cm_s`) through a JSON message, as Foxglove does.
fn plotted_values(message: &serde_json::Value, fields: &str) -> Vec<f64> {
    let mut values = vec![message.clone()];
    for part in fields.split('.').filter(|p| !p.is_empty()) {
        let name_end = part.find(['[', '{']).unwrap_or(part.len());
        let (name, rest) = part.split_at(name_end);
        let slice = rest.starts_with("[:]");
        let filter = rest
            .split_once('{')
            .map(|(_, f)| f.trim_end_matches('}').split_once("==").unwrap());
        let mut next = Vec::new();
        for value in values {
            let inner = if name.is_empty() {
                value
            } else {
                value[name].clone()
            };
            let items = if slice {
                inner.as_array().cloned().unwrap_or_default()
            } else {
                vec![inner]
            };
            next.extend(items.into_iter().filter(|item| {
                filter.is_none_or(|(key, wanted)| {
                    item[key].as_f64().is_some() && wanted.parse::<f64>().ok() == item[key].as_f64()
                })
            }));
        }
        values = next;
    }
    values.iter().filter_map(|v| v.as_f64()).collect()
}

/// Every path the layout plots names a topic of the log and a field that
/// holds numbers in it: no plot of the layout stays empty.
#[test]
fn every_layout_plot_draws_from_the_log() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut sim = Simulation::new(&spec, Some(3), None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let log = LogFile::from_bytes("paper", recorder.finish(&sim, false).unwrap().unwrap());
    let layout = foxglove_layout(ArenaExtent::default());
    let paths = plotted_paths(&layout);
    assert!(paths.len() >= 6, "{paths:?}");
    for path in paths {
        let (topic, fields) = path.split_at(path[1..].find(['.', '{']).unwrap() + 1);
        let (topic, fields) = match topic.split_once('{') {
            Some((t, _)) => (t.to_owned(), path[t.len()..].to_owned()),
            None => (topic.to_owned(), fields.to_owned()),
        };
        let messages = log.messages_json(&topic).unwrap();
        assert!(!messages.is_empty(), "{path}: no messages on {topic}");
        let values: Vec<f64> = messages
            .iter()
            .flat_map(|(_, m)| plotted_values(m, &fields))
            .collect();
        assert!(
            values.len() * 4 >= messages.len(),
            "{path}: {} values from {} messages",
            values.len(),
            messages.len()
        );
    }
}

/// Events read as sentences, at levels that mean something: lost messages
/// are warnings, the hunt's progress is info.
#[test]
fn events_are_sentences_with_meaningful_levels() {
    let text = std::fs::read_to_string("worlds/paper.toml")
        .unwrap()
        .replace("[communication]", "[communication]\ndrop_probability = 0.2");
    let spec = WorldSpec::from_toml(Path::new("lossy.toml"), &text).unwrap();
    let mut sim = Simulation::new(&spec, Some(3), None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let log = LogFile::from_bytes("events", recorder.finish(&sim, false).unwrap().unwrap());
    let events = log.messages_json("/events").unwrap();
    let (mut dropped, mut slots) = (0, 0);
    for (_, event) in &events {
        let message = event["message"].as_str().unwrap();
        for dump in ["Some(", "None", "[(", "\")"] {
            assert!(!message.contains(dump), "a debug dump: {message}");
        }
        // Foxglove's levels: 2 INFO, 3 WARNING.
        let expected = match event["file"].as_str().unwrap() {
            "message_dropped" | "energy_exhausted" | "fault" => 3,
            _ => 2,
        };
        assert_eq!(event["level"], expected, "{message}");
        dropped += usize::from(event["file"] == "message_dropped");
        slots += usize::from(event["file"] == "slot_assignment");
    }
    assert!(
        dropped > 0 && slots > 0,
        "{dropped} drops, {slots} slot assignments"
    );
}
