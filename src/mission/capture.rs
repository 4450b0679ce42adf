//! The capture predicate: is a target enclosed so that no gap lets it pass?

use nalgebra::Point2;
use rapier2d::prelude::*;

use crate::mission::static_map::{StaticMap, to_f32};

/// How far inside a blocker's reach the target's centre is kept when bodies
/// overlap (a hard push): an overlapping hunter counts as touching, cm.
const CONTACT_EPSILON_CM: f64 = 1e-6;

/// Alternating projections that find a point common to two walls or obstacles.
const PROJECTION_ROUNDS: usize = 32;

/// What stands in the target's way, in the target's configuration space:
/// the set of places its centre cannot take. A hunter is the disc of its
/// body grown by the target's radius; a wall or obstacle is its shape grown
/// by the target's radius. Both are convex.
#[derive(Debug, Clone, Copy)]
struct Blocker<'a> {
    core: Core<'a>,
    /// How far the blocked set reaches beyond the core, cm. Clamped to stop
    /// just short of the target's centre, so a body pressed into the target
    /// counts exactly as one touching it.
    reach_cm: f64,
    /// A point of the core: where paths through this blocker start.
    anchor_cm: Point2<f64>,
}

#[derive(Debug, Clone, Copy)]
enum Core<'a> {
    /// A hunter's centre.
    Point(Point2<f64>),
    /// A wall or obstacle.
    Shape(&'a Pose, &'a SharedShape),
}

fn to_f64(v: Vector) -> Point2<f64> {
    Point2::new(f64::from(v.x), f64::from(v.y))
}

/// The point of a solid shape nearest to `point_cm` (the point itself inside).
fn project(pose: &Pose, shape: &SharedShape, point_cm: Point2<f64>) -> Point2<f64> {
    let projection = shape.project_point(pose, to_f32(point_cm), true);
    if projection.is_inside {
        point_cm
    } else {
        to_f64(projection.point)
    }
}

impl Blocker<'_> {
    fn nearest_core_point(&self, point_cm: Point2<f64>) -> Point2<f64> {
        match self.core {
            Core::Point(p) => p,
            Core::Shape(pose, shape) => project(pose, shape, point_cm),
        }
    }
}

/// A point in both blocked sets, if they overlap: the target cannot pass
/// between the two. `None` when the gap between them lets it through.
fn common_point(a: &Blocker<'_>, b: &Blocker<'_>, start_cm: Point2<f64>) -> Option<Point2<f64>> {
    let (on_a, on_b) = match (a.core, b.core) {
        (Core::Point(pa), Core::Point(pb)) => (pa, pb),
        (Core::Point(pa), Core::Shape(..)) => (pa, b.nearest_core_point(pa)),
        (Core::Shape(..), Core::Point(pb)) => (a.nearest_core_point(pb), pb),
        (Core::Shape(..), Core::Shape(..)) => {
            // Alternating projections converge to a common point of two
            // intersecting convex sets, or to their nearest pair, starting
            // from the target so the point found is near it.
            let mut on_a = a.nearest_core_point(start_cm);
            let mut on_b = b.nearest_core_point(on_a);
            for _ in 0..PROJECTION_ROUNDS {
                let next_a = a.nearest_core_point(on_b);
                let next_b = b.nearest_core_point(next_a);
                let settled = (next_a - on_a).norm() < 1e-9 && (next_b - on_b).norm() < 1e-9;
                (on_a, on_b) = (next_a, next_b);
                if settled {
                    break;
                }
            }
            (on_a, on_b)
        }
    };
    let gap_cm = (on_b - on_a).norm();
    let reach_cm = a.reach_cm + b.reach_cm;
    (gap_cm < reach_cm).then(|| on_a + (on_b - on_a) * (a.reach_cm / reach_cm))
}

/// Signed angle swept, as seen from `eye`, going straight from `from` to `to`.
fn swept_angle(eye: Point2<f64>, from: Point2<f64>, to: Point2<f64>) -> f64 {
    let (u, v) = (from - eye, to - eye);
    crate::math::atan2(u.x * v.y - u.y * v.x, u.dot(&v))
}

/// Is the target enclosed: is there no gap, between hunters' bodies and
/// walls or obstacles, wide enough for its body to pass?
///
/// A hunter blocks only with its body, whether it touches the target or
/// not, and a body pressed into the target counts as touching it. Two
/// blockers close a gap when the target's diameter does not fit between
/// them. The target is enclosed when blockers that close the gaps between
/// each other form a loop around it. In configuration space (each blocker
/// grown by the target's radius, all convex) that is a cycle of overlapping
/// blockers whose winding number about the target's centre is not zero; it
/// is found exactly with one pass over a spanning forest of the overlap
/// graph, each blocker carrying the angle accumulated along the forest.
/// Convex blockers cannot loop by themselves, so one or two hunters never
/// enclose a target in open space.
///
/// Only hunters whose bodies lie within `capture_distance_cm` of the
/// target's body count, and walls and obstacles within
/// `capture_distance_cm` plus the target's diameter (the old sweep's reach);
/// two walls or obstacles join only where they meet that close to the target.
pub fn is_enclosed(
    target_cm: Point2<f64>,
    target_radius_cm: f64,
    hunters_cm: &[(Point2<f64>, f64)],
    map: &StaticMap,
    capture_distance_cm: f64,
) -> bool {
    let reach_cm = capture_distance_cm + 2.0 * target_radius_cm;
    let mut blockers: Vec<Blocker<'_>> = Vec::new();
    for &(centre, radius) in hunters_cm {
        let distance = (centre - target_cm).norm();
        if distance - radius - target_radius_cm > capture_distance_cm {
            continue;
        }
        let reach = (radius + target_radius_cm).min(distance - CONTACT_EPSILON_CM);
        if reach > 0.0 {
            blockers.push(Blocker {
                core: Core::Point(centre),
                reach_cm: reach,
                anchor_cm: centre,
            });
        }
    }
    for (pose, shape) in map.shapes_near(target_cm, reach_cm) {
        let nearest = project(pose, shape, target_cm);
        let distance = (nearest - target_cm).norm();
        if distance > reach_cm {
            continue;
        }
        let reach = target_radius_cm.min(distance - CONTACT_EPSILON_CM);
        if reach > 0.0 {
            blockers.push(Blocker {
                core: Core::Shape(pose, shape),
                reach_cm: reach,
                anchor_cm: nearest,
            });
        }
    }
    if blockers.len() < 3 {
        return false;
    }
    // Edges of the overlap graph, each with the angle swept going from one
    // anchor through the common point to the other (inside the two convex
    // blocked sets, which the target's centre is outside of).
    let n = blockers.len();
    let mut edges: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for a in 0..n {
        for b in a + 1..n {
            let Some(common) = common_point(&blockers[a], &blockers[b], target_cm) else {
                continue;
            };
            let both_static = matches!(
                (blockers[a].core, blockers[b].core),
                (Core::Shape(..), Core::Shape(..))
            );
            if both_static && (common - target_cm).norm() > reach_cm {
                continue;
            }
            let angle = swept_angle(target_cm, blockers[a].anchor_cm, common)
                + swept_angle(target_cm, common, blockers[b].anchor_cm);
            edges[a].push((b, angle));
            edges[b].push((a, -angle));
        }
    }
    // Walk a spanning forest; a non-forest edge whose angle disagrees with
    // the accumulated ones by a full turn closes a loop around the target.
    let mut winding: Vec<Option<f64>> = vec![None; n];
    let mut queue = std::collections::VecDeque::new();
    for root in 0..n {
        if winding[root].is_some() {
            continue;
        }
        winding[root] = Some(0.0);
        queue.push_back(root);
        while let Some(u) = queue.pop_front() {
            let at_u = winding[u].expect("queued blockers have a winding");
            for &(v, angle) in &edges[u] {
                match winding[v] {
                    None => {
                        winding[v] = Some(at_u + angle);
                        queue.push_back(v);
                    }
                    Some(at_v) => {
                        if (at_u + angle - at_v).abs() > std::f64::consts::PI {
                            return true;
                        }
                    }
                }
            }
        }
    }
    false
}
