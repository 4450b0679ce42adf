//! A controller driven from Python: it records what its robot sensed and heard at each control tick and drives the twist it was last given.

use std::sync::{Arc, Mutex};

use corral::control::{Command, Controller, DecisionContext, Twist};
use corral::sensing::Observation;

use crate::observation_layout::ObservationLayout;

/// What one agent and the environment share: the twist to drive, and the
/// observation vector of the last control tick.
#[derive(Debug, Default)]
pub struct AgentSlot {
    pub twist: Twist,
    pub observation: Vec<f32>,
}

pub type SharedSlot = Arc<Mutex<AgentSlot>>;

/// Drives the twist in its slot, from the physics step after it is set
/// (between control ticks too), and fills the slot's observation from the
/// robot's own observation and inbox at every control tick. It never
/// touches the physics.
pub struct ExternalController {
    pub slot: SharedSlot,
    pub layout: ObservationLayout,
    pub arena_cm: (f64, f64),
}

impl Controller for ExternalController {
    fn decide(&mut self, observation: &Observation, context: &mut DecisionContext<'_>) -> Command {
        let mut slot = self.slot.lock().expect("an agent slot is never poisoned");
        let mut vector = std::mem::take(&mut slot.observation);
        vector.resize(self.layout.dim(), 0.0);
        self.layout.write(
            observation,
            &context.mailbox.inbox,
            self.arena_cm,
            &mut vector,
        );
        slot.observation = vector;
        Command::Drive(slot.twist)
    }

    fn role(&self) -> &'static str {
        "python"
    }

    fn command_between_ticks(&self, _time_s: f64) -> Option<Command> {
        Some(Command::Drive(
            self.slot
                .lock()
                .expect("an agent slot is never poisoned")
                .twist,
        ))
    }
}
