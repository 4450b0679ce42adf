//! The differential drive follows commanded twists: circles of radius v/omega,
//! speed held at the wheel limit, and never more acceleration than allowed.

use crate::common;

use common::{forward_speed, position, scripted_world, simulation};

#[test]
fn constant_twist_traces_a_circle_of_radius_v_over_omega() {
    for (v, omega) in [(20.0, 0.5), (10.0, 0.25), (25.0, -1.0)] {
        let toml = scripted_world(
            "[[500.0, 500.0, 0.0]]",
            &format!("[{{ duration_s = 100.0, v_cm_s = {v}, omega_rad_s = {omega} }}]"),
            "",
        );
        let mut sim = simulation(&toml);
        sim.run_for(3.0); // ramp over
        let period = std::f64::consts::TAU / f64::abs(omega);
        let steps = (period / sim.spec.dt_s()).round() as usize;
        let mut points = Vec::with_capacity(steps);
        for _ in 0..steps {
            sim.step();
            points.push(position(&sim, 0));
        }
        // Over one full period the centroid of evenly timed samples is the centre.
        let n = points.len() as f64;
        let cx = points.iter().map(|p| p.0).sum::<f64>() / n;
        let cy = points.iter().map(|p| p.1).sum::<f64>() / n;
        let expected = v / f64::abs(omega);
        for (x, y) in &points {
            let radius = (x - cx).hypot(y - cy);
            assert!(
                (radius - expected).abs() / expected < 0.01,
                "v={v} omega={omega}: radius {radius} vs {expected}"
            );
        }
    }
}

#[test]
fn straight_command_reaches_and_holds_speed_limit_without_exceeding_acceleration() {
    let toml = scripted_world(
        "[[100.0, 500.0, 0.0]]",
        "[{ duration_s = 100.0, v_cm_s = 500.0, omega_rad_s = 0.0 }]",
        "",
    );
    let mut sim = simulation(&toml);
    let limits = sim.scene.robots[0].drive.limits;
    let max_speed = f64::from(limits.max_wheel_speed_cm_s);
    let max_step_gain = f64::from(limits.max_wheel_accel_cm_s2) * sim.spec.dt_s();
    let mut previous = 0.0;
    let mut reached_at = None;
    for step in 0..(10.0 / sim.spec.dt_s()) as usize {
        sim.step();
        let speed = forward_speed(&sim, 0);
        assert!(
            speed - previous <= max_step_gain * 1.001 + 1e-4,
            "step {step}: speed rose {} > {max_step_gain}",
            speed - previous
        );
        assert!(
            speed <= max_speed * 1.001,
            "step {step}: {speed} above limit {max_speed}"
        );
        if reached_at.is_none() && speed >= max_speed * 0.999 {
            reached_at = Some(step);
        }
        if reached_at.is_some() {
            assert!(
                speed >= max_speed * 0.99,
                "step {step}: speed fell to {speed}"
            );
        }
        previous = speed;
    }
    let reached_at = reached_at.expect("speed limit reached") as f64 * sim.spec.dt_s();
    let ramp = max_speed / f64::from(limits.max_wheel_accel_cm_s2);
    assert!(
        (reached_at - ramp).abs() < 0.05,
        "reached at {reached_at} s, ramp {ramp} s"
    );
}
