//! Static-map queries as the obstacles grow: `static_map/<query>/<obstacles>`.
//!
//! A leader checks each slot of its formation against the walls and
//! obstacles every control tick (`disc_fits`), and the referee gathers the
//! obstacles near each target (`shapes_near`). Both read the shapes near the
//! point through the map's tree; `clearance_all` measures the distance to
//! every shape, the pass over all obstacles both used to make.
//!
//! Run: `cargo bench --bench static_map`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rapier2d::prelude::*;

use corral::mission::StaticMap;

/// The 1,000-hunter world's arena (`worlds/swarm_hunt.toml`), cm.
const WIDTH_CM: f64 = 6000.0;
const HEIGHT_CM: f64 = 2800.0;
/// Points asked about per measured iteration.
const QUERIES: usize = 1000;

fn map_with(obstacles: usize, rng: &mut ChaCha8Rng) -> StaticMap {
    let rocks = (0..obstacles)
        .map(|_| {
            let at = Vector::new(
                rng.random_range(0.0..WIDTH_CM as f32),
                rng.random_range(0.0..HEIGHT_CM as f32),
            );
            (Pose::from_translation(at), SharedShape::ball(8.0))
        })
        .collect();
    StaticMap::new(WIDTH_CM, HEIGHT_CM, 20.0, rocks)
}

fn static_map_queries(c: &mut Criterion) {
    let mut group = c.benchmark_group("static_map");
    for obstacles in [0, 100, 1_000, 10_000] {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let map = map_with(obstacles, &mut rng);
        let points: Vec<Point2<f64>> = (0..QUERIES)
            .map(|_| {
                Point2::new(
                    rng.random_range(0.0..WIDTH_CM),
                    rng.random_range(0.0..HEIGHT_CM),
                )
            })
            .collect();
        group.bench_with_input(BenchmarkId::new("disc_fits", obstacles), &map, |b, map| {
            b.iter(|| points.iter().filter(|p| map.disc_fits(**p, 6.0)).count())
        });
        group.bench_with_input(
            BenchmarkId::new("shapes_near", obstacles),
            &map,
            |b, map| {
                b.iter(|| {
                    points
                        .iter()
                        .map(|p| map.shapes_near(*p, 40.0).len())
                        .sum::<usize>()
                })
            },
        );
        group.bench_with_input(
            BenchmarkId::new("clearance_all", obstacles),
            &map,
            |b, map| {
                b.iter(|| {
                    points
                        .iter()
                        .map(|p| black_box(map.clearance_cm(*p)))
                        .sum::<f64>()
                })
            },
        );
    }
    group.finish();
}

criterion_group!(benches, static_map_queries);
criterion_main!(benches);
