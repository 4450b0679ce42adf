//! The paper's adaptive rigid formation: preset-angle slots, virtual where the environment blocks them.

use nalgebra::Point2;

use crate::control::formation::{Formation, FormationLayout, Slot, slot_at};
use crate::control::tracking::wrap_angle;
use crate::mission::{Location, StaticMap};

/// Slots every `360 / full_count` degrees around the target (world-fixed
/// angles). A slot whose hunter-sized disc would overlap a wall or obstacle
/// (a parry point query against the static map) is virtual where the
/// environment truly closes that direction, so the team shrinks to the real
/// slots (8 in the center, 5 at a border, 3 in a corner on the paper's
/// platform). Where it does not (a target flush against a wall, whose slots
/// along the wall miss by a fraction of a centimetre), the slot slides
/// along the ring until its hunter fits (see `close_wall_gaps`).
#[derive(Debug, Clone, Default)]
pub struct AdaptiveFormation;

/// Extra clearance a real slot keeps from walls, cm.
const SLOT_CLEARANCE_CM: f64 = 1.0;

/// How much narrower than the target's body a gap between a slot's hunter
/// and a wall may be and still count as a passage, cm: a hunter settles a
/// few millimetres from its slot, so a gap that misses the body by less
/// than this opened (a still target 15.5 cm from a wall was never
/// enclosed in 5 of 5 seeds, its two side hunters 10.2 and 10.7 cm clear
/// of the wall).
const PASSAGE_MARGIN_CM: f64 = 1.0;

/// How far a blocked slot slides along the ring per try, rad (0.5°): fine
/// enough to fit a hunter within a millimetre of where it must be, and
/// coarse enough that a formation centre drifting by less than that leaves
/// the slot table, and so the radio, alone.
const SLIDE_STEP_RAD: f64 = std::f64::consts::TAU / 720.0;

impl Formation for AdaptiveFormation {
    fn slots(
        &mut self,
        center_cm: Point2<f64>,
        _leader_cm: Point2<f64>,
        _team_size: usize,
        layout: &FormationLayout,
        map: &StaticMap,
    ) -> Vec<Slot> {
        let n = layout.full_count.max(1);
        let mut slots: Vec<Slot> = (0..n)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / n as f64;
                let slot = slot_at(center_cm, layout.radius_cm, angle, false);
                Slot {
                    is_virtual: !fits(slot.position_cm, layout, map),
                    ..slot
                }
            })
            .collect();
        close_wall_gaps(&mut slots, center_cm, layout, map);
        slots
    }

    fn team_needed(&self, location: Location, slots: &[Slot], layout: &FormationLayout) -> usize {
        // At least the paper's minimum for the location; hunters beyond the
        // real slots assist from an outer ring.
        let real = slots.iter().filter(|s| !s.is_virtual).count();
        real.max(layout.minimum_team.for_location(location))
    }

    fn reassigns(&self) -> bool {
        true
    }
}

/// True when a hunter at `position_cm` keeps [`SLOT_CLEARANCE_CM`] from
/// every wall and obstacle.
fn fits(position_cm: Point2<f64>, layout: &FormationLayout, map: &StaticMap) -> bool {
    map.disc_fits(position_cm, layout.hunter_radius_cm + SLOT_CLEARANCE_CM)
}

/// Make real every blocked slot that the environment does not close: one
/// next to a real slot whose hunter leaves the target room to pass between
/// it and a wall (a clearance of at least the target's diameter, less
/// [`PASSAGE_MARGIN_CM`]). Such a slot slides along the ring towards that
/// neighbour, in [`SLIDE_STEP_RAD`] steps, to the first angle where its
/// hunter fits and does not overlap the neighbour's; it stays virtual if
/// there is none. A slot made real can make its own blocked neighbour real
/// in turn; slots are visited in index order, so the result is
/// deterministic. A real slot that still leaves a passage beside a virtual
/// neighbour (the ring is too tight there for a hunter between it and the
/// wall) then slides itself towards that neighbour, until its own hunter
/// closes the passage (`narrow_wall_passages`).
fn close_wall_gaps(
    slots: &mut [Slot],
    center_cm: Point2<f64>,
    layout: &FormationLayout,
    map: &StaticMap,
) {
    let n = slots.len();
    if n < 3 {
        return;
    }
    let passable_cm = 2.0 * layout.target_radius_cm - PASSAGE_MARGIN_CM;
    let leaves_a_passage = |slot: &Slot| {
        let reach_cm = layout.hunter_radius_cm + passable_cm;
        map.clearance_up_to_cm(slot.position_cm, reach_cm) - layout.hunter_radius_cm >= passable_cm
    };
    loop {
        let mut changed = false;
        for k in 0..n {
            if !slots[k].is_virtual {
                continue;
            }
            for j in [(k + 1) % n, (k + n - 1) % n] {
                let neighbour = slots[j];
                if neighbour.is_virtual || !leaves_a_passage(&neighbour) {
                    continue;
                }
                if let Some(slot) = slide_towards(&slots[k], &neighbour, center_cm, layout, map) {
                    slots[k] = slot;
                    changed = true;
                    break;
                }
            }
        }
        if !changed {
            break;
        }
    }
    narrow_wall_passages(slots, center_cm, layout, map, &leaves_a_passage);
}

/// Slide each real slot whose hunter leaves a passage to a wall beside a
/// virtual neighbour towards that neighbour, to the first angle where its
/// hunter fits and leaves none; it stays if there is no such angle.
fn narrow_wall_passages(
    slots: &mut [Slot],
    center_cm: Point2<f64>,
    layout: &FormationLayout,
    map: &StaticMap,
    leaves_a_passage: &dyn Fn(&Slot) -> bool,
) {
    let n = slots.len();
    for k in 0..n {
        if slots[k].is_virtual || !leaves_a_passage(&slots[k]) {
            continue;
        }
        for j in [(k + 1) % n, (k + n - 1) % n] {
            if !slots[j].is_virtual {
                continue;
            }
            let closing = ring_slots_between(&slots[k], &slots[j], center_cm, layout)
                .take_while(|slot| fits(slot.position_cm, layout, map))
                .find(|slot| !leaves_a_passage(slot));
            if let Some(slot) = closing {
                slots[k] = slot;
                break;
            }
        }
    }
}

/// `blocked` moved along the ring towards `neighbour` to the first angle
/// where its hunter fits and clears the neighbour's hunter, if any.
fn slide_towards(
    blocked: &Slot,
    neighbour: &Slot,
    center_cm: Point2<f64>,
    layout: &FormationLayout,
    map: &StaticMap,
) -> Option<Slot> {
    ring_slots_between(blocked, neighbour, center_cm, layout).find(|slot| {
        (slot.position_cm - neighbour.position_cm).norm() >= 2.0 * layout.hunter_radius_cm
            && fits(slot.position_cm, layout, map)
    })
}

/// The real slots on the ring from `from` towards `to`, one
/// [`SLIDE_STEP_RAD`] apart, short of both.
fn ring_slots_between<'a>(
    from: &'a Slot,
    to: &Slot,
    center_cm: Point2<f64>,
    layout: &'a FormationLayout,
) -> impl Iterator<Item = Slot> + 'a {
    let apart_rad = wrap_angle(to.angle_rad - from.angle_rad);
    let steps = (apart_rad.abs() / SLIDE_STEP_RAD).floor() as usize;
    (1..steps)
        .map(move |m| from.angle_rad + apart_rad.signum() * m as f64 * SLIDE_STEP_RAD)
        .map(move |angle| slot_at(center_cm, layout.radius_cm, angle, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier2d::prelude::*;

    fn layout() -> FormationLayout {
        FormationLayout::from_file(&crate::world::FormationFile::default(), 5.0, 5.0)
    }

    fn real(slots: &[Slot]) -> usize {
        slots.iter().filter(|s| !s.is_virtual).count()
    }

    #[test]
    fn walls_make_slots_virtual() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let mut formation = AdaptiveFormation;
        assert_eq!(
            real(&formation.slots(
                Point2::new(300.0, 140.0),
                Point2::origin(),
                8,
                &layout(),
                &map
            )),
            8
        );
        let border = formation.slots(
            Point2::new(300.0, 10.0),
            Point2::origin(),
            8,
            &layout(),
            &map,
        );
        assert_eq!(real(&border), 5);
        // The virtual ones face the wall (below the target).
        assert!(
            border
                .iter()
                .filter(|s| s.is_virtual)
                .all(|s| s.position_cm.y < 10.0)
        );
        assert_eq!(
            real(&formation.slots(
                Point2::new(10.0, 10.0),
                Point2::origin(),
                8,
                &layout(),
                &map
            )),
            3
        );
        assert_eq!(
            formation.team_needed(Location::Border, &border, &layout()),
            5
        );
    }

    #[test]
    fn obstacles_make_slots_virtual() {
        let rock = (Pose::translation(325.0, 140.0), SharedShape::ball(8.0));
        let map = StaticMap::new(600.0, 280.0, 20.0, vec![rock]);
        let slots = AdaptiveFormation.slots(
            Point2::new(300.0, 140.0),
            Point2::origin(),
            8,
            &layout(),
            &map,
        );
        assert!(slots[0].is_virtual, "slot towards the rock");
        assert_eq!(real(&slots), 7);
    }

    /// The gap a hunter at `slot` leaves to the nearest wall, cm.
    fn wall_gap(slot: &Slot, map: &StaticMap) -> f64 {
        map.clearance_cm(slot.position_cm) - 5.0
    }

    #[test]
    fn a_target_flush_against_a_wall_keeps_its_sides_along_the_wall() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        for y in [5.0, 5.05, 5.5] {
            let slots = AdaptiveFormation.slots(
                Point2::new(300.0, y),
                Point2::origin(),
                8,
                &layout(),
                &map,
            );
            let real: Vec<&Slot> = slots.iter().filter(|s| !s.is_virtual).collect();
            assert_eq!(real.len(), 5, "y = {y}: {slots:?}");
            // The slots along the wall slid up the ring by a few degrees
            // and leave the target no channel between hunter and wall.
            let along: Vec<&&Slot> = real.iter().filter(|s| s.position_cm.y < y + 5.0).collect();
            assert_eq!(along.len(), 2, "y = {y}: {slots:?}");
            for slot in along {
                let slide_deg = wrap_angle(slot.angle_rad).abs().to_degrees();
                let slide_deg = slide_deg.min(180.0 - slide_deg);
                assert!((0.5..5.0).contains(&slide_deg), "y = {y}: {slot:?}");
                assert!(wall_gap(slot, &map) < 10.0, "y = {y}: {slot:?}");
                assert!(map.disc_fits(slot.position_cm, 6.0), "y = {y}: {slot:?}");
            }
        }
    }

    #[test]
    fn a_wall_that_closes_a_side_keeps_its_slot_virtual() {
        // 7 cm from the wall the target's 10 cm body cannot pass beneath
        // the 0° hunter: the slots below stay virtual, as in the paper.
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let slots = AdaptiveFormation.slots(
            Point2::new(300.0, 12.0),
            Point2::origin(),
            8,
            &layout(),
            &map,
        );
        assert_eq!(real(&slots), 5);
        // 15 cm from it the target could: the 315° and 225° slots slide up
        // just enough to close that channel.
        let slots = AdaptiveFormation.slots(
            Point2::new(300.0, 20.0),
            Point2::origin(),
            8,
            &layout(),
            &map,
        );
        assert_eq!(real(&slots), 7, "{slots:?}");
        // The lowest real hunter on each side leaves the wall no channel.
        for side in [-1.0, 1.0] {
            let lowest = slots
                .iter()
                .filter(|s| !s.is_virtual && (s.position_cm.x - 300.0) * side > 0.0)
                .min_by(|a, b| a.position_cm.y.total_cmp(&b.position_cm.y))
                .unwrap();
            assert!(wall_gap(lowest, &map) < 10.0, "{lowest:?}");
        }
    }

    #[test]
    fn a_target_flush_in_a_corner_gets_the_papers_three_hunters() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let slots =
            AdaptiveFormation.slots(Point2::new(5.0, 5.0), Point2::origin(), 8, &layout(), &map);
        assert_eq!(real(&slots), 3, "{slots:?}");
    }
}
