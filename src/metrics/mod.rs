//! Metrics: per-robot totals, the run's outcome, its summary and its trajectory's fingerprint.

mod invariant_check;
mod outcome;
mod robot_stats;
mod run_summary;
mod trajectory_hash;

pub use invariant_check::{
    CONTACT_GRACE_S, InvariantCheck, OVERLAP_TOLERANCE_CM, Violation, WHEEL_SPEED_SLACK_CM_S,
    WHEEL_SPEED_TOLERANCE,
};
pub use outcome::Outcome;
pub use robot_stats::RobotStats;
pub use run_summary::{CollisionSummary, RobotSummary, RunSummary, TargetSummary};
pub use trajectory_hash::{BothLogs, TrajectoryHash};
