//! Where logging time goes (development aid): `cargo run --release --example log_cost`.
use corral::logging::{Frame, MemorySink, RunRecorder};
use std::path::Path;
use std::time::Instant;
fn main() {
    let spec = corral::WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let t = Instant::now();
    let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
    while sim.step().is_none() {}
    println!("sim only: {:?} ({} steps)", t.elapsed(), sim.steps());
    let t = Instant::now();
    let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
    let mut frames = 0;
    while sim.step().is_none() {
        if sim.steps() % 2 == 0 {
            let f = Frame::capture(&sim);
            frames += f.robots.len();
        }
    }
    println!("sim + capture: {:?} {frames}", t.elapsed());
    let t = Instant::now();
    let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
    let mut rec = RunRecorder::start(MemorySink::default(), &sim).unwrap();
    while sim.step_with(&mut rec).unwrap().is_none() {}
    let sink = rec.finish(&sim, false).unwrap();
    let bytes: usize = sink.messages.iter().map(|m| m.2.len()).sum();
    let mut per_topic = std::collections::BTreeMap::new();
    for (c, _, d) in &sink.messages {
        *per_topic
            .entry(sink.channels[*c as usize].0.clone())
            .or_insert(0usize) += d.len();
    }
    println!(
        "sim + json to memory: {:?}, {} bytes json",
        t.elapsed(),
        bytes
    );
    for (k, v) in per_topic {
        if !k.starts_with("/robot/") || k == "/robot/0/state" {
            println!("  {k}: {v}");
        }
    }
}
