//! One trial's numbers (one algorithm on one seed) and their CSV row.

use crate::error::{CorralError, Result};
use crate::metrics::{Outcome, RunSummary};

/// What a comparison keeps of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    /// The world's file name.
    pub world: String,
    /// The contender's name.
    pub algorithm: String,
    /// The run's seed.
    pub seed: u64,
    /// How the run ended.
    pub outcome: Outcome,
    /// When the last target was captured, s (`None`: not captured).
    pub capture_time_s: Option<f64>,
    /// Simulated time at the end of the run, s.
    pub sim_time_s: f64,
    /// Mean hunter energy used, as a fraction of the budget: up to the
    /// capture when the run went on after it.
    pub energy_used: f64,
    /// Contact starts: robot-robot (all kinds), robot-wall, and the
    /// split of the robot pairs and of obstacles (the last four columns).
    pub collisions_robot_robot: u64,
    /// Contacts of a robot with an arena wall.
    pub collisions_robot_wall: u64,
    /// Mean distance driven by a hunter, cm.
    pub hunter_distance_cm: f64,
    /// The run's fastest impact, cm/s: up to the capture when the run went
    /// on after it.
    pub max_impact_speed_cm_s: f64,
    /// Hunters in the run: the team the algorithm had.
    pub hunters: usize,
    /// With targets that keep escaping: every capture held for
    /// `capture.contained_for_s` (`None`: not measured, or no capture).
    pub contained: Option<bool>,
    /// The captured targets' mean distance to the nearest wall or obstacle
    /// at capture, cm (`None` without a capture).
    pub capture_clearance_cm: Option<f64>,
    /// Contacts of a robot with an obstacle.
    pub collisions_robot_obstacle: u64,
    /// Contacts between two hunters.
    pub collisions_hunter_hunter: u64,
    /// Contacts between a hunter and a target.
    pub collisions_hunter_target: u64,
    /// Contacts between two targets.
    pub collisions_target_target: u64,
    /// With targets that keep escaping: contact starts (robot-robot,
    /// robot-wall and robot-obstacle) after the capture, in the hold that
    /// watches containment; the columns above stop at the capture.
    pub hold_contacts: Option<u64>,
    /// With targets that keep escaping: mean hunter energy used after the
    /// capture, fraction of the budget.
    pub hold_energy_used: Option<f64>,
}

/// The first line of `trials.csv`: the columns, in order.
pub const CSV_HEADER: &str = "world,algorithm,seed,outcome,capture_time_s,sim_time_s,energy_used,collisions_robot_robot,collisions_robot_wall,hunter_distance_cm,max_impact_speed_cm_s,hunters,contained,capture_clearance_cm,collisions_robot_obstacle,collisions_hunter_hunter,collisions_hunter_target,collisions_target_target,hold_contacts,hold_energy_used";

/// Fields in a row of [`CSV_HEADER`].
const CSV_FIELDS: usize = 20;
/// Fields in a row written before the hold's own columns: still read.
const CSV_FIELDS_WITHOUT_HOLD: usize = 18;

impl TrialResult {
    /// The row of one finished run of `world`.
    pub fn from_summary(world: &str, summary: &RunSummary) -> Self {
        let hunters: Vec<f64> = summary
            .robots
            .iter()
            .filter(|r| r.kind == "hunter")
            .map(|r| r.distance_cm)
            .collect();
        // Every column counts up to the capture when the run went on after
        // it; the hold after it has columns of its own.
        let collisions = summary.collisions_at_capture.unwrap_or(summary.collisions);
        Self {
            world: world.to_owned(),
            algorithm: summary.algorithm.clone(),
            seed: summary.seed,
            outcome: summary.outcome,
            capture_time_s: summary.capture_time_s,
            sim_time_s: summary.sim_time_s,
            energy_used: summary
                .hunter_energy_used_at_capture_mean
                .unwrap_or(summary.hunter_energy_used_mean),
            collisions_robot_robot: collisions.robot_robot,
            collisions_robot_wall: collisions.robot_wall,
            hunter_distance_cm: if hunters.is_empty() {
                0.0
            } else {
                hunters.iter().sum::<f64>() / hunters.len() as f64
            },
            max_impact_speed_cm_s: summary
                .max_impact_speed_at_capture_cm_s
                .unwrap_or(summary.max_impact_speed_cm_s),
            hunters: summary.robots.iter().filter(|r| r.kind == "hunter").count(),
            contained: {
                let captured = summary.targets.iter().filter(|t| t.captured);
                let known: Option<Vec<bool>> = captured.map(|t| t.contained).collect();
                known
                    .filter(|k| !k.is_empty())
                    .map(|k| k.iter().all(|&c| c))
            },
            capture_clearance_cm: {
                let clearances: Vec<f64> = summary
                    .targets
                    .iter()
                    .filter_map(|t| t.capture_clearance_cm)
                    .collect();
                (!clearances.is_empty())
                    .then(|| clearances.iter().sum::<f64>() / clearances.len() as f64)
            },
            collisions_robot_obstacle: collisions.robot_obstacle,
            collisions_hunter_hunter: collisions.hunter_hunter,
            collisions_hunter_target: collisions.hunter_target,
            collisions_target_target: collisions.target_target,
            hold_contacts: summary
                .collisions_at_capture
                .map(|at| summary.collisions.contact_starts() - at.contact_starts()),
            hold_energy_used: summary
                .hunter_energy_used_at_capture_mean
                .map(|at| summary.hunter_energy_used_mean - at),
        }
    }

    /// The CSV row. Floats use Rust's shortest round-trip form, so parsing
    /// and re-writing a row gives the same bytes (what `merge` relies on).
    pub fn to_csv(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.world,
            self.algorithm,
            self.seed,
            self.outcome.name(),
            self.capture_time_s
                .map_or_else(String::new, |t| t.to_string()),
            self.sim_time_s,
            self.energy_used,
            self.collisions_robot_robot,
            self.collisions_robot_wall,
            self.hunter_distance_cm,
            self.max_impact_speed_cm_s,
            self.hunters,
            self.contained.map_or_else(String::new, |c| c.to_string()),
            self.capture_clearance_cm
                .map_or_else(String::new, |c| c.to_string()),
            self.collisions_robot_obstacle,
            self.collisions_hunter_hunter,
            self.collisions_hunter_target,
            self.collisions_target_target,
            self.hold_contacts
                .map_or_else(String::new, |c| c.to_string()),
            self.hold_energy_used
                .map_or_else(String::new, |e| e.to_string()),
        )
    }

    /// Parse line `line_number` of `file` (a `trials.csv`).
    pub fn from_csv(line: &str, file: &str, line_number: usize) -> Result<Self> {
        let bad = |what: &str| CorralError::Argument {
            what: format!("{file}: line {line_number}"),
            problem: format!("bad {what} in trials row `{line}`"),
        };
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != CSV_FIELDS && fields.len() != CSV_FIELDS_WITHOUT_HOLD {
            return Err(bad("field count"));
        }
        let optional = |k: usize| fields.get(k).copied().filter(|f| !f.is_empty());
        let outcome = match fields[3] {
            "captured" => Outcome::Captured,
            "escaped" => Outcome::Escaped,
            "timeout" => Outcome::Timeout,
            "interrupted" => Outcome::Interrupted,
            _ => return Err(bad("outcome")),
        };
        // Only finite numbers: a NaN or inf row is not a trial's.
        let float = |k: usize, what: &str| {
            fields[k]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(what))
        };
        let int = |k: usize, what: &str| fields[k].parse::<u64>().map_err(|_| bad(what));
        Ok(Self {
            world: fields[0].to_owned(),
            algorithm: fields[1].to_owned(),
            seed: int(2, "seed")?,
            outcome,
            capture_time_s: if fields[4].is_empty() {
                None
            } else {
                Some(float(4, "capture_time_s")?)
            },
            sim_time_s: float(5, "sim_time_s")?,
            energy_used: float(6, "energy_used")?,
            collisions_robot_robot: int(7, "collisions_robot_robot")?,
            collisions_robot_wall: int(8, "collisions_robot_wall")?,
            hunter_distance_cm: float(9, "hunter_distance_cm")?,
            max_impact_speed_cm_s: float(10, "max_impact_speed_cm_s")?,
            hunters: usize::try_from(int(11, "hunters")?).map_err(|_| bad("hunters"))?,
            contained: match fields[12] {
                "" => None,
                "true" => Some(true),
                "false" => Some(false),
                _ => return Err(bad("contained")),
            },
            capture_clearance_cm: if fields[13].is_empty() {
                None
            } else {
                Some(float(13, "capture_clearance_cm")?)
            },
            collisions_robot_obstacle: int(14, "collisions_robot_obstacle")?,
            collisions_hunter_hunter: int(15, "collisions_hunter_hunter")?,
            collisions_hunter_target: int(16, "collisions_hunter_target")?,
            collisions_target_target: int(17, "collisions_target_target")?,
            hold_contacts: match optional(18) {
                Some(_) => Some(int(18, "hold_contacts")?),
                None => None,
            },
            hold_energy_used: match optional(19) {
                Some(_) => Some(float(19, "hold_energy_used")?),
                None => None,
            },
        })
    }
}

/// A row for unit tests: `algorithm` on `seed` of a w.toml run with 8
/// hunters, captured at `capture_time_s` or timed out at 300 s, every
/// count zero.
#[cfg(test)]
pub(crate) fn test_row(
    algorithm: &str,
    seed: u64,
    capture_time_s: Option<f64>,
    energy_used: f64,
) -> TrialResult {
    TrialResult {
        world: "w.toml".into(),
        algorithm: algorithm.into(),
        seed,
        outcome: if capture_time_s.is_some() {
            Outcome::Captured
        } else {
            Outcome::Timeout
        },
        capture_time_s,
        sim_time_s: capture_time_s.unwrap_or(300.0),
        energy_used,
        collisions_robot_robot: 0,
        collisions_robot_wall: 0,
        hunter_distance_cm: 0.0,
        max_impact_speed_cm_s: 0.0,
        hunters: 8,
        contained: None,
        capture_clearance_cm: None,
        collisions_robot_obstacle: 0,
        collisions_hunter_hunter: 0,
        collisions_hunter_target: 0,
        collisions_target_target: 0,
        hold_contacts: None,
        hold_energy_used: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trip_is_byte_identical() {
        let trial = TrialResult {
            world: "paper.toml".into(),
            algorithm: "adaptive".into(),
            seed: 7,
            outcome: Outcome::Captured,
            capture_time_s: Some(12.716666666666667),
            sim_time_s: 12.716666666666667,
            energy_used: 0.0345678901234,
            collisions_robot_robot: 3,
            collisions_robot_wall: 1,
            hunter_distance_cm: 301.1,
            max_impact_speed_cm_s: 41.25,
            hunters: 10,
            contained: Some(false),
            capture_clearance_cm: Some(37.5),
            collisions_robot_obstacle: 2,
            collisions_hunter_hunter: 2,
            collisions_hunter_target: 1,
            collisions_target_target: 0,
            hold_contacts: Some(7),
            hold_energy_used: Some(0.125),
        };
        let row = trial.to_csv();
        let back = TrialResult::from_csv(&row, "t.csv", 2).unwrap();
        assert_eq!(back, trial);
        assert_eq!(back.to_csv(), row);
        assert!(TrialResult::from_csv("a,b", "t.csv", 3).is_err());
        let nan = row.replacen("0.0345678901234", "NaN", 1);
        assert!(TrialResult::from_csv(&nan, "t.csv", 4).is_err());
        // A row of a run without a hold, and one written before the hold
        // had columns, read as no hold.
        let without = TrialResult {
            hold_contacts: None,
            hold_energy_used: None,
            ..trial
        };
        let row = without.to_csv();
        assert!(row.ends_with(",0,,"), "{row}");
        assert_eq!(TrialResult::from_csv(&row, "t.csv", 5).unwrap(), without);
        let old = row.strip_suffix(",,").unwrap();
        assert_eq!(TrialResult::from_csv(old, "t.csv", 6).unwrap(), without);
    }
}
