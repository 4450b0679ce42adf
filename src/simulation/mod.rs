//! One run: the world, its robots and their controllers, advanced one physics step at a time.
//!
//! [`Simulation`] holds the whole run's state; each file beside this one
//! holds one concern of it: `construction.rs` builds a run from a world,
//! `step.rs` advances it by one step through its named stages (listed in
//! order in docs/architecture.md), `faults.rs` starts and ends faults,
//! `judging.rs` is the referee, the outcome and the summary, and
//! `run_threads.rs` the threads a run may use inside a step, and
//! `stage_clock.rs` names the stages and times them for the benches.

mod construction;
mod faults;
mod judging;
mod run_threads;
mod stage_clock;
mod step;

pub use stage_clock::{NoClock, Stage, StageClock, StageTimes};

use std::time::Instant;

use rand_chacha::ChaCha8Rng;

use crate::control::{Command, Controller, MapKnowledge};
use crate::error::Result;
use crate::metrics::{CollisionSummary, Outcome, RobotStats, RunSummary};
use crate::mission::{CaptureReferee, FaultSchedule, Mailbox, MissionEvent, Radio, SpatialGrid};
use crate::physics::{ImpactForecast, PhysicsScene, RobotKind};
use crate::sensing::{Observation, RobotStates, Sensor};
use crate::world::{Algorithm, CapturedTarget, WorldSpec};

use run_threads::RunThreads;

/// What the log stage of a step writes to (see [`crate::logging::RunRecorder`]).
pub trait RunLog {
    /// Called once after every step, with the simulation read-only.
    fn record(&mut self, sim: &Simulation) -> Result<()>;
}

/// A log that keeps nothing.
pub struct NoLog;

impl RunLog for NoLog {
    fn record(&mut self, _sim: &Simulation) -> Result<()> {
        Ok(())
    }
}

/// A whole run. All state is here and passed explicitly; nothing is global.
pub struct Simulation {
    /// The world being run.
    pub spec: WorldSpec,
    /// The run's seed.
    pub seed: u64,
    /// The built-in algorithm, or the world's own when a custom controller
    /// drives the hunters (see [`SimulationBuilder`](crate::SimulationBuilder)).
    pub algorithm: Algorithm,
    /// What drives the hunters, as summaries and logs name it.
    pub algorithm_name: String,
    /// Rapier's world and every robot's body and drive.
    pub scene: PhysicsScene,
    controllers: Vec<Box<dyn Controller>>,
    commands: Vec<Command>,
    mailboxes: Vec<Mailbox>,
    stats: Vec<RobotStats>,
    hunter_sensor: Sensor,
    target_sensor: Sensor,
    hunter_map: MapKnowledge,
    target_map: MapKnowledge,
    radio: Radio,
    referee: CaptureReferee,
    /// Each target's distance from its centre to the nearest wall or
    /// obstacle when it was captured, cm.
    capture_clearance_cm: Vec<Option<f64>>,
    /// Mean hunter energy (fraction of the budget) when the last target was
    /// captured.
    energy_at_capture: Option<f64>,
    /// Contact starts so far, and the fastest impact (cm/s), when the last
    /// target was captured.
    collisions_at_capture: Option<(CollisionSummary, f64)>,
    faults: FaultSchedule,
    /// Robots stopped dead by a fault: no decisions, no radio, brakes on.
    failed: Vec<bool>,
    /// Hunters whose energy ran out that have sent their last message
    /// ([`MessageBody::Leave`](crate::mission::MessageBody::Leave)).
    sent_leave: Vec<bool>,
    /// Which steps hold an impact and are split into substeps.
    impact_forecast: ImpactForecast,
    /// Robot index of each target, in target order.
    target_indices: Vec<usize>,
    /// Robots whose controllers command by time between control ticks
    /// ([`Controller::command_between_ticks`]), asked once when the run is built.
    timed_controllers: Vec<usize>,
    /// Events of the current step.
    events: Vec<MissionEvent>,
    /// The last control tick's observations, one per robot: written by the
    /// sense stage, read by decide and transmit, and kept so the next tick
    /// reuses their memory.
    observations: Vec<Observation>,
    /// Every robot's position and velocity for this tick's sensing, in the
    /// memory of the last tick's.
    robot_states: RobotStates,
    /// The run's one RNG stream: spawn, then controllers, noise and radio in a fixed order.
    rng: ChaCha8Rng,
    step_index: u64,
    steps_per_control: u64,
    collisions: CollisionSummary,
    energy_budget: f64,
    outcome: Option<(Outcome, f64)>,
    /// Hunters bucketed by position for the referee, rebuilt each step.
    referee_grid: SpatialGrid,
    /// The largest robot radius, cm: how far beyond the capture distance
    /// the referee looks for hunters (radii never change in a run).
    widest_radius_cm: f64,
    /// Where sensing and rapier's step run: this thread, or the run's own
    /// pools with feature `parallel`.
    threads: RunThreads,
}

impl Simulation {
    /// Build a run of `spec` with `seed` (the world's own seed when `None`)
    /// and `algorithm` (the world's own when `None`).
    pub fn new(spec: &WorldSpec, seed: Option<u64>, algorithm: Option<Algorithm>) -> Result<Self> {
        Self::build(spec, seed, algorithm, None, None)
    }

    /// What happened in the last step (detections, elections, captures...).
    pub fn events(&self) -> &[MissionEvent] {
        &self.events
    }

    /// Events of the last step (detections, elections, captures...).
    pub fn step_events(&self) -> &[MissionEvent] {
        &self.events
    }

    /// Simulated time, s.
    pub fn time_s(&self) -> f64 {
        self.step_index as f64 * self.spec.dt_s()
    }

    /// Physics steps taken.
    pub fn steps(&self) -> u64 {
        self.step_index
    }

    /// How and when the run ended, once it has.
    pub fn outcome(&self) -> Option<(Outcome, f64)> {
        self.outcome
    }

    /// End the run as interrupted now (a signal stopped it), unless it had
    /// already ended: its summary and log then say so, with the time.
    pub fn interrupt(&mut self) {
        if self.outcome.is_none() {
            self.outcome = Some((Outcome::Interrupted, self.time_s()));
        }
    }

    /// Robots in the run (hunters, then targets).
    pub fn robot_count(&self) -> usize {
        self.scene.robots.len()
    }

    /// Robot `index`'s distance, top speed and last position.
    pub fn stats(&self, index: usize) -> &RobotStats {
        &self.stats[index]
    }

    /// The command robot `index` is driving.
    pub fn command(&self, index: usize) -> Command {
        self.commands[index]
    }

    /// Energy robot `index` has drawn from its battery (net of what
    /// regenerative braking returned), J.
    pub fn energy_drawn_j(&self, index: usize) -> f64 {
        self.stats[index].energy_drawn * crate::physics::units::JOULES_PER_INTERNAL_ENERGY
    }

    /// Energy robot `index` has used, fraction of its budget.
    pub fn energy_used(&self, index: usize) -> f64 {
        self.stats[index].energy_drawn / self.energy_budget
    }

    /// Contact starts so far, by what touched what.
    pub fn collisions(&self) -> CollisionSummary {
        self.collisions
    }

    /// True when robot `index` was stopped by a fault.
    pub fn is_failed(&self, index: usize) -> bool {
        self.failed[index]
    }

    /// True when robot `index` has spent its energy budget.
    pub fn is_exhausted(&self, index: usize) -> bool {
        self.stats[index].exhausted_at_s.is_some()
    }

    /// True when robot `index` takes no part in the hunt any more: stopped
    /// by a fault or out of energy. It decides nothing, its radio is
    /// silent, it leads no team and no fault on a role picks it; its body
    /// still blocks like any other.
    pub fn is_out_of_hunt(&self, index: usize) -> bool {
        self.is_failed(index) || self.is_exhausted(index)
    }

    /// Robot `index`'s role for logs and summaries: a target is `target`
    /// (or `captured target`) whatever its policy; a hunter's role is its
    /// controller's (`patrolling`, `leader`, `follower`, ...), or `failed`
    /// or `exhausted` once it is out of the hunt.
    pub fn role(&self, index: usize) -> &'static str {
        match self.scene.robots[index].kind {
            RobotKind::Target if self.is_captured(index) => "captured target",
            RobotKind::Target => "target",
            RobotKind::Hunter if self.failed[index] => "failed",
            RobotKind::Hunter if self.is_exhausted(index) => "exhausted",
            RobotKind::Hunter => self.controllers[index].role(),
        }
    }

    /// True when robot `index` is a target that has been captured.
    pub fn is_captured(&self, index: usize) -> bool {
        // Targets are indexed in ascending order (after the hunters).
        self.target_indices
            .binary_search(&index)
            .is_ok_and(|k| self.referee.captured_at_s[k].is_some())
    }

    /// True when robot `index` is a captured target that the world makes
    /// stop (`capture.captured_target = "stops"`).
    fn is_stopped_by_capture(&self, index: usize) -> bool {
        self.spec.file.capture.captured_target == CapturedTarget::Stops && self.is_captured(index)
    }

    /// Robot `index`'s controller.
    pub fn controller(&self, index: usize) -> &dyn Controller {
        self.controllers[index].as_ref()
    }

    /// The sensor robots of `kind` observe with: its reach, noise,
    /// occlusion and proximity ring, as the world sets them.
    pub fn sensor(&self, kind: RobotKind) -> &Sensor {
        match kind {
            RobotKind::Hunter => &self.hunter_sensor,
            RobotKind::Target => &self.target_sensor,
        }
    }

    /// The radio and its counts.
    pub fn radio(&self) -> &Radio {
        &self.radio
    }

    /// The hunter currently leading the hunt for target `index` (lowest index if several).
    pub fn leader_of(&self, target: usize) -> Option<usize> {
        (0..self.controllers.len()).find(|&i| {
            !self.is_out_of_hunt(i)
                && self.controllers[i]
                    .hunt_status()
                    .is_some_and(|status| status.target == target && status.leader.is_none())
        })
    }

    /// Step until the run ends or `duration_s` of simulated time has passed.
    pub fn run_for(&mut self, duration_s: f64) -> Option<Outcome> {
        let end_step =
            ((duration_s / self.spec.dt_s()).round() as u64).saturating_add(self.step_index);
        while self.step_index < end_step {
            if let Some(outcome) = self.step() {
                return Some(outcome);
            }
        }
        None
    }

    /// Run to the end (outcome or the world's time limit, or `duration_s` if
    /// given) and summarise, timing the wall clock.
    pub fn run_to_end(&mut self, duration_s: Option<f64>) -> RunSummary {
        let started = Instant::now();
        let duration = duration_s.unwrap_or(self.spec.file.timing.max_time_s);
        self.run_for(duration);
        self.summary(started.elapsed().as_secs_f64())
    }
}
