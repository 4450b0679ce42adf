//! One run: the world, its robots and their controllers, advanced one physics step at a time.

use std::sync::Arc;
use std::time::Instant;

use nalgebra::{Point2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::control::{
    AdaptiveFormation, Command, Controller, DecisionContext, Escape, FormationLayout, HuntSettings,
    Hunter, MapKnowledge, Patrol, RigidFormation, Scripted, WallAwareEscape,
};
use crate::error::Result;
use crate::metrics::{
    CollisionSummary, Outcome, RobotStats, RobotSummary, RunSummary, TargetSummary,
};
use crate::mission::{
    CaptureReferee, EventKind, FaultSchedule, GapSide, Mailbox, MissionEvent, Radio, SpatialGrid,
    StaticMap, describe_fault, escape_gap, is_enclosed,
};
use crate::physics::units::JOULES_PER_INTERNAL_ENERGY;
use crate::physics::{PhysicsScene, RobotKind};
use crate::sensing::{Observation, RobotStates, Sensor};
use crate::world::{
    Algorithm, CapturedTarget, FaultKind, FaultRobot, RobotModelFile, TargetPolicy, WorldSpec,
    fault_name, plan_spawn,
};

/// Fraction of the wheel speed limit hunters patrol at.
const PATROL_SPEED_FRACTION: f64 = 0.8;

/// Room for sensed hunters, targets and surfaces each robot's observation is
/// made with at the first control tick. A hunter in a formation of the
/// 10,000-hunter hunt senses up to 14 hunters; lists that outgrow this still
/// grow, only elsewhere in memory. Made this way, in robot order, sensing
/// and the decisions took 8.3-8.5% and 10.3-10.6% of two late-hunt
/// profiles, against 10.0% and 11.2-11.3% with lists grown as needed, for
/// about 10 MB more at 10,000 hunters.
const OBSERVATION_ROOM: (usize, usize, usize) = (16, 4, 4);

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
    faults: FaultSchedule,
    /// Robots stopped dead by a fault: no decisions, no radio, brakes on.
    failed: Vec<bool>,
    /// Robot index of each target, in target order.
    target_indices: Vec<usize>,
    /// Robots whose controllers command by time between control ticks
    /// ([`Controller::command_between_ticks`]), asked once when the run is built.
    timed_controllers: Vec<usize>,
    /// Events of the current step.
    events: Vec<MissionEvent>,
    /// The last control tick's observations, one per robot, kept so the
    /// next tick reuses their memory.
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
    /// The run's own threads for sensing (feature `parallel`). A run does
    /// not share a pool with other runs: when rapier's step ran on the
    /// same pool, two runs sharing one (as `compare` runs them) could each
    /// hold a thread the other waited for.
    #[cfg(feature = "parallel")]
    pool: rayon::ThreadPool,
    /// The one thread rapier's step runs on (feature `parallel`). On a pool
    /// of two or more, rapier 0.36 hands its deferred broad-phase tree
    /// optimization to `rayon::spawn` and later waits for it with a blocking
    /// `recv` on the worker running the step; 5 of 330 runs of the parallel
    /// golden tests hung there for good, with the pool's other worker
    /// asleep, and none of 382 with this pool. On one worker rapier runs that
    /// pass inline at the same point and leaves the same tree, which the
    /// golden references confirm.
    #[cfg(feature = "parallel")]
    physics_pool: rayon::ThreadPool,
}

fn map_for(
    spec: &WorldSpec,
    model: &RobotModelFile,
    speed_cap_cm_s: f64,
    static_map: &Arc<StaticMap>,
) -> MapKnowledge {
    let max_speed = model.max_wheel_speed_cm_s.min(speed_cap_cm_s);
    MapKnowledge {
        static_map: Arc::clone(static_map),
        width_cm: spec.file.arena.width_cm,
        height_cm: spec.file.arena.height_cm,
        robot_radius_cm: model.radius_cm,
        max_speed_cm_s: max_speed,
        max_omega_rad_s: 2.0 * model.max_wheel_speed_cm_s / model.wheel_base_cm,
    }
}

impl Simulation {
    /// Build a run of `spec` with `seed` (the world's own seed when `None`)
    /// and `algorithm` (the world's own when `None`).
    pub fn new(spec: &WorldSpec, seed: Option<u64>, algorithm: Option<Algorithm>) -> Result<Self> {
        Self::build(spec, seed, algorithm, None, None)
    }

    /// [`Simulation::new`], with hunters and targets built by the given
    /// factories where given ([`SimulationBuilder`](crate::SimulationBuilder)).
    pub(crate) fn build(
        spec: &WorldSpec,
        seed: Option<u64>,
        algorithm: Option<Algorithm>,
        hunters: Option<&crate::simulation_builder::NamedFactory>,
        targets: Option<&crate::simulation_builder::ControllerFactory>,
    ) -> Result<Self> {
        let file = &spec.file;
        let seed = seed.unwrap_or(file.seed);
        let algorithm = algorithm.unwrap_or(file.algorithm);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let spawn = plan_spawn(spec, &mut rng)?;
        // Random fault times come next in the one stream (nothing is drawn
        // for worlds without faults).
        let faults = FaultSchedule::new(&file.faults, &mut rng);
        let scene = PhysicsScene::build(spec, &spawn);
        let static_map = Arc::new(StaticMap::from_spec(spec));
        let hunter_map = map_for(spec, &file.hunters.model, f64::INFINITY, &static_map);
        let target_map = map_for(
            spec,
            &file.targets.model,
            file.targets.max_speed_cm_s,
            &static_map,
        );

        let mut controllers: Vec<Box<dyn Controller>> = Vec::with_capacity(scene.robots.len());
        for (index, robot) in scene.robots.iter().enumerate() {
            let setup = |map| crate::simulation_builder::ControllerSetup {
                index,
                kind: robot.kind,
                spec,
                map,
            };
            controllers.push(match (robot.kind, hunters, targets) {
                (RobotKind::Hunter, Some(custom), _) => (custom.factory)(&setup(&hunter_map)),
                (RobotKind::Hunter, None, _) => hunter_controller(spec, algorithm, &hunter_map),
                (RobotKind::Target, _, Some(factory)) => factory(&setup(&target_map)),
                (RobotKind::Target, _, None) => target_controller(spec, &target_map),
            });
        }
        let algorithm_name =
            hunters.map_or_else(|| algorithm.name().to_owned(), |h| h.name.clone());
        let stats = (0..scene.robots.len())
            .map(|i| {
                let p = scene.body(i).translation();
                RobotStats::new(Point2::new(f64::from(p.x), f64::from(p.y)))
            })
            .collect();
        let count = scene.robots.len();
        let target_indices: Vec<usize> = (0..count)
            .filter(|&i| scene.robots[i].kind == RobotKind::Target)
            .collect();
        let timed_controllers = (0..count)
            .filter(|&i| controllers[i].command_between_ticks(0.0).is_some())
            .collect();
        let widest_radius_cm = scene
            .robots
            .iter()
            .map(|robot| f64::from(robot.drive.limits.radius_cm))
            .fold(0.0, f64::max);
        Ok(Self {
            radio: Radio::new(
                file.communication.range_cm,
                file.communication.latency_s,
                file.communication.drop_probability,
            ),
            referee: CaptureReferee::new(target_indices.len(), file.capture.hold_s),
            capture_clearance_cm: vec![None; target_indices.len()],
            energy_at_capture: None,
            faults,
            failed: vec![false; count],
            target_indices,
            timed_controllers,
            events: Vec::new(),
            observations: Vec::new(),
            robot_states: RobotStates::default(),
            spec: spec.clone(),
            seed,
            algorithm,
            algorithm_name,
            controllers,
            commands: vec![Command::STOP; count],
            mailboxes: vec![Mailbox::default(); count],
            stats,
            hunter_sensor: Sensor {
                radius_cm: file.sensing.detection_radius_cm,
                position_noise_cm: file.sensing.position_noise_cm,
            },
            target_sensor: Sensor {
                radius_cm: spec.target_sensing_radius_cm(),
                position_noise_cm: file.sensing.position_noise_cm,
            },
            hunter_map,
            target_map,
            rng,
            step_index: 0,
            referee_grid: SpatialGrid::default(),
            widest_radius_cm,
            #[cfg(feature = "parallel")]
            pool: rayon::ThreadPoolBuilder::new()
                .build()
                .expect("a thread pool for the run"),
            #[cfg(feature = "parallel")]
            physics_pool: rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .expect("a thread for the run's physics"),
            steps_per_control: spec.steps_per_control(),
            collisions: CollisionSummary::default(),
            energy_budget: file.energy.budget * file.energy.unit_j / JOULES_PER_INTERNAL_ENERGY,
            scene,
            outcome: None,
        })
    }

    /// What happened in the last step (detections, elections, captures...).
    pub fn events(&self) -> &[MissionEvent] {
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

    /// Energy used by robot `index` as a fraction of the budget.
    /// Mean energy used by the hunters, as a fraction of the budget.
    fn hunter_energy_mean(&self) -> f64 {
        let hunters: Vec<f64> = (0..self.scene.robots.len())
            .filter(|&i| self.scene.robots[i].kind == RobotKind::Hunter)
            .map(|i| self.energy_used(i))
            .collect();
        if hunters.is_empty() {
            0.0
        } else {
            hunters.iter().sum::<f64>() / hunters.len() as f64
        }
    }

    /// Energy robot `index` has used, fraction of its budget.
    pub fn energy_used(&self, index: usize) -> f64 {
        self.stats[index].energy_drawn / self.energy_budget
    }

    /// Contact starts so far, by what touched what.
    pub fn collisions(&self) -> CollisionSummary {
        self.collisions
    }

    /// One physics step without a log. Returns the outcome once the run has ended.
    pub fn step(&mut self) -> Option<Outcome> {
        self.step_with(&mut NoLog)
            .expect("a step without a log cannot fail")
    }

    /// One physics step: sense, decide, actuate, physics, measure, log.
    /// Returns the outcome once the run has ended; errors come only from the log.
    pub fn step_with(&mut self, log: &mut dyn RunLog) -> Result<Option<Outcome>> {
        if let Some((outcome, _)) = self.outcome {
            return Ok(Some(outcome));
        }
        self.events.clear();
        let time_s = self.time_s();
        let control_tick = self.step_index.is_multiple_of(self.steps_per_control);
        self.start_faults(time_s);
        if control_tick {
            // Messages due by now reach their inboxes (a failed robot hears nothing).
            self.radio.deliver(time_s, &mut self.mailboxes);
            for (mailbox, _) in self
                .mailboxes
                .iter_mut()
                .zip(&self.failed)
                .filter(|(_, f)| **f)
            {
                mailbox.inbox.clear();
            }
            // Sense: every robot observes the same, read-only physics state.
            // The geometry first (on several threads with feature
            // `parallel`), then noise and misses drawn robot by robot in
            // index order, so the RNG stream is the same either way.
            let miss = self.faults.sensor_miss(time_s);
            let sensor_of = |kind: RobotKind| match kind {
                RobotKind::Hunter => &self.hunter_sensor,
                RobotKind::Target => &self.target_sensor,
            };
            // Last tick's observations lend their lists' memory to this tick's.
            let mut observations = std::mem::take(&mut self.observations);
            let scene = &self.scene;
            observations.resize_with(scene.robots.len(), || {
                let (hunters, targets, surfaces) = OBSERVATION_ROOM;
                Observation::with_room(0, hunters, targets, surfaces)
            });
            self.robot_states.refresh(scene);
            let states = &self.robot_states;
            let perceive = |(i, observation): (usize, &mut Observation)| {
                sensor_of(scene.robots[i].kind).perceive_into(
                    scene,
                    states,
                    i,
                    time_s,
                    observation,
                );
            };
            #[cfg(feature = "parallel")]
            self.pool.install(|| {
                use rayon::prelude::*;
                observations.par_iter_mut().enumerate().for_each(perceive);
            });
            #[cfg(not(feature = "parallel"))]
            observations.iter_mut().enumerate().for_each(perceive);
            for observation in &mut observations {
                sensor_of(observation.kind).add_noise(observation, &mut self.rng);
                if miss > 0.0 && observation.kind == RobotKind::Hunter {
                    let rng = &mut self.rng;
                    observation.targets.retain(|_| !rng.random_bool(miss));
                }
            }
            // A captured target shows it to the hunters that see it.
            for observation in &mut observations {
                for target in &mut observation.targets {
                    target.declared_captured = self.is_captured(target.index);
                }
            }
            // Decide: controllers map observations to commands, in index order.
            for (i, observation) in observations.iter().enumerate() {
                self.commands[i] = if self.stats[i].exhausted_at_s.is_some() {
                    Command::Coast
                } else if self.failed[i] {
                    Command::STOP
                } else if self.is_stopped_by_capture(i) {
                    // The paper's Step 9: a captured target stops moving.
                    Command::STOP
                } else {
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
                };
            }
            // Outgoing messages go on the air from where their senders are.
            let positions: Vec<Point2<f64>> =
                observations.iter().map(Observation::position_cm).collect();
            // A failed robot has no radio.
            let hunters: Vec<bool> = observations
                .iter()
                .zip(&self.failed)
                .map(|(o, failed)| o.kind == RobotKind::Hunter && !failed)
                .collect();
            for (mailbox, _) in self
                .mailboxes
                .iter_mut()
                .zip(&self.failed)
                .filter(|(_, f)| **f)
            {
                mailbox.outbox.clear();
            }
            self.radio.transmit(
                &mut self.mailboxes,
                &positions,
                &hunters,
                &mut self.rng,
                &mut self.events,
                &self.faults.radio(time_s),
            );
            self.observations = observations;
        }
        self.timed_commands(time_s);
        // Actuate: the drive turns commands into bounded wheel impulses.
        let (stats, commands) = (&self.stats, &self.commands);
        self.scene.actuate_all(|i| {
            if stats[i].exhausted_at_s.is_some() {
                None
            } else {
                commands[i].twist()
            }
        });
        // Physics.
        self.step_index += 1;
        #[cfg(feature = "parallel")]
        let contacts = {
            let time_s = self.time_s();
            let (pool, scene) = (&self.physics_pool, &mut self.scene);
            pool.install(|| scene.step_physics(time_s))
        };
        #[cfg(not(feature = "parallel"))]
        let contacts = self.scene.step_physics(self.time_s());
        self.count_collisions(contacts);
        // Measure.
        let time_after_s = self.time_s();
        for i in 0..self.scene.robots.len() {
            let (energy, body) = self.scene.drawn_energy_and_body(i);
            let p = body.translation();
            let speed = f64::from(body.linvel().length());
            let exhausted = self.stats[i].record(
                Point2::new(f64::from(p.x), f64::from(p.y)),
                speed,
                energy,
                self.energy_budget,
                time_after_s,
            );
            if exhausted {
                self.events.push(MissionEvent {
                    time_s: time_after_s,
                    robot: Some(i),
                    kind: EventKind::EnergyExhausted,
                    text: format!(
                        "{} {i} exhausted its energy budget",
                        self.scene.robots[i].kind.name()
                    ),
                });
            }
        }
        if control_tick {
            self.referee_targets(time_after_s);
        }
        self.outcome = self.judge(time_after_s);
        // Log.
        log.record(self)?;
        Ok(self.outcome.map(|(outcome, _)| outcome))
    }

    /// Between control ticks, robots whose controllers command by time
    /// alone (scripts) take this step's command.
    /// Add the last step's contact starts to the run's counts, robot
    /// pairs split by the robots' kinds.
    fn count_collisions(&mut self, contacts: crate::physics::CollisionCounts) {
        let c = &mut self.collisions;
        c.robot_robot += contacts.robot_robot;
        c.robot_wall += contacts.robot_wall;
        c.robot_obstacle += contacts.robot_obstacle;
        for (_, record) in &self.scene.contact_changes().started {
            if let crate::physics::ContactParty::Robot(j) = record.other {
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

    fn timed_commands(&mut self, time_s: f64) {
        for &i in &self.timed_controllers {
            if self.stats[i].exhausted_at_s.is_some()
                || self.failed[i]
                || self.is_stopped_by_capture(i)
            {
                continue;
            }
            if let Some(command) = self.controllers[i].command_between_ticks(time_s) {
                self.commands[i] = command;
            }
        }
    }

    /// Start the faults due now, and log those that end.
    fn start_faults(&mut self, time_s: f64) {
        for (k, fault) in self.faults.due(time_s) {
            let robot = match &fault.robot {
                Some(FaultRobot::Index(i)) => Some(*i),
                Some(FaultRobot::Role(role)) if role == "follower" => {
                    self.target_indices.iter().find_map(|&t| {
                        (0..self.controllers.len()).find(|&i| {
                            !self.failed[i]
                                && self.controllers[i]
                                    .hunt_status()
                                    .is_some_and(|s| s.target == t && s.leader.is_some())
                        })
                    })
                }
                Some(FaultRobot::Role(_)) => {
                    self.target_indices.iter().find_map(|&t| self.leader_of(t))
                }
                None => None,
            };
            if robot.is_none() && fault.robot.is_some() {
                // No robot has that role yet: the fault waits for one.
                continue;
            }
            self.faults.start(k, time_s, robot);
            match (fault.kind, robot) {
                (FaultKind::Stop, Some(i)) => self.failed[i] = true,
                (FaultKind::WeakMotor, Some(i)) => {
                    let limit = fault.max_wheel_speed_cm_s.unwrap_or(0.0) as f32;
                    let limits = &mut self.scene.robots[i].drive.limits;
                    limits.max_wheel_speed_cm_s = limits.max_wheel_speed_cm_s.min(limit);
                }
                _ => {}
            }
            self.events.push(MissionEvent {
                time_s,
                robot,
                kind: EventKind::Fault,
                text: describe_fault(&fault, robot),
            });
        }
        let dt = self.spec.dt_s();
        let ended: Vec<(FaultKind, Option<usize>)> = self
            .faults
            .ending_on(time_s, dt)
            .into_iter()
            .map(|(f, robot)| (f.kind, robot))
            .collect();
        for (kind, robot) in ended {
            // A robot fault that ends gives the robot back, unless another
            // fault of the same kind still holds it.
            match (kind, robot) {
                (FaultKind::Stop, Some(i)) => self.failed[i] = self.faults.stopped(time_s, i),
                (FaultKind::WeakMotor, Some(i)) => {
                    let nominal = self.nominal_wheel_speed_cm_s(i);
                    let limit = self
                        .faults
                        .weak_motor_limit(time_s, i)
                        .map_or(nominal, |weak| weak.min(nominal));
                    self.scene.robots[i].drive.limits.max_wheel_speed_cm_s = limit as f32;
                }
                _ => {}
            }
            self.events.push(MissionEvent {
                time_s,
                robot,
                kind: EventKind::Fault,
                text: match robot {
                    Some(i) => format!("fault {} on robot {i} ends", fault_name(kind)),
                    None => format!("fault {} ends", fault_name(kind)),
                },
            });
        }
    }

    /// Robot `index`'s wheel-speed limit from its world-file model.
    fn nominal_wheel_speed_cm_s(&self, index: usize) -> f64 {
        let file = &self.spec.file;
        match self.scene.robots[index].kind {
            RobotKind::Hunter => file.hunters.model.max_wheel_speed_cm_s,
            RobotKind::Target => file.targets.model.max_wheel_speed_cm_s,
        }
    }

    /// True when robot `index` was stopped by a fault.
    pub fn is_failed(&self, index: usize) -> bool {
        self.failed[index]
    }

    /// The referee checks, from ground truth, whether each target is
    /// enclosed, and whether a captured target that keeps escaping has
    /// broken out.
    fn referee_targets(&mut self, time_s: f64) {
        if self.target_indices.is_empty() {
            return;
        }
        let capture = &self.spec.file.capture;
        let watch_captured = capture.captured_target == CapturedTarget::KeepsEscaping;
        let robots = &self.scene.robots;
        let positions: Vec<Point2<f64>> = self.stats.iter().map(|s| s.last_position_cm).collect();
        let radius = |i: usize| f64::from(robots[i].drive.limits.radius_cm);
        // Only hunters whose bodies come within the capture distance of a
        // target's body can block it: look them up, in index order.
        let reach_cm = capture.distance_cm + 2.0 * self.widest_radius_cm;
        let scene = &self.scene;
        self.referee_grid
            .rebuild(&positions, reach_cm, |i| scene.kind(i) == RobotKind::Hunter);
        let mut nearby = Vec::new();
        for (k, &index) in self.target_indices.iter().enumerate() {
            let captured = self.referee.captured_at_s[k].is_some();
            // A capture of a target that stops stands: nothing left to judge;
            // nor is there once a target has broken out.
            if captured && (!watch_captured || self.referee.broke_out[k].is_some()) {
                continue;
            }
            let position = self.stats[index].last_position_cm;
            let target_radius = radius(index);
            self.referee_grid.near(
                position,
                capture.distance_cm + target_radius + self.widest_radius_cm,
                &mut nearby,
            );
            let hunters: Vec<(Point2<f64>, f64)> =
                nearby.iter().map(|&i| (positions[i], radius(i))).collect();
            let map = &self.hunter_map.static_map;
            let enclosed = is_enclosed(position, target_radius, &hunters, map, capture.distance_cm);
            if captured {
                let velocity = self.scene.body(index).linvel();
                let heading = Vector2::new(f64::from(velocity.x), f64::from(velocity.y));
                let gap = || {
                    let sides: Vec<(usize, Point2<f64>, f64)> = nearby
                        .iter()
                        .map(|&i| (i, positions[i], radius(i)))
                        .collect();
                    let reach = capture.distance_cm + 2.0 * target_radius;
                    escape_gap(position, heading, &sides, map, reach)
                };
                if let Some(out) = self.referee.watch(k, enclosed, time_s, gap) {
                    let side = |s: GapSide| match s {
                        GapSide::Hunter(i) => format!("hunter {i}"),
                        GapSide::Surface => "a wall".to_owned(),
                    };
                    self.events.push(MissionEvent {
                        time_s,
                        robot: Some(index),
                        kind: EventKind::BreakOut,
                        text: format!(
                            "target {index} broke out at {:.2} s between {} and {} ({:.1} cm gap)",
                            out.time_s,
                            side(out.between[0]),
                            side(out.between[1]),
                            out.gap_cm
                        ),
                    });
                }
            } else if self.referee.update(k, enclosed, time_s) {
                self.capture_clearance_cm[k] = Some(map.clearance_cm(position));
                if self.referee.all_captured() {
                    self.energy_at_capture = Some(self.hunter_energy_mean());
                }
                self.events.push(MissionEvent {
                    time_s,
                    robot: Some(index),
                    kind: EventKind::Capture,
                    text: format!("target {index} captured at {time_s:.2} s"),
                });
            }
        }
    }

    /// Robot `index`'s role for logs and summaries: a target is `target`
    /// (or `captured target`) whatever its policy; a hunter's role is its
    /// controller's (`patrolling`, `leader`, `follower`, ...).
    pub fn role(&self, index: usize) -> &'static str {
        match self.scene.robots[index].kind {
            RobotKind::Target if self.is_captured(index) => "captured target",
            RobotKind::Target => "target",
            RobotKind::Hunter if self.failed[index] => "failed",
            RobotKind::Hunter => self.controllers[index].role(),
        }
    }

    /// True when robot `index` is a captured target that the world makes
    /// stop (`capture.captured_target = "stops"`).
    fn is_stopped_by_capture(&self, index: usize) -> bool {
        self.spec.file.capture.captured_target == CapturedTarget::Stops && self.is_captured(index)
    }

    /// True when robot `index` is a target that has been captured.
    pub fn is_captured(&self, index: usize) -> bool {
        // Targets are indexed in ascending order (after the hunters).
        self.target_indices
            .binary_search(&index)
            .is_ok_and(|k| self.referee.captured_at_s[k].is_some())
    }

    /// Events of the last step (detections, elections, captures...).
    pub fn step_events(&self) -> &[MissionEvent] {
        &self.events
    }

    /// Robot `index`'s controller.
    pub fn controller(&self, index: usize) -> &dyn Controller {
        self.controllers[index].as_ref()
    }

    /// The radio and its counts.
    pub fn radio(&self) -> &Radio {
        &self.radio
    }

    fn judge(&self, time_s: f64) -> Option<(Outcome, f64)> {
        if self.referee.all_captured() {
            let last = self
                .referee
                .captured_at_s
                .iter()
                .flatten()
                .fold(0.0, |a: f64, &b| a.max(b));
            let capture = &self.spec.file.capture;
            // A target that keeps escaping is watched until its containment
            // is known (or the time limit).
            let watched = capture.captured_target == CapturedTarget::KeepsEscaping
                && time_s < self.spec.file.timing.max_time_s - 1e-9
                && (0..self.target_indices.len()).any(|k| {
                    self.referee
                        .contained(k, capture.contained_for_s, time_s)
                        .is_none()
                });
            return (!watched).then_some((Outcome::Captured, last));
        }
        let mut hunters = self
            .scene
            .robots
            .iter()
            .zip(&self.stats)
            .filter(|(robot, _)| robot.kind == RobotKind::Hunter)
            .peekable();
        if hunters.peek().is_some() && hunters.all(|(_, stats)| stats.exhausted_at_s.is_some()) {
            return Some((Outcome::Escaped, time_s));
        }
        if time_s >= self.spec.file.timing.max_time_s - 1e-9 {
            return Some((Outcome::Timeout, time_s));
        }
        None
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

    /// Everything the JSON summary reports. `wall_time_s` is passed in by the caller who timed it.
    pub fn summary(&self, wall_time_s: f64) -> RunSummary {
        let (outcome, capture_time_s) = match self.outcome {
            Some((Outcome::Captured, t)) => (Outcome::Captured, Some(t)),
            Some((outcome, _)) => (outcome, None),
            None => (Outcome::Timeout, None),
        };
        let robots: Vec<RobotSummary> = self
            .scene
            .robots
            .iter()
            .enumerate()
            .map(|(i, robot)| (i, robot, self.scene.contact_totals(i)))
            .map(|(i, robot, contacts)| RobotSummary {
                contacts: contacts.count,
                max_impact_speed_cm_s: contacts.max_impact_speed_cm_s,
                contact_impulse_n_s: contacts.impulse_n_s,
                role: self.role(i).to_owned(),
                id: i,
                kind: robot.kind.name().to_owned(),
                energy_used_fraction: self.energy_used(i),
                distance_cm: self.stats[i].distance_cm,
                max_speed_seen_cm_s: self.stats[i].max_speed_cm_s,
                energy_exhausted_at_s: self.stats[i].exhausted_at_s,
            })
            .collect();
        // Each target's leader, the lowest index first, in one pass.
        let mut leaders: Vec<Option<usize>> = vec![None; self.scene.robots.len()];
        for (i, controller) in self.controllers.iter().enumerate().rev() {
            if let Some(status) = controller.hunt_status()
                && status.leader.is_none()
                && !self.failed[i]
                && status.target < leaders.len()
            {
                leaders[status.target] = Some(i);
            }
        }
        let targets = self
            .target_indices
            .iter()
            .enumerate()
            .map(|(k, &index)| TargetSummary {
                id: index,
                captured: self.referee.captured_at_s[k].is_some(),
                capture_time_s: self.referee.captured_at_s[k],
                leader: leaders[index],
                capture_clearance_cm: self.capture_clearance_cm[k],
                contained: (self.spec.file.capture.captured_target
                    == CapturedTarget::KeepsEscaping)
                    .then(|| {
                        self.referee.contained(
                            k,
                            self.spec.file.capture.contained_for_s,
                            self.time_s(),
                        )
                    })
                    .flatten(),
                break_out: self.referee.broke_out[k],
            })
            .collect();
        RunSummary {
            world: self.spec.path.display().to_string(),
            seed: self.seed,
            algorithm: self.algorithm_name.clone(),
            outcome,
            capture_time_s,
            sim_time_s: self.time_s(),
            wall_time_s,
            steps: self.step_index,
            collisions: self.collisions,
            max_impact_speed_cm_s: robots
                .iter()
                .map(|r| r.max_impact_speed_cm_s)
                .fold(0.0, f64::max),
            hunter_energy_used_mean: self.hunter_energy_mean(),
            hunter_energy_used_at_capture_mean: self.energy_at_capture.filter(|_| {
                self.spec.file.capture.captured_target == CapturedTarget::KeepsEscaping
            }),
            targets,
            robots,
        }
    }

    /// The hunter currently leading the hunt for target `index` (lowest index if several).
    pub fn leader_of(&self, target: usize) -> Option<usize> {
        (0..self.controllers.len()).find(|&i| {
            !self.failed[i]
                && self.controllers[i]
                    .hunt_status()
                    .is_some_and(|status| status.target == target && status.leader.is_none())
        })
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

fn hunt_settings(spec: &WorldSpec, map: &MapKnowledge) -> HuntSettings {
    let file = &spec.file;
    let formation = &file.formation;
    HuntSettings {
        layout: FormationLayout::from_file(formation, file.hunters.model.radius_cm),
        group_distance_cm: formation.group_distance_cm,
        resend_period_s: file.communication.resend_period_s,
        lost_after_s: LOST_AFTER_S,
        patrol_speed_cm_s: PATROL_SPEED_FRACTION * map.max_speed_cm_s,
        center_time_constant_s: formation.center_time_constant_s,
        capture_distance_cm: file.capture.distance_cm,
    }
}

/// A leader without sight of its target, or a follower without word from its
/// leader, returns to patrol after this long.
const LOST_AFTER_S: f64 = 5.0;

fn hunter_controller(
    spec: &WorldSpec,
    algorithm: Algorithm,
    map: &MapKnowledge,
) -> Box<dyn Controller> {
    let patrol_speed = PATROL_SPEED_FRACTION * map.max_speed_cm_s;
    match algorithm {
        Algorithm::Scripted => Box::new(Scripted::new(spec.file.scripted.segments.clone())),
        Algorithm::Patrol => Box::new(Patrol::spreading_out(patrol_speed)),
        Algorithm::Adaptive => Box::new(Hunter::new(AdaptiveFormation, hunt_settings(spec, map))),
        Algorithm::Rigid => Box::new(Hunter::new(
            RigidFormation::default(),
            hunt_settings(spec, map),
        )),
    }
}

fn target_controller(spec: &WorldSpec, map: &MapKnowledge) -> Box<dyn Controller> {
    let targets = &spec.file.targets;
    match targets.policy {
        TargetPolicy::Still => Box::new(Scripted::new(Vec::new())),
        TargetPolicy::Scripted => Box::new(Scripted::new(spec.file.scripted.segments.clone())),
        TargetPolicy::Wander => Box::new(Patrol::wandering(map.max_speed_cm_s)),
        TargetPolicy::Escape => {
            Box::new(WallAwareEscape::new(map.max_speed_cm_s, targets.alliance))
        }
        TargetPolicy::PaperEscape => Box::new(Escape::new(map.max_speed_cm_s, targets.alliance)),
    }
}
