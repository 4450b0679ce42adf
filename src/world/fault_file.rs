//! `[[faults]]` entries: what goes wrong during a hunt, to which robot, and when.

use serde::{Deserialize, Serialize};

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
