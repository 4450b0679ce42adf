//! The capture predicate: is a target enclosed so that no gap lets it pass?

use nalgebra::Point2;
use rapier2d::parry::query::{ShapeCastOptions, cast_shapes};
use rapier2d::parry::shape::Ball;
use rapier2d::prelude::*;

use crate::mission::static_map::StaticMap;

/// Directions tried around the target.
const ESCAPE_DIRECTIONS: usize = 120;

/// A target is enclosed when a disc of its size, swept outwards in every
/// direction for `capture_distance_cm` plus its diameter, hits a hunter or a
/// wall or obstacle: every escape direction is blocked, so no gap between
/// neighbouring blockers is wide enough for it to pass. Only hunters whose
/// bodies lie within `capture_distance_cm` of the target's body count.
pub fn is_enclosed(
    target_cm: Point2<f64>,
    target_radius_cm: f64,
    hunters_cm: &[(Point2<f64>, f64)],
    map: &StaticMap,
    capture_distance_cm: f64,
) -> bool {
    let sweep_cm = capture_distance_cm + 2.0 * target_radius_cm;
    // Hunters are discs: sweeping the target's disc against one is a ray
    // against a disc of the summed radius, solved exactly here.
    let hunters: Vec<(nalgebra::Vector2<f64>, f64)> = hunters_cm
        .iter()
        .filter(|(p, r)| (p - target_cm).norm() - r - target_radius_cm <= capture_distance_cm)
        .map(|(p, r)| (p - target_cm, r + target_radius_cm))
        .collect();
    // Walls and obstacles go through parry's shape cast.
    let target_shape = Ball::new(target_radius_cm as f32);
    let target_pose = Pose::translation(target_cm.x as f32, target_cm.y as f32);
    let reach = sweep_cm + target_radius_cm;
    let statics: Vec<&(Pose, SharedShape)> = map
        .shapes
        .iter()
        .filter(|(pose, shape)| {
            f64::from(shape.distance_to_point(pose, target_pose.translation, true)) <= reach
        })
        .collect();
    if hunters.is_empty() && statics.is_empty() {
        return false;
    }
    let options = ShapeCastOptions {
        max_time_of_impact: sweep_cm as f32,
        stop_at_penetration: true,
        ..ShapeCastOptions::default()
    };
    (0..ESCAPE_DIRECTIONS).all(|k| {
        let angle = std::f64::consts::TAU * k as f64 / ESCAPE_DIRECTIONS as f64;
        let direction = nalgebra::Vector2::new(angle.cos(), angle.sin());
        let hunter_blocks = hunters.iter().any(|(offset, radius)| {
            let distance_sq = offset.norm_squared();
            if distance_sq <= radius * radius {
                return true;
            }
            let along = offset.dot(&direction);
            let miss_sq = distance_sq - along * along;
            along > 0.0
                && miss_sq <= radius * radius
                && along - (radius * radius - miss_sq).sqrt() <= sweep_cm
        });
        hunter_blocks
            || statics.iter().any(|(pose, shape)| {
                let velocity = Vector::new(direction.x as f32, direction.y as f32);
                matches!(
                    cast_shapes(
                        &target_pose,
                        velocity,
                        &target_shape,
                        pose,
                        Vector::ZERO,
                        shape.as_ref(),
                        options
                    ),
                    Ok(Some(_))
                )
            })
    })
}

/// Keeps the referee's view of each target: enclosed since when, captured when.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaptureReferee {
    pub hold_s: f64,
    enclosed_since_s: Vec<Option<f64>>,
    pub captured_at_s: Vec<Option<f64>>,
}

impl CaptureReferee {
    pub fn new(target_count: usize, hold_s: f64) -> Self {
        Self {
            hold_s,
            enclosed_since_s: vec![None; target_count],
            captured_at_s: vec![None; target_count],
        }
    }

    /// Update target `k` with this tick's enclosure; returns true on the tick it becomes captured.
    pub fn update(&mut self, k: usize, enclosed: bool, time_s: f64) -> bool {
        if self.captured_at_s[k].is_some() {
            return false;
        }
        if !enclosed {
            self.enclosed_since_s[k] = None;
            return false;
        }
        let since = *self.enclosed_since_s[k].get_or_insert(time_s);
        if time_s - since >= self.hold_s - 1e-9 {
            self.captured_at_s[k] = Some(time_s);
            return true;
        }
        false
    }

    pub fn all_captured(&self) -> bool {
        !self.captured_at_s.is_empty() && self.captured_at_s.iter().all(Option::is_some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> StaticMap {
        StaticMap::new(600.0, 280.0, 20.0, Vec::new())
    }

    fn ring(center: Point2<f64>, radius: f64, angles_deg: &[f64]) -> Vec<(Point2<f64>, f64)> {
        angles_deg
            .iter()
            .map(|a| {
                let a = a.to_radians();
                (
                    center + nalgebra::Vector2::new(a.cos(), a.sin()) * radius,
                    5.0,
                )
            })
            .collect()
    }

    #[test]
    fn eight_hunters_around_enclose() {
        let c = Point2::new(300.0, 140.0);
        let angles: Vec<f64> = (0..8).map(|k| 45.0 * k as f64).collect();
        assert!(is_enclosed(c, 5.0, &ring(c, 20.0, &angles), &map(), 30.0));
    }

    #[test]
    fn one_missing_hunter_opens_a_gap() {
        let c = Point2::new(300.0, 140.0);
        let angles: Vec<f64> = (0..7).map(|k| 45.0 * k as f64).collect();
        assert!(!is_enclosed(c, 5.0, &ring(c, 20.0, &angles), &map(), 30.0));
    }

    #[test]
    fn far_hunters_do_not_count() {
        let c = Point2::new(300.0, 140.0);
        let angles: Vec<f64> = (0..8).map(|k| 45.0 * k as f64).collect();
        assert!(!is_enclosed(c, 5.0, &ring(c, 60.0, &angles), &map(), 30.0));
    }

    #[test]
    fn wall_closes_the_gap_at_a_border() {
        // Target 10 cm from the bottom wall; five hunters on the open side.
        let c = Point2::new(300.0, 10.0);
        let open_side = ring(c, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]);
        assert!(is_enclosed(c, 5.0, &open_side, &map(), 30.0));
        // The same five hunters in open space leave the bottom open.
        let free = Point2::new(300.0, 140.0);
        assert!(!is_enclosed(
            free,
            5.0,
            &ring(free, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]),
            &map(),
            30.0
        ));
    }

    #[test]
    fn corner_needs_three() {
        let c = Point2::new(10.0, 10.0);
        assert!(is_enclosed(
            c,
            5.0,
            &ring(c, 20.0, &[0.0, 45.0, 90.0]),
            &map(),
            30.0
        ));
        assert!(!is_enclosed(
            c,
            5.0,
            &ring(c, 20.0, &[0.0, 90.0]),
            &map(),
            30.0
        ));
    }

    #[test]
    fn obstacle_closes_a_gap() {
        let c = Point2::new(300.0, 140.0);
        let hunters = ring(c, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]);
        assert!(!is_enclosed(c, 5.0, &hunters, &map(), 30.0));
        let slab = (
            Pose::translation(300.0, 118.0),
            SharedShape::cuboid(40.0, 5.0),
        );
        let with_obstacle = StaticMap::new(600.0, 280.0, 20.0, vec![slab]);
        assert!(is_enclosed(c, 5.0, &hunters, &with_obstacle, 30.0));
    }

    /// The predicate with every blocker, hunters included, swept by parry.
    fn enclosed_by_parry(
        target: Point2<f64>,
        r_t: f64,
        hunters: &[(Point2<f64>, f64)],
        map: &StaticMap,
        d_cap: f64,
    ) -> bool {
        let sweep = (d_cap + 2.0 * r_t) as f32;
        let pose = Pose::translation(target.x as f32, target.y as f32);
        let mut blockers: Vec<(Pose, SharedShape)> = hunters
            .iter()
            .filter(|(p, r)| (p - target).norm() - r - r_t <= d_cap)
            .map(|(p, r)| {
                (
                    Pose::translation(p.x as f32, p.y as f32),
                    SharedShape::ball(*r as f32),
                )
            })
            .collect();
        blockers.extend(map.shapes.iter().cloned());
        let options = ShapeCastOptions {
            max_time_of_impact: sweep,
            stop_at_penetration: true,
            ..ShapeCastOptions::default()
        };
        (0..ESCAPE_DIRECTIONS).all(|k| {
            let a = std::f64::consts::TAU * k as f64 / ESCAPE_DIRECTIONS as f64;
            let v = Vector::new(a.cos() as f32, a.sin() as f32);
            blockers.iter().any(|(p, s)| {
                matches!(
                    cast_shapes(
                        &pose,
                        v,
                        &Ball::new(r_t as f32),
                        p,
                        Vector::ZERO,
                        s.as_ref(),
                        options
                    ),
                    Ok(Some(_))
                )
            })
        })
    }

    #[test]
    fn exact_disc_sweep_agrees_with_parry() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let map = map();
        let mut enclosed = 0;
        for _ in 0..400 {
            let target = Point2::new(rng.random_range(6.0..594.0), rng.random_range(6.0..274.0));
            let n = rng.random_range(3..11);
            let hunters: Vec<(Point2<f64>, f64)> = (0..n)
                .map(|k| {
                    let a =
                        std::f64::consts::TAU * k as f64 / n as f64 + rng.random_range(-0.3..0.3);
                    let d = rng.random_range(10.5..32.0);
                    (target + nalgebra::Vector2::new(a.cos(), a.sin()) * d, 5.0)
                })
                .collect();
            let fast = is_enclosed(target, 5.0, &hunters, &map, 30.0);
            assert_eq!(
                fast,
                enclosed_by_parry(target, 5.0, &hunters, &map, 30.0),
                "{target} {hunters:?}"
            );
            enclosed += usize::from(fast);
        }
        assert!(
            enclosed > 20 && enclosed < 380,
            "both cases exercised: {enclosed}"
        );
    }

    #[test]
    fn referee_needs_the_hold_time() {
        let mut referee = CaptureReferee::new(1, 1.0);
        assert!(!referee.update(0, true, 0.0));
        assert!(!referee.update(0, true, 0.5));
        assert!(!referee.update(0, false, 0.6));
        assert!(!referee.update(0, true, 0.7));
        assert!(referee.update(0, true, 1.7));
        assert!(referee.all_captured());
    }
}
