//! Messages hunters exchange over the radio.

use nalgebra::{Point2, Vector2};

use crate::mission::location::Location;

/// A radio message. `to = None` broadcasts to every hunter in range.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// The sender (robot index).
    pub from: usize,
    /// The recipient (`None`: every hunter in range).
    pub to: Option<usize>,
    /// When it was sent, s.
    pub sent_s: f64,
    /// What it says.
    pub body: MessageBody,
    /// Where the sender was when the message went on the air: stamped by
    /// the radio (senders leave it at the origin).
    pub sender_position_cm: Point2<f64>,
}

/// Targets are named by the lowest robot index in their group.
#[derive(Debug, Clone, PartialEq)]
pub enum MessageBody {
    /// A leader's sighting: where the target (group) was, how fast, when;
    /// who leads it since when (for the deterministic leader tie-break); and
    /// the formation center (f1) at that time, which followers lay their
    /// slots around.
    Sighting {
        /// The target (robot index).
        target: usize,
        /// Where it is, world frame, cm.
        position_cm: Point2<f64>,
        /// Its velocity, cm/s.
        velocity_cm_s: Vector2<f64>,
        /// When it was seen, s.
        stamp_s: f64,
        /// The sender's leader for this target.
        leader: usize,
        /// Since when that leader leads, s (the earlier claim wins).
        leader_since_s: f64,
        /// The formation's center, world frame, cm.
        center_cm: Point2<f64>,
    },
    /// The leader asks for followers for a target at `location` near
    /// `position_cm`. Followers relay it (`hops` > 0) so that hunters beyond
    /// the leader's range head towards the hunt until they hear the leader.
    Recruit {
        /// The target (robot index).
        target: usize,
        /// The recruiting leader.
        leader: usize,
        /// Hunters still needed.
        needed: usize,
        /// Where the target is.
        location: Location,
        /// The target's position, world frame, cm.
        position_cm: Point2<f64>,
        /// How many times it has been passed on.
        hops: u8,
    },
    /// A free hunter offers itself to the leader of `target`.
    Join {
        /// The target (robot index).
        target: usize,
    },
    /// The leader's slot table (slot angles around the target, holder of each
    /// slot), sent to each member until it acknowledges `seq`.
    Assign {
        /// The target (robot index).
        target: usize,
        /// The table's sequence number, to acknowledge.
        seq: u64,
        /// Each slot's angle around the target, rad.
        slot_angles_rad: Vec<f64>,
        /// Each slot's holder (robot index), if any.
        table: Vec<Option<usize>>,
        /// The slot circle's radius, cm.
        radius_cm: f64,
    },
    /// A follower has the slot table `seq`.
    Ack {
        /// The target (robot index).
        target: usize,
        /// The table acknowledged.
        seq: u64,
    },
    /// A follower that sees the target took `slot` by its own choice.
    Claim {
        /// The target (robot index).
        target: usize,
        /// The slot claimed.
        slot: usize,
    },
    /// The leader has no place for this hunter: back to patrol.
    Dismiss {
        /// The target (robot index).
        target: usize,
    },
    /// The sender's energy is spent and it is out of the hunt: its last
    /// message, broadcast once by its battery monitor as the drive shuts
    /// down (a robot stopped by a fault sends nothing). Its leader frees
    /// its slot at once, and its followers stop waiting for it.
    Leave,
}

impl MessageBody {
    /// Its kind's name in logs.
    pub fn kind(&self) -> &'static str {
        match self {
            MessageBody::Sighting { .. } => "sighting",
            MessageBody::Recruit { .. } => "recruit",
            MessageBody::Join { .. } => "join",
            MessageBody::Assign { .. } => "assign",
            MessageBody::Ack { .. } => "ack",
            MessageBody::Claim { .. } => "claim",
            MessageBody::Dismiss { .. } => "dismiss",
            MessageBody::Leave => "leave",
        }
    }
}
