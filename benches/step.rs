//! Step throughput: corral's full step (sense, decide, actuate, physics,
//! measure) on the paper and swarm worlds, against a bare rapier step of the
//! same bodies and colliders replaying the same velocities.
//!
//! Run: `cargo bench --bench step`. Real-time factor = simulated seconds per
//! iteration (steps x dt) / measured time per iteration.

use std::path::Path;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use rapier2d::prelude::*;

use corral::physics::PhysicsScene;
use corral::world::{Algorithm, plan_spawn};
use corral::{Simulation, WorldSpec};

/// Per step, every robot's (linear, angular) velocity during a corral run.
type VelocityTrack = Vec<Vec<(Vector, Real)>>;

fn load(world: &str) -> WorldSpec {
    let mut spec = WorldSpec::load(Path::new(world)).expect("world loads");
    // Never end: no time limit and no capture, so every measured step is a
    // real step (the hunt keeps its formation around the target).
    spec.file.timing.max_time_s = 1e9;
    spec.file.capture.hold_s = 1e9;
    spec
}

fn record_velocities(spec: &WorldSpec, algorithm: Algorithm, steps: usize) -> VelocityTrack {
    let mut sim = Simulation::new(spec, None, Some(algorithm)).unwrap();
    (0..steps)
        .map(|_| {
            sim.step();
            (0..sim.robot_count())
                .map(|i| (sim.scene.body(i).linvel(), sim.scene.body(i).angvel()))
                .collect()
        })
        .collect()
}

fn bare_scene(spec: &WorldSpec) -> PhysicsScene {
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(spec.file.seed);
    let spawn = plan_spawn(spec, &mut rng).unwrap();
    PhysicsScene::build(spec, &spawn)
}

fn bench_world(c: &mut Criterion, name: &str, world: &str, algorithm: Algorithm, steps: usize) {
    let spec = load(world);
    let track = record_velocities(&spec, algorithm, steps);
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    group.bench_function(format!("corral_full_step_x{steps}"), |b| {
        b.iter_batched(
            || Simulation::new(&spec, None, Some(algorithm)).unwrap(),
            |mut sim| {
                for _ in 0..steps {
                    sim.step();
                }
                sim
            },
            BatchSize::PerIteration,
        )
    });
    group.bench_function(format!("bare_rapier_step_x{steps}"), |b| {
        b.iter_batched(
            || bare_scene(&spec),
            |mut scene| {
                for velocities in &track {
                    for (robot, (linvel, angvel)) in scene.robots.iter().zip(velocities) {
                        let body = &mut scene.world.bodies[robot.body];
                        body.set_linvel(*linvel, true);
                        body.set_angvel(*angvel, true);
                    }
                    scene.world.step();
                }
                scene
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

fn benches(c: &mut Criterion) {
    // 20 s of the paper's hunt, and 5 s of the 1000-hunter patrol.
    bench_world(c, "paper", "worlds/paper.toml", Algorithm::Adaptive, 1200);
    bench_world(c, "swarm1000", "worlds/swarm.toml", Algorithm::Patrol, 300);
}

criterion_group!(step, benches);
criterion_main!(step);
