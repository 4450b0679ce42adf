//! The capture referee: enclosed since when, captured when, and, for a target that keeps escaping, whether and where it broke out.

use serde::{Deserialize, Serialize};

use crate::mission::blockers_round::{BlockersRound, GapSide, PassedGap};
use crate::mission::static_map::StaticMap;

/// How a captured target got out: when the enclosure opened for good, and
/// the gap it left through.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BreakOut {
    /// When the enclosure opened (it then stayed open for the hold time), s.
    pub time_s: f64,
    /// The blockers either side of the target's path out: the two whose
    /// segment its centre crossed as the enclosure opened (see
    /// [`CaptureReferee::watch`]).
    pub between: [GapSide; 2],
    /// The free width between those two blockers' surfaces when the
    /// target's centre crossed the segment between them, cm: interpolated
    /// between the referee's ticks either side of the crossing (or, if it
    /// crossed none by the break-out, the widest opening round it when the
    /// enclosure opened).
    pub gap_cm: f64,
}

/// A captured target's open enclosure: since when, the widest opening
/// round the target then, and the gap it passed through (kept once found).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Opening {
    time_s: f64,
    opened_through: PassedGap,
    passed: Option<PassedGap>,
}

/// What the referee last saw round a captured target that keeps escaping:
/// the blockers at the last tick, and the last gap it passed through while
/// still enclosed, with when.
#[derive(Debug, Clone, Default, PartialEq)]
struct Watch {
    last_look: Option<BlockersRound>,
    passed_while_enclosed: Option<(f64, PassedGap)>,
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
    /// The blockers round each captured target, tick to tick.
    watches: Vec<Watch>,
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
            watches: vec![Watch::default(); target_count],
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

    /// Watch captured target `k` that keeps escaping: an enclosure open
    /// for the hold time (as long as a capture needs) is a break-out, dated
    /// from when it opened. `look` is asked each tick for the blockers round
    /// the target, to see which two of them it passes between. The
    /// break-out names the gap it passed through on the tick the enclosure
    /// opened, or the last one in the hold time before (a target that
    /// squeezes between two hunters is enclosed until its centre is past
    /// them), or else the first one after, with its width at the crossing;
    /// if it passed none, the widest opening round it on the tick the
    /// enclosure opened. Returns the break-out on the tick it is confirmed.
    pub fn watch(
        &mut self,
        k: usize,
        enclosed: bool,
        time_s: f64,
        look: impl FnOnce() -> BlockersRound,
        map: &StaticMap,
    ) -> Option<BreakOut> {
        if self.captured_at_s[k].is_none() || self.broke_out[k].is_some() {
            return None;
        }
        let watch = &mut self.watches[k];
        let now = look();
        let passed = watch
            .last_look
            .as_ref()
            .and_then(|before| now.passed_since(before, map));
        if enclosed {
            if let Some(gap) = passed {
                watch.passed_while_enclosed = Some((time_s, gap));
            }
            watch.last_look = Some(now);
            self.open_since[k] = None;
            return None;
        }
        let hold_s = self.hold_s;
        let opening = self.open_since[k].get_or_insert_with(|| {
            let recent = watch
                .passed_while_enclosed
                .filter(|(t, _)| time_s - t < hold_s + 1e-9)
                .map(|(_, gap)| gap);
            Opening {
                time_s,
                opened_through: now.widest_opening(map),
                passed: passed.or(recent),
            }
        });
        opening.passed = opening.passed.or(passed);
        watch.last_look = Some(now);
        if time_s - opening.time_s < hold_s - 1e-9 {
            return None;
        }
        let (between, gap_cm) = opening.passed.unwrap_or(opening.opened_through);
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

#[cfg(test)]
mod tests {
    use nalgebra::Point2;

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
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let mut referee = CaptureReferee::new(1, 1.0);
        referee.update(0, true, 0.0);
        assert!(referee.update(0, true, 1.0));
        // Hunters 1 and 2 at x = 300 -+ `half`, on the line y = 150; the
        // target walks up x = 300 from y = 140.
        let map_ref = &map;
        let look = |half: f64, y: f64| {
            move || {
                let hunters = [
                    (1, Point2::new(300.0 - half, 150.0), 5.0),
                    (2, Point2::new(300.0 + half, 150.0), 5.0),
                ];
                BlockersRound::look(Point2::new(300.0, y), &hunters, map_ref, 30.0)
            }
        };
        // A flicker is not a break-out.
        assert!(
            referee
                .watch(0, false, 2.0, look(11.0, 140.0), &map)
                .is_none()
        );
        assert!(
            referee
                .watch(0, true, 2.1, look(11.0, 140.0), &map)
                .is_none()
        );
        assert!(
            referee
                .watch(0, false, 3.0, look(11.0, 140.0), &map)
                .is_none()
        );
        assert_eq!(referee.contained(0, 10.0, 3.5), None);
        assert!(
            referee
                .watch(0, false, 3.2, look(11.0, 148.0), &map)
                .is_none()
        );
        // Crossed between y = 148 and y = 152, halfway, while the hunters
        // closed from a 12 to an 8 cm gap: a 10 cm gap then. A later,
        // wider look is not the exit.
        assert!(
            referee
                .watch(0, false, 3.4, look(9.0, 152.0), &map)
                .is_none()
        );
        let out = referee
            .watch(0, false, 4.0, look(30.0, 180.0), &map)
            .expect("out after 1 s open");
        assert_eq!(out.time_s, 3.0);
        assert_eq!(out.between, [GapSide::Hunter(1), GapSide::Hunter(2)]);
        assert!((out.gap_cm - 10.0).abs() < 1e-9, "{out:?}");
        assert_eq!(referee.contained(0, 10.0, 4.0), Some(false));
        // A break-out after the window still leaves the capture contained.
        assert_eq!(referee.contained(0, 1.5, 4.0), Some(true));
    }

    #[test]
    fn a_ring_that_opens_round_a_still_target_names_its_widest_opening() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let mut referee = CaptureReferee::new(1, 1.0);
        referee.update(0, true, 0.0);
        assert!(referee.update(0, true, 1.0));
        // Three hunters round a still target; the one below has left.
        let look = || {
            let hunters = [
                (0, Point2::new(320.0, 140.0), 5.0),
                (1, Point2::new(300.0, 160.0), 5.0),
                (2, Point2::new(280.0, 140.0), 5.0),
            ];
            BlockersRound::look(Point2::new(300.0, 140.0), &hunters, &map, 30.0)
        };
        assert!(referee.watch(0, false, 2.0, look, &map).is_none());
        let out = referee.watch(0, false, 3.0, look, &map).expect("open 1 s");
        assert_eq!(out.between, [GapSide::Hunter(2), GapSide::Hunter(0)]);
        assert!((out.gap_cm - 30.0).abs() < 1e-9, "{out:?}");
    }

    #[test]
    fn a_target_that_squeezed_out_while_enclosed_names_that_gap() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let mut referee = CaptureReferee::new(1, 1.0);
        referee.update(0, true, 0.0);
        assert!(referee.update(0, true, 1.0));
        // Hunters 1 and 2 pressed 9.99 cm apart on y = 150, a third far
        // below; the target's centre crosses their line while the referee
        // still counts it enclosed, and the ring opens two ticks later.
        let map_ref = &map;
        let look = |y: f64| {
            move || {
                let hunters = [
                    (1, Point2::new(295.005, 150.0), 5.0),
                    (2, Point2::new(314.995, 150.0), 5.0),
                    (3, Point2::new(305.0, 120.0), 5.0),
                ];
                BlockersRound::look(Point2::new(305.0, y), &hunters, map_ref, 40.0)
            }
        };
        assert!(referee.watch(0, true, 2.0, look(149.0), &map).is_none());
        assert!(referee.watch(0, true, 2.1, look(151.0), &map).is_none());
        assert!(referee.watch(0, false, 2.2, look(153.0), &map).is_none());
        let out = referee
            .watch(0, false, 3.2, look(160.0), &map)
            .expect("out after 1 s open");
        assert_eq!(out.time_s, 2.2);
        assert_eq!(out.between, [GapSide::Hunter(1), GapSide::Hunter(2)]);
        assert!((out.gap_cm - 9.99).abs() < 1e-9, "{out:?}");
    }
}
