//! What logging costs: `cargo run --release --example log_cost [RUNS]`.
//!
//! For the paper world's default hunt, a 60 s paper-world patrol and a 10 s
//! swarm patrol, runs each without a log and with `corral run`'s log (an
//! MCAP file through the Foxglove SDK), interleaved, and prints the median
//! wall times, their ratio, the log's size per simulated minute and its
//! messages per simulated second.
use std::path::Path;
use std::time::Instant;

use corral::logging::{LogFile, RunRecorder};
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn run(spec: &WorldSpec, algorithm: Option<Algorithm>, log: Option<&Path>) -> f64 {
    let started = Instant::now();
    let mut sim = Simulation::new(spec, None, algorithm).unwrap();
    let end_step = (spec.file.timing.max_time_s / spec.dt_s()).round() as u64;
    match log {
        Some(path) => {
            let mut recorder = RunRecorder::to_file(path, &sim).unwrap();
            while sim.steps() < end_step && sim.step_with(&mut recorder).unwrap().is_none() {}
            recorder.finish(&sim, false).unwrap();
        }
        None => while sim.steps() < end_step && sim.step().is_none() {},
    }
    started.elapsed().as_secs_f64()
}

fn main() {
    let runs: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(7);
    let cases = [
        ("paper hunt", "worlds/paper.toml", None, None),
        (
            "paper patrol 60 s",
            "worlds/paper.toml",
            Some(Algorithm::Patrol),
            Some(60.0),
        ),
        ("swarm 10 s", "worlds/swarm.toml", None, Some(10.0)),
    ];
    let path = std::env::temp_dir().join(format!("corral-log-cost-{}.mcap", std::process::id()));
    println!(
        "case | no log, ms | log, ms | ratio | MB per simulated minute | messages per simulated s"
    );
    for (name, world, algorithm, duration) in cases {
        let mut spec = WorldSpec::load(Path::new(world)).unwrap();
        if let Some(duration) = duration {
            spec.file.timing.max_time_s = duration;
        }
        let (mut plain, mut logged) = (Vec::new(), Vec::new());
        for _ in 0..runs {
            plain.push(run(&spec, algorithm, None));
            logged.push(run(&spec, algorithm, Some(&path)));
        }
        let (plain, logged) = (median(plain), median(logged));
        let bytes = std::fs::metadata(&path).unwrap().len() as f64;
        let overview = LogFile::open(&path).unwrap().overview().unwrap();
        let seconds = overview.end_ns as f64 * 1e-9;
        println!(
            "{name} | {:.1} | {:.1} | {:.2}x | {:.2} | {:.0}",
            plain * 1e3,
            logged * 1e3,
            logged / plain,
            bytes / 1e6 * 60.0 / seconds,
            overview.message_count as f64 / seconds
        );
    }
    let _ = std::fs::remove_file(&path);
}
