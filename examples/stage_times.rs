//! Where a run's step time goes, stage by stage (profiling aid):
//! `cargo run --release --example stage_times -- worlds/swarm_hunt.toml 20`
//! steps the world for 20 simulated seconds and prints each stage's share.
use std::path::Path;

use corral::simulation::{Stage, StageTimes};

fn main() {
    let mut arguments = std::env::args().skip(1);
    let world = arguments
        .next()
        .unwrap_or_else(|| "worlds/swarm_hunt.toml".into());
    let seconds: f64 = arguments
        .next()
        .map_or(20.0, |s| s.parse().expect("seconds"));
    let spec = corral::WorldSpec::load(Path::new(&world)).expect("world");
    let mut sim = corral::Simulation::new(&spec, None, None).expect("simulation");
    let steps = (seconds / spec.file.timing.physics_dt_s).round() as usize;
    let mut times = StageTimes::default();
    let started = std::time::Instant::now();
    for _ in 0..steps {
        times.start();
        let ended = sim
            .step_timed(&mut corral::simulation::NoLog, &mut times)
            .expect("no log");
        if ended.is_some() {
            break;
        }
    }
    let total_ms = started.elapsed().as_secs_f64() * 1e3;
    println!(
        "{world}: {:.4} ms per step over {steps} steps",
        total_ms / steps as f64
    );
    for stage in Stage::ALL {
        let ms = times.total_ns(stage) as f64 / 1e6;
        println!(
            "  {:<15} {:>8.4} ms/step {:>5.1}%",
            stage.name(),
            ms / steps as f64,
            100.0 * ms / total_ms
        );
    }
}
