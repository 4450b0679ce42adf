//! Tracking laws that turn a wanted heading or point into a twist within the drive's limits.

use nalgebra::{Point2, Vector2};

use crate::control::controller::MapKnowledge;
use crate::control::twist::Twist;
use crate::sensing::PoseInWorld;

/// Wrap an angle to (-pi, pi].
pub fn wrap_angle(angle_rad: f64) -> f64 {
    let wrapped =
        (angle_rad + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    if wrapped <= -std::f64::consts::PI {
        wrapped + std::f64::consts::TAU
    } else {
        wrapped
    }
}

/// Gain from heading error to yaw rate, 1/s.
const HEADING_GAIN_PER_S: f64 = 4.0;

/// Turn towards `heading_rad` and drive at up to `speed_cm_s`, slowing while
/// the heading error is large so the robot turns before it runs.
pub fn steer_to_heading(
    pose: &PoseInWorld,
    heading_rad: f64,
    speed_cm_s: f64,
    map: &MapKnowledge,
) -> Twist {
    let error = wrap_angle(heading_rad - pose.heading_rad);
    let omega = (HEADING_GAIN_PER_S * error).clamp(-map.max_omega_rad_s, map.max_omega_rad_s);
    let v = speed_cm_s.min(map.max_speed_cm_s) * crate::math::cos(error).max(0.0).powi(2);
    Twist {
        v_cm_s: v,
        omega_rad_s: omega,
    }
}

/// Proportional pursuit of a (moving) goal: the velocity that removes the
/// position error while matching the goal's own velocity, capped at `speed_limit_cm_s`.
pub fn pursuit_velocity(
    pose: &PoseInWorld,
    goal_cm: Point2<f64>,
    goal_velocity_cm_s: Vector2<f64>,
    speed_limit_cm_s: f64,
) -> Vector2<f64> {
    const POSITION_GAIN_PER_S: f64 = 1.5;
    let wanted = goal_velocity_cm_s + (goal_cm - pose.position_cm) * POSITION_GAIN_PER_S;
    let speed = wanted.norm();
    if speed > speed_limit_cm_s {
        wanted * (speed_limit_cm_s / speed)
    } else {
        wanted
    }
}

/// Follow a wanted world-frame velocity with a differential drive: turn
/// towards it, drive at its speed (slower while badly misaligned).
pub fn follow_velocity(pose: &PoseInWorld, wanted_cm_s: Vector2<f64>, map: &MapKnowledge) -> Twist {
    const STOP_BELOW_CM_S: f64 = 0.3;
    let speed = wanted_cm_s.norm();
    if speed < STOP_BELOW_CM_S {
        return Twist::default();
    }
    steer_to_heading(
        pose,
        crate::math::atan2(wanted_cm_s.y, wanted_cm_s.x),
        speed,
        map,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_range() {
        for a in [-10.0, -3.2, 0.0, 3.2, 10.0] {
            let w = wrap_angle(a);
            assert!(w > -std::f64::consts::PI && w <= std::f64::consts::PI);
            assert!(
                ((a - w) / std::f64::consts::TAU).fract().abs() < 1e-9
                    || ((a - w) / std::f64::consts::TAU).fract().abs() > 1.0 - 1e-9
            );
        }
    }
}
