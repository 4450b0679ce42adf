//! One trial's numbers (one algorithm on one seed) and their CSV row.

use crate::error::{CorralError, Result};
use crate::metrics::{Outcome, RunSummary};

/// What a comparison keeps of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialResult {
    pub world: String,
    pub algorithm: String,
    pub seed: u64,
    pub outcome: Outcome,
    pub capture_time_s: Option<f64>,
    pub sim_time_s: f64,
    /// Mean hunter energy used, as a fraction of the budget.
    pub energy_used: f64,
    pub collisions_robot_robot: u64,
    pub collisions_robot_wall: u64,
    /// Mean distance driven by a hunter, cm.
    pub hunter_distance_cm: f64,
    /// The run's fastest impact, cm/s.
    pub max_impact_speed_cm_s: f64,
}

pub const CSV_HEADER: &str = "world,algorithm,seed,outcome,capture_time_s,sim_time_s,energy_used,collisions_robot_robot,collisions_robot_wall,hunter_distance_cm,max_impact_speed_cm_s";

impl TrialResult {
    pub fn from_summary(world: &str, summary: &RunSummary) -> Self {
        let hunters: Vec<f64> = summary
            .robots
            .iter()
            .filter(|r| r.kind == "hunter")
            .map(|r| r.distance)
            .collect();
        Self {
            world: world.to_owned(),
            algorithm: summary.algorithm.clone(),
            seed: summary.seed,
            outcome: summary.outcome,
            capture_time_s: summary.capture_time_s,
            sim_time_s: summary.sim_time_s,
            energy_used: summary.hunter_energy_used_mean,
            collisions_robot_robot: summary.collisions.robot_robot,
            collisions_robot_wall: summary.collisions.robot_wall,
            hunter_distance_cm: if hunters.is_empty() {
                0.0
            } else {
                hunters.iter().sum::<f64>() / hunters.len() as f64
            },
            max_impact_speed_cm_s: summary.max_impact_speed_cm_s,
        }
    }

    /// The CSV row. Floats use Rust's shortest round-trip form, so parsing
    /// and re-writing a row gives the same bytes (what `merge` relies on).
    pub fn to_csv(&self) -> String {
        format!(
            "{},{},{},{},{},{},{},{},{},{},{}",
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
            self.max_impact_speed_cm_s
        )
    }

    pub fn from_csv(line: &str, file: &str, line_number: usize) -> Result<Self> {
        let bad = |what: &str| CorralError::Argument {
            what: format!("{file}: line {line_number}"),
            problem: format!("bad {what} in trials row `{line}`"),
        };
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != 11 {
            return Err(bad("field count"));
        }
        let outcome = match fields[3] {
            "captured" => Outcome::Captured,
            "escaped" => Outcome::Escaped,
            "timeout" => Outcome::Timeout,
            _ => return Err(bad("outcome")),
        };
        let float = |k: usize, what: &str| fields[k].parse::<f64>().map_err(|_| bad(what));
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
        })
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
        };
        let row = trial.to_csv();
        let back = TrialResult::from_csv(&row, "t.csv", 2).unwrap();
        assert_eq!(back, trial);
        assert_eq!(back.to_csv(), row);
        assert!(TrialResult::from_csv("a,b", "t.csv", 3).is_err());
    }
}
