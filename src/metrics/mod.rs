//! Metrics: per-robot totals, the run's outcome and its summary.

mod outcome;
mod robot_stats;
mod run_summary;

pub use outcome::Outcome;
pub use robot_stats::RobotStats;
pub use run_summary::{CollisionSummary, RobotSummary, RunSummary, TargetSummary};
