//! The conditions `corral reproduce` judges the paper's claims under: each a world of `worlds/` with a few keys set.

/// A condition the paper's results depend on: a world of `worlds/` and
/// the keys set on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Condition {
    /// Its directory name under the report.
    pub slug: &'static str,
    /// Its row heading.
    pub name: &'static str,
    /// The world file's name in `worlds/`.
    pub world: &'static str,
    /// Keys set on it, as `corral sweep --set` takes them.
    pub settings: &'static [(&'static str, &'static str)],
    /// Whether the target sits at a border or in a corner, where the
    /// blind-angle claim is tested.
    pub at_a_wall: bool,
    /// What the condition changes, for the report.
    pub note: &'static str,
}

/// The conditions, in the report's row order: the paper's target with each
/// energy meter, the wall-aware target, targets that keep escaping after
/// the capture, equal teams at a border and in a corner, and the physics
/// step four times finer.
pub const CONDITIONS: [Condition; 7] = [
    Condition {
        slug: "paper-mechanical",
        name: "paper target, mechanical meter",
        world: "paper.toml",
        settings: &[("energy.meter", "mechanical")],
        at_a_wall: false,
        note: "The meter the paper's energy figure was reproduced with: wheel work over the drive efficiency.",
    },
    Condition {
        slug: "paper-electrical",
        name: "paper target, electrical meter, dt 1/60",
        world: "paper.toml",
        settings: &[],
        at_a_wall: false,
        note: "corral's default: the DC motor model, work plus copper losses, at the default physics step.",
    },
    Condition {
        slug: "wall-aware",
        name: "wall-aware target",
        world: "paper.toml",
        settings: &[("targets.policy", "escape")],
        at_a_wall: false,
        note: "A target that turns before it drives and keeps off walls, instead of the paper's.",
    },
    Condition {
        slug: "keeps-escaping",
        name: "target keeps escaping",
        world: "paper.toml",
        settings: &[("capture.captured_target", "keeps_escaping")],
        at_a_wall: false,
        note: "The target keeps its policy after the capture. The hunt up to the capture is the paper's, so the claims repeat its row by design; what this adds is whether each capture held for 10 s.",
    },
    Condition {
        slug: "border",
        name: "border, 8 hunters each",
        world: "border.toml",
        settings: &[],
        at_a_wall: true,
        note: "A still target 9 cm from the bottom wall, each formation with 8 hunters (the adaptive minimum at a border is 5).",
    },
    Condition {
        slug: "corner",
        name: "corner, 10 hunters each",
        world: "corner.toml",
        settings: &[],
        at_a_wall: true,
        note: "A still target 9 cm from both walls of a corner, each formation with 10 hunters (the adaptive minimum in a corner is 3).",
    },
    Condition {
        slug: "dt-240",
        name: "paper target, dt 1/240",
        world: "paper.toml",
        settings: &[("timing.physics_dt_s", "0.004166666666666667")],
        at_a_wall: false,
        note: "The physics step four times finer than the default 1/60 s.",
    },
];
