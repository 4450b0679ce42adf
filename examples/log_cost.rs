//! Where logging time goes (development aid): `cargo run --release --example log_cost`.
//! Times the paper world's run alone, with JSON encoding into memory, and
//! with encoding plus zstd MCAP writing, all on one thread.
use std::path::Path;
use std::time::Instant;

use corral::logging::{McapSink, MemorySink, RunRecorder, run_info};

fn main() {
    let spec = corral::WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (mut sim_only, mut json, mut mcap) = (Vec::new(), Vec::new(), Vec::new());
    let mut bytes = 0;
    for _ in 0..15 {
        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        while sim.step().is_none() {}
        sim_only.push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        let mut recorder = RunRecorder::start(MemorySink::default(), &sim).unwrap();
        while sim.step_with(&mut recorder).unwrap().is_none() {}
        let sink = recorder.finish(&sim, false).unwrap();
        json.push(t.elapsed().as_secs_f64() * 1e3);
        bytes = sink.messages.iter().map(|m| m.2.len()).sum::<usize>();

        let t = Instant::now();
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        let path = std::env::temp_dir().join("corral-log-cost.mcap");
        let mut recorder =
            RunRecorder::start(McapSink::create(&path, &run_info(&sim)).unwrap(), &sim).unwrap();
        while sim.step_with(&mut recorder).unwrap().is_none() {}
        recorder.finish(&sim, false).unwrap();
        mcap.push(t.elapsed().as_secs_f64() * 1e3);
    }
    println!(
        "medians of 15: simulation {:.1} ms, + JSON to memory {:.1} ms ({bytes} bytes), + zstd MCAP file {:.1} ms (one thread)",
        median(sim_only),
        median(json),
        median(mcap)
    );
}
