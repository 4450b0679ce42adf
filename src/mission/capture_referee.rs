//! The capture referee: enclosed since when, captured when, and, for a target that keeps escaping, whether and where it broke out.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::mission::exit_gap::{ExitGap, GapSide, side_of};

/// How a captured target got out: when the enclosure opened for good, and
/// the gap it left through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BreakOut {
    /// When the enclosure opened (it then stayed open for the hold time), s.
    pub time_s: f64,
    /// The blockers either side of the target's path out: as seen from
    /// where it was when the enclosure opened, either side of where it went.
    pub between: [GapSide; 2],
    /// The free width between those two blockers' surfaces when the
    /// target's centre crossed the line between them, cm: interpolated
    /// between the referee's ticks either side of the crossing (or, if it
    /// had not crossed it by the break-out, their width then).
    pub gap_cm: f64,
}

/// A captured target's open enclosure: since when, from where, and the
/// last look at the gap it is leaving through (where the target was, and
/// the gap; kept once crossed).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Opening {
    time_s: f64,
    from_cm: Point2<f64>,
    /// The widest opening round the target when its enclosure opened.
    opened_through: ([GapSide; 2], f64),
    last: Option<(Point2<f64>, ExitGap)>,
}

/// Keeps the referee's view of each target.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CaptureReferee {
    /// How long an enclosure must hold, s.
    pub hold_s: f64,
    enclosed_since_s: Vec<Option<f64>>,
    /// When each target was captured, s.
    pub captured_at_s: Vec<Option<f64>>,
    /// Since when a captured target's enclosure has been open, from where,
    /// and the gap it is leaving through.
    open_since: Vec<Option<Opening>>,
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

    /// Watch captured target `k` that keeps escaping, now at
    /// `position_cm`: an enclosure open for the hold time (as long as a
    /// capture needs) is a break-out, dated from when it opened. While it
    /// is open, `exit` is asked each tick, until the target has crossed it,
    /// for the gap it is leaving through from where it was when the
    /// enclosure opened; the break-out names the first one crossed, with its
    /// width at the crossing, or, if the target crossed none, the opening
    /// `opening_now` found round it on the tick the enclosure opened.
    /// Returns the break-out on the tick it is confirmed.
    pub fn watch(
        &mut self,
        k: usize,
        enclosed: bool,
        time_s: f64,
        position_cm: Point2<f64>,
        exit: impl FnOnce(Point2<f64>) -> Option<ExitGap>,
        opening_now: impl FnOnce() -> ([GapSide; 2], f64),
    ) -> Option<BreakOut> {
        if self.captured_at_s[k].is_none() || self.broke_out[k].is_some() {
            return None;
        }
        if enclosed {
            self.open_since[k] = None;
            return None;
        }
        let opening = self.open_since[k].get_or_insert_with(|| Opening {
            time_s,
            from_cm: position_cm,
            opened_through: opening_now(),
            last: None,
        });
        if !opening.last.is_some_and(|(_, e)| e.crossed)
            && let Some(mut found) = exit(opening.from_cm)
        {
            if found.crossed
                && let Some((before_cm, before)) = opening.last
                && before.between == found.between
                && let Some((a, b)) = found.line_cm
            {
                found.gap_cm =
                    width_at_crossing(before_cm, before.gap_cm, position_cm, found.gap_cm, a, b);
            }
            opening.last = Some((position_cm, found));
        }
        if time_s - opening.time_s < self.hold_s - 1e-9 {
            return None;
        }
        // Not crossed: the ring opened round a target that stayed put, and
        // the break-out is the opening it had when the ring opened.
        let (between, gap_cm) = match opening.last {
            Some((_, e)) if e.crossed => (e.between, e.gap_cm),
            _ => opening.opened_through,
        };
        let out = BreakOut {
            time_s: opening.time_s,
            between,
            gap_cm,
        };
        self.broke_out[k] = Some(out);
        Some(out)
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

/// The width `before_cm`'s and `now_cm`'s looks gave a gap, interpolated to
/// where the path between them crosses the line from `a` to `b`.
fn width_at_crossing(
    before_cm: Point2<f64>,
    width_before_cm: f64,
    now_cm: Point2<f64>,
    width_now_cm: f64,
    a: Point2<f64>,
    b: Point2<f64>,
) -> f64 {
    let (d_before, d_now) = (side_of((a, b), before_cm), side_of((a, b), now_cm));
    if (d_before - d_now).abs() < 1e-12 {
        return width_now_cm;
    }
    let fraction = (d_before / (d_before - d_now)).clamp(0.0, 1.0);
    width_before_cm + fraction * (width_now_cm - width_before_cm)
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
        // Two hunters at (-10, 10) and (10, 10): the line y = 10. The
        // target walks up from the origin.
        let line = Some((Point2::new(-10.0, 10.0), Point2::new(10.0, 10.0)));
        let exit = |gap_cm: f64, crossed: bool| {
            move |_: Point2<f64>| {
                Some(ExitGap {
                    between: [GapSide::Hunter(1), GapSide::Hunter(2)],
                    gap_cm,
                    line_cm: line,
                    crossed,
                })
            }
        };
        let at = |y: f64| Point2::new(0.0, y);
        let no_opening = || -> ([GapSide; 2], f64) { ([GapSide::Surface, GapSide::Surface], 99.0) };
        // A flicker is not a break-out.
        assert!(
            referee
                .watch(0, false, 2.0, at(0.0), exit(12.0, false), no_opening)
                .is_none()
        );
        assert!(
            referee
                .watch(0, true, 2.1, at(0.0), exit(12.0, false), no_opening)
                .is_none()
        );
        assert!(
            referee
                .watch(0, false, 3.0, at(0.0), exit(12.0, false), no_opening)
                .is_none()
        );
        assert_eq!(referee.contained(0, 10.0, 3.5), None);
        assert!(
            referee
                .watch(0, false, 3.2, at(8.0), exit(12.0, false), no_opening)
                .is_none()
        );
        // Crossed between y = 8 and y = 12, halfway: the width then, half
        // way from 12 to 8 cm. A later, wider look is not the exit.
        assert!(
            referee
                .watch(0, false, 3.4, at(12.0), exit(8.0, true), no_opening)
                .is_none()
        );
        let out = referee
            .watch(0, false, 4.0, at(40.0), exit(30.0, true), no_opening)
            .expect("out after 1 s open");
        assert_eq!(out.time_s, 3.0);
        assert!((out.gap_cm - 10.0).abs() < 1e-12, "{out:?}");
        assert_eq!(referee.contained(0, 10.0, 4.0), Some(false));
        // A break-out after the window still leaves the capture contained.
        assert_eq!(referee.contained(0, 1.5, 4.0), Some(true));
    }
}
