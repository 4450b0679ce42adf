//! The order-preserving matching of hunters to slots of least total travel: an exact search for small teams, a greedy one beyond.

use nalgebra::Point2;

/// Largest team or slot count matched exactly (order-preserving search).
pub(super) const MAX_EXACT: usize = 12;

/// The order-preserving matching of least total travel, by exhaustive search
/// over cyclic shifts and increasing subsets. Returns, per slot, a hunter position in `hunter_angles`.
///
/// A candidate is dropped as soon as its running total reaches the best so
/// far: travels are never negative, so its total could not beat the best,
/// and the matching found is the one the full search finds.
pub(super) fn ordered_matching(
    slot_angles: &[f64],
    hunter_angles: &[f64],
    travel: &dyn Fn(usize, usize) -> f64,
) -> Vec<Option<usize>> {
    let slots = angular_order(slot_angles);
    let hunters = angular_order(hunter_angles);
    let (n, m) = (slots.len(), hunters.len());
    let mut table = vec![None; n];
    let pairs = n.min(m);
    if pairs == 0 {
        return table;
    }
    // Choose `pairs` of the larger side in increasing order, then pair them
    // with the smaller side rotated by every shift.
    let larger = n.max(m);
    let pair = pairing(&slots, &hunters);
    // travels[position * pairs + k]: the travel of the k-th of the smaller
    // side to the `position`-th of the larger, both in angular order.
    let travels: Vec<f64> = (0..larger)
        .flat_map(|position| (0..pairs).map(move |k| pair(position, k)))
        .map(|(slot, hunter)| travel(slot, hunter))
        .collect();
    let mut best_cost = f64::INFINITY;
    let mut best: (Vec<usize>, usize) = (Vec::new(), 0);
    let mut subset: Vec<usize> = (0..pairs).collect();
    loop {
        for shift in 0..larger {
            let mut cost = 0.0;
            let mut complete = true;
            for (k, &chosen) in subset.iter().enumerate() {
                let position = (chosen + shift) % larger;
                cost += travels[position * pairs + k];
                if cost >= best_cost - 1e-12 {
                    complete = false;
                    break;
                }
            }
            if complete {
                best_cost = cost;
                best.0.clone_from(&subset);
                best.1 = shift;
            }
        }
        if !next_subset(&mut subset, larger) {
            break;
        }
    }
    for (k, &chosen) in best.0.iter().enumerate() {
        let (slot, hunter) = pair((chosen + best.1) % larger, k);
        table[slot] = Some(hunter);
    }
    table
}

/// The (slot, hunter) that the `position`-th of the larger side and the
/// `k`-th of the smaller side stand for, each side in angular order.
fn pairing<'a>(
    slots: &'a [usize],
    hunters: &'a [usize],
) -> impl Fn(usize, usize) -> (usize, usize) + Copy + 'a {
    move |position, k| {
        if slots.len() >= hunters.len() {
            (slots[position], hunters[k])
        } else {
            (slots[k], hunters[position])
        }
    }
}

/// Indices of `angles` from the smallest angle up (ties by index).
fn angular_order(angles: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..angles.len()).collect();
    order.sort_by(|&a, &b| angles[a].total_cmp(&angles[b]).then(a.cmp(&b)));
    order
}

/// Advance `subset` (increasing indices into 0..larger) to the next one in
/// lexicographic order; false when it was the last.
fn next_subset(subset: &mut [usize], larger: usize) -> bool {
    let pairs = subset.len();
    for i in (0..pairs).rev() {
        if subset[i] < larger - pairs + i {
            subset[i] += 1;
            for j in i + 1..pairs {
                subset[j] = subset[j - 1] + 1;
            }
            return true;
        }
    }
    false
}

/// Closest hunter-slot pair first (ties by index); for very large teams.
pub(super) fn greedy_matching(
    slots_cm: &[Point2<f64>],
    hunters: &[(usize, Point2<f64>)],
) -> Vec<Option<usize>> {
    let mut table = vec![None; slots_cm.len()];
    let mut placed = vec![false; hunters.len()];
    let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
    for (slot, position) in slots_cm.iter().enumerate() {
        for (k, (_, hunter)) in hunters.iter().enumerate() {
            pairs.push(((position - hunter).norm(), slot, k));
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    for (_, slot, k) in pairs {
        if table[slot].is_none() && !placed[k] {
            table[slot] = Some(k);
            placed[k] = true;
        }
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full search without the early exit, as it was before.
    fn full_search(
        slot_angles: &[f64],
        hunter_angles: &[f64],
        travel: &dyn Fn(usize, usize) -> f64,
    ) -> Vec<Option<usize>> {
        let (slots, hunters) = (angular_order(slot_angles), angular_order(hunter_angles));
        let (n, m) = (slots.len(), hunters.len());
        let pair = pairing(&slots, &hunters);
        let mut best: (f64, Vec<Option<usize>>) = (f64::INFINITY, vec![None; n]);
        let (pairs, larger) = (n.min(m), n.max(m));
        if pairs == 0 {
            return best.1;
        }
        let mut subset: Vec<usize> = (0..pairs).collect();
        loop {
            for shift in 0..larger {
                let mut cost = 0.0;
                let mut table = vec![None; n];
                for (k, &chosen) in subset.iter().enumerate() {
                    let (slot, hunter) = pair((chosen + shift) % larger, k);
                    cost += travel(slot, hunter);
                    table[slot] = Some(hunter);
                }
                if cost < best.0 - 1e-12 {
                    best = (cost, table);
                }
            }
            if !next_subset(&mut subset, larger) {
                return best.1;
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn the_early_exit_finds_what_the_full_search_finds(
            slots in proptest::collection::vec(-3.2f64..3.2, 0..9),
            hunters in proptest::collection::vec(-3.2f64..3.2, 0..9),
            coarse in proptest::bool::ANY,
        ) {
            // Coarse angles (multiples of 30 degrees) make exact ties.
            let step = std::f64::consts::FRAC_PI_6;
            let round = |a: f64| if coarse { (a / step).round() * step } else { a };
            let slots: Vec<f64> = slots.into_iter().map(round).collect();
            let hunters: Vec<f64> = hunters.into_iter().map(round).collect();
            let travel = |s: usize, k: usize| {
                crate::control::tracking::wrap_angle(slots[s] - hunters[k]).abs()
            };
            proptest::prop_assert_eq!(
                ordered_matching(&slots, &hunters, &travel),
                full_search(&slots, &hunters, &travel)
            );
        }
    }
}
