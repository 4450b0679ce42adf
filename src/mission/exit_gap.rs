//! The gaps round a target: the blockers either side of its way out, and how wide the way is.

use nalgebra::{Point2, Vector2};
use serde::{Deserialize, Serialize};

use crate::mission::static_map::{StaticMap, to_f32};

/// One side of the gap a target broke out through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GapSide {
    /// A hunter, by robot index.
    Hunter(usize),
    /// A wall or obstacle.
    Surface,
}

/// The gap a target is leaving through, as [`exit_gap`] finds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExitGap {
    /// The blockers either side of the path.
    pub between: [GapSide; 2],
    /// Their free width now, cm.
    pub gap_cm: f64,
    /// The line between them (hunter centres, nearest surface points).
    pub line_cm: Option<Line>,
    /// Whether the target's centre is past that line.
    pub crossed: bool,
}

/// The gap a target that was at `from_cm` when its enclosure opened and is
/// now at `now_cm` is leaving through: the blockers either side of its path
/// as seen from `from_cm` ([`escape_gap`] along `now_cm - from_cm`), their
/// free width now, and whether its centre has crossed the line between
/// them. `None` while it has not moved.
pub fn exit_gap(
    from_cm: Point2<f64>,
    now_cm: Point2<f64>,
    hunters: &[(usize, Point2<f64>, f64)],
    map: &StaticMap,
    reach_cm: f64,
) -> Option<ExitGap> {
    let path = now_cm - from_cm;
    if path.norm() < 1e-6 {
        return None;
    }
    let (between, gap_cm, line_cm) = gap_between(from_cm, path, hunters, map, reach_cm);
    let crossed = line_cm.is_some_and(|line| side_of(line, from_cm) * side_of(line, now_cm) < 0.0);
    Some(ExitGap {
        between,
        gap_cm,
        line_cm,
        crossed,
    })
}

/// The gap a target at `target_cm` moving along `heading` passes through:
/// the nearest blockers (hunter bodies of `(index, centre, radius)`, and
/// walls or obstacles within `reach_cm`) either side of that direction, as
/// seen from the target, and the free width between their surfaces.
pub fn escape_gap(
    target_cm: Point2<f64>,
    heading: Vector2<f64>,
    hunters: &[(usize, Point2<f64>, f64)],
    map: &StaticMap,
    reach_cm: f64,
) -> ([GapSide; 2], f64) {
    let (between, gap_cm, _) = gap_between(target_cm, heading, hunters, map, reach_cm);
    (between, gap_cm)
}

/// The widest opening round a target at `target_cm`: of the blockers
/// (hunter bodies of `(index, centre, radius)`, walls or obstacles within
/// `reach_cm`) taken in angle order round it, the neighbouring pair with
/// the most free width between their surfaces, and that width.
pub fn widest_opening(
    target_cm: Point2<f64>,
    hunters: &[(usize, Point2<f64>, f64)],
    map: &StaticMap,
    reach_cm: f64,
) -> ([GapSide; 2], f64) {
    let mut sides = blockers_round(target_cm, hunters, map, reach_cm);
    if sides.len() < 2 {
        return ([GapSide::Surface, GapSide::Surface], f64::INFINITY);
    }
    let angle = |s: &Side| {
        let d = s.point_cm - target_cm;
        crate::math::atan2(d.y, d.x)
    };
    sides.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    (0..sides.len())
        .map(|k| {
            let (a, b) = (&sides[k], &sides[(k + 1) % sides.len()]);
            ([a.side, b.side], width_between(a, b, map))
        })
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .expect("two blockers or more")
}

/// A line between two points, cm.
pub type Line = (Point2<f64>, Point2<f64>);

/// Which side of the line from `a` to `b` the point `p` lies on, scaled by
/// its distance from it: positive on the left, negative on the right.
pub(crate) fn side_of((a, b): Line, p: Point2<f64>) -> f64 {
    (b - a).perp(&(p - a))
}

/// A blocker as the gap finders see it: which, where its nearest point is,
/// and (for a hunter) its centre and radius.
struct Side {
    side: GapSide,
    point_cm: Point2<f64>,
    hunter: Option<(Point2<f64>, f64)>,
}

/// The hunters, and the walls and obstacles within `reach_cm`, round a
/// target at `target_cm`.
fn blockers_round(
    target_cm: Point2<f64>,
    hunters: &[(usize, Point2<f64>, f64)],
    map: &StaticMap,
    reach_cm: f64,
) -> Vec<Side> {
    let mut sides: Vec<Side> = hunters
        .iter()
        .map(|&(index, centre, radius)| Side {
            side: GapSide::Hunter(index),
            point_cm: centre,
            hunter: Some((centre, radius)),
        })
        .collect();
    for (pose, shape) in map.shapes_near(target_cm, reach_cm) {
        let p = shape.project_point(pose, to_f32(target_cm), true).point;
        sides.push(Side {
            side: GapSide::Surface,
            point_cm: Point2::new(f64::from(p.x), f64::from(p.y)),
            hunter: None,
        });
    }
    sides
}

/// The free width between two blockers' surfaces, cm.
fn width_between(a: &Side, b: &Side, map: &StaticMap) -> f64 {
    let surface_gap = |(centre, radius): (Point2<f64>, f64)| map.clearance_cm(centre) - radius;
    let width = match (a.hunter, b.hunter) {
        (Some((p, rp)), Some((q, rq))) => (q - p).norm() - rp - rq,
        (Some(h), None) | (None, Some(h)) => surface_gap(h),
        (None, None) => (b.point_cm - a.point_cm).norm(),
    };
    width.max(0.0)
}

/// [`escape_gap`], with the line between the two blockers' points (hunter
/// centres, nearest surface points) when they are two.
fn gap_between(
    target_cm: Point2<f64>,
    heading: Vector2<f64>,
    hunters: &[(usize, Point2<f64>, f64)],
    map: &StaticMap,
    reach_cm: f64,
) -> ([GapSide; 2], f64, Option<Line>) {
    let sides = blockers_round(target_cm, hunters, map, reach_cm);
    let heading_rad = crate::math::atan2(heading.y, heading.x);
    // Angle of each side anticlockwise from the heading, in [0, 2 pi).
    let angle = |s: &Side| {
        let d = s.point_cm - target_cm;
        (crate::math::atan2(d.y, d.x) - heading_rad).rem_euclid(std::f64::consts::TAU)
    };
    let left = sides.iter().min_by(|a, b| angle(a).total_cmp(&angle(b)));
    let right = sides.iter().max_by(|a, b| angle(a).total_cmp(&angle(b)));
    let (Some(left), Some(right)) = (left, right) else {
        return ([GapSide::Surface, GapSide::Surface], f64::INFINITY, None);
    };
    if std::ptr::eq(left, right) {
        return ([left.side, right.side], f64::INFINITY, None);
    }
    (
        [left.side, right.side],
        width_between(left, right, map),
        Some((left.point_cm, right.point_cm)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gap_is_the_pair_either_side_of_the_heading() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let target = Point2::new(300.0, 140.0);
        let hunters = [
            (0, Point2::new(320.0, 150.0), 5.0),
            (1, Point2::new(320.0, 130.0), 5.0),
            (2, Point2::new(280.0, 140.0), 5.0),
        ];
        let (between, gap) = escape_gap(target, Vector2::x(), &hunters, &map, 30.0);
        assert_eq!(between, [GapSide::Hunter(0), GapSide::Hunter(1)]);
        assert!((gap - 10.0).abs() < 1e-9, "gap {gap}");
        // Heading south it passes between hunter 1 (anticlockwise of the
        // heading) and hunter 2 (clockwise).
        let (between, gap) = escape_gap(target, -Vector2::y(), &hunters, &map, 30.0);
        assert_eq!(between, [GapSide::Hunter(1), GapSide::Hunter(2)]);
        assert!((gap - (1700.0_f64.sqrt() - 10.0)).abs() < 1e-9, "gap {gap}");
    }

    #[test]
    fn a_path_out_crosses_the_line_between_the_two_hunters_it_passes() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let hunters = [
            (0, Point2::new(292.0, 160.0), 5.0),
            (1, Point2::new(308.0, 160.0), 5.0),
            (2, Point2::new(300.0, 120.0), 5.0),
        ];
        let from = Point2::new(300.0, 140.0);
        let inside = exit_gap(from, Point2::new(300.5, 150.0), &hunters, &map, 30.0).unwrap();
        assert_eq!(inside.between, [GapSide::Hunter(0), GapSide::Hunter(1)]);
        assert!(!inside.crossed);
        assert!((inside.gap_cm - 6.0).abs() < 1e-9, "{inside:?}");
        let out = exit_gap(from, Point2::new(300.5, 165.0), &hunters, &map, 30.0).unwrap();
        assert!(out.crossed, "{out:?}");
        assert!(exit_gap(from, from, &hunters, &map, 30.0).is_none());
    }

    #[test]
    fn the_widest_opening_is_the_widest_neighbouring_pair() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let target = Point2::new(300.0, 140.0);
        // Hunters at 0, 90 and 180 degrees, 20 cm out: the open side is
        // below, between hunters 2 (180) and 0 (0), 40 - 10 cm wide.
        let hunters = [
            (0, Point2::new(320.0, 140.0), 5.0),
            (1, Point2::new(300.0, 160.0), 5.0),
            (2, Point2::new(280.0, 140.0), 5.0),
        ];
        let (between, width) = widest_opening(target, &hunters, &map, 30.0);
        assert_eq!(between, [GapSide::Hunter(2), GapSide::Hunter(0)]);
        assert!((width - 30.0).abs() < 1e-9, "{width}");
    }
}
