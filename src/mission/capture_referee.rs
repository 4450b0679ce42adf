//! The capture referee: enclosed since when, captured when, and, for a target that keeps escaping, whether and where it broke out.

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

/// How a captured target got out: when the enclosure opened for good, and
/// the gap it moved towards at that moment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BreakOut {
    /// When the enclosure opened (it then stayed open for the hold time), s.
    pub time_s: f64,
    /// The blockers either side of the target's direction of motion.
    pub between: [GapSide; 2],
    /// The free width between those two blockers' surfaces, cm.
    pub gap_cm: f64,
}

/// Keeps the referee's view of each target.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaptureReferee {
    /// How long an enclosure must hold, s.
    pub hold_s: f64,
    enclosed_since_s: Vec<Option<f64>>,
    /// When each target was captured, s.
    pub captured_at_s: Vec<Option<f64>>,
    /// Since when a captured target's enclosure has been open, and the gap
    /// it was heading for when it opened.
    open_since: Vec<Option<BreakOut>>,
    /// Each captured target's break-out, if it broke out.
    pub broke_out: Vec<Option<BreakOut>>,
}

impl CaptureReferee {
    /// A referee for `target_count` targets, with enclosures held for `hold_s`.
    pub fn new(target_count: usize, hold_s: f64) -> Self {
        Self {
            hold_s,
            enclosed_since_s: vec![None; target_count],
            captured_at_s: vec![None; target_count],
            open_since: vec![None; target_count],
            broke_out: vec![None; target_count],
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

    /// Watch captured target `k` that keeps escaping: an enclosure open for
    /// the hold time (as long as a capture needs) is a break-out, dated from
    /// when it opened, through the gap `gap` finds at that moment. Returns
    /// the break-out on the tick it is confirmed.
    pub fn watch(
        &mut self,
        k: usize,
        enclosed: bool,
        time_s: f64,
        gap: impl FnOnce() -> ([GapSide; 2], f64),
    ) -> Option<BreakOut> {
        if self.captured_at_s[k].is_none() || self.broke_out[k].is_some() {
            return None;
        }
        if enclosed {
            self.open_since[k] = None;
            return None;
        }
        let opened = *self.open_since[k].get_or_insert_with(|| {
            let (between, gap_cm) = gap();
            BreakOut {
                time_s,
                between,
                gap_cm,
            }
        });
        if time_s - opened.time_s >= self.hold_s - 1e-9 {
            self.broke_out[k] = Some(opened);
            return Some(opened);
        }
        None
    }

    /// Whether target `k` stayed in for `window_s` after its capture:
    /// `None` before that is known (not captured, or the window still open
    /// at `time_s` without a break-out).
    pub fn contained(&self, k: usize, window_s: f64, time_s: f64) -> Option<bool> {
        let captured = self.captured_at_s[k]?;
        match self.broke_out[k] {
            Some(b) if b.time_s < captured + window_s => Some(false),
            _ if time_s >= captured + window_s - 1e-9 => Some(true),
            _ => None,
        }
    }

    /// Every target is captured.
    pub fn all_captured(&self) -> bool {
        !self.captured_at_s.is_empty() && self.captured_at_s.iter().all(Option::is_some)
    }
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
    /// A blocker as the gap finder sees it: which, where its nearest point
    /// is, and (for a hunter) its centre and radius.
    struct Side {
        side: GapSide,
        point_cm: Point2<f64>,
        hunter: Option<(Point2<f64>, f64)>,
    }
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
    let heading_rad = crate::math::atan2(heading.y, heading.x);
    // Angle of each side anticlockwise from the heading, in [0, 2 pi).
    let angle = |s: &Side| {
        let d = s.point_cm - target_cm;
        (crate::math::atan2(d.y, d.x) - heading_rad).rem_euclid(std::f64::consts::TAU)
    };
    let left = sides.iter().min_by(|a, b| angle(a).total_cmp(&angle(b)));
    let right = sides.iter().max_by(|a, b| angle(a).total_cmp(&angle(b)));
    let (Some(left), Some(right)) = (left, right) else {
        return ([GapSide::Surface, GapSide::Surface], f64::INFINITY);
    };
    let surface_gap = |(centre, radius): (Point2<f64>, f64)| map.clearance_cm(centre) - radius;
    let gap_cm = match (left.hunter, right.hunter) {
        _ if std::ptr::eq(left, right) => f64::INFINITY,
        (Some((a, ra)), Some((b, rb))) => (b - a).norm() - ra - rb,
        (Some(h), None) | (None, Some(h)) => surface_gap(h),
        (None, None) => (right.point_cm - left.point_cm).norm(),
    };
    ([left.side, right.side], gap_cm.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn a_break_out_is_an_opening_that_lasts_the_hold_time() {
        let mut referee = CaptureReferee::new(1, 1.0);
        referee.update(0, true, 0.0);
        assert!(referee.update(0, true, 1.0));
        let gap = || ([GapSide::Hunter(1), GapSide::Hunter(2)], 7.5);
        // A flicker is not a break-out.
        assert!(referee.watch(0, false, 2.0, gap).is_none());
        assert!(referee.watch(0, true, 2.1, gap).is_none());
        assert!(referee.watch(0, false, 3.0, gap).is_none());
        assert_eq!(referee.contained(0, 10.0, 3.5), None);
        let out = referee
            .watch(0, false, 4.0, gap)
            .expect("out after 1 s open");
        assert_eq!(out.time_s, 3.0);
        assert_eq!(out.gap_cm, 7.5);
        assert_eq!(referee.contained(0, 10.0, 4.0), Some(false));
        // A break-out after the window still leaves the capture contained.
        assert_eq!(referee.contained(0, 1.5, 4.0), Some(true));
    }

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
}
