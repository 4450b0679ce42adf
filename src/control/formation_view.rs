//! What a leader shows of its formation: center, radius, location and slots with holders (for logs).

use nalgebra::Point2;

use crate::control::formation::Slot;
use crate::mission::Location;

/// What a leader shows of its formation (for the log's `/formation` topic).
#[derive(Debug, Clone, PartialEq)]
pub struct FormationView {
    /// The target the formation surrounds (robot index).
    pub target: usize,
    /// The formation's center, world frame, cm.
    pub center_cm: Point2<f64>,
    /// The slot circle's radius, cm.
    pub radius_cm: f64,
    /// Where the target is: center, border or corner.
    pub location: Location,
    /// Every slot with its holder (virtual slots have none).
    pub slots: Vec<(Slot, Option<usize>)>,
    /// The followers in the team (the leader not included).
    pub members: Vec<usize>,
    /// The team the target's location needs, leader included.
    pub team_needed: usize,
}
