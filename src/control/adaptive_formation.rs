//! The paper's adaptive rigid formation: preset-angle slots, virtual where the environment blocks them.

use nalgebra::Point2;

use crate::control::formation::{Formation, FormationLayout, Slot, slot_at};
use crate::mission::{Location, StaticMap};

/// Slots every `360 / full_count` degrees around the target (world-fixed
/// angles). A slot whose hunter-sized disc would overlap a wall or obstacle
/// (a parry point query against the static map) is virtual: the environment
/// closes that direction, so the team shrinks to the real slots (8 in the
/// center, 5 at a border, 3 in a corner on the paper's platform).
#[derive(Debug, Clone, Default)]
pub struct AdaptiveFormation;

/// Extra clearance a real slot keeps from walls, cm.
const SLOT_CLEARANCE_CM: f64 = 1.0;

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
        (0..n)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / n as f64;
                let slot = slot_at(center_cm, layout.radius_cm, angle, false);
                let blocked = !map.disc_fits(
                    slot.position_cm,
                    layout.hunter_radius_cm + SLOT_CLEARANCE_CM,
                );
                Slot {
                    is_virtual: blocked,
                    ..slot
                }
            })
            .collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use rapier2d::prelude::*;

    fn layout() -> FormationLayout {
        FormationLayout::from_file(&crate::world::FormationFile::default(), 5.0)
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
}
