//! The paper's escape policy (`paper_escape`): flee sensed hunters, keep off walls, head for the widest angular gap between hunters.

use nalgebra::Vector2;

use crate::control::controller::{Controller, DecisionContext};
use crate::control::patrol::Patrol;
use crate::control::tracking::follow_velocity;
use crate::control::twist::Command;
use crate::sensing::Observation;

/// Flees at up to V_T. With no hunter in sight it wanders at a stroll. An
/// allied target also keeps close to the other targets it senses.
#[derive(Debug, Clone)]
pub struct Escape {
    /// Top speed the target flees at, cm/s.
    pub max_speed_cm_s: f64,
    /// Targets flee together (the paper's alliance) instead of each alone.
    pub alliance: bool,
    wander: Patrol,
}

/// Fraction of V_T used while no hunter is in sight.
const STROLL_FRACTION: f64 = 0.5;
/// Walls closer than this many body radii push the target away.
const WALL_RANGE_RADII: f64 = 4.0;

impl Escape {
    /// A target fleeing at up to `max_speed_cm_s`, together with the other targets when `alliance` is set.
    pub fn new(max_speed_cm_s: f64, alliance: bool) -> Self {
        Self {
            max_speed_cm_s,
            alliance,
            wander: Patrol::wandering(STROLL_FRACTION * max_speed_cm_s),
        }
    }

    /// Direction of the bisector of the widest angular gap between the hunters it senses.
    fn widest_gap(observation: &Observation) -> Option<(Vector2<f64>, f64)> {
        let me = observation.position_cm();
        let mut angles: Vec<f64> = observation
            .hunters
            .iter()
            .map(|h| {
                let d = h.position_cm - me;
                crate::math::atan2(d.y, d.x)
            })
            .collect();
        if angles.is_empty() {
            return None;
        }
        angles.sort_by(f64::total_cmp);
        let mut best = (0.0, 0.0);
        for k in 0..angles.len() {
            let from = angles[k];
            let to = if k + 1 < angles.len() {
                angles[k + 1]
            } else {
                angles[0] + std::f64::consts::TAU
            };
            let width = to - from;
            if width > best.0 {
                best = (width, from + 0.5 * width);
            }
        }
        Some((Vector2::new(best.1.cos(), best.1.sin()), best.0))
    }
}

impl Controller for Escape {
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let me = observation.position_cm();
        let radius = context.map.robot_radius_cm;
        if observation.hunters.is_empty() {
            if self.alliance
                && let Some(ally) = observation.targets.first()
            {
                let to_ally = ally.position_cm - me;
                if to_ally.norm() > 6.0 * radius {
                    return Command::Drive(follow_velocity(
                        &observation.pose_in_world,
                        to_ally.normalize() * self.wander.speed_cm_s,
                        context.map,
                    ));
                }
            }
            return self.wander.decide(observation, context);
        }
        let mut flee = Vector2::zeros();
        for hunter in &observation.hunters {
            let away = me - hunter.position_cm;
            let d = away.norm().max(1.0);
            flee += away / (d * d);
        }
        let flee = if flee.norm() > 1e-12 {
            flee.normalize()
        } else {
            Vector2::zeros()
        };
        let (gap_direction, gap_width) = Self::widest_gap(observation).expect("hunters sensed");
        let mut walls = Vector2::zeros();
        for surface in &observation.surfaces {
            let away = me - surface.closest_point_cm;
            let d = away.norm().max(0.5);
            if d < WALL_RANGE_RADII * radius {
                walls += away / d * (WALL_RANGE_RADII * radius / d - 1.0);
            }
        }
        // The gap matters more the narrower the ring around the target is.
        let gap_weight = if gap_width < std::f64::consts::PI {
            1.5
        } else {
            0.5
        };
        let mut direction = flee + gap_direction * gap_weight + walls;
        if self.alliance
            && let Some(ally) = observation.targets.first()
        {
            let to_ally = ally.position_cm - me;
            if to_ally.norm() > 4.0 * radius {
                direction += to_ally.normalize() * 0.5;
            }
        }
        if direction.norm() < 1e-9 {
            direction = gap_direction;
        }
        Command::Drive(follow_velocity(
            &observation.pose_in_world,
            direction.normalize() * self.max_speed_cm_s,
            context.map,
        ))
    }

    fn role(&self) -> &'static str {
        "target"
    }
}
