//! Turns an obstacle entry of the world file into a parry shape at its pose.

use rapier2d::prelude::*;

use crate::world::arena_file::{ObstacleFile, ObstacleShape};

/// The obstacle's shape and its pose in the world. The world file was
/// validated, so the size keys the shape needs are present and sane.
pub fn obstacle_shape(obstacle: &ObstacleFile) -> (Pose, SharedShape) {
    let pose_in_world = Pose::new(
        Vector::new(obstacle.x_cm as f32, obstacle.y_cm as f32),
        (obstacle.angle_deg as f32).to_radians(),
    );
    let shape = match obstacle.shape {
        ObstacleShape::Box => SharedShape::cuboid(
            obstacle.half_width_cm.unwrap_or(1.0) as f32,
            obstacle.half_height_cm.unwrap_or(1.0) as f32,
        ),
        ObstacleShape::Disc => SharedShape::ball(obstacle.radius_cm.unwrap_or(1.0) as f32),
        ObstacleShape::Polygon => polygon_hull(obstacle.points_cm.as_deref().unwrap_or(&[]))
            .expect("validated convex polygon has a hull"),
    };
    (pose_in_world, shape)
}

/// The convex polygon through `points_cm` as the f32 physics builds it, or
/// `None` when parry finds it degenerate or drops a vertex (the points are
/// then not strictly convex in f32, whatever they are in f64).
pub fn polygon_hull(points_cm: &[[f64; 2]]) -> Option<SharedShape> {
    let points: Vec<Vector> = points_cm
        .iter()
        .map(|[x, y]| Vector::new(*x as f32, *y as f32))
        .collect();
    let hull = SharedShape::convex_hull(&points)?;
    let kept = hull.as_convex_polygon().map_or(0, |p| p.points().len());
    (kept == points.len()).then_some(hull)
}
