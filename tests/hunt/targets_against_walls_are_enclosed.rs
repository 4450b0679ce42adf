//! The adaptive formation encloses a still target at any clearance from a
//! wall, from flush (0 cm) up: along the bottom wall (the issue's
//! reproducer), against a side wall and in a corner, at clearances 0,
//! 0.05, 0.5 and 1 cm, over seeds 1-5. Before the slots along a wall could
//! slide to fit, a target within 0.5 cm of a wall kept a 14 cm channel open
//! between the wall and the nearest hunter, and these hunts timed out.

use crate::common;

use corral::metrics::Outcome;

const CLEARANCES_CM: [f64; 4] = [0.0, 0.05, 0.5, 1.0];

/// Eight adaptive hunters spawned in `region` around a still target at
/// `(x, y)` in the paper's arena, for 120 s.
fn still_target_world(target: (f64, f64), region: [f64; 4]) -> String {
    format!(
        r#"
seed = 1
algorithm = "adaptive"
[arena]
width_cm = 600.0
height_cm = 280.0
[hunters]
count = 8
spawn.region_cm = [{}, {}, {}, {}]
[targets]
count = 1
policy = "still"
spawn.poses = [[{}, {}, 0.0]]
[timing]
max_time_s = 120.0
"#,
        region[0], region[1], region[2], region[3], target.0, target.1
    )
}

/// Capture time of each seed 1-5 of the world, or the seed that failed.
fn capture_times(toml: &str) -> Vec<Result<f64, u64>> {
    let spec = common::world(toml);
    (1..=5)
        .map(|seed| {
            let mut sim = corral::Simulation::new(&spec, Some(seed), None).unwrap();
            let summary = sim.run_to_end(None);
            match (summary.outcome, summary.capture_time_s) {
                (Outcome::Captured, Some(t)) => Ok(t),
                _ => Err(seed),
            }
        })
        .collect()
}

/// Every seed at every clearance is captured within `limit_s`; `place`
/// puts the target at a clearance (cm) from the wall or walls.
fn enclosed_at_every_clearance(place: impl Fn(f64) -> (f64, f64), region: [f64; 4], limit_s: f64) {
    enclosed_at(&CLEARANCES_CM, place, region, limit_s);
}

/// [`enclosed_at_every_clearance`] at `clearances_cm`.
fn enclosed_at(
    clearances_cm: &[f64],
    place: impl Fn(f64) -> (f64, f64),
    region: [f64; 4],
    limit_s: f64,
) {
    let target_radius_cm = 5.0;
    for &clearance in clearances_cm {
        let target = place(target_radius_cm + clearance);
        for (k, result) in capture_times(&still_target_world(target, region))
            .into_iter()
            .enumerate()
        {
            let seed = k + 1;
            match result {
                Ok(t) => assert!(
                    t <= limit_s,
                    "clearance {clearance} cm, seed {seed}: captured only at {t:.2} s"
                ),
                Err(_) => panic!("clearance {clearance} cm, seed {seed}: not captured in 120 s"),
            }
        }
    }
}

#[test]
fn a_target_flush_against_the_bottom_wall_is_enclosed() {
    // The issue's reproducer. Seed 5 takes 68-71 s at every clearance,
    // 1 cm included, where the layout did not change: its recruits are
    // out of radio range for a minute. The limit is the world's.
    enclosed_at_every_clearance(|y| (300.0, y), [150.0, 60.0, 450.0, 200.0], 120.0);
}

#[test]
fn a_target_flush_against_a_side_wall_is_enclosed() {
    enclosed_at_every_clearance(|x| (x, 140.0), [60.0, 10.0, 200.0, 270.0], 60.0);
}

#[test]
fn a_target_flush_in_a_corner_is_enclosed() {
    enclosed_at_every_clearance(|c| (c, c), [30.0, 30.0, 150.0, 120.0], 60.0);
}

#[test]
fn a_target_a_hunter_width_from_the_bottom_wall_is_enclosed() {
    // 9.9 and 10.5 cm between the target's body and the wall: the hunters
    // beside it along the wall, on their slots, leave 9.9 and 10.5 cm to
    // the wall, and a few millimetres off their slots the target fits
    // through. Before such near-passages were closed, 3 and 5 of these 5
    // seeds timed out.
    enclosed_at(
        &[9.9, 10.5],
        |y| (300.0, y),
        [150.0, 60.0, 450.0, 200.0],
        120.0,
    );
}
