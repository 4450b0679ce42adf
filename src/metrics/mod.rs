//! Metrics: per-robot totals, the run's outcome, its summary and its trajectory's fingerprint.

mod outcome;
mod robot_stats;
mod run_summary;
mod trajectory_hash;

pub use outcome::Outcome;
pub use robot_stats::RobotStats;
pub use run_summary::{CollisionSummary, RobotSummary, RunSummary, TargetSummary};
pub use trajectory_hash::{BothLogs, TrajectoryHash};
