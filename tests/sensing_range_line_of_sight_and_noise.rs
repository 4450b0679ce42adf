//! Sensing through rapier's query pipeline: targets within r are seen, not
//! beyond it and not behind an obstacle; walls are sensed; noise has the set spread.

mod common;

use rand::SeedableRng;

use corral::sensing::Sensor;

fn scene_with(obstacles: &str) -> corral::Simulation {
    common::simulation(&format!(
        r#"
algorithm = "patrol"
[hunters]
count = 3
spawn.poses = [[100.0, 140.0, 0.0], [300.0, 140.0, 0.0], [300.0, 20.0, 0.0]]
[targets]
count = 2
policy = "still"
spawn.poses = [[128.0, 140.0, 0.0], [340.0, 140.0, 0.0]]
{obstacles}
"#
    ))
}

#[test]
fn targets_within_r_and_in_sight_are_detected() {
    let sim = scene_with("");
    let sensor = Sensor {
        radius_cm: 33.0,
        position_noise_cm: 0.0,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    // Hunter 0 is 28 cm from target 3; hunter 1 is 40 cm from target 4 (body 35 cm away: beyond r).
    let near = sensor.observe(&sim.scene, 0, 0.0, &mut rng);
    assert_eq!(
        near.targets.iter().map(|t| t.index).collect::<Vec<_>>(),
        vec![3]
    );
    let far = sensor.observe(&sim.scene, 1, 0.0, &mut rng);
    assert!(far.targets.is_empty(), "{:?}", far.targets);
    // Hunter 2 is 20 cm from the bottom wall: it senses the wall, with its closest point.
    let by_wall = sensor.observe(&sim.scene, 2, 0.0, &mut rng);
    let (point, distance) = by_wall.nearest_surface().expect("wall in range");
    assert!(
        (distance - 20.0).abs() < 1e-3 && point.y.abs() < 1e-3,
        "{point} {distance}"
    );
    assert!(by_wall.surfaces.iter().any(|s| s.is_boundary_wall));
}

#[test]
fn an_obstacle_blocks_the_line_of_sight() {
    let wall = "[[obstacles]]\nshape = \"box\"\nx_cm = 114.0\ny_cm = 140.0\nhalf_width_cm = 2.0\nhalf_height_cm = 20.0\n";
    let sim = scene_with(wall);
    let sensor = Sensor {
        radius_cm: 33.0,
        position_noise_cm: 0.0,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let blocked = sensor.observe(&sim.scene, 0, 0.0, &mut rng);
    assert!(blocked.targets.is_empty(), "seen through the obstacle");
    assert!(
        !blocked.surfaces.is_empty(),
        "the obstacle itself is sensed"
    );
}

#[test]
fn position_noise_has_the_configured_spread() {
    let sim = scene_with("");
    let sensor = Sensor {
        radius_cm: 33.0,
        position_noise_cm: 2.0,
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let truth_x = 128.0;
    let errors: Vec<f64> = (0..4000)
        .map(|_| {
            sensor.observe(&sim.scene, 0, 0.0, &mut rng).targets[0]
                .position_cm
                .x
                - truth_x
        })
        .collect();
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let std = (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / errors.len() as f64).sqrt();
    assert!(mean.abs() < 0.15, "mean {mean}");
    assert!((std - 2.0).abs() < 0.15, "std {std}");
}
