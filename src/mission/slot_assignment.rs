//! Conflict-free assignment of hunters to formation slots (the paper's 3.3).

use nalgebra::Point2;

use crate::mission::ordered_matching::{MAX_EXACT, greedy_matching, ordered_matching};

/// Assign hunters to slots so that no slot has two hunters and, while
/// hunters remain, every slot is filled; returns, for each slot, its holder.
///
/// Hunters keep their circular order around `center_cm`: the k-th hunter
/// counter-clockwise gets the k-th chosen slot counter-clockwise, so no
/// hunter has to pass another on the circle (crossing paths deadlock a
/// formation). Among those order-preserving matchings the one with the least
/// total angular travel wins. `previous[s]` is the last holder of slot `s`:
/// the previous table is kept while its travel is within 10% (plus
/// `KEEP_MARGIN_RAD`) of the best, so the table does not flicker.
pub fn assign_slots(
    center_cm: Point2<f64>,
    slots_cm: &[Point2<f64>],
    hunters: &[(usize, Point2<f64>)],
    previous: &[Option<usize>],
) -> Vec<Option<usize>> {
    assign(center_cm, slots_cm, hunters, previous, true)
}

/// [`assign_slots`], with or without the shortcut for a settled team (the
/// tests check that it changes no answer).
fn assign(
    center_cm: Point2<f64>,
    slots_cm: &[Point2<f64>],
    hunters: &[(usize, Point2<f64>)],
    previous: &[Option<usize>],
    skip_settled: bool,
) -> Vec<Option<usize>> {
    const KEEP_MARGIN_RAD: f64 = 0.1;
    let angle = |p: &Point2<f64>| {
        let d = p - center_cm;
        crate::math::atan2(d.y, d.x)
    };
    let slot_angles: Vec<f64> = slots_cm.iter().map(angle).collect();
    let hunter_angles: Vec<f64> = hunters.iter().map(|(_, p)| angle(p)).collect();
    let travel = |slot: usize, k: usize| {
        crate::control::tracking::wrap_angle(slot_angles[slot] - hunter_angles[k]).abs()
    };
    let table_cost = |table: &[Option<usize>]| -> f64 {
        table
            .iter()
            .enumerate()
            .filter_map(|(s, k)| k.map(|k| travel(s, k)))
            .sum()
    };
    // The previous table, when its holders still stand in circular order,
    // with its travel: the only kind of table kept.
    let previous_table: Option<(Vec<Option<usize>>, f64)> = (previous.len() == slots_cm.len())
        .then(|| {
            previous
                .iter()
                .map(|held| held.and_then(|id| hunters.iter().position(|(h, _)| *h == id)))
                .collect::<Vec<_>>()
        })
        .filter(|table| keeps_circular_order(table, &slot_angles, &hunter_angles))
        .map(|table| {
            let cost = table_cost(&table);
            (table, cost)
        });
    let holders = |table: &[Option<usize>]| table.iter().map(|k| k.map(|k| hunters[k].0)).collect();
    // A settled team: the previous table, full and in order, is within
    // KEEP_MARGIN_RAD of its slots. With finite angles every travel is
    // finite and not negative, so the best matching fills as many slots
    // and costs at least 0: the test below keeps this table whatever the
    // best is, and the search is skipped.
    if let Some((table, cost)) = previous_table.as_ref().filter(|_| skip_settled) {
        let finite = slot_angles
            .iter()
            .chain(&hunter_angles)
            .all(|a| a.is_finite());
        if finite
            && table.iter().flatten().count() == slots_cm.len().min(hunters.len())
            && *cost <= KEEP_MARGIN_RAD
        {
            return holders(table);
        }
    }
    let best = if slots_cm.len() <= MAX_EXACT && hunters.len() <= MAX_EXACT {
        ordered_matching(&slot_angles, &hunter_angles, &travel)
    } else {
        greedy_matching(slots_cm, hunters)
    };
    if let Some((table, cost)) = previous_table
        && table.iter().flatten().count() == best.iter().flatten().count()
        && cost <= 1.1 * table_cost(&best) + KEEP_MARGIN_RAD
    {
        return holders(&table);
    }
    holders(&best)
}

/// True when the holders in `table` (per slot, an index into
/// `hunter_angles`) stand in the same circular order as their slots: walking
/// the held slots counter-clockwise meets the hunters counter-clockwise, so
/// none has to pass another to reach its slot.
fn keeps_circular_order(
    table: &[Option<usize>],
    slot_angles: &[f64],
    hunter_angles: &[f64],
) -> bool {
    let mut held: Vec<(f64, f64)> = table
        .iter()
        .enumerate()
        .filter_map(|(s, k)| k.map(|k| (slot_angles[s], hunter_angles[k])))
        .collect();
    held.sort_by(|a, b| a.0.total_cmp(&b.0));
    let descents = (0..held.len())
        .filter(|&i| held[(i + 1) % held.len()].1 < held[i].1)
        .count();
    descents <= 1
}

/// A follower that sees the target picks its own slot: the nearer of its own
/// best slot and the leader's assignment; if that one is held by another
/// hunter, the next best free one. `table[s]` is the holder of slot `s`.
pub fn choose_own_slot(
    me: usize,
    position_cm: Point2<f64>,
    slots_cm: &[Point2<f64>],
    table: &[Option<usize>],
    assigned: Option<usize>,
) -> Option<usize> {
    if slots_cm.is_empty() {
        return None;
    }
    let distance = |s: usize| (slots_cm[s] - position_cm).norm();
    // The nearest slot among those `allowed`, ties to the lower index: the
    // first of them in the order (distance, index), found without sorting.
    let nearest = |allowed: &dyn Fn(usize) -> bool| {
        (0..slots_cm.len())
            .filter(|&s| allowed(s))
            .map(|s| (distance(s), s))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, s)| s)
    };
    let own_best = nearest(&|_| true)?;
    let candidate = match assigned {
        Some(a) if a < slots_cm.len() && distance(a) <= distance(own_best) => a,
        _ => own_best,
    };
    let free = |s: usize| {
        table
            .get(s)
            .copied()
            .flatten()
            .is_none_or(|holder| holder == me)
    };
    if free(candidate) {
        return Some(candidate);
    }
    nearest(&free)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize) -> Vec<Point2<f64>> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(20.0 * crate::math::cos(a), 20.0 * crate::math::sin(a))
            })
            .collect()
    }

    #[test]
    fn no_two_hunters_share_a_slot_and_all_slots_fill() {
        let slots = circle(8);
        // Ten hunters, all crowded on one side.
        let hunters: Vec<(usize, Point2<f64>)> = (0..10)
            .map(|i| (i, Point2::new(50.0 + i as f64, 3.0 * i as f64)))
            .collect();
        let table = assign_slots(Point2::origin(), &slots, &hunters, &[]);
        assert!(table.iter().all(Option::is_some));
        let mut held: Vec<usize> = table.iter().flatten().copied().collect();
        held.sort();
        held.dedup();
        assert_eq!(held.len(), 8);
    }

    #[test]
    fn fewer_hunters_than_slots_leaves_only_empty_slots_unshared() {
        let slots = circle(8);
        let hunters = vec![(4, Point2::new(30.0, 0.0)), (9, Point2::new(-30.0, 0.0))];
        let table = assign_slots(Point2::origin(), &slots, &hunters, &[]);
        assert_eq!(table[0], Some(4));
        assert_eq!(table[4], Some(9));
        assert_eq!(table.iter().flatten().count(), 2);
    }

    #[test]
    fn hunters_keep_their_circular_order() {
        // Five slots on the upper half circle, five hunters bunched but in
        // counter-clockwise order 7, 3, 9, 1, 5: slot k gets the k-th hunter.
        let slots: Vec<Point2<f64>> = (0..5)
            .map(|k| {
                let a = std::f64::consts::FRAC_PI_4 * k as f64;
                Point2::new(20.0 * crate::math::cos(a), 20.0 * crate::math::sin(a))
            })
            .collect();
        let hunters: Vec<(usize, Point2<f64>)> =
            [(7, 60.0_f64), (3, 70.0), (9, 80.0), (1, 95.0), (5, 110.0)]
                .iter()
                .map(|&(id, deg)| {
                    (
                        id,
                        Point2::new(
                            30.0 * crate::math::cos(deg.to_radians()),
                            30.0 * crate::math::sin(deg.to_radians()),
                        ),
                    )
                })
                .collect();
        let table = assign_slots(Point2::origin(), &slots, &hunters, &[]);
        assert_eq!(table, vec![Some(7), Some(3), Some(9), Some(1), Some(5)]);
    }

    #[test]
    fn previous_table_is_kept_unless_clearly_worse() {
        let slots = circle(4);
        let hunters = vec![(1, Point2::new(20.0, 1.0)), (2, Point2::new(1.0, 20.0))];
        // Previous: 1 at slot 0, 2 at slot 1: also the best, kept.
        let kept = assign_slots(
            Point2::origin(),
            &slots,
            &hunters,
            &[Some(1), Some(2), None, None],
        );
        assert_eq!(kept, vec![Some(1), Some(2), None, None]);
        // Previous had them swapped across the circle: replaced.
        let fixed = assign_slots(
            Point2::origin(),
            &slots,
            &hunters,
            &[None, None, Some(1), Some(2)],
        );
        assert_eq!(fixed, vec![Some(1), Some(2), None, None]);
    }

    #[test]
    fn follower_takes_nearer_free_slot_else_next_best() {
        let slots = circle(8);
        let me = 3;
        let near_slot_0 = Point2::new(22.0, 1.0);
        // Leader assigned slot 4 (far); own best slot 0 is free: take 0.
        assert_eq!(
            choose_own_slot(me, near_slot_0, &slots, &[None; 8], Some(4)),
            Some(0)
        );
        // Slot 0 held by hunter 7: the nearer candidate is taken, so fall to the next best free (1).
        let mut table = vec![None; 8];
        table[0] = Some(7);
        table[4] = Some(me);
        assert_eq!(
            choose_own_slot(me, near_slot_0, &slots, &table, Some(4)),
            Some(1)
        );
        // Leader's assignment nearer than own best: keep it.
        assert_eq!(
            choose_own_slot(me, Point2::new(0.0, 21.0), &slots, &[None; 8], Some(2)),
            Some(2)
        );
    }

    /// choose_own_slot as it was, by sorting every slot by distance.
    fn choose_by_sorting(
        me: usize,
        position_cm: Point2<f64>,
        slots_cm: &[Point2<f64>],
        table: &[Option<usize>],
        assigned: Option<usize>,
    ) -> Option<usize> {
        if slots_cm.is_empty() {
            return None;
        }
        let distance = |s: usize| (slots_cm[s] - position_cm).norm();
        let mut by_distance: Vec<usize> = (0..slots_cm.len()).collect();
        by_distance.sort_by(|&a, &b| distance(a).total_cmp(&distance(b)).then(a.cmp(&b)));
        let own_best = by_distance[0];
        let candidate = match assigned {
            Some(a) if a < slots_cm.len() && distance(a) <= distance(own_best) => a,
            _ => own_best,
        };
        let free = |s: usize| table.get(s).copied().flatten().is_none_or(|h| h == me);
        if free(candidate) {
            return Some(candidate);
        }
        by_distance.into_iter().find(|&s| free(s))
    }

    proptest::proptest! {
        #[test]
        fn the_nearest_free_slot_is_the_one_sorting_finds(
            slots in proptest::collection::vec((-3i32..4, -3i32..4), 0..10),
            holders in proptest::collection::vec(proptest::option::of(0usize..4), 10),
            assigned in proptest::option::of(0usize..12),
            (x, y) in (-4i32..5, -4i32..5),
        ) {
            // Slots on a coarse grid: many equal distances, so ties matter.
            let slots: Vec<Point2<f64>> =
                slots.iter().map(|&(a, b)| Point2::new(f64::from(a), f64::from(b))).collect();
            let table = &holders[..slots.len()];
            let me = 2;
            let position = Point2::new(0.5 * f64::from(x), 0.5 * f64::from(y));
            proptest::prop_assert_eq!(
                choose_own_slot(me, position, &slots, table, assigned),
                choose_by_sorting(me, position, &slots, table, assigned)
            );
        }

        #[test]
        fn a_settled_team_keeps_the_table_the_search_would_keep(
            slot_count in 0usize..14,
            jitter_rad in proptest::collection::vec(-0.12f64..0.12, 14),
            extra_hunters in 0usize..5,
            holders in proptest::collection::vec(proptest::option::weighted(0.9, 0usize..16), 14),
            settled in proptest::bool::weighted(0.7),
        ) {
            // Hunters standing near slots (or anywhere), and a previous
            // table that mostly names the hunter at each slot: the shortcut
            // fires often, near its margin, on teams larger than the exact
            // search takes, and where a better table exists.
            let center = Point2::new(3.0, -2.0);
            let on_circle = |a: f64| center + 20.0 * nalgebra::Vector2::new(a.cos(), a.sin());
            let slot_angle = |k: usize| std::f64::consts::TAU * k as f64 / slot_count.max(1) as f64;
            let slots: Vec<Point2<f64>> = (0..slot_count).map(|k| on_circle(slot_angle(k))).collect();
            let hunters: Vec<(usize, Point2<f64>)> = (0..slot_count + extra_hunters)
                .map(|k| {
                    // The extra hunters stand closer to their slots than
                    // the table's: the best may then differ from the table.
                    let angle = match (settled, k.checked_sub(slot_count)) {
                        (true, None) => slot_angle(k) + jitter_rad[k],
                        (true, Some(extra)) => slot_angle(extra) + 0.1 * jitter_rad[extra],
                        (false, _) => 2.0 * k as f64,
                    };
                    (100 + k, on_circle(angle))
                })
                .collect();
            let previous: Vec<Option<usize>> = (0..slot_count)
                .map(|s| holders[s].map(|h| if settled && h < 12 { 100 + s } else { 100 + h }))
                .collect();
            proptest::prop_assert_eq!(
                assign(center, &slots, &hunters, &previous, true),
                assign(center, &slots, &hunters, &previous, false)
            );
        }
    }
}
