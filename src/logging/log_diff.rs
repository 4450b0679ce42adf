//! Compares two logs of the same world frame by frame: per robot the largest position, heading and energy difference and when, the first divergence beyond a tolerance, and whether the captures agree.

use std::collections::BTreeMap;

use crate::control::tracking::wrap_angle;
use crate::error::{CorralError, Result};
use crate::logging::corral_messages::RobotState;
use crate::logging::log_reader::LogFile;

/// The largest difference of one quantity and when it happened.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LargestDifference {
    /// The largest difference.
    pub value: f64,
    /// When it was, s.
    pub time_s: f64,
}

impl LargestDifference {
    fn update(&mut self, value: f64, time_s: f64) {
        if value > self.value {
            *self = Self { value, time_s };
        }
    }
}

/// One robot's largest differences over the common frames.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotDifference {
    /// The robot (index).
    pub robot: u32,
    /// Position, cm.
    pub position_cm: LargestDifference,
    /// Heading, rad.
    pub heading_rad: LargestDifference,
    /// Energy used, fraction of the budget.
    pub energy_used: LargestDifference,
}

/// One row of the deviation over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Deviation {
    /// When, s.
    pub time_s: f64,
    /// Which robot (index).
    pub robot: u32,
    /// Position difference, cm.
    pub position_cm: f64,
    /// Heading difference, rad.
    pub heading_rad: f64,
    /// Energy difference, fraction of the budget.
    pub energy_used: f64,
}

/// How the two runs ended: (outcome, capture time) of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Endings {
    /// Log a's outcome and capture time.
    pub a: (String, String),
    /// Log b's.
    pub b: (String, String),
}

impl Endings {
    /// Both ended the same way at the same time.
    pub fn agree(&self) -> bool {
        self.a == self.b
    }
}

/// What `corral diff` found.
#[derive(Debug, Clone, PartialEq)]
pub struct LogDiff {
    /// Frames both logs have, compared.
    pub frames: usize,
    /// Each robot's largest differences.
    pub robots: Vec<RobotDifference>,
    /// The first frame where a robot's pose differs beyond the tolerance
    /// (any bit, at tolerance 0): (time, robot, position difference).
    pub first_divergence: Option<(f64, u32, f64)>,
    /// How each run ended.
    pub endings: Endings,
    /// Frames where a robot differs beyond the tolerance.
    pub deviations: Vec<Deviation>,
    /// Frames one log has and the other does not: (count, first time s),
    /// for a and for b. Two logs of different lengths differ.
    pub only_in_a: (usize, Option<f64>),
    /// The same for b.
    pub only_in_b: (usize, Option<f64>),
}

impl LogDiff {
    /// Within tolerance: the same frames, no divergence and the same endings.
    pub fn within_tolerance(&self) -> bool {
        self.first_divergence.is_none()
            && self.endings.agree()
            && self.only_in_a.0 == 0
            && self.only_in_b.0 == 0
    }
}

/// Frames of `frames` at times `other` lacks: how many, and the first.
fn unmatched(
    frames: &BTreeMap<u64, Vec<RobotState>>,
    other: &BTreeMap<u64, Vec<RobotState>>,
) -> (usize, Option<f64>) {
    let mut times = frames.keys().filter(|t| !other.contains_key(t));
    let first = times.next().map(|&t| t as f64 * 1e-9);
    (first.map_or(0, |_| 1 + times.count()), first)
}

/// Every frame of `frames` names robots 0 .. n once each, n the first
/// frame's count.
fn check_frames(frames: &BTreeMap<u64, Vec<RobotState>>, path: &std::path::Path) -> Result<()> {
    let robots = frames.values().next().map_or(0, Vec::len);
    for (time, states) in frames {
        let mut ids: Vec<u32> = states.iter().map(|s| s.id).collect();
        ids.sort_unstable();
        if ids.len() != robots || ids.iter().enumerate().any(|(k, &id)| id as usize != k) {
            return Err(CorralError::Log {
                path: path.to_owned(),
                message: format!(
                    "the frame at {:.6} s does not name each of its {robots} robots once (ids {})",
                    *time as f64 * 1e-9,
                    short_list(&ids)
                ),
            });
        }
    }
    Ok(())
}

/// Up to eight ids, then how many more.
fn short_list(ids: &[u32]) -> String {
    let shown: Vec<String> = ids.iter().take(8).map(ToString::to_string).collect();
    if ids.len() > 8 {
        format!("{}, ... {} more", shown.join(", "), ids.len() - 8)
    } else {
        shown.join(", ")
    }
}

fn by_time(states: Vec<(u64, RobotState)>) -> BTreeMap<u64, Vec<RobotState>> {
    let mut frames: BTreeMap<u64, Vec<RobotState>> = BTreeMap::new();
    for (time, state) in states {
        frames.entry(time).or_default().push(state);
    }
    frames
}

fn ending(log: &LogFile) -> Result<(String, String)> {
    let overview = log.overview()?;
    let outcome = overview.metadata.get("corral.outcome");
    let get = |key: &str| {
        outcome
            .and_then(|m| m.get(key))
            .cloned()
            .unwrap_or_else(|| "not recorded".to_owned())
    };
    Ok((get("outcome"), get("capture_time_s")))
}

/// Compare `a` and `b`, which must be logs of the same world with the same
/// robots; `tolerance_cm` 0 means bit for bit.
pub fn diff(a: &LogFile, b: &LogFile, tolerance_cm: f64) -> Result<LogDiff> {
    let bad = |message: String| CorralError::Log {
        path: b.path.clone(),
        message,
    };
    let (world_a, world_b) = (a.world()?, b.world()?);
    let frames_a = by_time(a.robot_states()?);
    let frames_b = by_time(b.robot_states()?);
    check_frames(&frames_a, &a.path)?;
    check_frames(&frames_b, &b.path)?;
    let count =
        |frames: &BTreeMap<u64, Vec<RobotState>>| frames.values().next().map_or(0, Vec::len);
    if count(&frames_a) != count(&frames_b) {
        return Err(bad(format!(
            "logs {} robots but {} logs {}: not the same world",
            count(&frames_b),
            a.path.display(),
            count(&frames_a)
        )));
    }
    if world_a.1 != world_b.1 {
        return Err(bad(format!(
            "its world file ({}) differs from that of {} ({}): diff compares runs of one world",
            world_b.0,
            a.path.display(),
            world_a.0
        )));
    }
    let mut robots: BTreeMap<u32, RobotDifference> = BTreeMap::new();
    let mut first_divergence = None;
    let mut deviations = Vec::new();
    let mut frames = 0;
    for (time, states_a) in &frames_a {
        let Some(states_b) = frames_b.get(time) else {
            continue;
        };
        frames += 1;
        let time_s = *time as f64 * 1e-9;
        for state_a in states_a {
            let Some(state_b) = states_b.iter().find(|s| s.id == state_a.id) else {
                return Err(bad(format!(
                    "robot {} missing at {time_s:.6} s",
                    state_a.id
                )));
            };
            let position_cm = f64::from(state_a.x_cm - state_b.x_cm)
                .hypot(f64::from(state_a.y_cm - state_b.y_cm));
            let heading_rad =
                wrap_angle(f64::from(state_a.heading_rad) - f64::from(state_b.heading_rad)).abs();
            let energy_used = (state_a.energy_used - state_b.energy_used).abs();
            let entry = robots.entry(state_a.id).or_insert_with(|| RobotDifference {
                robot: state_a.id,
                ..Default::default()
            });
            entry.position_cm.update(position_cm, time_s);
            entry.heading_rad.update(heading_rad, time_s);
            entry.energy_used.update(energy_used, time_s);
            let bits_differ = [
                (state_a.x_cm, state_b.x_cm),
                (state_a.y_cm, state_b.y_cm),
                (state_a.heading_rad, state_b.heading_rad),
            ]
            .iter()
            .any(|(x, y)| x.to_bits() != y.to_bits());
            let beyond = if tolerance_cm > 0.0 {
                position_cm > tolerance_cm
            } else {
                bits_differ
            };
            if beyond && first_divergence.is_none() {
                first_divergence = Some((time_s, state_a.id, position_cm));
            }
            deviations.push(Deviation {
                time_s,
                robot: state_a.id,
                position_cm,
                heading_rad,
                energy_used,
            });
        }
    }
    if frames == 0 {
        return Err(bad(format!(
            "no frame at the same time as {} (different log rates?)",
            a.path.display()
        )));
    }
    Ok(LogDiff {
        frames,
        robots: robots.into_values().collect(),
        first_divergence,
        endings: Endings {
            a: ending(a)?,
            b: ending(b)?,
        },
        deviations,
        only_in_a: unmatched(&frames_a, &frames_b),
        only_in_b: unmatched(&frames_b, &frames_a),
    })
}
