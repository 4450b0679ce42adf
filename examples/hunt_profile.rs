//! Steps the paper world's hunt without ending at capture (profiling aid):
//! `cargo run --release --example hunt_profile`.
use std::path::Path;
fn main() {
    let mut spec = corral::WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    spec.file.capture.hold_s = 1e9;
    spec.file.timing.max_time_s = 1e9;
    let started = std::time::Instant::now();
    for _ in 0..20 {
        let mut sim = corral::Simulation::new(&spec, None, None).unwrap();
        for _ in 0..1200 {
            sim.step();
        }
    }
    println!("{:?} per 1200 steps", started.elapsed() / 20);
}
