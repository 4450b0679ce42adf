//! Lateral tyre grip is solved with the contacts: a robot pushed sideways
//! below its grip limit does not slide, above it slides against kinetic
//! friction, and neither depends on the physics step.

use crate::common;

use common::{position, simulation, velocity};

/// A scripted hunter (mass `hunter_kg`, `force_n` per wheel, wheel speeds up
/// to `hunter_speed`) drives into a still default target from the side: the
/// target faces +x, the hunter pushes along +y.
fn side_push(hunter_kg: f64, force_n: f64, hunter_speed: f64, dt_s: f64) -> corral::Simulation {
    simulation(&format!(
        r#"
algorithm = "scripted"
[arena]
width_cm = 600.0
height_cm = 1500.0
[hunters]
count = 1
spawn.poses = [[300.0, 80.0, 90.0]]
model.mass_kg = {hunter_kg}
model.max_drive_force_n = {force_n}
model.max_wheel_speed_cm_s = {hunter_speed}
model.max_wheel_accel_cm_s2 = 10000.0
# A motor for speeds far past the default one's 147 cm/s no-load speed.
model.motor.supply_voltage_v = 200.0
[targets]
count = 1
policy = "still"
spawn.poses = [[300.0, 100.0, 0.0]]
[timing]
physics_dt_s = {dt_s}
control_period_s = 0.1
max_time_s = 100.0
[capture]
hold_s = 1000.0
[energy]
budget = 1.0e6
[scripted]
segments = [{{ duration_s = 100.0, v_cm_s = {hunter_speed} }}]
"#
    ))
}

/// g in cm/s^2, and the default target's grip: 0.8 x 0.3 kg x g = 2.35 N.
const G_CM_S2: f64 = 981.0;
const TARGET_GRIP_N: f64 = 0.8 * 0.3 * 9.81;

#[test]
fn a_push_below_the_grip_limit_does_not_slide_the_target_at_any_step() {
    // The default hunter: 2 x 1 N = 2 N, 85% of the target's grip.
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let mut sim = side_push(0.3, 1.0, 30.0, dt);
        sim.run_for(3.0);
        let (_, y0) = position(&sim, 1);
        sim.run_for(3.0);
        let (x1, y1) = position(&sim, 1);
        let slide_cm_s = (y1 - y0) / 3.0;
        if std::env::var("SHOW_GRIP").is_ok() {
            eprintln!(
                "below the limit, dt {dt:.5}: shoved {:.3} cm by the impact, then slides at {slide_cm_s:.5} cm/s",
                y0 - 100.0
            );
        }
        assert!((x1 - 300.0).abs() < 0.5, "pushed straight: x = {x1}");
        // The 30 cm/s impact (and the bounces after it) may shove the
        // target a little before the grip holds it.
        assert!(
            (y1 - 100.0) < 2.0,
            "dt {dt}: the impact shoved it {} cm",
            y1 - 100.0
        );
        assert!(
            slide_cm_s.abs() < 0.1,
            "dt {dt}: slides at {slide_cm_s} cm/s (limit 1 mm/s)"
        );
    }
}

#[test]
fn a_push_above_the_grip_limit_slides_against_kinetic_friction_at_any_step() {
    // A 0.9 kg hunter pushing with 2 x 2 N (its tyres allow 2 x 3.5 N) and
    // no speed limit in reach: the pair accelerates at
    // (4 N - grip - the hunter's rolling resistance) / (0.9 + 0.3) kg.
    let rolling_n = 0.02 * 0.9 * 9.81;
    let expected_cm_s2 = (4.0 - TARGET_GRIP_N - rolling_n) / 1.2 * 100.0;
    let mut measured = Vec::new();
    for dt in [1.0 / 60.0, 1.0 / 240.0] {
        let mut sim = side_push(0.9, 2.0, 2000.0, dt);
        sim.run_for(0.5);
        let (_, v0) = velocity(&sim, 1);
        sim.run_for(0.5);
        let (_, v1) = velocity(&sim, 1);
        let acceleration = (v1 - v0) / 0.5;
        if std::env::var("SHOW_GRIP").is_ok() {
            eprintln!(
                "above the limit, dt {dt:.5}: {acceleration:.2} cm/s^2 (expected {expected_cm_s2:.2})"
            );
        }
        assert!(
            (acceleration - expected_cm_s2).abs() / expected_cm_s2 < 0.05,
            "dt {dt}: {acceleration} cm/s^2, kinetic friction predicts {expected_cm_s2}"
        );
        measured.push(acceleration);
    }
    assert!(
        (measured[0] - measured[1]).abs() / measured[1] < 0.10,
        "{measured:?}"
    );
    let _ = G_CM_S2;
}

#[test]
fn traction_is_limited_by_tyre_friction() {
    // Motors of 5 N per wheel on a 0.3 kg robot with grip 0.8: the tyres
    // pass at most 0.8 x 0.15 kg x g = 1.18 N each, so it accelerates from
    // rest at 2 x 1.18 N / 0.3 kg (less rolling resistance), not 2 x 5 N.
    // (Measured before it reaches the target 10 cm ahead.)
    let mut sim = side_push(0.3, 5.0, 2000.0, 1.0 / 240.0);
    sim.run_for(0.02);
    let (_, v0) = velocity(&sim, 0);
    sim.run_for(0.1);
    let (_, v1) = velocity(&sim, 0);
    let acceleration = (v1 - v0) / 0.1;
    let expected = (0.8 - 0.02) * G_CM_S2;
    assert!(
        (acceleration - expected).abs() / expected < 0.03,
        "{acceleration} cm/s^2, tyre friction allows {expected}"
    );
}
