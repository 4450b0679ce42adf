//! The fixed geometry every robot knows a priori: boundary walls and obstacles as parry shapes.

use nalgebra::Point2;
use rapier2d::prelude::*;

use crate::world::{ShapeIndex, WorldSpec, obstacle_shape};

/// Walls and obstacles, for virtual-slot checks and the capture predicate.
///
/// The shapes sit in a [`ShapeIndex`], so a question about one point (is a
/// slot blocked, which obstacles are near a target) reads the shapes near
/// it, not every obstacle of the world: leaders lay out slots and the
/// referee judges targets every control tick.
#[derive(Clone)]
pub struct StaticMap {
    /// Platform width, cm.
    pub width_cm: f64,
    /// Platform height, cm.
    pub height_cm: f64,
    /// Each fixed shape with its pose in the world; walls first.
    shapes: ShapeIndex,
}

impl std::fmt::Debug for StaticMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "StaticMap({} x {}, {} shapes)",
            self.width_cm,
            self.height_cm,
            self.shapes.shapes().len()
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
            shapes: ShapeIndex::new(shapes),
        }
    }

    /// The walls and obstacles of `spec`.
    pub fn from_spec(spec: &WorldSpec) -> Self {
        let arena = &spec.file.arena;
        Self::new(
            arena.width_cm,
            arena.height_cm,
            arena.wall_thickness_cm,
            spec.file.obstacles.iter().map(obstacle_shape).collect(),
        )
    }

    /// Each fixed shape with its pose in the world; walls first.
    pub fn shapes(&self) -> &[(Pose, SharedShape)] {
        self.shapes.shapes()
    }

    /// The shapes nearer than `reach_cm` to `point_cm`, and perhaps a few
    /// more a little farther, in the map's order (walls first).
    pub fn shapes_near(&self, point_cm: Point2<f64>, reach_cm: f64) -> Vec<&(Pose, SharedShape)> {
        self.shape_indices_near(point_cm, reach_cm)
            .into_iter()
            .map(|k| &self.shapes()[k])
            .collect()
    }

    /// [`Self::shapes_near`] as indices into [`Self::shapes`], ascending.
    pub fn shape_indices_near(&self, point_cm: Point2<f64>, reach_cm: f64) -> Vec<usize> {
        let mut near: Vec<usize> = self.shapes.near(to_f32(point_cm), reach_cm).collect();
        near.sort_unstable();
        near
    }

    /// Distance from a point to the nearest wall or obstacle (0 inside one).
    pub fn clearance_cm(&self, point_cm: Point2<f64>) -> f64 {
        self.clearance_up_to_cm(point_cm, f64::INFINITY)
    }

    /// [`clearance_cm`](Self::clearance_cm) where it is below `bound_cm`,
    /// and some distance not below `bound_cm` where it is not: only the
    /// shapes near the point are measured.
    pub fn clearance_up_to_cm(&self, point_cm: Point2<f64>, bound_cm: f64) -> f64 {
        self.shapes.clearance_up_to_cm(to_f32(point_cm), bound_cm)
    }

    /// True when a disc of `radius_cm` at `point_cm` overlaps no wall or obstacle.
    pub fn disc_fits(&self, point_cm: Point2<f64>, radius_cm: f64) -> bool {
        self.clearance_up_to_cm(point_cm, radius_cm) >= radius_cm
    }
}

/// A point in cm as parry's (f32) vector.
pub fn to_f32(point_cm: Point2<f64>) -> Vector {
    Vector::new(point_cm.x as f32, point_cm.y as f32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A 2,000 x 1,000 cm arena strewn with `count` discs, boxes and
    /// triangles of 2-40 cm at random poses.
    fn strewn_map(count: usize, rng: &mut ChaCha8Rng) -> StaticMap {
        let obstacles = (0..count)
            .map(|k| {
                let pose = Pose::new(
                    Vector::new(
                        rng.random_range(-50.0..2050.0),
                        rng.random_range(-50.0..1050.0),
                    ),
                    rng.random_range(0.0..std::f32::consts::TAU),
                );
                let size = rng.random_range(2.0..40.0_f32);
                let shape = match k % 3 {
                    0 => SharedShape::ball(size),
                    1 => SharedShape::cuboid(size, 0.3 * size),
                    _ => SharedShape::triangle(
                        Vector::new(-size, -size),
                        Vector::new(size, -size),
                        Vector::new(0.0, size),
                    ),
                };
                (pose, shape)
            })
            .collect();
        StaticMap::new(2000.0, 1000.0, 20.0, obstacles)
    }

    /// The distance to every shape, by a pass over all of them.
    fn distances(map: &StaticMap, point_cm: Point2<f64>) -> Vec<f64> {
        let point = Vector::new(point_cm.x as f32, point_cm.y as f32);
        map.shapes()
            .iter()
            .map(|(pose, shape)| f64::from(shape.distance_to_point(pose, point, true)))
            .collect()
    }

    #[test]
    fn indexed_queries_answer_as_a_pass_over_every_shape() {
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        for count in [0, 1, 40, 1500] {
            let map = strewn_map(count, &mut rng);
            for _ in 0..400 {
                let point = Point2::new(
                    rng.random_range(-100.0..2100.0),
                    rng.random_range(-100.0..1100.0),
                );
                let all = distances(&map, point);
                let nearest = all.iter().copied().fold(f64::INFINITY, f64::min);
                assert_eq!(map.clearance_cm(point).to_bits(), nearest.to_bits());
                let bound = rng.random_range(0.0..150.0);
                let up_to = map.clearance_up_to_cm(point, bound);
                if nearest < bound {
                    assert_eq!(
                        up_to.to_bits(),
                        nearest.to_bits(),
                        "{count} shapes at {point}"
                    );
                } else {
                    assert!(
                        up_to >= bound,
                        "{count} shapes at {point}: {up_to} < {bound}"
                    );
                }
                assert_eq!(map.disc_fits(point, bound), nearest >= bound);
                // Every shape within reach, in the map's order.
                let near: Vec<usize> = map
                    .shapes_near(point, bound)
                    .into_iter()
                    .map(|entry| {
                        map.shapes()
                            .iter()
                            .position(|other| std::ptr::eq(other, entry))
                            .expect("a shape of the map")
                    })
                    .collect();
                assert!(near.is_sorted(), "{near:?}");
                for (k, distance) in all.iter().enumerate() {
                    if *distance <= bound {
                        assert!(near.contains(&k), "shape {k} at {distance} cm of {point}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_query_reads_the_shapes_near_it_only() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let map = strewn_map(1500, &mut rng);
        let point = Point2::new(1000.0, 500.0);
        let near = map.shapes_near(point, 30.0).len();
        // 1,500 obstacles on 231 m² (6.5 per m²): about a dozen have boxes
        // that reach a 62 cm square, obstacles of up to 80 cm across.
        assert!(near < 60, "{near} of {} shapes", map.shapes().len());
    }
}
