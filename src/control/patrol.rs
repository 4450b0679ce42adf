//! The paper's patrol action: a random walk inside the arena that spreads hunters apart.

use rand::Rng;
use rand_distr::{Distribution, Normal};

use crate::control::controller::{Controller, DecisionContext};
use crate::control::tracking::{steer_to_heading, wrap_angle};
use crate::control::twist::Command;
use crate::physics::RobotKind;
use crate::sensing::Observation;

/// Random walk: hold a heading for a random while, then turn by a random
/// angle. Walls are avoided by turning away from the nearest wall point; when
/// `avoid_hunters` is set, a robot that meets another hunter turns away from
/// it instead of keeping its course (the paper's 3.1: to widen the search).
#[derive(Debug, Clone)]
pub struct Patrol {
    /// Walking speed, cm/s.
    pub speed_cm_s: f64,
    /// Turn away from other hunters met on the way (the paper's spreading out).
    pub avoid_hunters: bool,
    heading_rad: Option<f64>,
    next_turn_s: f64,
}

/// Distance at which a wall ahead makes the robot turn away, in body radii.
const WALL_MARGIN_RADII: f64 = 3.0;

impl Patrol {
    /// The paper's hunter patrol: a walk at `speed_cm_s` that turns away
    /// from other hunters, so the team spreads over the arena.
    pub fn spreading_out(speed_cm_s: f64) -> Self {
        Self::walk(speed_cm_s, true)
    }

    /// A walk at `speed_cm_s` that ignores other robots (a wandering target).
    pub fn wandering(speed_cm_s: f64) -> Self {
        Self::walk(speed_cm_s, false)
    }

    fn walk(speed_cm_s: f64, avoid_hunters: bool) -> Self {
        Self {
            speed_cm_s,
            avoid_hunters,
            heading_rad: None,
            next_turn_s: 0.0,
        }
    }

    /// The patrol heading for this tick (updates the walk's state).
    pub fn wanted_heading(
        &mut self,
        observation: &Observation,
        context: &mut DecisionContext<'_>,
    ) -> f64 {
        let position = observation.position_cm();
        let now = observation.time_s;
        let mut heading = *self
            .heading_rad
            .get_or_insert(observation.pose_in_world.heading_rad);
        if now >= self.next_turn_s {
            let turn = Normal::new(0.0, 1.0).expect("constant").sample(context.rng);
            heading = wrap_angle(heading + turn);
            self.next_turn_s = now + context.rng.random_range(1.0..4.0);
        }
        if self.avoid_hunters {
            let nearest = observation
                .hunters
                .iter()
                .filter(|h| h.kind == RobotKind::Hunter)
                .min_by(|a, b| {
                    (a.position_cm - position)
                        .norm_squared()
                        .total_cmp(&(b.position_cm - position).norm_squared())
                });
            if let Some(other) = nearest {
                let away = position - other.position_cm;
                if away.norm() > 1e-9 {
                    let away_heading = crate::math::atan2(away.y, away.x);
                    // Only turn if currently heading towards the other hunter.
                    if wrap_angle(away_heading - heading).abs() > std::f64::consts::FRAC_PI_2 {
                        heading = away_heading;
                    }
                }
            }
        }
        if let Some((wall_point, distance)) = observation.nearest_surface()
            && distance < WALL_MARGIN_RADII * context.map.robot_radius_cm
        {
            let away = position - wall_point;
            let away_heading = crate::math::atan2(away.y, away.x);
            if wrap_angle(away_heading - heading).abs() > std::f64::consts::FRAC_PI_2 * 0.9 {
                // Reflect off the wall: keep the tangential part, flip the normal part.
                let incoming =
                    nalgebra::Vector2::new(crate::math::cos(heading), crate::math::sin(heading));
                let normal = away / away.norm().max(1e-9);
                let reflected = incoming - normal * 2.0 * incoming.dot(&normal);
                heading = crate::math::atan2(reflected.y, reflected.x);
            }
        }
        self.heading_rad = Some(heading);
        heading
    }
}

impl Controller for Patrol {
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let heading = self.wanted_heading(observation, context);
        Command::Drive(steer_to_heading(
            &observation.pose_in_world,
            heading,
            self.speed_cm_s,
            context.map,
        ))
    }

    fn role(&self) -> &'static str {
        "patrolling"
    }
}
