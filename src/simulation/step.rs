//! One physics step of a run as its stages in order: faults, deliver, sense, decide, transmit, timed commands, split, actuate, physics, measure (once per part of a split step), referee, judge, log.

use nalgebra::Point2;
use rand::Rng;

use super::stage_clock::{NoClock, Stage, StageClock};
use super::{NoLog, RunLog, Simulation};
use crate::control::{Command, DecisionContext};
use crate::error::Result;
use crate::metrics::Outcome;
use crate::mission::{EventKind, Message, MessageBody, MissionEvent};
use crate::physics::{CollisionCounts, ContactParty, RobotKind};
use crate::sensing::{Observation, line_is_clear};

/// Room for sensed hunters, targets and surfaces each robot's observation is
/// made with at the first control tick. A hunter in a formation of the
/// 10,000-hunter hunt senses up to 14 hunters; lists that outgrow this still
/// grow, only elsewhere in memory. Made this way, in robot order, sensing
/// and the decisions took 8.3-8.5% and 10.3-10.6% of two late-hunt
/// profiles, against 10.0% and 11.2-11.3% with lists grown as needed, for
/// about 10 MB more at 10,000 hunters.
const OBSERVATION_ROOM: (usize, usize, usize) = (16, 4, 4);

impl Simulation {
    /// One physics step without a log. Returns the outcome once the run has ended.
    pub fn step(&mut self) -> Option<Outcome> {
        self.step_with(&mut NoLog)
            .expect("a step without a log cannot fail")
    }

    /// One physics step, stage by stage (docs/architecture.md lists them
    /// with their files). The radio, sensing, decisions and the referee run
    /// at control ticks only; the rest every step. Returns the outcome once
    /// the run has ended; errors come only from the log.
    pub fn step_with(&mut self, log: &mut dyn RunLog) -> Result<Option<Outcome>> {
        self.step_timed(log, &mut NoClock)
    }

    /// [`Simulation::step_with`], telling `clock` as each stage ends (the
    /// per-stage benches time stages this way). The clock only watches: a
    /// step gives the same results with any clock.
    pub fn step_timed(
        &mut self,
        log: &mut dyn RunLog,
        clock: &mut impl StageClock,
    ) -> Result<Option<Outcome>> {
        if let Some((outcome, _)) = self.outcome {
            return Ok(Some(outcome));
        }
        self.events.clear();
        let time_s = self.time_s();
        let control_tick = self.step_index.is_multiple_of(self.steps_per_control);
        self.apply_faults(time_s);
        clock.lap(Stage::Faults);
        if control_tick {
            self.deliver(time_s);
            clock.lap(Stage::Deliver);
            self.sense(time_s);
            clock.lap(Stage::Sense);
            self.decide();
            clock.lap(Stage::Decide);
            self.transmit(time_s);
            clock.lap(Stage::Transmit);
        }
        self.take_timed_commands(time_s);
        clock.lap(Stage::TimedCommands);
        let parts = self.split_for_impacts();
        clock.lap(Stage::Split);
        let time_after_s = self.step_end_s();
        for part in 0..parts {
            self.actuate();
            clock.lap(Stage::Actuate);
            self.advance_physics(part, parts, time_after_s);
            clock.lap(Stage::Physics);
            self.measure(time_after_s);
            clock.lap(Stage::Measure);
        }
        if control_tick {
            self.referee(time_after_s);
            clock.lap(Stage::Referee);
        }
        self.outcome = self.judge(time_after_s);
        clock.lap(Stage::Judge);
        log.record(self)?;
        clock.lap(Stage::Log);
        Ok(self.outcome.map(|(outcome, _)| outcome))
    }

    /// Deliver: reads the radio's messages in flight; writes the inboxes of
    /// those due by `time_s`. The radio of a robot out of the hunt (failed
    /// or exhausted) is silent: its inbox and outbox are emptied here, the
    /// one place that handles them, but for the one [`MessageBody::Leave`]
    /// a hunter whose energy ran out since the last tick sends as it stops.
    fn deliver(&mut self, time_s: f64) {
        self.radio.deliver(time_s, &mut self.mailboxes);
        for i in 0..self.mailboxes.len() {
            if self.is_out_of_hunt(i) {
                self.mailboxes[i].inbox.clear();
                self.mailboxes[i].outbox.clear();
                if self.stats[i].exhausted_at_s.is_some()
                    && self.scene.robots[i].kind == RobotKind::Hunter
                    && !self.sent_leave[i]
                {
                    self.sent_leave[i] = true;
                    self.mailboxes[i].outbox.push(Message {
                        from: i,
                        to: None,
                        sent_s: time_s,
                        body: MessageBody::Leave,
                        sender_position_cm: Point2::origin(),
                    });
                }
            }
        }
    }

    /// Sense: reads the physics scene (read-only, the same for every robot),
    /// the sensors, the sensor-miss faults and which targets are captured;
    /// writes `observations`, one per robot, and draws noise and misses
    /// from the run's RNG.
    fn sense(&mut self, time_s: f64) {
        // Last tick's observations lend their lists' memory to this tick's.
        let mut observations = std::mem::take(&mut self.observations);
        observations.resize_with(self.scene.robots.len(), || {
            let (hunters, targets, surfaces) = OBSERVATION_ROOM;
            Observation::with_room(0, hunters, targets, surfaces)
        });
        self.robot_states.refresh(&self.scene);
        self.perceive(time_s, &mut observations);
        self.add_noise_and_misses(time_s, &mut observations);
        self.mark_captured_targets(&mut observations);
        self.observations = observations;
    }

    /// Sense, the geometry: every robot's shape queries against the scene,
    /// on the run's threads; nothing random is drawn here.
    fn perceive(&self, time_s: f64, observations: &mut [Observation]) {
        let (scene, states) = (&self.scene, &self.robot_states);
        let (hunter_sensor, target_sensor) = (&self.hunter_sensor, &self.target_sensor);
        self.threads
            .for_each_indexed(observations, |i, observation| {
                let sensor = match scene.robots[i].kind {
                    RobotKind::Hunter => hunter_sensor,
                    RobotKind::Target => target_sensor,
                };
                sensor.perceive_into(scene, states, i, time_s, observation);
            });
    }

    /// Sense, the randomness: position noise, then (under a sensor-miss
    /// fault) hunters' missed targets, drawn robot by robot in index order,
    /// so the RNG stream is the same on any number of threads.
    fn add_noise_and_misses(&mut self, time_s: f64, observations: &mut [Observation]) {
        let miss = self.faults.sensor_miss(time_s);
        for observation in observations {
            let sensor = match observation.kind {
                RobotKind::Hunter => &self.hunter_sensor,
                RobotKind::Target => &self.target_sensor,
            };
            sensor.add_noise(observation, &mut self.rng);
            if miss > 0.0 && observation.kind == RobotKind::Hunter {
                let rng = &mut self.rng;
                observation.targets.retain(|_| !rng.random_bool(miss));
            }
        }
    }

    /// Sense, the referee's word: a captured target shows it to the hunters
    /// that see it.
    fn mark_captured_targets(&self, observations: &mut [Observation]) {
        for observation in observations {
            for target in &mut observation.targets {
                target.declared_captured = self.is_captured(target.index);
            }
        }
    }

    /// The command robot `index` takes whatever its controller would say:
    /// coasting once its energy is spent, stopped when failed or when the
    /// world stops captured targets (the paper's Step 9). `None` when its
    /// controller decides.
    fn imposed_command(&self, index: usize) -> Option<Command> {
        if self.stats[index].exhausted_at_s.is_some() {
            Some(Command::Coast)
        } else if self.failed[index] || self.is_stopped_by_capture(index) {
            Some(Command::STOP)
        } else {
            None
        }
    }

    /// Decide: reads `observations`, the maps and the inboxes; writes every
    /// robot's command, its outbox and events, in index order (controllers
    /// share the run's one RNG stream).
    fn decide(&mut self) {
        for (i, observation) in self.observations.iter().enumerate() {
            self.commands[i] = match self.imposed_command(i) {
                Some(command) => command,
                None => {
                    let map = match observation.kind {
                        RobotKind::Hunter => &self.hunter_map,
                        RobotKind::Target => &self.target_map,
                    };
                    let mut context = DecisionContext {
                        rng: &mut self.rng,
                        map,
                        mailbox: &mut self.mailboxes[i],
                        events: &mut self.events,
                    };
                    self.controllers[i].decide(observation, &mut context)
                }
            };
        }
    }

    /// Transmit: reads the outboxes and where each sender is now (its
    /// observation); puts their messages on the air to the hunters that
    /// have a radio (those still in the hunt), under the radio faults in force, drawing losses from
    /// the run's RNG.
    fn transmit(&mut self, time_s: f64) {
        let positions: Vec<Point2<f64>> = self
            .observations
            .iter()
            .map(Observation::position_cm)
            .collect();
        let radios: Vec<bool> = (0..self.observations.len())
            .map(|i| self.observations[i].kind == RobotKind::Hunter && !self.is_out_of_hunt(i))
            .collect();
        let scene = &self.scene;
        let bodies_block = self.spec.file.communication.bodies_block_radio;
        self.radio.transmit(
            &mut self.mailboxes,
            &positions,
            &radios,
            &mut self.rng,
            &mut self.events,
            &self.faults.radio(time_s),
            |from, to| !bodies_block || line_is_clear(scene, from, to),
        );
    }

    /// Timed commands: between control ticks, robots whose controllers
    /// command by time alone (scripts) take this step's command; writes
    /// their commands.
    fn take_timed_commands(&mut self, time_s: f64) {
        for &i in &self.timed_controllers {
            if self.imposed_command(i).is_some() {
                continue;
            }
            if let Some(command) = self.controllers[i].command_between_ticks(time_s) {
                self.commands[i] = command;
            }
        }
    }

    /// Split: reads the bodies rapier tracks in pairs; writes how many
    /// equal parts this step is run in (more than one when two robots meet
    /// or bounce apart in it, an impact:
    /// [`ImpactForecast`](crate::physics::ImpactForecast); 1 otherwise) and
    /// the scene's step length, one part's.
    fn split_for_impacts(&mut self) -> usize {
        let dt = self.spec.dt_s();
        let parts = self.impact_forecast.parts_for_step(&self.scene, dt as f32);
        self.scene
            .set_part_dt(if parts == 1 { dt } else { dt / parts as f64 } as f32);
        parts
    }

    /// Actuate: reads the commands; the drive turns each into bounded wheel
    /// impulses on its body (none for a robot whose energy is spent), over
    /// one part of the step.
    fn actuate(&mut self) {
        let (stats, commands) = (&self.stats, &self.commands);
        self.scene.actuate_all(|i| {
            if stats[i].exhausted_at_s.is_some() {
                None
            } else {
                commands[i].twist()
            }
        });
    }

    /// When the step being taken ends, s: what its contacts, measures and
    /// judgements are stamped with, whatever its parts.
    fn step_end_s(&self) -> f64 {
        (self.step_index + 1) as f64 * self.spec.dt_s()
    }

    /// Physics: advances rapier's world by part `part` of the step's
    /// `parts` (on the run's physics thread), the clock with the last part,
    /// then adds the contacts that started to the run's counts. A contact
    /// that starts in any part is stamped `time_after_s`, the step's end,
    /// as the log records it.
    fn advance_physics(&mut self, part: usize, parts: usize, time_after_s: f64) {
        if part + 1 == parts {
            self.step_index += 1;
        }
        let scene = &mut self.scene;
        // The first part starts the step's list of changes afresh.
        let counted = if part == 0 {
            0
        } else {
            scene.contact_changes().started.len()
        };
        let contacts = self
            .threads
            .physics(|| scene.step_physics(time_after_s, part == 0));
        self.count_collisions(contacts, counted);
    }

    /// Physics, the counts: adds the last part's contact starts (those of
    /// the step's changes from `from`) to the run's counts, robot pairs
    /// split by the robots' kinds.
    fn count_collisions(&mut self, contacts: CollisionCounts, from: usize) {
        let c = &mut self.collisions;
        c.robot_robot += contacts.robot_robot;
        c.robot_wall += contacts.robot_wall;
        c.robot_obstacle += contacts.robot_obstacle;
        for (_, record) in &self.scene.contact_changes().started[from..] {
            if let ContactParty::Robot(j) = record.other {
                let kinds = (
                    self.scene.robots[record.robot].kind,
                    self.scene.robots[j].kind,
                );
                match kinds {
                    (RobotKind::Hunter, RobotKind::Hunter) => c.hunter_hunter += 1,
                    (RobotKind::Target, RobotKind::Target) => c.target_target += 1,
                    _ => c.hunter_target += 1,
                }
            }
        }
    }

    /// Measure: reads every body and the energy its drive drew; writes each
    /// robot's distance, speed and energy, and an event when a robot's
    /// energy runs out.
    fn measure(&mut self, time_s: f64) {
        for i in 0..self.scene.robots.len() {
            let (energy, body) = self.scene.drawn_energy_and_body(i);
            let p = body.translation();
            let speed = f64::from(body.linvel().length());
            let exhausted = self.stats[i].record(
                Point2::new(f64::from(p.x), f64::from(p.y)),
                speed,
                energy,
                self.energy_budget,
                time_s,
            );
            if exhausted {
                self.events.push(MissionEvent {
                    time_s,
                    robot: Some(i),
                    kind: EventKind::EnergyExhausted,
                    text: format!(
                        "{} {i} exhausted its energy budget",
                        self.scene.robots[i].kind.name()
                    ),
                });
            }
        }
    }
}
