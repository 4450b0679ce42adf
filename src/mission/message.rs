//! Messages hunters exchange over the radio.

use nalgebra::{Point2, Vector2};

use crate::mission::location::Location;

/// A radio message. `to = None` broadcasts to every hunter in range.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub from: usize,
    pub to: Option<usize>,
    pub sent_s: f64,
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
        target: usize,
        position_cm: Point2<f64>,
        velocity_cm_s: Vector2<f64>,
        stamp_s: f64,
        leader: usize,
        leader_since_s: f64,
        center_cm: Point2<f64>,
    },
    /// The leader asks for followers for a target at `location` near
    /// `position_cm`. Followers relay it (`hops` > 0) so that hunters beyond
    /// the leader's range head towards the hunt until they hear the leader.
    Recruit {
        target: usize,
        leader: usize,
        needed: usize,
        location: Location,
        position_cm: Point2<f64>,
        hops: u8,
    },
    /// A free hunter offers itself to the leader of `target`.
    Join {
        target: usize,
    },
    /// The leader's slot table (slot angles around the target, holder of each
    /// slot), sent to each member until it acknowledges `seq`.
    Assign {
        target: usize,
        seq: u64,
        slot_angles_rad: Vec<f64>,
        table: Vec<Option<usize>>,
        radius_cm: f64,
    },
    Ack {
        target: usize,
        seq: u64,
    },
    /// A follower that sees the target took `slot` by its own choice.
    Claim {
        target: usize,
        slot: usize,
    },
    /// The leader has no place for this hunter: back to patrol.
    Dismiss {
        target: usize,
    },
}

impl MessageBody {
    pub fn kind(&self) -> &'static str {
        match self {
            MessageBody::Sighting { .. } => "sighting",
            MessageBody::Recruit { .. } => "recruit",
            MessageBody::Join { .. } => "join",
            MessageBody::Assign { .. } => "assign",
            MessageBody::Ack { .. } => "ack",
            MessageBody::Claim { .. } => "claim",
            MessageBody::Dismiss { .. } => "dismiss",
        }
    }
}
