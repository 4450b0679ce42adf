//! Which steps hold a robot-robot impact, so the step can be split into substeps that resolve it.

use crate::physics::{ColliderRole, PhysicsScene};

/// How close two robots' surfaces must be to count as touching, cm.
const TOUCHING_GAP_CM: f32 = 0.5;

/// How fast a touching pair must move apart, right after a split step, for
/// the next step to be split too (the bounce is still being resolved), cm/s.
const SEPARATING_SPEED_CM_S: f32 = 1.0;

/// Decides, before each step, into how many equal parts it is split.
///
/// A robot-robot impact lasts a few milliseconds: the struck robot is
/// thrown off, its tyres brake it, and the striker's speed servo (time
/// constant 0.02 s) drives it after the other. At 1/60 s all of that falls
/// inside one step, where each drive force is held from before the impact
/// and the restitution constraint shares the struck robot's grip with the
/// striker: a side strike at 30 cm/s slid 54% short of its converged slide.
/// A step that holds an impact is therefore run as `parts` substeps, each
/// with its own actuation, physics and metering; any other step is one
/// part, as before. docs/physics.md gives the measured slides and cost.
#[derive(Debug, Clone, PartialEq)]
pub struct ImpactForecast {
    /// Substeps of a step that holds an impact (`physics.impact_substeps`).
    parts: usize,
    /// Closing speed at which two robots' meeting counts as an impact,
    /// cm/s (`physics.impact_speed_cm_s`).
    impact_speed_cm_s: f32,
    /// Whether the last step was split.
    split_last_step: bool,
}

impl ImpactForecast {
    /// A forecast that splits impact steps into `parts` substeps, for
    /// robots closing faster than `impact_speed_cm_s`.
    pub fn new(parts: usize, impact_speed_cm_s: f64) -> Self {
        Self {
            parts: parts.max(1),
            impact_speed_cm_s: impact_speed_cm_s as f32,
            split_last_step: false,
        }
    }

    /// How many parts the coming step of `dt_s` takes in `scene`: the
    /// world's `impact_substeps` when two robots close faster than the
    /// impact speed and would touch within the step, or, right after a
    /// split step, when two touching robots still move apart; 1 otherwise.
    pub fn parts_for_step(&mut self, scene: &PhysicsScene, dt_s: f32) -> usize {
        let split = self.parts > 1 && self.impact_due(scene, dt_s);
        self.split_last_step = split;
        if split { self.parts } else { 1 }
    }

    /// Whether any robot pair rapier tracks is meeting or bouncing apart.
    fn impact_due(&self, scene: &PhysicsScene, dt_s: f32) -> bool {
        let world = &scene.world;
        let robot = |handle| {
            world
                .colliders
                .get(handle)
                .and_then(|c| match ColliderRole::decode(c.user_data) {
                    ColliderRole::Robot(index) => Some(index),
                    _ => None,
                })
        };
        world.narrow_phase.contact_pairs().any(|pair| {
            let (Some(i), Some(j)) = (robot(pair.collider1), robot(pair.collider2)) else {
                return false;
            };
            let (a, b) = (scene.body(i), scene.body(j));
            let between = b.translation() - a.translation();
            let distance = between.length();
            if distance <= 0.0 {
                return false;
            }
            let radii =
                scene.robots[i].drive.limits.radius_cm + scene.robots[j].drive.limits.radius_cm;
            let gap_cm = distance - radii;
            // Positive when the two move apart.
            let normal_speed = (b.linvel() - a.linvel()).dot(between / distance);
            let meeting = normal_speed < -self.impact_speed_cm_s
                && gap_cm + normal_speed * dt_s < TOUCHING_GAP_CM;
            let bouncing = self.split_last_step
                && normal_speed > SEPARATING_SPEED_CM_S
                && gap_cm < TOUCHING_GAP_CM;
            meeting || bouncing
        })
    }
}
