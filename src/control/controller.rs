//! The controller trait: observation in, command out; controllers never touch rapier.

use std::sync::Arc;

use rand_chacha::ChaCha8Rng;

use crate::control::formation_view::FormationView;
use crate::control::twist::Command;
use crate::mission::{Mailbox, MissionEvent, StaticMap};
use crate::sensing::Observation;

/// What a controller may use besides its observation: the run's single RNG
/// stream, what it knows of the map, and its radio.
pub struct DecisionContext<'a> {
    /// The run's single RNG stream: draw from it, never from a generator of your own.
    pub rng: &'a mut ChaCha8Rng,
    /// What every robot knows of the arena and of its own body.
    pub map: &'a MapKnowledge,
    /// This robot's radio: messages heard since the last tick, and messages to send.
    pub mailbox: &'a mut Mailbox,
    /// Notable moments, for the event log.
    pub events: &'a mut Vec<MissionEvent>,
}

/// Prior knowledge every robot has: the platform's size (the paper's hunters
/// know the platform has borders) and its own body.
#[derive(Debug, Clone)]
pub struct MapKnowledge {
    /// Platform width, cm.
    pub width_cm: f64,
    /// Platform height, cm.
    pub height_cm: f64,
    /// This robot's body radius, cm.
    pub robot_radius_cm: f64,
    /// This robot's top ground speed (its wheel-speed limit), cm/s.
    pub max_speed_cm_s: f64,
    /// This robot's top turn rate (both wheels at the limit, opposite ways), rad/s.
    pub max_omega_rad_s: f64,
    /// Walls and obstacles, for virtual-slot checks.
    pub static_map: Arc<StaticMap>,
}

/// Which hunt a hunter is part of: its target and, for followers, its leader.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HuntStatus {
    /// The target the hunt is after (robot index).
    pub target: usize,
    /// `None` when the hunter is the leader itself.
    pub leader: Option<usize>,
}

/// Maps one robot's observation to a drive command once per control period.
pub trait Controller: Send {
    /// The command for the next control period, from this tick's observation.
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command;
    /// Role and phase, for logs and summaries ("patrolling", "leader", ...).
    fn role(&self) -> &'static str {
        "driving"
    }
    /// The hunt this robot takes part in, if any.
    fn hunt_status(&self) -> Option<HuntStatus> {
        None
    }
    /// A leader's formation (center, slots, holders), for logs.
    fn formation_view(&self) -> Option<FormationView> {
        None
    }
    /// A command that depends on time alone, asked for at every physics
    /// step between control ticks (a script's segment ends when it says,
    /// not at the next tick). `None`, the default: the command decided at
    /// the last control tick holds until the next.
    fn command_between_ticks(&self, _time_s: f64) -> Option<Command> {
        None
    }
}
