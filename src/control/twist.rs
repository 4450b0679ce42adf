//! Velocity commands for a differential-drive base.

/// Body-frame velocity command: forward speed and yaw rate.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Twist {
    pub v_cm_s: f64,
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
    pub const STOP: Command = Command::Drive(Twist {
        v_cm_s: 0.0,
        omega_rad_s: 0.0,
    });

    pub fn twist(self) -> Option<Twist> {
        match self {
            Command::Drive(twist) => Some(twist),
            Command::Coast => None,
        }
    }
}
