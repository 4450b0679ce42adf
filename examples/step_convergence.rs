//! Measure how contact results move with the physics step (issue "Physics that converges"):
//! `cargo run --release --example step_convergence -- [SUBSTEPS] [SOLVER_ITERATIONS]`.
//!
//! Prints, at dt 1/60, 1/120, 1/240 and 1/480: the target's slide in
//! `worlds/golden/impact_slide.toml`, the pair's median speed 0.3-0.8 s
//! into `worlds/golden/push_above_grip.toml` (the target's speed), the
//! contact count and capture time of the paper world (seed 1, both
//! algorithms) and the wall-clock cost of a paper-world step.
use std::path::Path;
use std::time::Instant;

use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

fn with_step(path: &str, dt: f64, substeps: Option<usize>, iterations: Option<usize>) -> WorldSpec {
    let softness: Vec<f64> = std::env::var("SOFTNESS")
        .map(|v| v.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or_default();
    let spec = WorldSpec::load(Path::new(path)).unwrap();
    let mut file = spec.file.clone();
    file.timing.physics_dt_s = dt;
    if let Some(n) = substeps {
        file.physics.substeps = n;
    }
    if let Some(n) = iterations {
        file.physics.solver_iterations = n;
    }
    if let [frequency, damping] = softness[..] {
        file.physics.contact_frequency_hz = frequency;
        file.physics.contact_damping_ratio = damping;
    }
    WorldSpec::from_file(Path::new(path), file).unwrap()
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (substeps, iterations) = (args.first().copied(), args.get(1).copied());
    println!("substeps {substeps:?} solver_iterations {iterations:?}");
    println!(
        "dt      slide_cm  pair_cm_s  paper_contacts(a,r)  capture_s(a,r)   paper_ms_per_step"
    );
    for divisor in [60.0, 120.0, 240.0, 480.0, 960.0] {
        let dt = 1.0 / divisor;
        let spec = with_step("worlds/golden/impact_slide.toml", dt, substeps, iterations);
        let mut sim = Simulation::new(&spec, None, None).unwrap();
        let start = sim.scene.body(1).translation().x;
        sim.run_to_end(None);
        let slide = f64::from(sim.scene.body(1).translation().x - start);

        let spec = with_step(
            "worlds/golden/push_above_grip.toml",
            dt,
            substeps,
            iterations,
        );
        let mut sim = Simulation::new(&spec, None, None).unwrap();
        let mut speeds = Vec::new();
        while sim.time_s() < 0.8 - 1e-9 {
            sim.step();
            if sim.time_s() > 0.3 + 1e-9 {
                speeds.push(f64::from(sim.scene.body(1).linvel().length()));
            }
        }
        let pair = median(speeds);

        let mut contacts = Vec::new();
        let mut captures = Vec::new();
        let mut cost = Vec::new();
        for algorithm in [Algorithm::Adaptive, Algorithm::Rigid] {
            let spec = with_step("worlds/paper.toml", dt, substeps, iterations);
            let mut sim = Simulation::new(&spec, Some(1), Some(algorithm)).unwrap();
            let started = Instant::now();
            let summary = sim.run_to_end(None);
            cost.push(started.elapsed().as_secs_f64() * 1e3 / summary.steps as f64);
            contacts.push(summary.collisions.robot_robot + summary.collisions.robot_wall);
            captures.push(summary.capture_time_s.unwrap_or(f64::NAN));
        }
        println!(
            "1/{divisor:<4} {slide:8.3}  {pair:9.2}  {:>8} {:>8}     {:7.2} {:7.2}  {:.4}",
            contacts[0],
            contacts[1],
            captures[0],
            captures[1],
            median(cost)
        );
    }
}
