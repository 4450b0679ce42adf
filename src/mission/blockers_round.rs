//! The blockers round a target at one tick: the widest opening between them, and the gap the target passed through between two ticks.

use nalgebra::{Point2, Vector2};
use rapier2d::prelude::{Pose, SharedShape};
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

/// One blocker as the gap finders see it: which, its point nearest the
/// target (a hunter's centre), and a hunter's radius.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blocker {
    side: GapSide,
    /// A wall's or obstacle's index in the map, so that two looks name the
    /// same surface.
    shape: Option<usize>,
    point_cm: Point2<f64>,
    radius_cm: Option<f64>,
}

impl Blocker {
    /// Which blocker this is, the same at every tick.
    fn key(&self) -> (GapSide, Option<usize>) {
        (self.side, self.shape)
    }

    /// Whether `other` is the same blocker, seen at another tick.
    fn same_as(&self, other: &Blocker) -> bool {
        self.key() == other.key()
    }

    /// A wall's or obstacle's pose and shape in `map`.
    fn surface<'m>(&self, map: &'m StaticMap) -> &'m (Pose, SharedShape) {
        &map.shapes()[self.shape.expect("a surface has its shape")]
    }
}

/// The gap a target passed through: the blockers either side, and their
/// free width when its centre crossed the line between them, cm.
pub type PassedGap = ([GapSide; 2], f64);

/// The hunters, walls and obstacles round a target at one tick.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockersRound {
    target_cm: Point2<f64>,
    blockers: Vec<Blocker>,
}

impl BlockersRound {
    /// The blockers round a target at `target_cm`: the hunter bodies of
    /// `(index, centre, radius)`, and the walls and obstacles within
    /// `reach_cm` (at their points nearest the target).
    pub fn look(
        target_cm: Point2<f64>,
        hunters: &[(usize, Point2<f64>, f64)],
        map: &StaticMap,
        reach_cm: f64,
    ) -> Self {
        let mut blockers: Vec<Blocker> = hunters
            .iter()
            .map(|&(index, centre, radius)| Blocker {
                side: GapSide::Hunter(index),
                shape: None,
                point_cm: centre,
                radius_cm: Some(radius),
            })
            .collect();
        for k in map.shape_indices_near(target_cm, reach_cm) {
            let (pose, shape) = &map.shapes()[k];
            let p = shape.project_point(pose, to_f32(target_cm), true).point;
            blockers.push(Blocker {
                side: GapSide::Surface,
                shape: Some(k),
                point_cm: Point2::new(f64::from(p.x), f64::from(p.y)),
                radius_cm: None,
            });
        }
        Self {
            target_cm,
            blockers,
        }
    }

    /// The blockers in angle order round the target.
    fn in_angle_order(&self) -> Vec<&Blocker> {
        let mut sides: Vec<&Blocker> = self.blockers.iter().collect();
        let angle = |s: &Blocker| {
            let d = s.point_cm - self.target_cm;
            crate::math::atan2(d.y, d.x)
        };
        sides.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
        sides
    }

    /// Whether the blockers `a` and `b` are next to each other in angle
    /// order round the target, with no other blocker between them on one
    /// side.
    fn neighbours(&self, a: (GapSide, Option<usize>), b: (GapSide, Option<usize>)) -> bool {
        let sides = self.in_angle_order();
        let n = sides.len();
        let at = |key| sides.iter().position(|s| s.key() == key);
        let (Some(i), Some(j)) = (at(a), at(b)) else {
            return false;
        };
        n <= 3 || (i + 1) % n == j || (j + 1) % n == i
    }

    /// The widest opening round the target: of the blockers taken in angle
    /// order round it, the neighbouring pair with the most free width
    /// between their surfaces, and that width.
    pub fn widest_opening(&self, map: &StaticMap) -> PassedGap {
        let sides = self.in_angle_order();
        if sides.len() < 2 {
            return ([GapSide::Surface, GapSide::Surface], f64::INFINITY);
        }
        (0..sides.len())
            .map(|k| {
                let (a, b) = (sides[k], sides[(k + 1) % sides.len()]);
                ([a.side, b.side], width_between(a, b, map))
            })
            .max_by(|x, y| x.1.total_cmp(&y.1))
            .expect("two blockers or more")
    }

    /// The gap the target passed through since the look `before`: of the
    /// pairs of blockers seen both then and now that are neighbours round
    /// the target (then or now: a gap of the ring, not a chord across it),
    /// those whose segment (hunter centre or nearest surface point to the
    /// other's) the target's centre crossed as they all moved, from one side
    /// of it to the other and inside its ends; the narrowest of them, with
    /// its width interpolated to the moment of the crossing. `None` if it
    /// crossed none.
    pub fn passed_since(&self, before: &BlockersRound, map: &StaticMap) -> Option<PassedGap> {
        let then = |b: &Blocker| before.blockers.iter().find(|p| p.same_as(b));
        let mut passed: Option<PassedGap> = None;
        for (i, a_now) in self.blockers.iter().enumerate() {
            let Some(a_then) = then(a_now) else { continue };
            for b_now in &self.blockers[i + 1..] {
                let Some(b_then) = then(b_now) else { continue };
                let line_then = (a_then.point_cm, b_then.point_cm);
                let line_now = (a_now.point_cm, b_now.point_cm);
                let (Some(d_then), Some(d_now)) = (
                    distance_from(line_then, before.target_cm),
                    distance_from(line_now, self.target_cm),
                ) else {
                    continue;
                };
                if d_then * d_now >= 0.0 {
                    continue;
                }
                let f = d_then / (d_then - d_now);
                let lerp = |p: Point2<f64>, q: Point2<f64>| p + (q - p) * f;
                let (a, b) = (lerp(line_then.0, line_now.0), lerp(line_then.1, line_now.1));
                let target = lerp(before.target_cm, self.target_cm);
                let along = (target - a).dot(&(b - a)) / (b - a).norm_squared();
                if !(0.0..=1.0).contains(&along) {
                    continue;
                }
                // A gap of the ring, not a chord across it: the two are
                // neighbours round the target on one side of the crossing.
                let (ka, kb) = (a_now.key(), b_now.key());
                if !(before.neighbours(ka, kb) || self.neighbours(ka, kb)) {
                    continue;
                }
                let (w_then, w_now) = (
                    width_between(a_then, b_then, map),
                    width_between(a_now, b_now, map),
                );
                let width = w_then + f * (w_now - w_then);
                if passed.is_none_or(|(_, w)| width < w) {
                    passed = Some(([a_now.side, b_now.side], width));
                }
            }
        }
        passed
    }
}

/// Which side of the line from `a` to `b` the point `p` lies on, and how
/// far from it, cm: positive on the left, negative on the right; `None`
/// when the two ends meet.
fn distance_from((a, b): (Point2<f64>, Point2<f64>), p: Point2<f64>) -> Option<f64> {
    let along: Vector2<f64> = b - a;
    let length = along.norm();
    (length > 1e-9).then(|| along.perp(&(p - a)) / length)
}

/// The free width between two blockers' surfaces, cm: between a hunter
/// and a wall or obstacle, from the hunter's body to that surface; between
/// two walls or obstacles, between their shapes.
fn width_between(a: &Blocker, b: &Blocker, map: &StaticMap) -> f64 {
    let hunter_to_surface = |hunter: &Blocker, radius: f64, surface: &Blocker| {
        let (pose, shape) = surface.surface(map);
        f64::from(shape.distance_to_point(pose, to_f32(hunter.point_cm), true)) - radius
    };
    let width = match (a.radius_cm, b.radius_cm) {
        (Some(ra), Some(rb)) => (b.point_cm - a.point_cm).norm() - ra - rb,
        (Some(r), None) => hunter_to_surface(a, r, b),
        (None, Some(r)) => hunter_to_surface(b, r, a),
        // Two surfaces: as far apart as their shapes are (0 where walls
        // meet in a corner).
        (None, None) => {
            let ((pa, sa), (pb, sb)) = (a.surface(map), b.surface(map));
            rapier2d::parry::query::distance(pa, sa.as_ref(), pb, sb.as_ref())
                .map_or(0.0, |d| f64::from(d.distance))
        }
    };
    width.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_floor() -> StaticMap {
        StaticMap::new(600.0, 280.0, 20.0, Vec::new())
    }

    #[test]
    fn a_target_that_walks_between_two_hunters_passed_their_gap() {
        let map = open_floor();
        let hunters = [
            (0, Point2::new(292.0, 160.0), 5.0),
            (1, Point2::new(308.0, 160.0), 5.0),
            (2, Point2::new(300.0, 120.0), 5.0),
        ];
        let look = |y: f64| BlockersRound::look(Point2::new(300.5, y), &hunters, &map, 30.0);
        // Still inside: nothing passed.
        assert_eq!(look(150.0).passed_since(&look(140.0), &map), None);
        // Across the line y = 160 between hunters 0 and 1, 16 - 10 cm wide.
        let (between, width) = look(165.0).passed_since(&look(150.0), &map).unwrap();
        assert_eq!(between, [GapSide::Hunter(0), GapSide::Hunter(1)]);
        assert!((width - 6.0).abs() < 1e-9, "{width}");
        // Past the line's end, beside hunter 1 rather than between: no gap
        // of theirs.
        let beside = |x: f64, y: f64| BlockersRound::look(Point2::new(x, y), &hunters, &map, 30.0);
        assert_eq!(
            beside(320.0, 165.0).passed_since(&beside(320.0, 150.0), &map),
            None
        );
    }

    #[test]
    fn a_ring_that_drifts_past_a_point_is_not_a_crossing() {
        // The target rides with two hunters that flank it: all three move
        // 10 cm up together. The line between the hunters passes the
        // target's old position, but the target never crossed it.
        let map = open_floor();
        let at = |dy: f64| {
            let hunters = [
                (0, Point2::new(290.0, 145.0 + dy), 5.0),
                (1, Point2::new(310.0, 145.0 + dy), 5.0),
            ];
            BlockersRound::look(Point2::new(300.0, 140.0 + dy), &hunters, &map, 30.0)
        };
        assert_eq!(at(10.0).passed_since(&at(0.0), &map), None);
    }

    #[test]
    fn the_width_is_the_width_at_the_crossing() {
        // The hunters spread from 12 to 20 cm apart (2 to 10 cm gap) while
        // the target goes from 2 cm inside their line to 6 cm past it: it
        // crossed a quarter of the way, at a 4 cm gap.
        let map = open_floor();
        let look = |half_cm: f64, y: f64| {
            let hunters = [
                (0, Point2::new(300.0 - half_cm, 160.0), 5.0),
                (1, Point2::new(300.0 + half_cm, 160.0), 5.0),
            ];
            BlockersRound::look(Point2::new(300.0, y), &hunters, &map, 30.0)
        };
        let (_, width) = look(10.0, 166.0)
            .passed_since(&look(6.0, 158.0), &map)
            .unwrap();
        assert!((width - 4.0).abs() < 1e-9, "{width}");
    }

    #[test]
    fn the_widest_opening_is_the_widest_neighbouring_pair() {
        let map = open_floor();
        let target = Point2::new(300.0, 140.0);
        // Hunters at 0, 90 and 180 degrees, 20 cm out: the open side is
        // below, between hunters 2 (180) and 0 (0), 40 - 10 cm wide.
        let hunters = [
            (0, Point2::new(320.0, 140.0), 5.0),
            (1, Point2::new(300.0, 160.0), 5.0),
            (2, Point2::new(280.0, 140.0), 5.0),
        ];
        let (between, width) =
            BlockersRound::look(target, &hunters, &map, 30.0).widest_opening(&map);
        assert_eq!(between, [GapSide::Hunter(2), GapSide::Hunter(0)]);
        assert!((width - 30.0).abs() < 1e-9, "{width}");
    }

    #[test]
    fn a_gap_beside_a_wall_is_measured_to_the_wall() {
        // A hunter 14 cm above the bottom wall's face (y = 0): a 9 cm gap
        // under it, which the target, rolling along the wall, goes through.
        let map = open_floor();
        let hunters = [(0, Point2::new(300.0, 14.0), 5.0)];
        let look = |x: f64| BlockersRound::look(Point2::new(x, 5.0), &hunters, &map, 30.0);
        let (between, width) = look(304.0).passed_since(&look(296.0), &map).unwrap();
        assert_eq!(between, [GapSide::Hunter(0), GapSide::Surface]);
        assert!((width - 9.0).abs() < 1e-6, "{width}");
        assert_eq!(look(296.0).passed_since(&look(290.0), &map), None);
    }

    #[test]
    fn a_corner_is_no_opening() {
        // A target in the top-right corner with hunters left of it and
        // below: the two walls meet, so the widest opening is between the
        // hunter below and the right wall (600 - 585 - 5 = 10 cm), not the
        // corner between the walls.
        let map = open_floor();
        let hunters = [
            (0, Point2::new(580.0, 272.0), 5.0),
            (1, Point2::new(585.0, 255.0), 5.0),
        ];
        let look = BlockersRound::look(Point2::new(592.0, 272.0), &hunters, &map, 30.0);
        let (between, width) = look.widest_opening(&map);
        assert!(between.contains(&GapSide::Hunter(1)), "{between:?}");
        assert!(between.contains(&GapSide::Surface), "{between:?}");
        assert!((width - 10.0).abs() < 1e-6, "{width}");
    }

    #[test]
    fn a_chord_across_the_ring_is_no_gap() {
        // Hunters at 0, 90 and 180 degrees, 20 cm out, and one at 270: the
        // target walks from below the line between the 0 and 180 degree
        // hunters to above it, inside the ring all along. Hunter 1 (90
        // degrees) lies between them on the side it walks to, hunter 3 on
        // the other: that line is a chord, not a gap.
        let map = open_floor();
        let hunters = [
            (0, Point2::new(320.0, 140.0), 5.0),
            (1, Point2::new(300.0, 160.0), 5.0),
            (2, Point2::new(280.0, 140.0), 5.0),
            (3, Point2::new(300.0, 120.0), 5.0),
        ];
        let look = |y: f64| BlockersRound::look(Point2::new(301.0, y), &hunters, &map, 30.0);
        assert_eq!(look(143.0).passed_since(&look(137.0), &map), None);
    }
}
