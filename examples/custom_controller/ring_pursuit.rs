//! A simple encirclement strategy of your own: pure pursuit to evenly
//! spaced points on a ring around the target, without any radio.
//!
//! Each hunter that sees a target drives to the ring point (one of
//! `slots` evenly spaced around the target at `ring_radius_cm`) nearest its
//! own bearing from the target, leading the target by its velocity; a
//! hunter that has lost sight of the target for a while patrols like the
//! built-in hunters do.

use corral::ControllerSetup;
use corral::control::tracking::{follow_velocity, pursuit_velocity};
use corral::control::{Command, Controller, DecisionContext, Patrol};
use corral::sensing::Observation;
use nalgebra::{Point2, Vector2};

/// How long a hunter keeps heading for a target it no longer sees.
const MEMORY_S: f64 = 3.0;

pub struct RingPursuit {
    slots: usize,
    ring_radius_cm: f64,
    search: Patrol,
    /// The target last seen: position, velocity, when.
    last_seen: Option<(Point2<f64>, Vector2<f64>, f64)>,
}

impl RingPursuit {
    /// One per hunter, from the world's formation radius and patrol speed.
    pub fn new(setup: &ControllerSetup<'_>) -> Self {
        let formation = &setup.spec.file.formation;
        Self {
            slots: formation.min_hunters_center.max(3),
            ring_radius_cm: formation.radius_cm,
            search: Patrol::spreading_out(0.6 * setup.map.max_speed_cm_s),
            last_seen: None,
        }
    }
}

impl Controller for RingPursuit {
    fn role(&self) -> &'static str {
        if self.last_seen.is_some() {
            "follower"
        } else {
            "patrolling"
        }
    }

    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let me = observation.position_cm();
        if let Some(target) = observation.targets.iter().min_by(|a, b| {
            (a.position_cm - me)
                .norm()
                .total_cmp(&(b.position_cm - me).norm())
        }) {
            self.last_seen = Some((target.position_cm, target.velocity_cm_s, observation.time_s));
        }
        let Some((target, velocity, seen_s)) = self.last_seen else {
            return self.search.decide(observation, context);
        };
        let age_s = observation.time_s - seen_s;
        if age_s > MEMORY_S {
            self.last_seen = None;
            return self.search.decide(observation, context);
        }
        let predicted = target + velocity * age_s;
        let bearing = (me - predicted).y.atan2((me - predicted).x);
        let step = std::f64::consts::TAU / self.slots as f64;
        let slot = (bearing / step).round() * step;
        let goal = predicted + Vector2::new(slot.cos(), slot.sin()) * self.ring_radius_cm;
        let wanted = pursuit_velocity(
            &observation.pose_in_world,
            goal,
            velocity,
            context.map.max_speed_cm_s,
        );
        Command::Drive(follow_velocity(
            &observation.pose_in_world,
            wanted,
            context.map,
        ))
    }
}
