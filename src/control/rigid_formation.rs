//! The traditional rigid formation baseline (the paper's ref. 15): a fixed regular polygon.

use nalgebra::Point2;

use crate::control::formation::{Formation, FormationLayout, Slot, slot_at};
use crate::mission::{Location, StaticMap};

/// Hunters hold the vertices of a regular polygon (one per team member)
/// around the formation center. The polygon's orientation is fixed when the
/// formation is first laid out, with a vertex towards the leader (so the
/// leader need not move round), and kept for the rest of the hunt; there
/// are no virtual slots, no reshaping at
/// walls, and a hunter keeps the slot it was first given. It always recruits
/// the full open-space team.
#[derive(Debug, Clone, Default)]
pub struct RigidFormation {
    orientation_rad: Option<f64>,
}

impl Formation for RigidFormation {
    fn slots(
        &mut self,
        center_cm: Point2<f64>,
        leader_cm: Point2<f64>,
        team_size: usize,
        layout: &FormationLayout,
        _map: &StaticMap,
    ) -> Vec<Slot> {
        let n = team_size.clamp(1, layout.full_count.max(1));
        let orientation = *self.orientation_rad.get_or_insert_with(|| {
            let towards = leader_cm - center_cm;
            crate::math::atan2(towards.y, towards.x)
        });
        (0..n)
            .map(|k| {
                slot_at(
                    center_cm,
                    layout.radius_cm,
                    orientation + std::f64::consts::TAU * k as f64 / n as f64,
                    false,
                )
            })
            .collect()
    }

    fn team_needed(&self, _location: Location, _slots: &[Slot], layout: &FormationLayout) -> usize {
        layout.full_count
    }

    fn reset(&mut self) {
        self.orientation_rad = None;
    }

    fn reassigns(&self) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regular_polygon_even_inside_walls() {
        let map = StaticMap::new(600.0, 280.0, 20.0, Vec::new());
        let layout = FormationLayout::from_file(&crate::world::FormationFile::default(), 5.0, 5.0);
        let mut rigid = RigidFormation::default();
        // The leader is up and to the right: vertex 0 points at it, and the
        // orientation stays when the team and the center move.
        let center = Point2::new(300.0, 10.0);
        let slots = rigid.slots(center, Point2::new(320.0, 30.0), 5, &layout, &map);
        assert!((slots[0].angle_rad - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
        let later = rigid.slots(
            Point2::new(310.0, 12.0),
            Point2::new(250.0, 50.0),
            5,
            &layout,
            &map,
        );
        assert_eq!(later[0].angle_rad, slots[0].angle_rad);
        rigid.reset();
        let next_hunt = rigid.slots(center, Point2::new(300.0, 40.0), 5, &layout, &map);
        assert!((next_hunt[0].angle_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(slots.len(), 5);
        assert!(slots.iter().all(|s| !s.is_virtual));
        assert!(
            slots.iter().any(|s| s.position_cm.y < 0.0),
            "a vertex lies in the wall"
        );
        let gap = slots[1].angle_rad - slots[0].angle_rad;
        assert!((gap - std::f64::consts::TAU / 5.0).abs() < 1e-12);
        assert_eq!(rigid.team_needed(Location::Border, &slots, &layout), 8);
    }
}
