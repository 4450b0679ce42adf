//! Velocity commands for a differential-drive base.

/// Body-frame velocity command: forward speed and yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    /// Forward speed, cm/s (negative: backwards).
    pub v_cm_s: f64,
    /// Turn rate, rad/s (positive: counter-clockwise).
    pub omega_rad_s: f64,
}

/// What a controller asks of the drive for the next control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Track this twist (within the drive's limits).
    Drive(Twist),
    /// Motors off: the robot coasts and draws no energy.
    Coast,
}

impl Command {
    /// Stand still: both wheels brake to zero.
    pub const STOP: Command = Command::Drive(Twist {
        v_cm_s: 0.0,
        omega_rad_s: 0.0,
    });

    /// The twist, for a driving command; `None` when the motors are off.
    pub fn twist(self) -> Option<Twist> {
        match self {
            Command::Drive(twist) => Some(twist),
            Command::Coast => None,
        }
    }
}
