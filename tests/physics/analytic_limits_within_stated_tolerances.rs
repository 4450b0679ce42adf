//! Analytic checks of the drive and the contacts, each with its tolerance
//! and why: the largest turn rate at a given speed, the stopping distance
//! under the acceleration limit, charged energy against the integral of the
//! wheels' power at their commanded speeds, and restitution in robot-robot
//! impacts. (The grip limit's analytic checks, holding below μmg and
//! sliding against kinetic friction above it, are in
//! `grip_holds_against_contact_forces.rs`.)

use crate::common;

use common::{forward_speed, position, scripted_world, simulation, velocity};

/// The paper robot's defaults (`[hunters.model]`).
const MAX_WHEEL_CM_S: f64 = 30.0;
const WHEEL_BASE_CM: f64 = 8.0;
const MAX_ACCEL_CM_S2: f64 = 60.0;

/// `SHOW_ANALYTIC=1 cargo test --release --test analytic_limits_within_stated_tolerances -- --nocapture`
/// prints each measured value next to its analytic one.
fn show(what: &str, measured: f64, analytic: f64) {
    if std::env::var_os("SHOW_ANALYTIC").is_some() {
        eprintln!(
            "{what}: measured {measured:.5}, analytic {analytic:.5}, off by {:+.3}%",
            100.0 * (measured / analytic - 1.0)
        );
    }
}

/// Command (v, ω) for 6 s from rest and return the steady (v, ω).
fn steady_twist(v_cm_s: f64, omega_rad_s: f64) -> (f64, f64) {
    let mut sim = simulation(&scripted_world(
        "[[500.0, 500.0, 0.0]]",
        &format!("[{{ duration_s = 100.0, v_cm_s = {v_cm_s}, omega_rad_s = {omega_rad_s} }}]"),
        "",
    ));
    sim.run_for(6.0);
    (
        forward_speed(&sim, 0),
        f64::from(sim.scene.body(0).angvel()),
    )
}

/// At speed v the wheels allow at most ω = 2 (v_max - v) / b, and a
/// faster command is scaled down with both wheels, keeping its radius.
/// Tolerance 1%: the servo holds steady setpoints to its 0.1 cm/s dead band
/// against rolling resistance, and f32 rounding is far smaller.
#[test]
fn the_largest_turn_rate_at_a_speed_is_set_by_the_outer_wheel() {
    let v = 20.0;
    let omega_max = 2.0 * (MAX_WHEEL_CM_S - v) / WHEEL_BASE_CM;
    let (v_seen, omega_seen) = steady_twist(v, omega_max);
    show(
        "ω at the outer wheel's limit, v = 20",
        omega_seen,
        omega_max,
    );
    assert!((v_seen - v).abs() <= 0.01 * v, "v {v_seen}");
    assert!(
        (omega_seen - omega_max).abs() <= 0.01 * omega_max,
        "ω {omega_seen} against {omega_max}"
    );
    // Twice that: wheels (v - ωb/2, v + ωb/2) = (0, 40) scaled by 30/40.
    let (v_seen, omega_seen) = steady_twist(v, 2.0 * omega_max);
    let scale = MAX_WHEEL_CM_S / (v + omega_max * WHEEL_BASE_CM);
    let (v_expected, omega_expected) = (scale * v, scale * 2.0 * omega_max);
    show("v of a scaled command", v_seen, v_expected);
    show("ω of a scaled command", omega_seen, omega_expected);
    assert!(
        (v_seen - v_expected).abs() <= 0.01 * v_expected,
        "v {v_seen} against {v_expected}"
    );
    assert!(
        (omega_seen - omega_expected).abs() <= 0.01 * omega_expected,
        "ω {omega_seen} against {omega_expected}"
    );
    let outer = v_seen + omega_seen * 0.5 * WHEEL_BASE_CM;
    assert!(outer <= MAX_WHEEL_CM_S * 1.01, "outer wheel {outer}");
}

/// From full speed a stop command ramps the wheels down at the acceleration
/// limit: d = v²/(2a) = 7.5 cm, in v/a = 0.5 s. Tolerance: one step of travel
/// at full speed (0.5 cm at 60 Hz; the ramp is discrete) plus 2%.
#[test]
fn stopping_distance_from_full_speed_follows_the_acceleration_limit() {
    let mut sim = simulation(&scripted_world(
        "[[100.0, 500.0, 0.0]]",
        "[{ duration_s = 3.0, v_cm_s = 30.0 }, { duration_s = 100.0, v_cm_s = 0.0 }]",
        "",
    ));
    sim.run_for(3.0);
    let speed = forward_speed(&sim, 0);
    assert!(
        (speed - MAX_WHEEL_CM_S).abs() < 0.3,
        "at full speed: {speed}"
    );
    let (x0, _) = position(&sim, 0);
    let mut stopped_after_s = None;
    for step in 1..=120 {
        sim.run_for(1.0 / 60.0);
        if stopped_after_s.is_none() && forward_speed(&sim, 0).abs() < 0.05 {
            stopped_after_s = Some(step as f64 / 60.0);
        }
    }
    let (x1, _) = position(&sim, 0);
    let expected = speed * speed / (2.0 * MAX_ACCEL_CM_S2);
    let tolerance = speed / 60.0 + 0.02 * expected;
    show("stopping distance (cm)", x1 - x0, expected);
    assert!(
        ((x1 - x0) - expected).abs() <= tolerance,
        "stopped in {} cm, expected {expected} ± {tolerance}",
        x1 - x0
    );
    let time = stopped_after_s.expect("it stopped");
    let expected_time = speed / MAX_ACCEL_CM_S2;
    show("stopping time (s)", time, expected_time);
    assert!(
        (time - expected_time).abs() <= 2.0 / 60.0,
        "{time} s against {expected_time} s"
    );
}

/// The energy charged (from each wheel's force and its measured ground
/// speed, over the drive efficiency) against the integral of the same
/// forces times the wheels' commanded speeds (the servo setpoints), over
/// accelerating, cruising, a circle, and braking. Tolerance 3%: the two
/// differ only by the servo's tracking error, at most one step of the
/// acceleration ramp (1 cm/s at 60 Hz) against wheel speeds of 20-30 cm/s
/// while most of the energy is spent.
#[test]
fn charged_energy_matches_the_integral_of_commanded_wheel_power() {
    let mut sim = simulation(&scripted_world(
        "[[300.0, 500.0, 0.0]]",
        "[{ duration_s = 3.0, v_cm_s = 30.0 }, { duration_s = 4.0, v_cm_s = 20.0, omega_rad_s = 1.0 }, { duration_s = 3.0, v_cm_s = 0.0 }]",
        "[energy]\nmeter = \"mechanical\"",
    ));
    let dt = sim.spec.dt_s();
    let efficiency = sim.spec.file.hunters.model.drive_efficiency;
    let mut commanded_j = 0.0;
    let start = sim.energy_used(0);
    for _ in 0..600 {
        sim.step();
        let drive = &sim.scene.robots[0].drive;
        let power: f64 = (0..2)
            .map(|i| {
                let force_n = f64::from(drive.last_step.force[i]) / 100.0;
                let setpoint_m_s = f64::from(drive.wheel_speed_cm_s[i]) / 100.0;
                (force_n * setpoint_m_s).abs()
            })
            .sum();
        commanded_j += power * dt / efficiency;
    }
    let unit_j = sim.spec.file.energy.unit_j;
    let budget = sim.spec.file.energy.budget;
    let charged_j = (sim.energy_used(0) - start) * budget * unit_j;
    assert!(commanded_j > 0.01, "work was done: {commanded_j} J");
    show(
        "energy charged (J) against commanded wheel power",
        charged_j,
        commanded_j,
    );
    assert!(
        (charged_j - commanded_j).abs() <= 0.03 * commanded_j,
        "charged {charged_j} J against commanded {commanded_j} J"
    );
}

/// Two coasting robots of equal mass meet head-on: the relative speed after
/// is the restitution times the speed before (rapier averages the two
/// bodies' coefficients, both set alike here). Tolerance 5% of the closing
/// speed: rapier's contacts are soft and resolved over substeps.
#[test]
fn robot_robot_impacts_rebound_with_the_set_restitution() {
    for restitution in [0.3, 0.8] {
        let model = format!("model.rolling_resistance = 0.0\nmodel.restitution = {restitution}");
        let world = format!(
            r#"
algorithm = "scripted"
[arena]
width_cm = 1000.0
height_cm = 400.0
[hunters]
count = 2
spawn.poses = [[300.0, 200.0, 0.0], [400.0, 200.0, 180.0]]
{model}
[targets]
count = 0
[scripted]
segments = [{{ duration_s = 1.0, v_cm_s = 30.0 }}, {{ duration_s = 100.0, drive = false }}]
"#
        );
        let mut sim = simulation(&world);
        sim.run_for(1.2);
        let closing = velocity(&sim, 0).0 - velocity(&sim, 1).0;
        assert!(
            sim.collisions().robot_robot == 0 && closing > 50.0,
            "{closing}"
        );
        sim.run_for(2.0);
        assert_eq!(sim.collisions().robot_robot, 1);
        let separating = velocity(&sim, 1).0 - velocity(&sim, 0).0;
        let ratio = separating / closing;
        show(&format!("restitution {restitution}"), ratio, restitution);
        assert!(
            (ratio - restitution).abs() <= 0.05,
            "restitution {restitution}: separating {separating} / closing {closing} = {ratio}"
        );
    }
}
