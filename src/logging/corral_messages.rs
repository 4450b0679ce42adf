//! corral's own log messages (`corral.RobotStates`, `corral.Metrics`, `corral.Contact`), protobuf through the SDK's derive.
//!
//! Field order is the wire format (the derive numbers fields from 1 in
//! declaration order): append new fields at the end, never reorder.

use foxglove::Encode;

use crate::physics::{ContactParty, ContactRecord};

/// What a robot is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
#[repr(i32)]
pub enum Kind {
    /// A hunter.
    Hunter = 0,
    /// A target.
    Target = 1,
}

/// A robot's role, as its scene entity is coloured (protobuf enum values
/// share their message's scope, so no name repeats [`Kind`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
#[repr(i32)]
pub enum Role {
    /// Searching for a target.
    Patrolling = 0,
    /// Leading a hunt.
    Leader = 1,
    /// Following a leader to a slot.
    Follower = 2,
    /// A target not (yet) captured.
    Free = 3,
    /// A captured target.
    Captured = 4,
    /// Stopped by a fault.
    Failed = 5,
    /// Out of energy: coasting, out of the hunt.
    Exhausted = 6,
}

impl Role {
    /// The role named as [`Simulation::role`](crate::Simulation::role) names it.
    pub fn from_name(name: &str) -> Self {
        match name {
            "leader" => Self::Leader,
            "follower" => Self::Follower,
            "target" => Self::Free,
            "captured target" => Self::Captured,
            "failed" => Self::Failed,
            "exhausted" => Self::Exhausted,
            _ => Self::Patrolling,
        }
    }

    /// The role's name in logs and layouts.
    pub fn name(self) -> &'static str {
        match self {
            Self::Patrolling => "patrolling",
            Self::Leader => "leader",
            Self::Follower => "follower",
            Self::Free => "target",
            Self::Captured => "captured target",
            Self::Failed => "failed",
            Self::Exhausted => "exhausted",
        }
    }
}

/// One robot in a `/robot_states` frame. The pose keeps the simulator's own
/// f32 values, so `corral verify` compares them bit for bit; the plotted
/// quantities are f32 too (seven digits, far below what a plot shows).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct RobotState {
    /// Robot index (hunters first, then targets).
    pub id: u32,
    /// Hunter or target.
    pub kind: Kind,
    /// What it is doing.
    pub role: Role,
    /// Position, world frame, cm.
    pub x_cm: f32,
    /// The same, y.
    pub y_cm: f32,
    /// Heading from +x, rad.
    pub heading_rad: f32,
    /// Ground speed, cm/s.
    pub speed_cm_s: f32,
    /// Turn rate, rad/s.
    pub omega_rad_s: f32,
    /// The commanded twist; absent while the robot is not driving.
    pub cmd_v_cm_s: Option<f32>,
    /// Commanded turn rate, rad/s (absent when the motors are off).
    pub cmd_omega_rad_s: Option<f32>,
    /// Left wheel's ground speed, cm/s.
    pub wheel_left_cm_s: f32,
    /// Right wheel's ground speed, cm/s.
    pub wheel_right_cm_s: f32,
    /// Energy used, as a fraction of the robot's budget.
    pub energy_used: f64,
    /// Energy drawn from the battery (net of regeneration), J, to about
    /// 1 nJ at any budget.
    pub energy_drawn_j: f64,
    /// The target this hunter hunts, and its leader.
    pub target: Option<u32>,
    /// Its leader, for a follower (robot index).
    pub leader: Option<u32>,
}

#[cfg(test)]
impl RobotState {
    /// A hunter standing still at (x, y), facing +x, with nothing used:
    /// the unit tests' robot.
    pub(crate) fn resting_hunter(id: u32, role: Role, x_cm: f32, y_cm: f32) -> Self {
        RobotState {
            id,
            kind: Kind::Hunter,
            role,
            x_cm,
            y_cm,
            heading_rad: 0.0,
            speed_cm_s: 0.0,
            omega_rad_s: 0.0,
            cmd_v_cm_s: None,
            cmd_omega_rad_s: None,
            wheel_left_cm_s: 0.0,
            wheel_right_cm_s: 0.0,
            energy_used: 0.0,
            energy_drawn_j: 0.0,
            target: None,
            leader: None,
        }
    }
}

/// `/robot_states`: every robot at one logged instant (plot one with
/// `/robot_states.robots[:]{id==3}.energy_used`).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct RobotStates {
    /// Simulated time, s.
    pub time_s: f64,
    /// Every robot, in index order.
    pub robots: Vec<RobotState>,
}

/// `/metrics`: per-frame totals. Errors are absent while no formation exists.
#[derive(Debug, Clone, PartialEq, Encode)]
/// Run-wide measures at one moment (`/metrics`).
pub struct Metrics {
    /// Simulated time, s.
    pub time_s: f64,
    /// The paper's capture criterion |l_avg - l_tar|: the team's mean
    /// position against its target, averaged over formations.
    pub formation_center_error_cm: Option<f64>,
    /// |c - l_tar|: the f1 formation center against the target.
    pub center_controller_error_cm: Option<f64>,
    /// Slot circle radius against the formation's, averaged over formations, cm.
    pub radius_error_cm: Option<f64>,
    /// Hunters' angular spacing against their slots', averaged over formations, rad.
    pub angle_error_rad: Option<f64>,
    /// Mean energy used by hunters, fraction of the budget.
    pub hunter_energy_used_mean: f64,
    /// The most any hunter has used, fraction of its budget.
    pub hunter_energy_used_max: f64,
    /// Energy used by all robots, summed fractions of their budgets.
    pub energy_used_total: f64,
    /// Robot-robot contacts so far.
    pub collisions_robot_robot: u64,
    /// Robot-wall contacts so far.
    pub collisions_robot_wall: u64,
    /// Robot-obstacle contacts so far.
    pub collisions_robot_obstacle: u64,
    /// Targets captured so far.
    pub captured_targets: u32,
    /// Message copies sent so far.
    pub messages_sent: u64,
    /// Message copies lost so far.
    pub messages_dropped: u64,
}

/// When a `/contacts` message was written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
#[repr(i32)]
pub enum ContactPhase {
    /// The contact started (impact speed known, totals not yet).
    Start = 0,
    /// It ended: duration, peak force and impulse are its totals.
    End = 1,
    /// Still open when the run ended: totals so far.
    Open = 2,
}

/// What a robot touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
#[repr(i32)]
pub enum ContactOther {
    /// Another robot.
    Robot = 0,
    /// An arena wall.
    Wall = 1,
    /// An obstacle.
    Obstacle = 2,
}

/// `/contacts`: a contact when it starts, and again with its totals when it ends.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Contact {
    /// The contact's id, the same in its start and end messages.
    pub id: u64,
    /// Whether this is its start, its end or its state at the end of the run.
    pub phase: ContactPhase,
    /// When it started, s.
    pub start_time_s: f64,
    /// How long it has lasted, s.
    pub duration_s: f64,
    /// The robot (index).
    pub robot: u32,
    /// What it touched.
    pub other: ContactOther,
    /// The other robot's id, absent for walls and obstacles.
    pub other_robot: Option<u32>,
    /// Where the first touch was, world frame, cm.
    pub x_cm: f64,
    /// The same, y.
    pub y_cm: f64,
    /// The contact normal's x component.
    pub normal_x: f64,
    /// The contact normal's y component.
    pub normal_y: f64,
    /// Closing speed along the normal when it started, cm/s.
    pub impact_speed_cm_s: f64,
    /// The largest normal force so far, N.
    pub peak_force_n: f64,
    /// The normal impulse summed so far, N s.
    pub total_impulse_n_s: f64,
}

impl Contact {
    /// The message for contact `id` at `now_s` in `phase`.
    pub fn new(id: usize, contact: &ContactRecord, now_s: f64, phase: ContactPhase) -> Self {
        let (other, other_robot) = match contact.other {
            ContactParty::Robot(j) => (ContactOther::Robot, Some(j as u32)),
            ContactParty::Wall => (ContactOther::Wall, None),
            ContactParty::Obstacle => (ContactOther::Obstacle, None),
        };
        Self {
            id: id as u64,
            phase,
            start_time_s: contact.start_s,
            duration_s: match phase {
                ContactPhase::Start => 0.0,
                _ => contact.duration_s(now_s),
            },
            robot: contact.robot as u32,
            other,
            other_robot,
            x_cm: contact.point_cm.x,
            y_cm: contact.point_cm.y,
            normal_x: contact.normal.x,
            normal_y: contact.normal.y,
            impact_speed_cm_s: contact.impact_speed_cm_s,
            peak_force_n: contact.peak_force_n,
            total_impulse_n_s: contact.total_impulse_n_s,
        }
    }
}
