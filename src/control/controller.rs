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
    pub rng: &'a mut ChaCha8Rng,
    pub map: &'a MapKnowledge,
    pub mailbox: &'a mut Mailbox,
    /// Notable moments, for the event log.
    pub events: &'a mut Vec<MissionEvent>,
}

/// Prior knowledge every robot has: the platform's size (the paper's hunters
/// know the platform has borders) and its own body.
#[derive(Debug, Clone)]
pub struct MapKnowledge {
    pub width_cm: f64,
    pub height_cm: f64,
    pub robot_radius_cm: f64,
    pub max_speed_cm_s: f64,
    pub max_omega_rad_s: f64,
    /// Walls and obstacles, for virtual-slot checks.
    pub static_map: Arc<StaticMap>,
}

/// Which hunt a hunter is part of: its target and, for followers, its leader.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HuntStatus {
    pub target: usize,
    /// `None` when the hunter is the leader itself.
    pub leader: Option<usize>,
}

/// Maps one robot's observation to a drive command once per control period.
pub trait Controller: Send {
    fn name(&self) -> &'static str;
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
