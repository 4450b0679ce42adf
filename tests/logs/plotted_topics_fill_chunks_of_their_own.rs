//! The plotted topics, `/metrics` and `/contacts`, are written in MCAP
//! chunks that hold nothing else, one or more per second of the run, so
//! that Foxglove's plots read those chunks and not the ones of
//! `/robot_states`. Nothing is lost or reordered by holding them back: a
//! `/metrics` message for every frame, in time order, up to the last one.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use corral::logging::{LogFile, RunRecorder};
use corral::{Simulation, WorldSpec};

const PLOTTED: [&str; 2] = ["/metrics", "/contacts"];

/// A log of `world` (seed 3), `duration_s` long at most, in memory.
fn log_of(world: &str, duration_s: f64) -> (Vec<u8>, f64) {
    let mut spec = WorldSpec::load(Path::new(world)).unwrap();
    spec.file.timing.max_time_s = spec.file.timing.max_time_s.min(duration_s);
    let mut sim = Simulation::new(&spec, Some(3), None).unwrap();
    let mut recorder = RunRecorder::to_memory(&sim).unwrap();
    while sim.step_with(&mut recorder).unwrap().is_none() {}
    let end_s = sim.time_s();
    (recorder.finish(&sim, false).unwrap().unwrap(), end_s)
}

/// The topics of each chunk, in file order.
fn chunk_topics(bytes: &[u8]) -> Vec<BTreeSet<String>> {
    let summary = mcap::Summary::read(bytes).unwrap().expect("a summary");
    let topics: BTreeMap<u16, String> = summary
        .channels
        .iter()
        .map(|(id, channel)| (*id, channel.topic.clone()))
        .collect();
    summary
        .chunk_indexes
        .iter()
        .map(|index| {
            index
                .message_index_offsets
                .keys()
                .map(|id| topics[id].clone())
                .collect()
        })
        .collect()
}

fn check(world: &str, duration_s: f64) {
    let (bytes, end_s) = log_of(world, duration_s);
    let chunks = chunk_topics(&bytes);
    let plot_chunks = chunks
        .iter()
        .filter(|topics| topics.iter().any(|t| PLOTTED.contains(&t.as_str())))
        .inspect(|topics| {
            assert!(
                topics.iter().all(|t| PLOTTED.contains(&t.as_str())),
                "{world}: a chunk mixes plotted topics with others: {topics:?}"
            );
        })
        .count();
    assert!(
        plot_chunks as f64 >= end_s.floor(),
        "{world}: {plot_chunks} plot chunks in {end_s} s"
    );
    let log = LogFile::from_bytes(world, bytes);
    let metrics: Vec<u64> = log
        .messages("/metrics")
        .unwrap()
        .iter()
        .map(|(t, _)| *t)
        .collect();
    let frames: Vec<u64> = log
        .messages("/robot_states")
        .unwrap()
        .iter()
        .map(|(t, _)| *t)
        .collect();
    assert_eq!(
        metrics, frames,
        "{world}: a /metrics message for every frame, in order"
    );
}

#[test]
fn the_papers_plotted_topics_fill_chunks_of_their_own() {
    check("worlds/paper.toml", 300.0);
}

#[test]
fn a_swarms_plotted_topics_fill_chunks_of_their_own() {
    check("worlds/swarm_hunt.toml", 6.0);
}
