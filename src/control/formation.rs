//! The formation strategy trait: where the slots around a target are, and how many hunters to recruit.

use nalgebra::Point2;

use crate::mission::{Location, MinimumTeam, StaticMap};
use crate::world::FormationFile;

/// One place on the formation circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slot {
    /// Polar angle around the target (world frame).
    pub angle_rad: f64,
    /// Where the slot is, world frame, cm.
    pub position_cm: Point2<f64>,
    /// Blocked by a wall or obstacle: no hunter is sent there.
    pub is_virtual: bool,
}

/// What a formation needs to lay out its slots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormationLayout {
    /// k * rho: the radius of the slot circle.
    pub radius_cm: f64,
    /// A hunter's body radius, cm (slots must fit one).
    pub hunter_radius_cm: f64,
    /// The target's body radius, cm: a gap the target's diameter fits
    /// through is one the formation must close.
    pub target_radius_cm: f64,
    /// Slots on a full circle in open space (the Center team, 8 in the paper).
    pub full_count: usize,
    /// The smallest team for each kind of location.
    pub minimum_team: MinimumTeam,
}

impl FormationLayout {
    /// The layout a world file's `[formation]` table describes, for hunters
    /// of `hunter_radius_cm` around targets of `target_radius_cm`.
    pub fn from_file(
        formation: &FormationFile,
        hunter_radius_cm: f64,
        target_radius_cm: f64,
    ) -> Self {
        Self {
            radius_cm: formation.radius_factor * formation.radius_cm,
            hunter_radius_cm,
            target_radius_cm,
            full_count: formation.min_hunters_center,
            minimum_team: MinimumTeam {
                center: formation.min_hunters_center,
                border: formation.min_hunters_border,
                corner: formation.min_hunters_corner,
            },
        }
    }
}

/// A formation strategy. The adaptive and the rigid formation implement it;
/// [`crate::control::Hunter`] turns either into a controller.
pub trait Formation: Send {
    /// The slots around `center_cm` for a team of `team_size` hunters led
    /// by the hunter at `leader_cm`.
    fn slots(
        &mut self,
        center_cm: Point2<f64>,
        leader_cm: Point2<f64>,
        team_size: usize,
        layout: &FormationLayout,
        map: &StaticMap,
    ) -> Vec<Slot>;

    /// How many hunters (leader included) the leader recruits.
    fn team_needed(&self, location: Location, slots: &[Slot], layout: &FormationLayout) -> usize;

    /// Forget the last hunt's layout: called when a hunter takes the lead.
    fn reset(&mut self) {}

    /// Whether holders may move to other slots as the target moves (adaptive)
    /// or keep the slot they were first given (rigid).
    fn reassigns(&self) -> bool;
}

pub(crate) fn slot_at(
    center_cm: Point2<f64>,
    radius_cm: f64,
    angle_rad: f64,
    is_virtual: bool,
) -> Slot {
    Slot {
        angle_rad,
        position_cm: center_cm
            + nalgebra::Vector2::new(crate::math::cos(angle_rad), crate::math::sin(angle_rad))
                * radius_cm,
        is_virtual,
    }
}
