//! How a run ended: a value, not an error.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
/// How a run ended.
pub enum Outcome {
    /// Every target was enclosed for the hold time.
    Captured,
    /// Every hunter ran out of energy before all targets were captured.
    Escaped,
    /// The time limit came first.
    Timeout,
    /// The run was stopped (a signal) before it ended.
    Interrupted,
}

impl Outcome {
    /// Its name in summaries and tables: `captured`, `escaped`, `timed_out`, ...
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Captured => "captured",
            Outcome::Escaped => "escaped",
            Outcome::Timeout => "timeout",
            Outcome::Interrupted => "interrupted",
        }
    }
}
