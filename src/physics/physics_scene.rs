//! The rapier world of one run: boundary walls, obstacles and one dynamic disc per robot.

use rapier2d::prelude::*;

use crate::physics::collider_role::ColliderRole;
use crate::physics::contact_tracker::{CollisionCounts, ContactTracker};
use crate::physics::diff_drive::{DiffDrive, GripSolve};
use crate::physics::drive_limits::DriveLimits;
use crate::physics::robot_body::RobotBody;
use crate::physics::robot_kind::RobotKind;
use crate::world::{EnergyMeter, RobotModelFile, SpawnPlan, SpawnPose, WorldSpec, obstacle_shape};

/// Damping of the grip motor, internal units (kg/s): high enough that the
/// motor is a hard velocity constraint (its softness, 1/(dt * damping), is
/// about 1e-4 of a robot's inverse mass at dt 1/60) until its force bound.
const GRIP_DAMPING: f32 = 1.0e6;

/// Where the robots' sideways grip is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GripPolicy {
    /// In rapier's solver while a robot touches something (it has a contact
    /// pair, so a push can meet the grip inside the step); in closed form by
    /// the drive otherwise, where nothing but the robot's own motion acts
    /// sideways. The default, and what every run uses.
    #[default]
    InSolverWhenTouching,
    /// Always in rapier's solver, as a joint motor for every robot: slower,
    /// kept to check the closed form against
    /// (`tests/physics/grip_closed_form_matches_the_solver.rs`).
    AlwaysInSolver,
}

/// The physics state of a run. Robots are indexed hunters first, then targets.
pub struct PhysicsScene {
    /// Rapier's sets and pipelines.
    pub world: PhysicsWorld,
    /// Every robot, in index order.
    pub robots: Vec<RobotBody>,
    /// Where the grip is solved; set it before the first step.
    pub grip_policy: GripPolicy,
    /// The floor: a fixed body the tyres grip.
    floor: RigidBodyHandle,
    pub(super) contacts: ContactTracker,
    /// Whether [`PhysicsScene::actuate_all`] has remembered every robot's
    /// velocity for the coming step.
    velocities_remembered: bool,
    /// Bounding boxes of the walls and obstacles (they never move).
    fixed_bounds: Vec<Aabb>,
    /// How many of the robots are hunters (they come first).
    hunter_count: usize,
}

/// Margin on the boxes of [`PhysicsScene::may_block_segment`], cm: far more
/// than the rounding of a ray's end point.
const SEGMENT_BOUNDS_MARGIN_CM: f32 = 0.01;

/// Beyond this many walls and obstacles, checking their boxes one by one
/// costs more than the query pipeline's tree.
const MAX_FIXED_BOUNDS_CHECKED: usize = 32;

impl PhysicsScene {
    /// Build walls, obstacles and robots at their spawn poses.
    ///
    /// Sideways tyre grip is a joint motor between each robot and the
    /// floor, on the robot's lateral axis, driving the sideways speed to
    /// zero with a force of at most `lateral_grip * m * g` (Coulomb
    /// friction). It is solved in the same velocity solver as the contacts,
    /// so a push from another robot or a wall meets the grip inside the
    /// step: below the limit nothing slides whatever the step, above it the
    /// robot slides against kinetic friction. (An impulse computed from the
    /// velocity before the solve, as before, never saw the contact force and
    /// let a steady push slide a robot at a speed set by dt.)
    ///
    /// The joint is in the solver only while the robot has a contact pair
    /// (see [`GripPolicy`]): a robot that nothing touches has no force on it
    /// but its own, and the drive solves its grip in closed form. At 10,000
    /// robots the joints of free robots were most of rapier's step.
    pub fn build(spec: &WorldSpec, spawn: &SpawnPlan) -> Self {
        let file = &spec.file;
        let mut world = PhysicsWorld {
            gravity: Vector::ZERO,
            ..PhysicsWorld::default()
        };
        world.integration_parameters.dt = spec.dt_s() as f32;
        // The grip motors start each step from the last step's impulse, as
        // the contacts do, so a steady push is balanced from the first
        // solver iteration.
        world.integration_parameters.warmstart_joints = true;
        world.integration_parameters.length_unit = (2.0 * file.hunters.model.radius_cm) as f32;
        world.integration_parameters.num_solver_iterations = file.physics.substeps;
        world.integration_parameters.num_internal_pgs_iterations = file.physics.solver_iterations;
        let (frequency, damping) = (
            file.physics.contact_frequency_hz as f32,
            file.physics.contact_damping_ratio as f32,
        );
        world.integration_parameters.contact_softness = SpringCoefficients::new(frequency, damping);
        world.integration_parameters.static_contact_softness =
            SpringCoefficients::new(2.0 * frequency, damping);

        let (w, h) = (file.arena.width_cm as f32, file.arena.height_cm as f32);
        let t = file.arena.wall_thickness_cm as f32;
        let walls = [
            (Vector::new(0.5 * w, -0.5 * t), 0.5 * w + t, 0.5 * t),
            (Vector::new(0.5 * w, h + 0.5 * t), 0.5 * w + t, 0.5 * t),
            (Vector::new(-0.5 * t, 0.5 * h), 0.5 * t, 0.5 * h + t),
            (Vector::new(w + 0.5 * t, 0.5 * h), 0.5 * t, 0.5 * h + t),
        ];
        for (center, hx, hy) in walls {
            world.insert_collider(
                ColliderBuilder::cuboid(hx, hy)
                    .translation(center)
                    .restitution(file.arena.restitution as f32)
                    .friction(file.arena.friction as f32)
                    .user_data(ColliderRole::Wall.encode()),
                None,
            );
        }
        for obstacle in &file.obstacles {
            let (pose, shape) = obstacle_shape(obstacle);
            world.insert_collider(
                ColliderBuilder::new(shape)
                    .position(pose)
                    .restitution(obstacle.restitution.unwrap_or(file.arena.restitution) as f32)
                    .friction(obstacle.friction.unwrap_or(file.arena.friction) as f32)
                    .user_data(ColliderRole::Obstacle.encode()),
                None,
            );
        }

        let floor = world.insert_body(RigidBodyBuilder::fixed());
        let mut scene = Self {
            floor,
            world,
            robots: Vec::with_capacity(spawn.hunters.len() + spawn.targets.len()),
            grip_policy: GripPolicy::default(),
            contacts: ContactTracker::default(),
            velocities_remembered: false,
            fixed_bounds: Vec::new(),
            hunter_count: spawn.hunters.len(),
        };
        scene.fixed_bounds = scene
            .world
            .colliders
            .iter()
            .filter(|(_, collider)| collider.parent().is_none())
            .map(|(_, collider)| collider.compute_aabb())
            .collect();
        let meter = file.energy.meter;
        for pose in &spawn.hunters {
            scene.add_robot(RobotKind::Hunter, &file.hunters.model, meter, pose);
        }
        for pose in &spawn.targets {
            scene.add_robot(RobotKind::Target, &file.targets.model, meter, pose);
        }
        // Fill the broad phase now, so the first control tick (before any
        // physics step) already senses the world.
        scene.world.detect_collisions(&(), &());
        scene
    }

    fn add_robot(
        &mut self,
        kind: RobotKind,
        model: &RobotModelFile,
        meter: EnergyMeter,
        pose: &SpawnPose,
    ) {
        let index = self.robots.len();
        // Speculative contacts reach as far as the robot can travel in one
        // step (with margin), so even a fast impact meets the wall's surface
        // instead of sinking in before the contact exists.
        let dt = self.world.integration_parameters.dt;
        let soft_ccd_cm = 2.0 * model.max_wheel_speed_cm_s as f32 * dt;
        let body = self.world.insert_body(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(pose.x_cm as f32, pose.y_cm as f32))
                .rotation(pose.heading_rad as f32)
                .ccd_enabled(true)
                .soft_ccd_prediction(soft_ccd_cm),
        );
        let collider = self.world.insert_collider(
            ColliderBuilder::ball(model.radius_cm as f32)
                .mass(model.mass_kg as f32)
                .restitution(model.restitution as f32)
                .friction(0.2)
                .active_events(ActiveEvents::COLLISION_EVENTS)
                .user_data(ColliderRole::Robot(index).encode()),
            Some(body),
        );
        let limits = DriveLimits::with_meter(model, meter);
        let grip_force = limits.grip_limit();
        // The joint goes into rapier's set at the first step that needs it.
        let grip_joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame2(Pose::translation(pose.x_cm as f32, pose.y_cm as f32))
            .motor_model(JointAxis::LinY, MotorModel::ForceBased)
            .motor_velocity(JointAxis::LinY, 0.0, GRIP_DAMPING)
            .motor_max_force(JointAxis::LinY, grip_force)
            .build();
        self.robots.push(RobotBody {
            kind,
            body,
            collider,
            grip: None,
            grip_joint: Box::new(grip_joint),
            drive: DiffDrive::new(limits),
        });
    }

    /// False when no wall or obstacle can touch the segment from `from_cm`
    /// to `to_cm`: none of their bounding boxes comes near the segment's
    /// box. A ray along it then hits nothing fixed, and a line-of-sight
    /// check need not ask the query pipeline. True otherwise (and always in
    /// worlds with many obstacles, where the pipeline's tree is faster).
    pub fn may_block_segment(&self, from_cm: Vector, to_cm: Vector) -> bool {
        if self.fixed_bounds.len() > MAX_FIXED_BOUNDS_CHECKED {
            return true;
        }
        let segment =
            Aabb::new(from_cm.min(to_cm), from_cm.max(to_cm)).loosened(SEGMENT_BOUNDS_MARGIN_CM);
        self.fixed_bounds
            .iter()
            .any(|bounds| bounds.intersects(&segment))
    }

    /// Robot `index`'s kind, from where it sits in the list (hunters
    /// first, then targets) without reading its entry.
    pub fn kind(&self, index: usize) -> RobotKind {
        let kind = if index < self.hunter_count {
            RobotKind::Hunter
        } else {
            RobotKind::Target
        };
        debug_assert_eq!(kind, self.robots[index].kind);
        kind
    }

    /// Robot `index`'s rigid body.
    pub fn body(&self, index: usize) -> &RigidBody {
        &self.world.bodies[self.robots[index].body]
    }

    /// The length of the coming rapier step, s: the world's step, or a part
    /// of it when the step is split; the drives, rapier and the energy meter
    /// all read it.
    ///
    /// Rapier ends each step by predicting, from each body's velocity, the
    /// box it sweeps over a step of the same length, and finds the next
    /// step's contacts in those boxes. After a part, that is a part's
    /// travel: a robot at 90 cm/s met a wall one whole step later than it
    /// should and sank 1 cm into it. So going back up to a whole step, every
    /// robot's collider is marked as changed (its offset from its body set
    /// to what it is), and rapier sweeps its box over the whole step again
    /// before it looks for contacts.
    pub fn set_part_dt(&mut self, dt_s: f32) {
        let longer = dt_s > self.world.integration_parameters.dt;
        self.world.integration_parameters.dt = dt_s;
        if longer {
            for robot in &self.robots {
                if let Some(collider) = self.world.colliders.get_mut(robot.collider) {
                    let offset = collider.position_wrt_parent().copied().unwrap_or_default();
                    collider.set_position_wrt_parent(offset);
                }
            }
        }
    }

    /// Apply every robot's drive for this step, robot `i` with
    /// `command_of(i)` (`None`: motors off), and remember each robot's
    /// velocity before the step for the contacts, in the same pass over the
    /// bodies. (A separate pass was 2% of a 10,000-hunter step.)
    pub fn actuate_all(
        &mut self,
        mut command_of: impl FnMut(usize) -> Option<crate::control::Twist>,
    ) {
        let count = self.robots.len();
        for index in 0..count {
            let velocity = self.world.bodies[self.robots[index].body].linvel();
            self.contacts.remember_velocity(index, count, velocity);
            self.actuate(index, command_of(index));
        }
        self.velocities_remembered = true;
    }

    /// Apply one robot's drive for this step (`None`: motors off).
    pub fn actuate(&mut self, index: usize, command: Option<crate::control::Twist>) {
        let dt = self.world.integration_parameters.dt;
        let robot = &mut self.robots[index];
        let touching = self
            .world
            .narrow_phase
            .contact_pairs_with(robot.collider)
            .next()
            .is_some();
        let in_solver = touching || self.grip_policy == GripPolicy::AlwaysInSolver;
        let grip = if in_solver {
            GripSolve::InSolver
        } else {
            GripSolve::OnBody
        };
        let body = &mut self.world.bodies[robot.body];
        robot.drive.actuate(body, command, grip, dt);
        // The floor's end of the grip joint sits under the robot (where it
        // will be half-way through the step), so the grip acts at the
        // robot's centre (rapier applies a joint's free axes at the second
        // frame) and only on its sideways motion.
        let under = in_solver.then(|| body.translation() + body.linvel() * (0.5 * dt));
        self.put_grip_in_solver(index, in_solver);
        if let Some(under) = under
            && let Some(grip) = self.robots[index].grip
            && let Some(joint) = self.world.impulse_joints.get_mut(grip, false)
        {
            joint
                .data
                .set_local_frame2(Pose::translation(under.x, under.y));
        }
    }

    /// Put robot `index`'s grip joint in rapier's solver or take it out
    /// (only a change touches the joint set).
    ///
    /// Out of the solver the joint is removed from rapier's set, not just
    /// disabled: rapier scans every joint in its set whenever the set
    /// changes, which at 10,000 robots cost a tenth of the physics step
    /// for joints that were almost all disabled. Put back, it starts from
    /// no impulse (the last one it had is stale).
    pub fn put_grip_in_solver(&mut self, index: usize, in_solver: bool) {
        let robot = &mut self.robots[index];
        if robot.grip_in_solver() == in_solver {
            return;
        }
        if in_solver {
            robot.grip = Some(self.world.impulse_joints.insert(
                robot.body,
                self.floor,
                *robot.grip_joint,
                false,
            ));
        } else if let Some(grip) = robot.grip.take()
            && let Some(joint) = self.world.impulse_joints.remove(grip, false)
        {
            // Keep where its floor end was, as a disabled joint would.
            *robot.grip_joint = joint.data;
        }
    }

    /// Advance rapier by its step ([`PhysicsScene::set_part_dt`]) to
    /// `time_after_s`: a whole step, or one part of a split one (the first
    /// part of a step has `first_part`). Records
    /// the contacts that start, go on and end in it, and counts the starts;
    /// [`PhysicsScene::contact_changes`] holds every part's.
    pub fn step_physics(&mut self, time_after_s: f64, first_part: bool) -> CollisionCounts {
        if first_part {
            self.contacts.begin_step();
        }
        if !std::mem::take(&mut self.velocities_remembered) {
            self.contacts.before_step(&self.world, &self.robots);
        }
        self.world.step_with_events(&(), &self.contacts);
        self.contacts
            .after_step(&self.world, &self.robots, time_after_s)
    }

    /// Energy the robot's motors drew in the last step (internal units),
    /// and the robot's body, found once (the measure stage reads both for
    /// every robot after every step).
    pub fn drawn_energy_and_body(&self, index: usize) -> (f64, &RigidBody) {
        let robot = &self.robots[index];
        let body = &self.world.bodies[robot.body];
        let energy = robot
            .drive
            .drawn_energy(body, self.world.integration_parameters.dt);
        (energy, body)
    }
}
