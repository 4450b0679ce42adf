//! How a run is built from a world: the spawn and fault times drawn from the run's RNG stream, the physics scene, the maps, and one controller per robot.

use std::sync::Arc;

use nalgebra::Point2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::Simulation;
use super::run_threads::RunThreads;
use crate::control::{
    AdaptiveFormation, Command, Controller, ControllerFactory, ControllerSetup, Escape,
    FormationLayout, HuntSettings, Hunter, MapKnowledge, NamedFactory, Patrol, RigidFormation,
    Scripted, WallAwareEscape,
};
use crate::error::Result;
use crate::metrics::{CollisionSummary, RobotStats};
use crate::mission::{CaptureReferee, FaultSchedule, Mailbox, Radio, SpatialGrid, StaticMap};
use crate::physics::units::JOULES_PER_INTERNAL_ENERGY;
use crate::physics::{ImpactForecast, PhysicsScene, RobotKind};
use crate::sensing::{ProximityRing, RobotStates, Sensor};
use crate::world::{Algorithm, RobotModelFile, TargetPolicy, WorldSpec, plan_spawn};

/// Fraction of the wheel speed limit hunters patrol at.
const PATROL_SPEED_FRACTION: f64 = 0.8;

/// A leader without sight of its target, or a follower without word from its
/// leader, returns to patrol after this long.
const LOST_AFTER_S: f64 = 5.0;

impl Simulation {
    /// [`Simulation::new`], with hunters and targets built by the given
    /// factories where given ([`SimulationBuilder`](crate::SimulationBuilder)).
    pub(crate) fn build(
        spec: &WorldSpec,
        seed: Option<u64>,
        algorithm: Option<Algorithm>,
        hunters: Option<&NamedFactory>,
        targets: Option<&ControllerFactory>,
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
        let controllers = controllers(
            spec,
            &scene,
            algorithm,
            (&hunter_map, &target_map),
            (hunters, targets),
        );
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
            collisions_at_capture: None,
            faults,
            failed: vec![false; count],
            sent_leave: vec![false; count],
            impact_forecast: ImpactForecast::new(
                file.physics.impact_substeps,
                file.physics.impact_speed_cm_s,
            ),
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
                robots_block_sight: file.sensing.robots_block_sight,
                proximity: ProximityRing::of(&file.hunters.model),
            },
            target_sensor: Sensor {
                radius_cm: spec.target_sensing_radius_cm(),
                position_noise_cm: file.sensing.position_noise_cm,
                robots_block_sight: file.sensing.robots_block_sight,
                proximity: ProximityRing::of(&file.targets.model),
            },
            hunter_map,
            target_map,
            rng,
            step_index: 0,
            referee_grid: SpatialGrid::default(),
            widest_radius_cm,
            threads: RunThreads::new(),
            steps_per_control: spec.steps_per_control(),
            collisions: CollisionSummary::default(),
            energy_budget: file.energy.budget * file.energy.unit_j / JOULES_PER_INTERNAL_ENERGY,
            scene,
            outcome: None,
        })
    }
}

/// One controller per robot in index order: from the given factories where
/// given, else the world's algorithm for hunters and its policy for targets.
fn controllers(
    spec: &WorldSpec,
    scene: &PhysicsScene,
    algorithm: Algorithm,
    (hunter_map, target_map): (&MapKnowledge, &MapKnowledge),
    (hunters, targets): (Option<&NamedFactory>, Option<&ControllerFactory>),
) -> Vec<Box<dyn Controller>> {
    let setup = |index: usize, kind: RobotKind, map| ControllerSetup {
        index,
        kind,
        spec,
        map,
    };
    scene
        .robots
        .iter()
        .enumerate()
        .map(|(index, robot)| match (robot.kind, hunters, targets) {
            (RobotKind::Hunter, Some(custom), _) => {
                (custom.factory)(&setup(index, robot.kind, hunter_map))
            }
            (RobotKind::Hunter, None, _) => hunter_controller(spec, algorithm, hunter_map),
            (RobotKind::Target, _, Some(factory)) => factory(&setup(index, robot.kind, target_map)),
            (RobotKind::Target, _, None) => target_controller(spec, target_map),
        })
        .collect()
}

/// What robots of `model` know of the map and of their own limits, their
/// speed capped at `speed_cap_cm_s`.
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

fn hunt_settings(spec: &WorldSpec, map: &MapKnowledge) -> HuntSettings {
    let file = &spec.file;
    let formation = &file.formation;
    HuntSettings {
        layout: FormationLayout::from_file(
            formation,
            file.hunters.model.radius_cm,
            file.targets.model.radius_cm,
        ),
        group_distance_cm: formation.group_distance_cm,
        resend_period_s: file.communication.resend_period_s,
        lost_after_s: LOST_AFTER_S,
        patrol_speed_cm_s: PATROL_SPEED_FRACTION * map.max_speed_cm_s,
        center_time_constant_s: formation.center_time_constant_s,
        capture_distance_cm: file.capture.distance_cm,
    }
}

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
