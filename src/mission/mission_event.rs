//! Notable moments of a hunt, for the event log.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
/// What kind of moment an event records.
pub enum EventKind {
    /// A hunter starts seeing a target.
    Detection,
    /// A hunter becomes a target's leader.
    LeaderElected,
    /// A leader gives way to an earlier one.
    LeaderYielded,
    /// A leader recruits hunters.
    Recruitment,
    /// A leader hands out slots.
    SlotAssignment,
    /// A message copy was lost.
    MessageDropped,
    /// A target is captured.
    Capture,
    /// A captured target that keeps escaping got out.
    BreakOut,
    /// A robot's energy ran out.
    EnergyExhausted,
    /// A fault started or ended.
    Fault,
}

impl EventKind {
    /// Its name in logs.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Detection => "detection",
            EventKind::LeaderElected => "leader_elected",
            EventKind::LeaderYielded => "leader_yielded",
            EventKind::Recruitment => "recruitment",
            EventKind::SlotAssignment => "slot_assignment",
            EventKind::MessageDropped => "message_dropped",
            EventKind::Capture => "capture",
            EventKind::BreakOut => "break_out",
            EventKind::EnergyExhausted => "energy_exhausted",
            EventKind::Fault => "fault",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
/// A notable moment, for the `/events` log.
pub struct MissionEvent {
    /// Simulated time, s.
    pub time_s: f64,
    /// The robot it concerns, if one.
    pub robot: Option<usize>,
    /// What kind of moment.
    pub kind: EventKind,
    /// What happened, in words.
    pub text: String,
}
