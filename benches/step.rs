//! Step cost at scale: `step/<world>/<hunters>`, the hunt and a patrol of
//! the same robots at 100, 1,000 and 10,000 hunters (the paper's density,
//! one target per 10 hunters), each next to a bare rapier step of the same
//! bodies, colliders and grip joints replaying the same velocities (with the
//! same joints in the solver step by step).
//!
//! Run: `cargo bench --bench step`, then `python3 scripts/bench_table.py`
//! for the README's table. Each measured iteration is [`MEASURED_STEPS`]
//! steps after [`WARM_UP_S`] simulated seconds (so hunts are under way),
//! on one thread.

use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use rapier2d::prelude::*;

use corral::physics::PhysicsScene;
use corral::world::{Algorithm, plan_spawn};
use corral::{Simulation, WorldSpec};

/// Simulated time before each measured window.
const WARM_UP_S: f64 = 2.0;
/// Steps per measured iteration.
const MEASURED_STEPS: usize = 30;

/// Per step, every robot's (linear, angular) velocity during a corral run,
/// and whether its grip joint was in the solver.
type VelocityTrack = Vec<Vec<(Vector, Real, bool)>>;

/// The world at `hunters` hunters: the shipped file, or (for 100) the
/// 1,000-hunter world shrunk to the same density.
fn world(file: &str, hunters: usize) -> WorldSpec {
    let mut spec = WorldSpec::load(Path::new(file)).expect("world loads");
    let file_hunters = spec.file.hunters.count;
    if hunters != file_hunters {
        let scale = (hunters as f64 / file_hunters as f64).sqrt();
        spec.file.arena.width_cm = (spec.file.arena.width_cm * scale).round();
        spec.file.arena.height_cm = (spec.file.arena.height_cm * scale).round();
        spec.file.hunters.count = hunters;
        spec.file.targets.count = hunters / 10;
    }
    // Never end: every measured step is a real step.
    spec.file.timing.max_time_s = 1e9;
    spec.file.capture.hold_s = 1e9;
    spec
}

fn warm_steps(spec: &WorldSpec) -> usize {
    (WARM_UP_S / spec.dt_s()).round() as usize
}

fn record_velocities(spec: &WorldSpec, algorithm: Algorithm) -> VelocityTrack {
    let mut sim = Simulation::new(spec, None, Some(algorithm)).unwrap();
    (0..warm_steps(spec) + MEASURED_STEPS)
        .map(|_| {
            sim.step();
            (0..sim.robot_count())
                .map(|i| {
                    let body = sim.scene.body(i);
                    let grip = sim.scene.robots[i].grip_in_solver();
                    (body.linvel(), body.angvel(), grip)
                })
                .collect()
        })
        .collect()
}

/// One rapier step at the recorded velocities, with the grip joints in the
/// solver where the run had them (switched, as the run does, only when
/// that changes).
fn replay(scene: &mut PhysicsScene, velocities: &[(Vector, Real, bool)]) {
    for (index, (linvel, angvel, grip)) in velocities.iter().enumerate() {
        let body = &mut scene.world.bodies[scene.robots[index].body];
        body.set_linvel(*linvel, true);
        body.set_angvel(*angvel, true);
        scene.put_grip_in_solver(index, *grip);
    }
    scene.world.step();
}

fn bench_size(c: &mut Criterion, file: &str, name: &str, hunters: usize) {
    let spec = world(file, hunters);
    let mut group = c.benchmark_group(format!("step/{name}/{hunters}"));
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_millis(100));
    group.measurement_time(Duration::from_secs(1));
    let warm = warm_steps(&spec);
    for (label, algorithm) in [("hunt", Algorithm::Adaptive), ("patrol", Algorithm::Patrol)] {
        group.bench_function(label, |b| {
            b.iter_custom(|iterations| {
                let mut measured = Duration::ZERO;
                for _ in 0..iterations {
                    let mut sim = Simulation::new(&spec, None, Some(algorithm)).unwrap();
                    for _ in 0..warm {
                        sim.step();
                    }
                    let started = Instant::now();
                    for _ in 0..MEASURED_STEPS {
                        sim.step();
                    }
                    measured += started.elapsed();
                }
                measured
            })
        });
        let track = record_velocities(&spec, algorithm);
        group.bench_function(format!("bare_rapier_{label}"), |b| {
            b.iter_custom(|iterations| {
                let mut measured = Duration::ZERO;
                for _ in 0..iterations {
                    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(
                        spec.file.seed,
                    );
                    let spawn = plan_spawn(&spec, &mut rng).unwrap();
                    let mut scene = PhysicsScene::build(&spec, &spawn);
                    for velocities in &track[..warm] {
                        replay(&mut scene, velocities);
                    }
                    let started = Instant::now();
                    for velocities in &track[warm..] {
                        replay(&mut scene, velocities);
                    }
                    measured += started.elapsed();
                }
                measured
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let sizes: Vec<usize> = std::env::var("CORRAL_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|n| n.parse().ok()).collect())
        .unwrap_or_else(|| vec![100, 1000, 10_000]);
    for hunters in sizes {
        match hunters {
            10_000 => bench_size(c, "worlds/swarm_10k.toml", "swarm_10k", hunters),
            _ => bench_size(c, "worlds/swarm_hunt.toml", "swarm_hunt", hunters),
        }
    }
}

criterion_group!(step, benches);
criterion_main!(step);
