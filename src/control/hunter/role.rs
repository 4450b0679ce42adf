//! What a hunter is doing in the hunt (patrolling, leading, following) and the state each role keeps; the duties of each role live in leader.rs and follower.rs.

use nalgebra::{Point2, Vector2};

use crate::control::formation::Slot;
use crate::mission::Location;

/// What a hunter is doing in the hunt.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Role {
    /// Patrolling, before any target (or after losing one).
    Patrolling,
    /// Leading the hunt for a target.
    Leader(LeaderState),
    /// Following a leader into its formation.
    Follower(FollowerState),
}

#[derive(Debug, Clone, PartialEq)]
/// A follower's hunt: whose formation it joined and the slot table it holds.
pub(super) struct FollowerState {
    pub(super) target: usize,
    pub(super) leader: usize,
    /// The leader's table: slot angle and holder. Set through
    /// [`FollowerState::set_table`], which keeps `slot_directions` in step.
    pub(super) table: Vec<(f64, Option<usize>)>,
    /// The unit vector of each slot angle in `table`: a follower that sees
    /// the target places every slot each tick, and the angles only change
    /// with a new table.
    slot_directions: Vec<Vector2<f64>>,
    pub(super) radius_cm: f64,
    pub(super) seq: u64,
    pub(super) last_heard_s: f64,
    pub(super) last_claim_s: f64,
    pub(super) last_join_s: f64,
}

impl FollowerState {
    /// A follower of `leader` for `target` that has just sent its join at
    /// `now_s`, on a ring of `radius_cm`, with no table yet.
    pub(super) fn new(target: usize, leader: usize, radius_cm: f64, now_s: f64) -> Self {
        Self {
            target,
            leader,
            table: Vec::new(),
            slot_directions: Vec::new(),
            radius_cm,
            seq: 0,
            last_heard_s: now_s,
            last_claim_s: f64::NEG_INFINITY,
            last_join_s: now_s,
        }
    }

    /// The unit vector of each slot angle in the table, in its order.
    pub(super) fn slot_directions(&self) -> &[Vector2<f64>] {
        &self.slot_directions
    }

    /// Take the leader's table: slot angles and their holders.
    pub(super) fn set_table(&mut self, slot_angles_rad: Vec<f64>, holders: Vec<Option<usize>>) {
        self.slot_directions.clear();
        self.slot_directions.extend(
            slot_angles_rad
                .iter()
                .map(|a| Vector2::new(crate::math::cos(*a), crate::math::sin(*a))),
        );
        self.table = slot_angles_rad.into_iter().zip(holders).collect();
    }
}

#[derive(Debug, Clone, PartialEq)]
/// One member of a leader's team, as the leader knows it.
pub(super) struct Member {
    pub(super) id: usize,
    pub(super) position_cm: Point2<f64>,
    pub(super) acked_seq: u64,
    pub(super) last_sent_s: f64,
    /// When the leader last heard from it (members report every resend period).
    pub(super) last_heard_s: f64,
}

#[derive(Debug, Clone, PartialEq)]
/// A leader's hunt: its team, slot table and the target's location.
pub(super) struct LeaderState {
    pub(super) target: usize,
    pub(super) since_s: f64,
    pub(super) members: Vec<Member>,
    /// Real slots: (angle, holder).
    pub(super) table: Vec<(f64, Option<usize>)>,
    /// Every slot of the last layout, virtual ones included (for logs).
    pub(super) layout_slots: Vec<Slot>,
    pub(super) seq: u64,
    pub(super) last_recruit_s: f64,
    pub(super) location: Location,
    pub(super) extent_cm: f64,
    /// The team the target's location needs, leader included (0 before the
    /// first layout): joins beyond it are dismissed.
    pub(super) needed: usize,
}
