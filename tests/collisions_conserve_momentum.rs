//! Contacts between coasting robots conserve linear momentum.

mod common;

use common::{simulation, velocity};

#[test]
fn head_on_collision_of_coasting_robots_conserves_momentum() {
    // A hunter (0.3 kg) and a heavier scripted target (0.9 kg) drive at each
    // other for 1 s, then coast with motors off into a head-on collision.
    let toml = r#"
algorithm = "scripted"
[arena]
width_cm = 1000.0
height_cm = 400.0
[hunters]
count = 1
spawn.poses = [[300.0, 200.0, 0.0]]
model.rolling_resistance = 0.0
model.mass_kg = 0.3
model.restitution = 0.5
[targets]
count = 1
policy = "scripted"
max_speed_cm_s = 30.0
spawn.poses = [[400.0, 200.0, 180.0]]
model.rolling_resistance = 0.0
model.mass_kg = 0.9
model.restitution = 0.5
[scripted]
segments = [{ duration_s = 1.0, v_cm_s = 30.0 }, { duration_s = 100.0, drive = false }]
"#;
    let mut sim = simulation(toml);
    let masses = [0.3, 0.9];
    let momentum = |sim: &corral::Simulation| {
        (0..2).fold((0.0, 0.0), |acc, i| {
            let (vx, vy) = velocity(sim, i);
            (acc.0 + masses[i] * vx, acc.1 + masses[i] * vy)
        })
    };
    sim.run_for(1.2);
    let before = momentum(&sim);
    let (va_before, _) = velocity(&sim, 0);
    assert!(sim.collisions().robot_robot == 0, "not yet touching");
    sim.run_for(3.0);
    assert_eq!(sim.collisions().robot_robot, 1, "they collided once");
    let after = momentum(&sim);
    let (va_after, _) = velocity(&sim, 0);
    assert!(
        va_before > 20.0 && va_after < 0.0,
        "the light robot bounced back: {va_before} -> {va_after}"
    );
    let scale = masses[0] * va_before.abs();
    let error = (after.0 - before.0).hypot(after.1 - before.1);
    assert!(
        error / before.0.abs().max(1e-9) < 0.02,
        "momentum {before:?} -> {after:?} (scale {scale})"
    );
}
