//! The fixed geometry every robot knows a priori: boundary walls and obstacles as parry shapes.

use nalgebra::Point2;
use rapier2d::prelude::*;

use crate::world::{WorldSpec, obstacle_shape};

/// Walls and obstacles, for virtual-slot checks and the capture predicate.
#[derive(Clone)]
pub struct StaticMap {
    pub width_cm: f64,
    pub height_cm: f64,
    /// Each fixed shape with its pose in the world; walls first.
    pub shapes: Vec<(Pose, SharedShape)>,
}

impl std::fmt::Debug for StaticMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "StaticMap({} x {}, {} shapes)",
            self.width_cm,
            self.height_cm,
            self.shapes.len()
        )
    }
}

impl StaticMap {
    /// A rectangular arena with walls of `thickness_cm` outside it and the given obstacles.
    pub fn new(
        width_cm: f64,
        height_cm: f64,
        thickness_cm: f64,
        obstacles: Vec<(Pose, SharedShape)>,
    ) -> Self {
        let (w, h, t) = (width_cm as f32, height_cm as f32, thickness_cm as f32);
        let mut shapes = vec![
            (
                Pose::translation(0.5 * w, -0.5 * t),
                SharedShape::cuboid(0.5 * w + t, 0.5 * t),
            ),
            (
                Pose::translation(0.5 * w, h + 0.5 * t),
                SharedShape::cuboid(0.5 * w + t, 0.5 * t),
            ),
            (
                Pose::translation(-0.5 * t, 0.5 * h),
                SharedShape::cuboid(0.5 * t, 0.5 * h + t),
            ),
            (
                Pose::translation(w + 0.5 * t, 0.5 * h),
                SharedShape::cuboid(0.5 * t, 0.5 * h + t),
            ),
        ];
        shapes.extend(obstacles);
        Self {
            width_cm,
            height_cm,
            shapes,
        }
    }

    pub fn from_spec(spec: &WorldSpec) -> Self {
        let arena = &spec.file.arena;
        Self::new(
            arena.width_cm,
            arena.height_cm,
            arena.wall_thickness_cm,
            spec.file.obstacles.iter().map(obstacle_shape).collect(),
        )
    }

    /// Distance from a point to the nearest wall or obstacle (0 inside one).
    pub fn clearance_cm(&self, point_cm: Point2<f64>) -> f64 {
        let point = Vector::new(point_cm.x as f32, point_cm.y as f32);
        self.shapes
            .iter()
            .map(|(pose, shape)| f64::from(shape.distance_to_point(pose, point, true)))
            .fold(f64::INFINITY, f64::min)
    }

    /// True when a disc of `radius_cm` at `point_cm` overlaps no wall or obstacle.
    pub fn disc_fits(&self, point_cm: Point2<f64>, radius_cm: f64) -> bool {
        self.clearance_cm(point_cm) >= radius_cm
    }
}
