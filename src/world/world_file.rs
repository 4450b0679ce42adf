//! The world file as written on disk: strict TOML structures with documented defaults.
//!
//! Units throughout: length in centimetres (1 unit = 1 cm, so the paper's
//! 600 x 280 platform is 6 m x 2.8 m), time in seconds, mass in kilograms,
//! force in newtons, angles in degrees in the file and radians inside.

use serde::{Deserialize, Serialize};

use crate::world::arena_file::{ArenaFile, ObstacleFile};
use crate::world::fault_file::FaultFile;
use crate::world::settings_file::{
    CaptureFile, CommunicationFile, EnergyFile, FormationFile, LoggingFile, PhysicsFile,
    SensingFile, TimingFile,
};
use crate::world::team_file::{HuntersFile, ScriptedFile, TargetsFile};

/// The whole world file. Every table is optional and has the defaults of the
/// paper's Table 1 set-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldFile {
    /// Seed of the run's single RNG stream (spawn, patrol, noise, message loss).
    #[serde(default)]
    pub seed: u64,
    /// Which hunter controller drives the hunters.
    #[serde(default)]
    pub algorithm: Algorithm,
    #[serde(default)]
    /// `[arena]`.
    pub arena: ArenaFile,
    #[serde(default)]
    /// `[[obstacles]]`.
    pub obstacles: Vec<ObstacleFile>,
    #[serde(default)]
    /// `[hunters]`.
    pub hunters: HuntersFile,
    #[serde(default)]
    /// `[targets]`.
    pub targets: TargetsFile,
    #[serde(default)]
    /// `[sensing]`.
    pub sensing: SensingFile,
    #[serde(default)]
    /// `[communication]`.
    pub communication: CommunicationFile,
    #[serde(default)]
    /// `[formation]`.
    pub formation: FormationFile,
    #[serde(default)]
    /// `[capture]`.
    pub capture: CaptureFile,
    #[serde(default)]
    /// `[energy]`.
    pub energy: EnergyFile,
    #[serde(default)]
    /// `[timing]`.
    pub timing: TimingFile,
    #[serde(default)]
    /// `[physics]`.
    pub physics: PhysicsFile,
    #[serde(default)]
    /// `[logging]`.
    pub logging: LoggingFile,
    /// Only read when `algorithm = "scripted"`.
    #[serde(default)]
    pub scripted: ScriptedFile,
    /// Faults injected during the run (`[[faults]]`).
    #[serde(default)]
    pub faults: Vec<FaultFile>,
}

/// Hunter controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    /// The paper's adaptive rigid formation (virtual slots at walls).
    #[default]
    Adaptive,
    /// The traditional rigid formation baseline (regular polygon).
    Rigid,
    /// Patrol only (random walk that spreads hunters out); never hunts.
    Patrol,
    /// A fixed piecewise-constant twist from `[scripted]` (physics tests).
    Scripted,
}

impl Algorithm {
    /// Its name in world files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Adaptive => "adaptive",
            Algorithm::Rigid => "rigid",
            Algorithm::Patrol => "patrol",
            Algorithm::Scripted => "scripted",
        }
    }
}
