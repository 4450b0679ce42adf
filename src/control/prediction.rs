//! The paper's predictive action (3.4): age-compensated target estimates and interception points.

use nalgebra::{Point2, Vector2};

/// A time-stamped sighting of a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetTrack {
    /// The tracked target (robot index).
    pub target: usize,
    /// Its position when last seen or heard of, world frame, cm.
    pub position_cm: Point2<f64>,
    /// Its velocity then, world frame, cm/s.
    pub velocity_cm_s: Vector2<f64>,
    /// When that was, simulated s.
    pub stamp_s: f64,
}

/// Sightings older than this are extrapolated no further.
const MAX_EXTRAPOLATION_S: f64 = 2.0;

impl TargetTrack {
    /// Where the target should be at `now_s`, compensating for the sighting's age.
    pub fn predict(&self, now_s: f64) -> Point2<f64> {
        let age = (now_s - self.stamp_s).clamp(0.0, MAX_EXTRAPOLATION_S);
        self.position_cm + self.velocity_cm_s * age
    }
}

/// The earliest point where a hunter at `hunter_cm` moving at `speed_cm_s`
/// meets a target at `target_cm` moving at `velocity_cm_s`, if it can.
pub fn interception_point(
    hunter_cm: Point2<f64>,
    speed_cm_s: f64,
    target_cm: Point2<f64>,
    velocity_cm_s: Vector2<f64>,
) -> Option<Point2<f64>> {
    let d = target_cm - hunter_cm;
    let a = velocity_cm_s.norm_squared() - speed_cm_s * speed_cm_s;
    let b = 2.0 * d.dot(&velocity_cm_s);
    let c = d.norm_squared();
    let tau = if a.abs() < 1e-9 {
        if b >= 0.0 { return None } else { -c / b }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let (t1, t2) = ((-b - root) / (2.0 * a), (-b + root) / (2.0 * a));
        let best = [t1, t2]
            .into_iter()
            .filter(|t| *t > 0.0)
            .fold(f64::INFINITY, f64::min);
        if !best.is_finite() {
            return None;
        }
        best
    };
    Some(target_cm + velocity_cm_s * tau)
}

/// True when the target is moving towards this hunter (within 60 degrees):
/// that follower intercepts while the others chase.
pub fn target_approaches(
    hunter_cm: Point2<f64>,
    track_cm: Point2<f64>,
    velocity_cm_s: Vector2<f64>,
) -> bool {
    let to_hunter = hunter_cm - track_cm;
    let speed = velocity_cm_s.norm();
    speed > 1.0
        && to_hunter.norm() > 1e-9
        && velocity_cm_s.dot(&to_hunter) > 0.5 * speed * to_hunter.norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prediction_compensates_age() {
        let track = TargetTrack {
            target: 0,
            position_cm: Point2::new(0.0, 0.0),
            velocity_cm_s: Vector2::new(10.0, 0.0),
            stamp_s: 1.0,
        };
        assert!((track.predict(1.5) - Point2::new(5.0, 0.0)).norm() < 1e-12);
        assert!((track.predict(100.0) - Point2::new(20.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn interception_meets_the_target() {
        let hunter = Point2::new(0.0, 100.0);
        let target = Point2::new(-100.0, 0.0);
        let v = Vector2::new(10.0, 0.0);
        let p = interception_point(hunter, 30.0, target, v).unwrap();
        let t_target = (p - target).norm() / 10.0;
        let t_hunter = (p - hunter).norm() / 30.0;
        assert!((t_target - t_hunter).abs() < 1e-9);
        assert!(target_approaches(Point2::new(50.0, 0.0), target, v));
        assert!(!target_approaches(Point2::new(-150.0, 0.0), target, v));
    }
}
