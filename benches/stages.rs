//! Step cost stage by stage: `stage/<world>/<stage>`, the wall time each
//! named stage of `Simulation::step_with` takes per physics step (control-
//! tick stages averaged over every step), in the paper hunt, the 1,000-
//! hunter hunt and the 10,000-hunter hunt.
//!
//! Run: `cargo bench --bench stages` (about 4 minutes; `CORRAL_BENCH_WORLDS=paper,swarm_hunt`
//! picks worlds). Each world is one run, warmed up for [`WARM_UP_S`]
//! simulated seconds so the hunt is under way, that never ends, stepped on
//! one thread with a [`StageTimes`] clock; each stage's bench charges the
//! time of that stage alone. A cheap stage would have criterion ask for
//! millions of steps, so each stage's measuring window is set, in stage
//! time, to its share of the step: every stage's bench takes about
//! [`WALL_S_PER_STAGE`] seconds of stepping.

use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};

use corral::simulation::{NoLog, Stage, StageTimes};
use corral::{Simulation, WorldSpec};

/// Simulated time before the first measured step.
const WARM_UP_S: f64 = 2.0;
/// Wall seconds of stepping per stage's bench.
const WALL_S_PER_STAGE: f64 = 3.0;
/// Steps timed to find each stage's share of the step.
const SHARE_STEPS: usize = 120;

/// The world's hunt, made endless: every measured step is a real one.
fn endless(file: &str) -> WorldSpec {
    let mut spec = WorldSpec::load(Path::new(file)).expect("world loads");
    spec.file.timing.max_time_s = 1e9;
    spec.file.capture.hold_s = 1e9;
    spec
}

/// Step `sim` `steps` times with a fresh clock, which it returns.
fn timed_steps(sim: &mut Simulation, steps: u64) -> StageTimes {
    let mut times = StageTimes::default();
    for _ in 0..steps {
        times.start();
        sim.step_timed(&mut NoLog, &mut times)
            .expect("a step without a log cannot fail");
    }
    times
}

fn bench_world(c: &mut Criterion, name: &str, file: &str) {
    let spec = endless(file);
    let mut sim = Simulation::new(&spec, None, None).expect("world builds");
    let warm = (WARM_UP_S / spec.dt_s()).round() as u64;
    let steps_per_tick = ((spec.file.timing.control_period_s / spec.dt_s()).round() as u64).max(1);
    timed_steps(&mut sim, warm);
    let shares = timed_steps(&mut sim, SHARE_STEPS as u64);
    let step_ns: u64 = Stage::ALL.iter().map(|s| shares.total_ns(*s)).sum();
    let mut group = c.benchmark_group(format!("stage/{name}"));
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    for stage in Stage::ALL {
        let share = (shares.total_ns(stage).max(1) as f64 / step_ns as f64).min(1.0);
        let window = Duration::from_secs_f64(WALL_S_PER_STAGE * share);
        group.warm_up_time(window / 4);
        group.measurement_time(window);
        group.bench_function(stage.name(), |b| {
            b.iter_custom(|steps| {
                // Whole control periods, so every window holds its share of
                // ticks (a tick stage takes no time between ticks), scaled
                // back to the steps asked for.
                let stepped = steps.div_ceil(steps_per_tick) * steps_per_tick;
                let total_ns = timed_steps(&mut sim, stepped).total_ns(stage);
                Duration::from_nanos(
                    (total_ns as u128 * u128::from(steps) / u128::from(stepped)) as u64,
                )
            })
        });
    }
    group.finish();
}

fn benches(c: &mut Criterion) {
    let picked = std::env::var("CORRAL_BENCH_WORLDS").ok();
    let wanted = |name: &str| {
        picked
            .as_deref()
            .is_none_or(|list| list.split(',').any(|w| w == name))
    };
    for (name, file) in [
        ("paper", "worlds/paper.toml"),
        ("swarm_hunt", "worlds/swarm_hunt.toml"),
        ("swarm_10k", "worlds/swarm_10k.toml"),
    ] {
        if wanted(name) {
            bench_world(c, name, file);
        }
    }
}

criterion_group!(stages, benches);
criterion_main!(stages);
