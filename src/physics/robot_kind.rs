//! What a robot is in the hunt: a hunter or a target.

/// What a robot is in the hunt.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RobotKind {
    /// A hunter.
    Hunter,
    /// A target.
    Target,
}

impl RobotKind {
    /// `hunter` or `target`.
    pub fn name(self) -> &'static str {
        match self {
            RobotKind::Hunter => "hunter",
            RobotKind::Target => "target",
        }
    }
}
