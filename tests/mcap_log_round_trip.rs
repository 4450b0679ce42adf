//! A run's MCAP log read back with the mcap crate: channels, schemas, counts,
//! time range, poses identical to the simulation's, and plotted quantities
//! within their logging step of it.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use corral::logging::{
    ANGULAR_STEP, ENERGY_STEP, LogFile, McapSink, MemorySink, RunRecorder, SPEED_STEP, run_info,
    time_ns,
};
use corral::{Simulation, WorldSpec};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("corral-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn log_has_expected_channels_counts_time_range_exact_poses_and_rounded_plots() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let path = temp("round-trip.mcap");
    let mut sim = Simulation::new(&spec, Some(2), None).unwrap();
    let mut recorder =
        RunRecorder::start_threaded(McapSink::create(&path, &run_info(&sim)).unwrap(), &sim)
            .unwrap();
    // The simulation's own poses at every logged frame (30 Hz at dt 1/60:
    // every 2 steps), and its velocities and energy for the plotted values.
    type Truth = BTreeMap<(u64, usize), ([u64; 3], [f64; 4])>;
    let mut truth: Truth = BTreeMap::new();
    let record = |sim: &Simulation, truth: &mut Truth| {
        for i in 0..sim.robot_count() {
            let body = sim.scene.body(i);
            let p = body.translation();
            let pose = [
                f64::from(p.x),
                f64::from(p.y),
                f64::from(body.rotation().angle()),
            ];
            let v = body.linvel();
            let plotted = [
                f64::from(v.x),
                f64::from(v.y),
                f64::from(body.angvel()),
                sim.energy_used(i),
            ];
            truth.insert(
                (time_ns(sim.time_s()), i),
                (pose.map(f64::to_bits), plotted),
            );
        }
    };
    record(&sim, &mut truth);
    let steps = 20_000;
    for _ in 0..steps {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
        if sim.steps().is_multiple_of(2) {
            record(&sim, &mut truth);
        }
    }
    // The recorder closes with a frame at the last step too.
    if !sim.steps().is_multiple_of(2) {
        record(&sim, &mut truth);
    }
    recorder.finish(&sim, false).unwrap();
    let frames = (truth.len() / sim.robot_count()) as u64;

    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let stats = summary.stats.expect("statistics");
    let mut counts: BTreeMap<String, (String, u64)> = BTreeMap::new();
    for channel in summary.channels.values() {
        let schema = channel.schema.as_ref().expect("every channel has a schema");
        assert_eq!(schema.encoding, "jsonschema");
        assert_eq!(channel.message_encoding, "json");
        counts.insert(
            channel.topic.clone(),
            (
                schema.name.clone(),
                stats
                    .channel_message_counts
                    .get(&channel.id)
                    .copied()
                    .unwrap_or(0),
            ),
        );
    }
    for (topic, schema) in [
        ("/arena", "foxglove.SceneUpdate"),
        ("/robots", "foxglove.SceneUpdate"),
        ("/formation", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/events", "foxglove.Log"),
        ("/metrics", "corral.Metrics"),
    ] {
        assert_eq!(
            counts.get(topic).map(|c| c.0.as_str()),
            Some(schema),
            "{topic}"
        );
    }
    assert_eq!(counts["/arena"].1, 1);
    for topic in ["/robots", "/formation", "/tf", "/metrics"] {
        assert_eq!(counts[topic].1, frames, "{topic}");
    }
    for i in 0..sim.robot_count() {
        assert_eq!(
            counts[&format!("/robot/{i}/state")],
            ("corral.RobotState".to_owned(), frames)
        );
    }
    assert!(
        counts["/events"].1 > 0,
        "detections and elections were logged"
    );
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, time_ns(sim.time_s()));
    assert!(
        stats.chunk_count > 0 && !summary.chunk_indexes.is_empty(),
        "chunked and indexed"
    );
    for index in &summary.chunk_indexes {
        assert_eq!(index.compression, "zstd");
    }

    let log = LogFile::open(&path).unwrap();
    let overview = log.overview().unwrap();
    assert!(overview.library.starts_with("corral "));
    assert_eq!(overview.metadata["corral"]["seed"], "2");
    assert_eq!(log.world().unwrap().1, spec.source);
    let states = log.robot_states().unwrap();
    assert_eq!(states.len() as u64, frames * sim.robot_count() as u64);
    for (time, state) in states {
        let expected = truth
            .get(&(time, state.id))
            .unwrap_or_else(|| panic!("no truth at {time} for {}", state.id));
        assert_eq!(
            [state.x_cm, state.y_cm, state.heading_rad].map(|v| f64::from(v).to_bits()),
            expected.0,
            "robot {} at {time}",
            state.id
        );
        let logged = [
            state.vx_cm_s,
            state.vy_cm_s,
            state.omega_rad_s,
            state.energy_used,
        ];
        for ((value, truth), step) in
            logged
                .iter()
                .zip(expected.1)
                .zip([SPEED_STEP, SPEED_STEP, ANGULAR_STEP, ENERGY_STEP])
        {
            assert!(
                (value - truth).abs() <= 0.5 * step + 1e-12 * truth.abs(),
                "robot {} at {time}: logged {value}, simulated {truth}",
                state.id
            );
        }
    }
}

#[test]
fn memory_and_file_sinks_carry_the_same_messages() {
    let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
    let run = |threaded: bool| {
        let mut sim = Simulation::new(&spec, Some(4), None).unwrap();
        if threaded {
            let mut recorder = RunRecorder::start_threaded(MemorySink::default(), &sim).unwrap();
            for _ in 0..300 {
                sim.step_with(&mut recorder).unwrap();
            }
            let sink = recorder.finish(&sim, false).unwrap();
            sink.into_inner().expect("the writer handed the sink back")
        } else {
            let mut recorder = RunRecorder::start(MemorySink::default(), &sim).unwrap();
            for _ in 0..300 {
                sim.step_with(&mut recorder).unwrap();
            }
            recorder.finish(&sim, false).unwrap()
        }
    };
    let (inline, threaded) = (run(false), run(true));
    assert_eq!(inline, threaded);
    let robots = inline.on_topic("/robots");
    assert_eq!(robots.len(), 151);
    let entities = robots[10].1["entities"].as_array().unwrap();
    assert_eq!(entities.len(), 5);
    assert_eq!(entities[0]["id"], "robot_0");
    assert_eq!(entities[0]["frame_id"], "robot_0");
    let tf = inline.on_topic("/tf");
    assert_eq!(tf[10].1["transforms"].as_array().unwrap().len(), 5);
    assert!(inline.closing.as_ref().unwrap().contains_key("outcome"));
}

/// A recorder dropped mid-run (an error unwinding `corral run`) still lets
/// the writer thread drain and complete the file.
#[test]
fn a_threaded_log_dropped_without_finish_is_complete_and_readable() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let path = temp("dropped.mcap");
    let mut sim = Simulation::new(&spec, Some(3), None).unwrap();
    let mut recorder =
        RunRecorder::start_threaded(McapSink::create(&path, &run_info(&sim)).unwrap(), &sim)
            .unwrap();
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
    let mut recorder = RunRecorder::start(MemorySink::default(), &sim).unwrap();
    for _ in 0..3600 {
        if sim.step_with(&mut recorder).unwrap().is_some() {
            break;
        }
    }
    let sink = recorder.finish(&sim, false).unwrap();
    let records = sim.scene.contact_history().expect("kept");
    assert!(records.len() > 3, "a hunt has contacts: {}", records.len());
    let messages = sink.on_topic("/contacts");
    let starts: Vec<&serde_json::Value> = messages
        .iter()
        .filter(|(_, m)| m["phase"] == "start")
        .map(|(_, m)| m)
        .collect();
    assert_eq!(starts.len(), records.len());
    let closed = messages
        .iter()
        .filter(|(_, m)| m["phase"] == "end" || m["phase"] == "open")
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
        match message["phase"].as_str().unwrap() {
            "start" => assert!((logged_at_s - record.start_s).abs() < 1e-6),
            "end" => {
                assert!((logged_at_s - record.end_s.unwrap()).abs() < 1e-6);
                assert_eq!(
                    message["total_impulse_n_s"].as_f64().unwrap(),
                    record.total_impulse_n_s
                );
            }
            _ => assert!(record.end_s.is_none()),
        }
    }
    let markers = sink.on_topic("/contact_markers");
    assert_eq!(markers.len(), records.len());
    let first = &markers[0].1["entities"][0];
    assert_eq!(first["lifetime"]["sec"], 1);
    let x_m = first["spheres"][0]["pose"]["position"]["x"]
        .as_f64()
        .unwrap();
    // Scene positions are rounded to the scene step (well under a millimetre).
    assert!(
        (x_m - records[0].point_cm.x * 0.01).abs() <= 0.5e-4 + 1e-12,
        "{x_m}"
    );
}
