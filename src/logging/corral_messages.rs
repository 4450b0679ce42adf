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
    Hunter = 0,
    Target = 1,
}

/// A robot's role, as its scene entity is coloured (protobuf enum values
/// share their message's scope, so no name repeats [`Kind`]'s).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
#[repr(i32)]
pub enum Role {
    Patrolling = 0,
    Leader = 1,
    Follower = 2,
    /// A target not (yet) captured.
    Free = 3,
    /// A captured target.
    Captured = 4,
    Failed = 5,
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
            _ => Self::Patrolling,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::Patrolling => "patrolling",
            Self::Leader => "leader",
            Self::Follower => "follower",
            Self::Free => "target",
            Self::Captured => "captured target",
            Self::Failed => "failed",
        }
    }
}

/// One robot in a `/robot_states` frame. The pose keeps the simulator's own
/// f32 values, so `corral verify` compares them bit for bit; the plotted
/// quantities are f32 too (seven digits, far below what a plot shows).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct RobotState {
    pub id: u32,
    pub kind: Kind,
    pub role: Role,
    pub x_cm: f32,
    pub y_cm: f32,
    pub heading_rad: f32,
    pub speed_cm_s: f32,
    pub omega_rad_s: f32,
    /// The commanded twist; absent while the robot is not driving.
    pub cmd_v_cm_s: Option<f32>,
    pub cmd_omega_rad_s: Option<f32>,
    pub wheel_left_cm_s: f32,
    pub wheel_right_cm_s: f32,
    /// Energy used, as a fraction of the robot's budget.
    pub energy_used: f64,
    /// The target this hunter hunts, and its leader.
    pub target: Option<u32>,
    pub leader: Option<u32>,
}

/// `/robot_states`: every robot at one logged instant (plot one with
/// `/robot_states.robots[:]{id==3}.energy_used`).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct RobotStates {
    pub time_s: f64,
    pub robots: Vec<RobotState>,
}

/// `/metrics`: per-frame totals. Errors are absent while no formation exists.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Metrics {
    pub time_s: f64,
    /// The paper's capture criterion |l_avg - l_tar|: the team's mean
    /// position against its target, averaged over formations.
    pub formation_center_error_cm: Option<f64>,
    /// |c - l_tar|: the f1 formation center against the target.
    pub center_controller_error_cm: Option<f64>,
    pub radius_error_cm: Option<f64>,
    pub angle_error_rad: Option<f64>,
    pub hunter_energy_used_mean: f64,
    /// The most any hunter has used, fraction of its budget.
    pub hunter_energy_used_max: f64,
    pub energy_used_total: f64,
    pub collisions_robot_robot: u64,
    pub collisions_robot_wall: u64,
    pub collisions_robot_obstacle: u64,
    pub captured_targets: u32,
    pub messages_sent: u64,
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
    Robot = 0,
    Wall = 1,
    Obstacle = 2,
}

/// `/contacts`: a contact when it starts, and again with its totals when it ends.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Contact {
    pub id: u64,
    pub phase: ContactPhase,
    pub start_time_s: f64,
    pub duration_s: f64,
    pub robot: u32,
    pub other: ContactOther,
    /// The other robot's id, absent for walls and obstacles.
    pub other_robot: Option<u32>,
    pub x_cm: f64,
    pub y_cm: f64,
    pub normal_x: f64,
    pub normal_y: f64,
    pub impact_speed_cm_s: f64,
    pub peak_force_n: f64,
    pub total_impulse_n_s: f64,
}

impl Contact {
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
