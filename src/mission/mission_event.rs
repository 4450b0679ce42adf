//! Notable moments of a hunt, for the event log.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    Detection,
    LeaderElected,
    LeaderYielded,
    Recruitment,
    SlotAssignment,
    MessageDropped,
    Capture,
    /// A captured target that keeps escaping got out.
    BreakOut,
    EnergyExhausted,
    Fault,
}

impl EventKind {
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
pub struct MissionEvent {
    pub time_s: f64,
    pub robot: Option<usize>,
    pub kind: EventKind,
    pub text: String,
}
