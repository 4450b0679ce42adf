//! The hunt's settings tables: `[sensing]`, `[communication]`, `[formation]`, `[capture]`, `[energy]`, `[timing]`, `[physics]` and `[logging]`.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
/// `[sensing]`.
pub struct SensingFile {
    /// r: a hunter sees a target whose body lies within this distance.
    pub detection_radius_cm: f64,
    /// Standard deviation of Gaussian noise added to sensed positions.
    pub position_noise_cm: f64,
    /// Robots' bodies block sight as walls and obstacles do: a robot is
    /// seen only when the line from the sensing robot's centre to its
    /// centre meets its body first (hunters and targets alike). Off (the
    /// paper's worlds): hunters are seen through everything and targets
    /// through robots, but not through walls or obstacles.
    pub robots_block_sight: bool,
}

impl Default for SensingFile {
    fn default() -> Self {
        Self {
            detection_radius_cm: 33.0,
            position_noise_cm: 0.0,
            robots_block_sight: false,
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
    /// A body between sender and receiver (a robot, a wall or an obstacle
    /// on the line between their centres) blocks a message copy, as in
    /// ARGoS's range-and-bearing medium with `check_occlusions`. Off: the
    /// radio reaches through everything within range.
    pub bodies_block_radio: bool,
}

impl Default for CommunicationFile {
    fn default() -> Self {
        Self {
            range_cm: 100.0,
            latency_s: 0.05,
            drop_probability: 0.0,
            resend_period_s: 0.3,
            bodies_block_radio: false,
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
    /// The DC motor model ([`MotorFile`](crate::world::MotorFile)): mechanical power where positive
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
    /// Equal substeps a step is split into when it holds a robot-robot
    /// impact, each with its own actuation, physics and metering (1: never
    /// split). At 8, a side strike at the default step slides within 2% of
    /// its converged slide (docs/physics.md).
    pub impact_substeps: usize,
    /// Closing speed above which two robots meeting is an impact whose step
    /// is split, cm/s.
    pub impact_speed_cm_s: f64,
}

impl Default for PhysicsFile {
    fn default() -> Self {
        Self {
            substeps: 4,
            solver_iterations: 1,
            contact_frequency_hz: 60.0,
            contact_damping_ratio: 10.0,
            impact_substeps: 8,
            impact_speed_cm_s: 5.0,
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
