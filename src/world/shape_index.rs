//! Fixed shapes in a bounding-volume tree: which of them come near a point, and how near the nearest is.

use rapier2d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier2d::parry::partitioning::{Bvh, BvhBuildStrategy};
use rapier2d::prelude::*;

/// Walls or obstacles with their poses in the world, and a tree over their
/// bounding boxes: a question about one point reads the shapes near it, not
/// all of them (a world may hold thousands of obstacles, and the spawn
/// planner, the leaders' slot checks and the referee ask about points all
/// the time).
#[derive(Clone)]
pub struct ShapeIndex {
    shapes: Vec<(Pose, SharedShape)>,
    /// Leaf `k` is the bounding box of `shapes[k]`.
    tree: Bvh,
}

/// Added to the reach of a query box: the boxes are in f32 and the points
/// asked about in f64, and a shape at the edge of the reach must not be
/// missed through rounding.
const QUERY_MARGIN_CM: f64 = 1.0;

impl ShapeIndex {
    /// An index of `shapes`, each at its pose.
    pub fn new(shapes: Vec<(Pose, SharedShape)>) -> Self {
        let boxes: Vec<Aabb> = shapes
            .iter()
            .map(|(pose, shape)| shape.compute_aabb(pose))
            .collect();
        Self {
            tree: Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes),
            shapes,
        }
    }

    /// The shapes, in the order they were given.
    pub fn shapes(&self) -> &[(Pose, SharedShape)] {
        &self.shapes
    }

    /// The indices of the shapes whose boxes come within `reach_cm` of
    /// `point`, in no particular order: every shape nearer than `reach_cm`
    /// is among them, and perhaps a few a little farther.
    pub fn near(&self, point: Vector, reach_cm: f64) -> impl Iterator<Item = usize> + '_ {
        let reach = (reach_cm + QUERY_MARGIN_CM) as f32;
        let query = Aabb::new(point - Vector::splat(reach), point + Vector::splat(reach));
        self.tree
            .leaves(move |node| node.aabb().intersects(&query))
            .map(|leaf| leaf as usize)
    }

    /// The distance from `point` to the nearest shape (0 inside one) where
    /// it is below `bound_cm`, and some distance not below `bound_cm` where
    /// it is not (infinity without shapes near). Only the shapes near the
    /// point are measured; the nearest is always among them, so the answer
    /// is the one a pass over every shape gives.
    pub fn clearance_up_to_cm(&self, point: Vector, bound_cm: f64) -> f64 {
        self.near(point, bound_cm)
            .map(|k| {
                let (pose, shape) = &self.shapes[k];
                f64::from(shape.distance_to_point(pose, point, true))
            })
            .fold(f64::INFINITY, f64::min)
    }
}
