//! Contacts between coasting robots conserve linear momentum.

use crate::common;

use common::{simulation, velocity};

/// A hunter (0.3 kg) and a heavier scripted target (0.9 kg) drive at each
/// other at 30 cm/s for 1 s, then coast with motors off into a head-on
/// collision (no rolling resistance, restitution 0.5).
const HEAD_ON: &str = r#"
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

#[test]
fn head_on_collision_of_coasting_robots_conserves_momentum() {
    let toml = HEAD_ON;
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

#[test]
fn a_head_on_collision_is_recorded_with_its_impact_speed_and_impulse() {
    // Both robots coast into each other: the light one at about +30 cm/s,
    // the heavy one at about -30 cm/s, so they close at about 60 cm/s.
    let toml = HEAD_ON;
    let mut sim = simulation(toml);
    sim.scene.keep_contact_history();
    sim.run_for(1.2);
    let (va_before, _) = velocity(&sim, 0);
    let (vb_before, _) = velocity(&sim, 1);
    let closing = va_before - vb_before;
    assert!(closing > 55.0, "closing at {closing} cm/s");
    assert_eq!(sim.scene.contact_count(), 0);
    sim.run_for(3.0);
    let (va_after, _) = velocity(&sim, 0);
    let contacts = sim.scene.contact_history().expect("kept");
    assert_eq!(contacts.len(), 1, "{contacts:?}");
    let contact = &contacts[0];
    assert_eq!(
        (contact.robot, contact.other),
        (0, corral::physics::ContactParty::Robot(1))
    );
    assert!(
        (contact.impact_speed_cm_s - closing).abs() / closing < 0.01,
        "impact speed {} cm/s, closing speed {closing} cm/s",
        contact.impact_speed_cm_s
    );
    // The normal points from robot 0 to robot 1 (+x), and they touch half-way.
    assert!(contact.normal.x > 0.999, "{:?}", contact.normal);
    let momentum_change_n_s = 0.3 * (va_before - va_after).abs() / 100.0;
    assert!(
        (contact.total_impulse_n_s - momentum_change_n_s).abs() / momentum_change_n_s < 0.05,
        "impulse {} N s, m dv {momentum_change_n_s} N s",
        contact.total_impulse_n_s
    );
    let duration = contact.duration_s(sim.time_s());
    assert!(
        contact.end_s.is_some() && duration > 0.0 && duration < 0.5,
        "{contact:?}"
    );
    assert!(contact.peak_force_n > 0.0);
    if std::env::var("SHOW_CONTACTS").is_ok() {
        eprintln!("{contact:?}; closing {closing} cm/s, m dv {momentum_change_n_s} N s");
    }
}
