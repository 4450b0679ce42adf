//! A snapshot of one logged instant, taken read-only from the simulation.

use nalgebra::Point2;

use crate::control::tracking::wrap_angle;
use crate::control::{Command, FormationView};
use crate::logging::corral_messages::{Kind, Metrics, RobotState, RobotStates, Role};
use crate::physics::RobotKind;
use crate::simulation::Simulation;

/// Everything one logged frame shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulated time, ns (the log's clock).
    pub time_ns: u64,
    /// Every robot's state.
    pub states: RobotStates,
    /// Every robot's body radius, cm.
    pub radii_cm: Vec<f64>,
    /// Every formation, one per leader.
    pub formations: Vec<FormationView>,
    /// Run-wide measures.
    pub metrics: Metrics,
    /// The hunters' detection radius r, cm.
    pub detection_radius_cm: f64,
    /// The radio range R, cm.
    pub communication_range_cm: f64,
    /// The arena's width and height, cm.
    pub arena_cm: (f64, f64),
}

/// Simulation time in integer nanoseconds, the log's one clock.
pub fn time_ns(time_s: f64) -> u64 {
    (time_s * 1e9).round() as u64
}

/// `value` rounded to a multiple of 2^-`bits`. Binary steps leave the low
/// bytes of the number zero, which compression then all but removes; a
/// decimal step would not.
pub fn quantize(value: f64, bits: i32) -> f64 {
    let scale = 2f64.powi(bits);
    (value * scale).round() / scale
}

/// Plotted speeds (cm/s, rad/s) are kept to 2^-10 (about 0.001).
pub const PLOT_BITS: i32 = 10;
/// Energy (a fraction of the budget) is kept to 2^-24 (about 6e-8).
pub const ENERGY_BITS: i32 = 24;
/// Energy in joules is kept to 2^-30 J (about 1 nJ), whatever the budget:
/// the fraction alone resolved 2^-24 of a 1e6 J budget, 60 mJ.
pub const ENERGY_J_BITS: i32 = 30;

fn plotted(value: f32) -> f32 {
    quantize(f64::from(value), PLOT_BITS) as f32
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

impl Frame {
    /// A snapshot of `sim` now.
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
            let (cmd_v, cmd_omega) = match command {
                Command::Drive(t) if sim.stats(i).exhausted_at_s.is_none() => (
                    Some(plotted(t.v_cm_s as f32)),
                    Some(plotted(t.omega_rad_s as f32)),
                ),
                _ => (None, None),
            };
            robots.push(RobotState {
                id: i as u32,
                kind: match robot.kind {
                    RobotKind::Hunter => Kind::Hunter,
                    RobotKind::Target => Kind::Target,
                },
                role: Role::from_name(sim.role(i)),
                x_cm: p.x,
                y_cm: p.y,
                heading_rad: body.rotation().angle(),
                speed_cm_s: plotted(v.length()),
                omega_rad_s: plotted(body.angvel()),
                cmd_v_cm_s: cmd_v,
                cmd_omega_rad_s: cmd_omega,
                wheel_left_cm_s: plotted(robot.drive.wheel_speed_cm_s[0]),
                wheel_right_cm_s: plotted(robot.drive.wheel_speed_cm_s[1]),
                energy_used: quantize(sim.energy_used(i), ENERGY_BITS),
                energy_drawn_j: quantize(sim.energy_drawn_j(i), ENERGY_J_BITS),
                target: status.map(|s| s.target as u32),
                leader: status.and_then(|s| s.leader.map(|l| l as u32)),
            });
            radii_cm.push(f64::from(robot.drive.limits.radius_cm));
        }
        // One formation per target: a stopped leader's team is gone, and
        // of two leaders of one target the lower index is shown.
        let mut formations: Vec<FormationView> = Vec::new();
        for i in (0..sim.robot_count()).filter(|&i| !sim.is_out_of_hunt(i)) {
            if let Some(view) = sim.controller(i).formation_view()
                && formations.iter().all(|shown| shown.target != view.target)
            {
                formations.push(view);
            }
        }
        let position = |i: usize| Point2::new(f64::from(robots[i].x_cm), f64::from(robots[i].y_cm));
        let (mut team_errors, mut center_errors, mut radius_errors, mut angle_errors) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        // Each team's position sum, in one pass over the robots (index
        // order, as a per-team loop would add them).
        let mut teams = vec![(nalgebra::Vector2::<f64>::zeros(), 0usize); robots.len()];
        for (i, robot) in robots.iter().enumerate() {
            if let Some(target) = robot.target.map(|t| t as usize)
                && target < robots.len()
                && target != i
            {
                teams[target].0 += position(i).coords;
                teams[target].1 += 1;
            }
        }
        for view in &formations {
            if view.target < robots.len() {
                let target = position(view.target);
                center_errors.push((view.center_cm - target).norm());
                let (sum, count) = teams[view.target];
                if count > 0 {
                    let mean = sum / count as f64;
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
            .filter(|r| r.kind == Kind::Hunter)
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
            hunter_energy_used_max: hunters.iter().copied().fold(0.0, f64::max),
            energy_used_total: robots.iter().map(|r| r.energy_used).sum(),
            collisions_robot_robot: collisions.robot_robot,
            collisions_robot_wall: collisions.robot_wall,
            collisions_robot_obstacle: collisions.robot_obstacle,
            captured_targets: (0..sim.robot_count())
                .filter(|&i| sim.is_captured(i))
                .count() as u32,
            messages_sent: sim.radio().sent,
            messages_dropped: sim.radio().dropped,
        };
        Self {
            time_ns: time_ns(sim.time_s()),
            states: RobotStates {
                time_s: sim.time_s(),
                robots,
            },
            radii_cm,
            formations,
            metrics,
            detection_radius_cm: sim.spec.file.sensing.detection_radius_cm,
            communication_range_cm: sim.spec.file.communication.range_cm,
            arena_cm: (sim.spec.file.arena.width_cm, sim.spec.file.arena.height_cm),
        }
    }
}
