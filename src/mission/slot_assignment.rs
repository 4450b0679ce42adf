//! Conflict-free assignment of hunters to formation slots (the paper's 3.3).

use nalgebra::Point2;

/// Assign hunters to slots so that no slot has two hunters and, while
/// hunters remain, every slot is filled. `previous[s]` is the hunter that held
/// slot `s` before; it keeps it if it is still in the team. The rest are
/// paired greedily, closest hunter-slot pair first (ties by index).
/// Returns, for each slot, the hunter assigned to it.
pub fn assign_slots(
    slots_cm: &[Point2<f64>],
    hunters: &[(usize, Point2<f64>)],
    previous: &[Option<usize>],
) -> Vec<Option<usize>> {
    let mut table: Vec<Option<usize>> = vec![None; slots_cm.len()];
    let mut placed = vec![false; hunters.len()];
    for (slot, held) in previous.iter().enumerate().take(slots_cm.len()) {
        if let Some(hunter) = held {
            if let Some(k) = hunters.iter().position(|(id, _)| id == hunter) {
                if !placed[k] {
                    table[slot] = Some(*hunter);
                    placed[k] = true;
                }
            }
        }
    }
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (slot, position) in slots_cm.iter().enumerate() {
        if table[slot].is_some() {
            continue;
        }
        for (k, (_, hunter)) in hunters.iter().enumerate() {
            if !placed[k] {
                pairs.push(((position - hunter).norm(), slot, k));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (_, slot, k) in pairs {
        if table[slot].is_none() && !placed[k] {
            table[slot] = Some(hunters[k].0);
            placed[k] = true;
        }
    }
    table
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
    let mut by_distance: Vec<usize> = (0..slots_cm.len()).collect();
    by_distance.sort_by(|&a, &b| distance(a).total_cmp(&distance(b)).then(a.cmp(&b)));
    let own_best = by_distance[0];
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
    by_distance.into_iter().find(|&s| free(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize) -> Vec<Point2<f64>> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                Point2::new(20.0 * a.cos(), 20.0 * a.sin())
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
        let table = assign_slots(&slots, &hunters, &[]);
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
        let table = assign_slots(&slots, &hunters, &[]);
        assert_eq!(table[0], Some(4));
        assert_eq!(table[4], Some(9));
        assert_eq!(table.iter().flatten().count(), 2);
    }

    #[test]
    fn previous_holders_keep_their_slots() {
        let slots = circle(4);
        let hunters = vec![(1, Point2::new(20.0, 0.0)), (2, Point2::new(21.0, 0.0))];
        let table = assign_slots(&slots, &hunters, &[None, None, Some(1)]);
        assert_eq!(table[2], Some(1));
        assert_eq!(table[0], Some(2));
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
}
