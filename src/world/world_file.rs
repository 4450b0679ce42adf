//! The world file as written on disk: strict TOML structures with documented defaults.
//!
//! Units throughout: length in centimetres (1 unit = 1 cm, so the paper's
//! 600 x 280 platform is 6 m x 2.8 m), time in seconds, mass in kilograms,
//! force in newtons, angles in degrees in the file and radians inside.

use serde::{Deserialize, Serialize};

/// The whole world file. Every table is optional and has the defaults of the
/// paper's Table 1 set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldFile {
    /// Seed of the run's single RNG stream (spawn, patrol, noise, message loss).
    #[serde(default)]
    pub seed: u64,
    /// Which hunter controller drives the hunters.
    #[serde(default)]
    pub algorithm: Algorithm,
    #[serde(default)]
    /// `[arena]`.
    pub arena: ArenaFile,
    #[serde(default)]
    /// `[[obstacles]]`.
    pub obstacles: Vec<ObstacleFile>,
    #[serde(default)]
    /// `[hunters]`.
    pub hunters: HuntersFile,
    #[serde(default)]
    /// `[targets]`.
    pub targets: TargetsFile,
    #[serde(default)]
    /// `[sensing]`.
    pub sensing: SensingFile,
    #[serde(default)]
    /// `[communication]`.
    pub communication: CommunicationFile,
    #[serde(default)]
    /// `[formation]`.
    pub formation: FormationFile,
    #[serde(default)]
    /// `[capture]`.
    pub capture: CaptureFile,
    #[serde(default)]
    /// `[energy]`.
    pub energy: EnergyFile,
    #[serde(default)]
    /// `[timing]`.
    pub timing: TimingFile,
    #[serde(default)]
    /// `[physics]`.
    pub physics: PhysicsFile,
    #[serde(default)]
    /// `[logging]`.
    pub logging: LoggingFile,
    /// Only read when `algorithm = "scripted"`.
    #[serde(default)]
    pub scripted: ScriptedFile,
    /// Faults injected during the run (`[[faults]]`).
    #[serde(default)]
    pub faults: Vec<FaultFile>,
}

/// What goes wrong during a hunt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// A robot stops dead (brakes to rest, no decisions, no radio) for good.
    Stop,
    /// The radio is off everywhere, or in `region_cm`, for `duration_s`.
    Blackout,
    /// Each message copy is lost with `drop_probability` for `duration_s`.
    MessageLoss,
    /// Every message takes `latency_s` longer for `duration_s`.
    Latency,
    /// Hunters miss a target they should see with `probability` for `duration_s`.
    SensorMiss,
    /// A robot's wheel-speed limit drops to `max_wheel_speed_cm_s`.
    WeakMotor,
}

/// Which robot a fault hits: an index, `"leader"` (the leader of the first
/// target that has one) or `"follower"` (the lowest index follower of the
/// first target that has one). A fault on a role waits from its start time
/// until some robot has that role.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum FaultRobot {
    /// A robot index.
    Index(usize),
    /// `"leader"` or `"follower"` of the first target.
    Role(String),
}

impl<'de> Deserialize<'de> for FaultRobot {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RobotVisitor;
        impl serde::de::Visitor<'_> for RobotVisitor {
            type Value = FaultRobot;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a robot index (0 or more), \"leader\" or \"follower\"")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<FaultRobot, E> {
                usize::try_from(v)
                    .map(FaultRobot::Index)
                    .map_err(|_| E::custom(format!("robot index {v} is too large")))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<FaultRobot, E> {
                u64::try_from(v)
                    .map_err(|_| {
                        E::custom(format!(
                            "robot {v}: give a robot index (0 or more), \"leader\" or \"follower\""
                        ))
                    })
                    .and_then(|v| self.visit_u64(v))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<FaultRobot, E> {
                Ok(FaultRobot::Role(v.to_owned()))
            }
        }
        deserializer.deserialize_any(RobotVisitor)
    }
}

/// One `[[faults]]` entry. It starts at `at_s`, or at a time drawn from
/// the run's RNG in `random_at_s = [from, to]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultFile {
    /// What goes wrong.
    pub kind: FaultKind,
    /// The robot, for `stop` and `weak_motor`.
    pub robot: Option<FaultRobot>,
    /// When it starts, s.
    pub at_s: Option<f64>,
    #[serde(default, deserialize_with = "crate::world::exact_array::window")]
    /// A random start in `[from, to]`, s.
    pub random_at_s: Option<[f64; 2]>,
    /// How long the fault lasts (default: to the end of the run).
    pub duration_s: Option<f64>,
    #[serde(default, deserialize_with = "crate::world::exact_array::region")]
    /// `[x_min, y_min, x_max, y_max]`, cm, for a local blackout.
    pub region_cm: Option<[f64; 4]>,
    /// For `message_loss`: chance each copy is lost.
    pub drop_probability: Option<f64>,
    /// For `latency`: extra delay per message, s.
    pub latency_s: Option<f64>,
    /// For `sensor_miss`: chance a visible target is missed.
    pub probability: Option<f64>,
    /// For `weak_motor`: the lowered wheel-speed limit, cm/s.
    pub max_wheel_speed_cm_s: Option<f64>,
}

/// Hunter controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    /// The paper's adaptive rigid formation (virtual slots at walls).
    #[default]
    Adaptive,
    /// The traditional rigid formation baseline (regular polygon).
    Rigid,
    /// Patrol only (random walk that spreads hunters out); never hunts.
    Patrol,
    /// A fixed piecewise-constant twist from `[scripted]` (physics tests).
    Scripted,
}

impl Algorithm {
    /// Its name in world files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Adaptive => "adaptive",
            Algorithm::Rigid => "rigid",
            Algorithm::Patrol => "patrol",
            Algorithm::Scripted => "scripted",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[arena]`: the platform and its walls.
pub struct ArenaFile {
    /// Platform width, cm.
    pub width_cm: f64,
    /// Platform height, cm.
    pub height_cm: f64,
    /// Thickness of the four boundary walls, outside the arena.
    pub wall_thickness_cm: f64,
    /// The walls' bounciness (0 = plastic, 1 = elastic). A contact bounces
    /// with the mean of its two surfaces' restitutions and rubs with the
    /// mean of their frictions (rapier's `Average` combine rule): a robot
    /// of restitution 0.3 against a wall of 0.3 bounces with 0.3.
    pub restitution: f64,
    /// The walls' Coulomb friction coefficient against a robot's body.
    pub friction: f64,
}

impl Default for ArenaFile {
    fn default() -> Self {
        Self {
            width_cm: 600.0,
            height_cm: 280.0,
            wall_thickness_cm: 20.0,
            restitution: WALL_RESTITUTION,
            friction: WALL_FRICTION,
        }
    }
}

/// Default restitution of walls and obstacles: that of a robot, so a robot
/// bounces off a wall as it is configured to.
pub const WALL_RESTITUTION: f64 = 0.3;
/// Default friction of walls and obstacles against a robot's body.
pub const WALL_FRICTION: f64 = 0.3;

/// A fixed obstacle. `shape` selects which of the size keys apply.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    /// Box, disc or polygon.
    pub shape: ObstacleShape,
    /// Centre of the obstacle (its local origin for polygons).
    pub x_cm: f64,
    /// Centre y, cm.
    pub y_cm: f64,
    #[serde(default)]
    /// Rotation, degrees.
    pub angle_deg: f64,
    /// box: half extents.
    pub half_width_cm: Option<f64>,
    /// Half height of a box, cm.
    pub half_height_cm: Option<f64>,
    /// disc: radius.
    pub radius_cm: Option<f64>,
    /// polygon: vertices in the obstacle's frame, convex, counter-clockwise or not.
    #[serde(default, deserialize_with = "crate::world::exact_array::points")]
    pub points_cm: Option<Vec<[f64; 2]>>,
    /// Bounciness (default: the arena's walls', `arena.restitution`).
    pub restitution: Option<f64>,
    /// Friction against a robot's body (default: `arena.friction`).
    pub friction: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
/// An obstacle's shape.
pub enum ObstacleShape {
    /// A box (`half_width_cm`, `half_height_cm`).
    Box,
    /// A disc (`radius_cm`).
    Disc,
    /// A convex polygon (`points_cm`).
    Polygon,
}

/// Physical model of one kind of robot: a disc on two driven wheels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotModelFile {
    /// Body radius (paper: robot size 10, so radius 5).
    pub radius_cm: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Distance between the two wheels' ground contacts.
    pub wheel_base_cm: f64,
    /// Wheel speed limit, cm/s.
    pub max_wheel_speed_cm_s: f64,
    /// Wheel acceleration limit, cm/s^2.
    pub max_wheel_accel_cm_s2: f64,
    /// Largest traction force one wheel can exert.
    pub max_drive_force_n: f64,
    /// Coulomb friction coefficient resisting sideways slip.
    pub lateral_grip: f64,
    /// Bounciness in collisions (0 = plastic, 1 = elastic).
    pub restitution: f64,
    /// Rolling-resistance coefficient: a force of `rolling_resistance * m * g`
    /// opposes forward motion.
    pub rolling_resistance: f64,
    /// Fraction of drawn energy that becomes wheel work, for the mechanical
    /// meter only (`energy.meter = "mechanical"`; the electrical meter
    /// models the motor's losses itself).
    pub drive_efficiency: f64,
    /// Radius of the driven wheels: the lever between a wheel's traction
    /// force and its motor's torque.
    pub wheel_radius_cm: f64,
    /// Each wheel's DC gearmotor, for the electrical energy meter.
    pub motor: MotorFile,
}

/// A brushed DC gearmotor, seen at its gearbox's output shaft. Electrical
/// power is `torque * speed + I^2 R` with `I = torque / k_t`, per wheel,
/// plus the robot's constant electronics draw.
///
/// Defaults: Pololu's 75:1 Micro Metal Gearmotor HPCB 12V (datasheet: 12 V,
/// no load 450 RPM at 80 mA; stall, extrapolated, 1.0 kg cm at 0.75 A), so
/// `R = 12 V / 0.75 A = 16 ohm` and `k_t = 0.0981 N m / 0.75 A = 0.131 N m/A`
/// (the gearbox's losses at stall are in this `k_t`). With a 1.6 cm wheel
/// the default robot's 1 N traction limit is 0.16 kg cm, a sixth of stall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MotorFile {
    /// Torque per ampere at the output shaft, N m / A.
    pub torque_constant_n_m_per_a: f64,
    /// Winding resistance, ohm.
    pub winding_resistance_ohm: f64,
    /// The robot's electronics (sensors, radio, controller): a constant draw, W.
    pub electronics_power_w: f64,
    /// A braking motor returns its mechanical power to the battery (less
    /// its copper losses). Off: braking costs its copper losses only.
    pub regenerative_braking: bool,
}

impl Default for MotorFile {
    fn default() -> Self {
        Self {
            torque_constant_n_m_per_a: 0.0981 / 0.75,
            winding_resistance_ohm: 16.0,
            electronics_power_w: 0.0,
            regenerative_braking: false,
        }
    }
}

impl Default for RobotModelFile {
    fn default() -> Self {
        Self {
            radius_cm: 5.0,
            mass_kg: 0.3,
            wheel_base_cm: 8.0,
            max_wheel_speed_cm_s: 30.0,
            max_wheel_accel_cm_s2: 60.0,
            max_drive_force_n: 1.0,
            lateral_grip: 0.8,
            restitution: 0.3,
            rolling_resistance: 0.02,
            drive_efficiency: 0.8,
            wheel_radius_cm: 1.6,
            motor: MotorFile::default(),
        }
    }
}

/// Where robots start: a random non-overlapping placement inside `region_cm`
/// (`[x_min, y_min, x_max, y_max]`, default the whole arena), or explicit
/// `poses` (`[x_cm, y_cm, heading_deg]` each, count must match).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpawnFile {
    #[serde(deserialize_with = "crate::world::exact_array::region")]
    /// `[x_min, y_min, x_max, y_max]`, cm: random poses inside.
    pub region_cm: Option<[f64; 4]>,
    #[serde(deserialize_with = "crate::world::exact_array::poses")]
    /// `[[x_cm, y_cm, heading_deg], ...]`: one pose per robot.
    pub poses: Option<Vec<[f64; 3]>>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[hunters]`.
pub struct HuntersFile {
    /// How many hunters.
    pub count: usize,
    /// Where they start.
    pub spawn: SpawnFile,
    /// Their body and drive.
    pub model: RobotModelFile,
}

impl Default for HuntersFile {
    fn default() -> Self {
        Self {
            count: 10,
            spawn: SpawnFile::default(),
            model: RobotModelFile::default(),
        }
    }
}

/// How targets move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetPolicy {
    /// Flee the hunters it senses through the widest way out that neither
    /// a hunter nor a wall or obstacle blocks (gaps between a hunter and a
    /// wall included).
    #[default]
    Escape,
    /// The paper's policy: flee the hunters, head for the widest angular gap
    /// between them, pushed off walls but blind to the gaps they leave.
    #[serde(rename = "paper_escape")]
    PaperEscape,
    /// Random walk, ignoring hunters.
    Wander,
    /// Stand still (drive holds zero speed).
    Still,
    /// Play the `[scripted]` segments, like scripted hunters (physics tests).
    Scripted,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[targets]`.
pub struct TargetsFile {
    /// How many targets.
    pub count: usize,
    /// Where they start.
    pub spawn: SpawnFile,
    /// V_T: the target never commands more than this forward speed.
    pub max_speed_cm_s: f64,
    /// How far the target senses hunters (default: the hunters' detection radius).
    pub sensing_radius_cm: Option<f64>,
    /// How they flee.
    pub policy: TargetPolicy,
    /// Targets flee together (an escape alliance) instead of separately.
    pub alliance: bool,
    /// Their body and drive.
    pub model: RobotModelFile,
}

impl Default for TargetsFile {
    fn default() -> Self {
        Self {
            count: 1,
            spawn: SpawnFile::default(),
            max_speed_cm_s: 20.0,
            sensing_radius_cm: None,
            policy: TargetPolicy::Escape,
            alliance: false,
            model: RobotModelFile::default(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[sensing]`.
pub struct SensingFile {
    /// r: a hunter sees a target whose body lies within this distance.
    pub detection_radius_cm: f64,
    /// Standard deviation of Gaussian noise added to sensed positions.
    pub position_noise_cm: f64,
}

impl Default for SensingFile {
    fn default() -> Self {
        Self {
            detection_radius_cm: 33.0,
            position_noise_cm: 0.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[communication]`.
pub struct CommunicationFile {
    /// R: messages reach hunters within this distance (the paper needs R >= 2r).
    pub range_cm: f64,
    /// Delay between sending and delivery.
    pub latency_s: f64,
    /// Probability that one message is lost.
    pub drop_probability: f64,
    /// The leader re-sends an unacknowledged assignment after this long.
    pub resend_period_s: f64,
}

impl Default for CommunicationFile {
    fn default() -> Self {
        Self {
            range_cm: 100.0,
            latency_s: 0.05,
            drop_probability: 0.0,
            resend_period_s: 0.3,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[formation]`.
pub struct FormationFile {
    /// rho: the preset formation radius.
    pub radius_cm: f64,
    /// k: the radius factor; slots lie on a circle of radius k * rho.
    pub radius_factor: f64,
    /// Minimum team for a target in the Center, at a Border, in a Corner.
    pub min_hunters_center: usize,
    /// Minimum team against a border.
    pub min_hunters_border: usize,
    /// Minimum team in a corner.
    pub min_hunters_corner: usize,
    /// Targets closer than this to each other are hunted as one group.
    pub group_distance_cm: f64,
    /// f1: the time constant with which the formation center converges on
    /// the target, while it also follows the target's displacement.
    pub center_time_constant_s: f64,
}

impl Default for FormationFile {
    fn default() -> Self {
        Self {
            radius_cm: 20.0,
            radius_factor: 1.0,
            min_hunters_center: 8,
            min_hunters_border: 5,
            min_hunters_corner: 3,
            group_distance_cm: 25.0,
            center_time_constant_s: 0.5,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[capture]`.
pub struct CaptureFile {
    /// A hunter blocks a direction when its body is within this distance of the target's.
    pub distance_cm: f64,
    /// The enclosure must hold this long.
    pub hold_s: f64,
    /// What a captured target does: stops (the paper's Step 9) or keeps
    /// trying to escape, so that the hold of the formation is measured.
    pub captured_target: CapturedTarget,
    /// With `captured_target = "keeps_escaping"`: a capture counts as
    /// contained when the target has not broken out this long after it.
    pub contained_for_s: f64,
}

impl Default for CaptureFile {
    fn default() -> Self {
        Self {
            distance_cm: 30.0,
            hold_s: 1.0,
            captured_target: CapturedTarget::Stops,
            contained_for_s: 10.0,
        }
    }
}

/// What a target does once it is captured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CapturedTarget {
    /// It stops moving and the run ends at the last capture (the paper).
    #[default]
    Stops,
    /// It keeps its escape policy; the run goes on for `contained_for_s`
    /// after the last capture and records every break-out.
    KeepsEscaping,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[energy]`.
pub struct EnergyFile {
    /// Energy each robot may draw, in energy units (paper: 100).
    pub budget: f64,
    /// How many joules one energy unit is.
    pub unit_j: f64,
    /// What a robot's motors are charged.
    pub meter: EnergyMeter,
}

impl Default for EnergyFile {
    fn default() -> Self {
        Self {
            budget: 100.0,
            unit_j: 0.1,
            meter: EnergyMeter::Electrical,
        }
    }
}

/// How drawn energy is metered.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EnergyMeter {
    /// The DC motor model ([`MotorFile`]): mechanical power where positive
    /// (or returned with regenerative braking), plus copper losses `I^2 R`
    /// and the electronics draw. A stalled motor pays its copper losses.
    #[default]
    Electrical,
    /// Wheel work alone, `|F u| / drive_efficiency` (a stalled wheel costs
    /// nothing): what the paper's energy figures were reproduced with.
    Mechanical,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[timing]`.
pub struct TimingFile {
    /// Physics step, s.
    pub physics_dt_s: f64,
    /// Sensing and controllers run once per control period (a multiple of dt).
    pub control_period_s: f64,
    /// Time limit, s.
    pub max_time_s: f64,
}

impl Default for TimingFile {
    fn default() -> Self {
        Self {
            physics_dt_s: 1.0 / 60.0,
            control_period_s: 0.1,
            max_time_s: 300.0,
        }
    }
}

/// rapier's solver, as the step resolves contacts, grip and drive forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsFile {
    /// Solver substeps per physics step (rapier's `num_solver_iterations`:
    /// each one integrates a fraction of the step and solves every
    /// constraint again).
    pub substeps: usize,
    /// Projected Gauss-Seidel sweeps over the constraints in each substep
    /// (rapier's `num_internal_pgs_iterations`).
    pub solver_iterations: usize,
    /// Stiffness of contacts between robots, as the natural frequency of
    /// the spring rapier's soft contacts behave like, Hz (rapier's
    /// `contact_softness`). Contacts with walls and obstacles are twice as
    /// stiff. rapier's 30 Hz let a 5 kg hunter with a 50 N motor press a
    /// target 0.69 cm into itself against a wall; at 60 Hz the overlap
    /// stays within the invariants' 0.5 cm.
    pub contact_frequency_hz: f64,
    /// Damping ratio of that spring (rapier: 10).
    pub contact_damping_ratio: f64,
}

impl Default for PhysicsFile {
    fn default() -> Self {
        Self {
            substeps: 4,
            solver_iterations: 1,
            contact_frequency_hz: 60.0,
            contact_damping_ratio: 10.0,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[logging]`.
pub struct LoggingFile {
    /// Frames per simulated second written to the MCAP log.
    pub rate_hz: f64,
}

impl Default for LoggingFile {
    fn default() -> Self {
        Self { rate_hz: 30.0 }
    }
}

/// A piecewise-constant twist, played by every hunter when `algorithm =
/// "scripted"` and by every target whose policy is `"scripted"`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScriptedFile {
    /// Played in order from t = 0.
    pub segments: Vec<ScriptSegmentFile>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
/// One segment of a script.
pub struct ScriptSegmentFile {
    /// How long it lasts, s.
    pub duration_s: f64,
    #[serde(default)]
    /// Forward speed, cm/s.
    pub v_cm_s: f64,
    #[serde(default)]
    /// Turn rate, rad/s.
    pub omega_rad_s: f64,
    /// false: motors off, the robot coasts (no drive force, no energy).
    #[serde(default = "default_true")]
    pub drive: bool,
}

fn default_true() -> bool {
    true
}
