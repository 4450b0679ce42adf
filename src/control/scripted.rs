//! The scripted controller: a piecewise-constant twist from the world file, for physics tests.

use crate::control::controller::{Controller, DecisionContext};
use crate::control::twist::{Command, Twist};
use crate::sensing::Observation;
use crate::world::ScriptSegmentFile;

/// Plays `segments` in order from t = 0; after the last one the robot holds still.
#[derive(Debug, Clone)]
pub struct Scripted {
    segments: Vec<ScriptSegmentFile>,
}

impl Scripted {
    /// A robot that plays `segments` from t = 0, then holds still.
    pub fn new(segments: Vec<ScriptSegmentFile>) -> Self {
        Self { segments }
    }

    /// The command the script gives at `time_s`.
    pub fn command_at(&self, time_s: f64) -> Command {
        let mut start = 0.0;
        for segment in &self.segments {
            if time_s < start + segment.duration_s {
                return if segment.drive {
                    Command::Drive(Twist {
                        v_cm_s: segment.v_cm_s,
                        omega_rad_s: segment.omega_rad_s,
                    })
                } else {
                    Command::Coast
                };
            }
            start += segment.duration_s;
        }
        Command::STOP
    }
}

impl Controller for Scripted {
    fn decide(&mut self, observation: &Observation, _context: &mut DecisionContext<'_>) -> Command {
        self.command_at(observation.time_s)
    }

    fn command_between_ticks(&self, time_s: f64) -> Option<Command> {
        Some(self.command_at(time_s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_play_in_order_then_stop() {
        let script = Scripted::new(vec![
            ScriptSegmentFile {
                duration_s: 1.0,
                v_cm_s: 10.0,
                omega_rad_s: 0.0,
                drive: true,
            },
            ScriptSegmentFile {
                duration_s: 1.0,
                v_cm_s: 0.0,
                omega_rad_s: 0.0,
                drive: false,
            },
        ]);
        assert_eq!(script.command_at(0.5).twist().unwrap().v_cm_s, 10.0);
        assert_eq!(script.command_at(1.5), Command::Coast);
        assert_eq!(script.command_at(2.5), Command::STOP);
    }
}
