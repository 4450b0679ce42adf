//! Messages hunters exchange over the radio.

use nalgebra::{Point2, Vector2};

/// A radio message. `to = None` broadcasts to every hunter in range.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub from: usize,
    pub to: Option<usize>,
    pub sent_s: f64,
    pub body: MessageBody,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MessageBody {
    /// A leader's sighting of a target: where it was, how fast, and when.
    Sighting {
        target: usize,
        position_cm: Point2<f64>,
        velocity_cm_s: Vector2<f64>,
        stamp_s: f64,
    },
}
