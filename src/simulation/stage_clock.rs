//! The named stages of a step, and the clock a caller may hand a step to time each stage.

use std::time::Instant;

/// One stage of a step, in the order [`Simulation::step_with`](super::Simulation::step_with)
/// runs them (docs/architecture.md lists each with its file).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Faults start and end.
    Faults,
    /// The radio's messages reach their inboxes (tick).
    Deliver,
    /// Every robot's observation is made (tick).
    Sense,
    /// Every controller turns its observation into a command (tick).
    Decide,
    /// Outboxes go on the air (tick).
    Transmit,
    /// Scripted and imposed commands take over.
    TimedCommands,
    /// The step is split into parts if it holds an impact.
    Split,
    /// The drives turn commands into wheel forces.
    Actuate,
    /// Rapier's step.
    Physics,
    /// Energy, distance and contacts are counted.
    Measure,
    /// Captures are judged (tick).
    Referee,
    /// The run's outcome, if it has ended.
    Judge,
    /// The log the caller passed records the step.
    Log,
}

impl Stage {
    /// Every stage, in step order.
    pub const ALL: [Stage; 13] = [
        Stage::Faults,
        Stage::Deliver,
        Stage::Sense,
        Stage::Decide,
        Stage::Transmit,
        Stage::TimedCommands,
        Stage::Split,
        Stage::Actuate,
        Stage::Physics,
        Stage::Measure,
        Stage::Referee,
        Stage::Judge,
        Stage::Log,
    ];

    /// The stage's name, as benches and docs/architecture.md write it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Faults => "faults",
            Stage::Deliver => "deliver",
            Stage::Sense => "sense",
            Stage::Decide => "decide",
            Stage::Transmit => "transmit",
            Stage::TimedCommands => "timed_commands",
            Stage::Split => "split",
            Stage::Actuate => "actuate",
            Stage::Physics => "physics",
            Stage::Measure => "measure",
            Stage::Referee => "referee",
            Stage::Judge => "judge",
            Stage::Log => "log",
        }
    }
}

/// Told when each stage of a step ends. A step's results never depend on
/// its clock: the clock only watches.
pub trait StageClock {
    /// `stage` has just finished.
    fn lap(&mut self, stage: Stage);
}

/// The clock of an ordinary step: it notes nothing, and compiles away.
pub struct NoClock;

impl StageClock for NoClock {
    #[inline(always)]
    fn lap(&mut self, _stage: Stage) {}
}

/// Wall time spent in each stage, summed over the steps it timed.
pub struct StageTimes {
    /// When the last lap (or [`StageTimes::start`]) was noted.
    last: Instant,
    /// Per stage, in [`Stage::ALL`] order: nanoseconds summed.
    total_ns: [u64; Stage::ALL.len()],
}

impl Default for StageTimes {
    fn default() -> Self {
        Self {
            last: Instant::now(),
            total_ns: [0; Stage::ALL.len()],
        }
    }
}

impl StageTimes {
    /// Note the start of a step: time before this is nobody's.
    pub fn start(&mut self) {
        self.last = Instant::now();
    }

    /// Nanoseconds spent in `stage` so far. A stage that did not run in a
    /// step (the control-tick stages between ticks) still gets the moment
    /// between its neighbours' laps, a few nanoseconds.
    pub fn total_ns(&self, stage: Stage) -> u64 {
        self.total_ns[stage as usize]
    }
}

impl StageClock for StageTimes {
    fn lap(&mut self, stage: Stage) {
        let now = Instant::now();
        self.total_ns[stage as usize] += now.duration_since(self.last).as_nanos() as u64;
        self.last = now;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_are_listed_in_the_order_of_their_discriminants() {
        for (index, stage) in Stage::ALL.iter().enumerate() {
            assert_eq!(*stage as usize, index, "{stage:?}");
        }
    }

    #[test]
    fn a_lap_is_charged_to_the_stage_that_ended() {
        let mut times = StageTimes::default();
        times.start();
        std::thread::sleep(std::time::Duration::from_millis(5));
        times.lap(Stage::Physics);
        times.lap(Stage::Measure);
        assert!(times.total_ns(Stage::Physics) >= 5_000_000);
        assert!(times.total_ns(Stage::Measure) < 5_000_000);
        assert_eq!(times.total_ns(Stage::Sense), 0);
    }
}
