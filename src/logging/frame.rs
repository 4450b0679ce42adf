//! A snapshot of one logged instant, taken read-only from the simulation.

use std::borrow::Cow;

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

use crate::control::tracking::wrap_angle;
use crate::control::{Command, FormationView};
use crate::logging::foxglove_types::round_to;
use crate::physics::{ContactParty, ContactRecord, RobotKind};
use crate::simulation::Simulation;

/// One robot's state as written on `/robot/<id>/state` (corral.RobotState).
/// The pose keeps the simulator's own f32 values: written in their shortest
/// form they read back bit for bit, so `corral verify` can replay against
/// them. The rest is for plotting and is rounded to a step far below what a
/// plot shows ([`SPEED_STEP`], [`ANGULAR_STEP`], [`ENERGY_STEP`]): short
/// numbers are cheaper to write and to compress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    pub id: usize,
    pub kind: Cow<'static, str>,
    pub role: Cow<'static, str>,
    pub x_cm: f32,
    pub y_cm: f32,
    pub heading_rad: f32,
    pub vx_cm_s: f64,
    pub vy_cm_s: f64,
    pub speed_cm_s: f64,
    pub omega_rad_s: f64,
    pub cmd_v_cm_s: Option<f64>,
    pub cmd_omega_rad_s: Option<f64>,
    pub wheel_left_cm_s: f64,
    pub wheel_right_cm_s: f64,
    pub energy_used: f64,
    pub target: Option<usize>,
    pub leader: Option<usize>,
}

/// Logged speeds are rounded to 1 µm/s (in cm/s).
pub const SPEED_STEP: f64 = 1e-4;
/// Logged angular speeds are rounded to 1e-5 rad/s.
pub const ANGULAR_STEP: f64 = 1e-5;
/// Logged energy is rounded to 1e-7 of the budget.
pub const ENERGY_STEP: f64 = 1e-7;

fn speed(value_cm_s: f64) -> f64 {
    round_to(value_cm_s, SPEED_STEP)
}

/// Per-frame totals as written on `/metrics` (corral.Metrics).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    pub energy_used_total: f64,
    pub collisions_robot_robot: u64,
    pub collisions_robot_wall: u64,
    pub captured_targets: usize,
    pub messages_sent: u64,
    pub messages_dropped: u64,
}

/// One message on `/contacts` (corral.Contact): a contact when it starts,
/// and again with its totals when it ends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactMessage {
    pub id: usize,
    pub phase: String,
    pub start_time_s: f64,
    pub duration_s: f64,
    pub robot: usize,
    pub other: String,
    pub other_robot: i64,
    pub x_cm: f64,
    pub y_cm: f64,
    pub normal_x: f64,
    pub normal_y: f64,
    pub impact_speed_cm_s: f64,
    pub peak_force_n: f64,
    pub total_impulse_n_s: f64,
}

impl ContactMessage {
    pub fn new(id: usize, contact: &ContactRecord, now_s: f64, ended: bool) -> Self {
        let (other, other_robot) = match contact.other {
            ContactParty::Robot(j) => ("robot", j as i64),
            ContactParty::Wall => ("wall", -1),
            ContactParty::Obstacle => ("obstacle", -1),
        };
        Self {
            id,
            phase: if ended { "end" } else { "start" }.to_owned(),
            start_time_s: contact.start_s,
            duration_s: if ended {
                contact.duration_s(now_s)
            } else {
                0.0
            },
            robot: contact.robot,
            other: other.to_owned(),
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

/// Everything one logged frame shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub time_ns: u64,
    pub robots: Vec<RobotState>,
    pub radii_cm: Vec<f64>,
    pub formations: Vec<FormationView>,
    pub metrics: Metrics,
    pub detection_radius_cm: f64,
    pub communication_range_cm: f64,
}

/// Simulation time in integer nanoseconds, the log's one clock.
pub fn time_ns(time_s: f64) -> u64 {
    (time_s * 1e9).round() as u64
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

impl Frame {
    pub fn capture(sim: &Simulation) -> Self {
        let mut robots = Vec::with_capacity(sim.robot_count());
        let mut radii_cm = Vec::with_capacity(sim.robot_count());
        for i in 0..sim.robot_count() {
            let robot = &sim.scene.robots[i];
            let body = sim.scene.body(i);
            let p = body.translation();
            let v = body.linvel();
            let command = sim.command(i);
            let status = sim.controller(i).hunt_status();
            let role = sim.role(i);
            let (cmd_v, cmd_omega) = match command {
                Command::Drive(t) if sim.stats(i).exhausted_at_s.is_none() => (
                    Some(speed(t.v_cm_s)),
                    Some(round_to(t.omega_rad_s, ANGULAR_STEP)),
                ),
                _ => (None, None),
            };
            robots.push(RobotState {
                id: i,
                kind: Cow::Borrowed(robot.kind.name()),
                role: Cow::Borrowed(role),
                x_cm: p.x,
                y_cm: p.y,
                heading_rad: body.rotation().angle(),
                vx_cm_s: speed(v.x.into()),
                vy_cm_s: speed(v.y.into()),
                speed_cm_s: speed(v.length().into()),
                omega_rad_s: round_to(body.angvel().into(), ANGULAR_STEP),
                cmd_v_cm_s: cmd_v,
                cmd_omega_rad_s: cmd_omega,
                wheel_left_cm_s: speed(robot.drive.wheel_speed_cm_s[0].into()),
                wheel_right_cm_s: speed(robot.drive.wheel_speed_cm_s[1].into()),
                energy_used: round_to(sim.energy_used(i), ENERGY_STEP),
                target: status.map(|s| s.target),
                leader: status.and_then(|s| s.leader),
            });
            radii_cm.push(f64::from(robot.drive.limits.radius_cm));
        }
        let formations: Vec<FormationView> = (0..sim.robot_count())
            .filter_map(|i| sim.controller(i).formation_view())
            .collect();
        let position = |i: usize| Point2::new(f64::from(robots[i].x_cm), f64::from(robots[i].y_cm));
        let (mut team_errors, mut center_errors, mut radius_errors, mut angle_errors) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for view in &formations {
            if view.target < robots.len() {
                let target = position(view.target);
                center_errors.push((view.center_cm - target).norm());
                let team: Vec<Point2<f64>> = (0..robots.len())
                    .filter(|&i| robots[i].target == Some(view.target) && i != view.target)
                    .map(position)
                    .collect();
                if !team.is_empty() {
                    let mean = team
                        .iter()
                        .map(|p| p.coords)
                        .sum::<nalgebra::Vector2<f64>>()
                        / team.len() as f64;
                    team_errors.push((Point2::from(mean) - target).norm());
                }
            }
            for (slot, holder) in &view.slots {
                if let Some(h) = holder {
                    let offset = position(*h) - view.center_cm;
                    radius_errors.push((offset.norm() - view.radius_cm).abs());
                    angle_errors.push(wrap_angle(offset.y.atan2(offset.x) - slot.angle_rad).abs());
                }
            }
        }
        let hunters: Vec<f64> = robots
            .iter()
            .filter(|r| r.kind == RobotKind::Hunter.name())
            .map(|r| r.energy_used)
            .collect();
        let collisions = sim.collisions();
        let metrics = Metrics {
            time_s: sim.time_s(),
            formation_center_error_cm: mean(&team_errors),
            center_controller_error_cm: mean(&center_errors),
            radius_error_cm: mean(&radius_errors),
            angle_error_rad: mean(&angle_errors),
            hunter_energy_used_mean: mean(&hunters).unwrap_or(0.0),
            energy_used_total: robots.iter().map(|r| r.energy_used).sum(),
            collisions_robot_robot: collisions.robot_robot,
            collisions_robot_wall: collisions.robot_wall,
            captured_targets: (0..sim.robot_count())
                .filter(|&i| sim.is_captured(i))
                .count(),
            messages_sent: sim.radio().sent,
            messages_dropped: sim.radio().dropped,
        };
        Self {
            time_ns: time_ns(sim.time_s()),
            robots,
            radii_cm,
            formations,
            metrics,
            detection_radius_cm: sim.spec.file.sensing.detection_radius_cm,
            communication_range_cm: sim.spec.file.communication.range_cm,
        }
    }
}
