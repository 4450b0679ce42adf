//! The paper's section 2 controllers: center f1, angle f2 and radius f3, giving each hunter a goal.

use nalgebra::{Point2, Vector2};

use crate::control::tracking::wrap_angle;

/// f1: the formation center follows the target's displacement over each
/// control period and converges to the target:
/// `c(t+dt) = c(t) + [l_tar(t+dt) - l_tar(t)] + gain * (l_tar(t+dt) - c(t))`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CenterController {
    center_cm: Option<Point2<f64>>,
    last_target_cm: Option<Point2<f64>>,
}

/// Fraction of the center-to-target error removed per control period.
const CENTER_GAIN: f64 = 0.5;

impl CenterController {
    pub fn update(&mut self, target_cm: Point2<f64>) -> Point2<f64> {
        let center = match (self.center_cm, self.last_target_cm) {
            (Some(center), Some(last)) => {
                let followed = center + (target_cm - last);
                followed + (target_cm - followed) * CENTER_GAIN
            }
            _ => target_cm,
        };
        self.center_cm = Some(center);
        self.last_target_cm = Some(target_cm);
        center
    }

    /// The current formation center, once a target has been seen.
    pub fn center(&self) -> Option<Point2<f64>> {
        self.center_cm
    }

    pub fn reset(&mut self) {
        *self = Self::default();
    }
}

/// f2: `delta theta = preset - (theta_i - theta_next)`, where `theta_next` is
/// the polar angle of the hunter clockwise of hunter i.
pub fn angle_correction(theta_i: f64, theta_next: f64, preset_rad: f64) -> f64 {
    preset_rad - wrap_angle(theta_i - theta_next).rem_euclid(std::f64::consts::TAU)
}

/// f3: `delta rho = rho - |y_i - l_tar|`.
pub fn radius_correction(radius_cm: f64, hunter_cm: Point2<f64>, center_cm: Point2<f64>) -> f64 {
    radius_cm - (hunter_cm - center_cm).norm()
}

/// Largest change of polar angle asked for in one control period: hunters
/// orbit to their slot instead of cutting across the target.
const MAX_ANGLE_STEP_RAD: f64 = 0.6;

/// Combine f2 and f3 into a goal position. The angle goal pulls towards the
/// hunter's slot angle and, when the clockwise neighbour is known, evens the
/// spacing with it (f2); the radius goal removes the radius offset (f3).
pub fn formation_goal(
    hunter_cm: Point2<f64>,
    center_cm: Point2<f64>,
    radius_cm: f64,
    slot_angle_rad: f64,
    neighbour: Option<(f64, f64)>,
) -> Point2<f64> {
    let offset = hunter_cm - center_cm;
    let theta_i = offset.y.atan2(offset.x);
    let to_slot = wrap_angle(slot_angle_rad - theta_i);
    // f2 applies while the neighbour is behind this hunter by less than two
    // preset angles; a hunter on the wrong side of it goes to its slot first.
    let spaced = neighbour.filter(|(theta_next, preset)| {
        wrap_angle(theta_i - theta_next).rem_euclid(std::f64::consts::TAU) < 2.0 * preset
    });
    let delta_theta = match spaced {
        // (theta_next, preset angle between the two slots)
        Some((theta_next, preset)) => {
            0.5 * to_slot + 0.5 * angle_correction(theta_i, theta_next, preset).clamp(-1.0, 1.0)
        }
        None => to_slot,
    };
    let theta_goal = theta_i + delta_theta.clamp(-MAX_ANGLE_STEP_RAD, MAX_ANGLE_STEP_RAD);
    let rho = offset.norm();
    let rho_goal = rho + radius_correction(radius_cm, hunter_cm, center_cm);
    center_cm + Vector2::new(theta_goal.cos(), theta_goal.sin()) * rho_goal
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn center_follows_and_converges() {
        let mut f1 = CenterController::default();
        let mut target = Point2::new(0.0, 0.0);
        f1.update(target);
        for _ in 0..30 {
            target += Vector2::new(1.0, 0.5);
            f1.update(target);
        }
        let c = f1.update(target);
        assert!((c - target).norm() < 1e-6);
    }

    #[test]
    fn angle_and_radius_corrections_vanish_in_formation() {
        let preset = std::f64::consts::FRAC_PI_4;
        assert!(angle_correction(preset, 0.0, preset).abs() < 1e-12);
        assert!((angle_correction(0.5, 0.0, preset) - (preset - 0.5)).abs() < 1e-12);
        let c = Point2::new(10.0, 10.0);
        assert!(radius_correction(20.0, Point2::new(30.0, 10.0), c).abs() < 1e-12);
        assert!((radius_correction(20.0, Point2::new(25.0, 10.0), c) - 5.0).abs() < 1e-12);
        // A hunter on its slot stays there.
        let goal = formation_goal(
            Point2::new(30.0, 10.0),
            c,
            20.0,
            0.0,
            Some((-preset, preset)),
        );
        assert!((goal - Point2::new(30.0, 10.0)).norm() < 1e-9);
    }

    #[test]
    fn far_slot_is_reached_by_orbiting() {
        let c = Point2::new(0.0, 0.0);
        let goal = formation_goal(Point2::new(20.0, 0.0), c, 20.0, std::f64::consts::PI, None);
        assert!((goal.coords.norm() - 20.0).abs() < 1e-9);
        assert!(goal.y.abs() > 5.0, "goes round, not through: {goal}");
    }
}
