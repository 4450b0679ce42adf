//! Walls are solid: robots driven into them at full speed stay inside, barely
//! penetrate, and a robot pushing a wall stalls.

use crate::common;

use common::{forward_speed, position, simulation};

fn wall_world(seed: u64, max_speed: f64, omega: f64) -> String {
    format!(
        r#"
seed = {seed}
algorithm = "scripted"
[arena]
width_cm = 200.0
height_cm = 120.0
[hunters]
count = 12
model.max_wheel_speed_cm_s = {max_speed}
model.max_wheel_accel_cm_s2 = {accel}
model.max_drive_force_n = 5.0
# A motor for speeds far past the default one's 147 cm/s no-load speed.
model.motor.supply_voltage_v = 200.0
[targets]
count = 0
[timing]
max_time_s = 100.0
[scripted]
segments = [{{ duration_s = 100.0, v_cm_s = 10000.0, omega_rad_s = {omega} }}]
"#,
        accel = max_speed * 4.0,
    )
}

#[test]
fn robots_driven_into_walls_and_corners_never_leave_or_penetrate() {
    let mut checked = 0;
    for seed in 0..8 {
        for (max_speed, omega) in [(30.0, 0.0), (30.0, 0.3), (90.0, 0.0), (150.0, 0.2)] {
            let mut sim = simulation(&wall_world(seed, max_speed, omega));
            let radius = f64::from(sim.scene.robots[0].drive.limits.radius_cm);
            let (w, h) = (sim.spec.file.arena.width_cm, sim.spec.file.arena.height_cm);
            // At 150 cm/s twelve robots pile up: one already touching a wall
            // and slammed by another (closing at up to 300 cm/s) sinks in for
            // a step or two before the soft contact pushes it back out.
            let depth_share = if max_speed > 100.0 { 0.2 } else { 0.1 };
            let allowed = radius * (1.0 - depth_share);
            let mut worst: f64 = radius;
            for _ in 0..(8.0 / sim.spec.dt_s()) as usize {
                sim.step();
                for i in 0..sim.robot_count() {
                    let (x, y) = position(&sim, i);
                    worst = worst.min(x).min(y).min(w - x).min(h - y);
                    assert!(
                        x >= allowed && x <= w - allowed && y >= allowed && y <= h - allowed,
                        "seed {seed} speed {max_speed}: robot {i} at ({x}, {y}) is more than {:.0}% of its radius into a wall",
                        depth_share * 100.0
                    );
                    checked += 1;
                }
            }
            assert!(
                sim.collisions().robot_wall > 0,
                "robots did reach the walls"
            );
            if std::env::var("SHOW_PENETRATION").is_ok() {
                eprintln!(
                    "seed {seed} speed {max_speed} omega {omega}: deepest {:.3} cm ({:.1}% of radius)",
                    radius - worst,
                    100.0 * (radius - worst) / radius
                );
            }
        }
    }
    assert!(checked > 100_000);
}

#[test]
fn robot_pushing_a_wall_stalls() {
    let toml = r#"
algorithm = "scripted"
[arena]
width_cm = 200.0
height_cm = 100.0
[hunters]
count = 1
spawn.poses = [[150.0, 50.0, 0.0]]
[targets]
count = 0
[scripted]
segments = [{ duration_s = 100.0, v_cm_s = 30.0, omega_rad_s = 0.0 }]
"#;
    let mut sim = simulation(toml);
    sim.run_for(5.0); // reaches the wall after about 1.6 s
    let (x_start, _) = position(&sim, 0);
    let mut max_speed: f64 = 0.0;
    for _ in 0..120 {
        sim.step();
        max_speed = max_speed.max(forward_speed(&sim, 0).abs());
    }
    let (x_end, _) = position(&sim, 0);
    let drive = &sim.scene.robots[0].drive;
    // The wheels still want full speed and push with their force limit...
    assert!(drive.wheel_speed_cm_s[0] > 29.0);
    assert!(drive.last_step.force[0] >= drive.limits.max_force * 0.999);
    // ...but the body does not move and stays outside the wall.
    assert!(
        max_speed < 0.5,
        "stalled robot still moves at {max_speed} cm/s"
    );
    assert!(
        (x_end - x_start).abs() < 0.05,
        "drifted {} cm",
        x_end - x_start
    );
    assert!(x_end <= 200.0 - 5.0 * 0.9, "x = {x_end}");
}
