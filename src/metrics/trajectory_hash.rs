//! A fingerprint of a whole run: every robot's pose bits after every step, hashed (FNV-1a, 64 bit), with checkpoints to say from when two runs differ.

use crate::error::Result;
use crate::simulation::{RunLog, Simulation};

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// Hashes every robot's position and heading (their f32 bits) after every
/// step; used as a [`RunLog`], alone or next to a recorder.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryHash {
    hash: u64,
    checkpoint_every_steps: u64,
    /// (simulated time, hash of the run up to then), every checkpoint.
    checkpoints: Vec<(f64, u64)>,
}

impl TrajectoryHash {
    /// Checkpoints every `checkpoint_every_steps` steps (at least 1).
    pub fn new(checkpoint_every_steps: u64) -> Self {
        Self {
            hash: FNV_OFFSET,
            checkpoint_every_steps: checkpoint_every_steps.max(1),
            checkpoints: Vec::new(),
        }
    }

    fn mix(&mut self, value: u32) {
        for byte in value.to_le_bytes() {
            self.hash = (self.hash ^ u64::from(byte)).wrapping_mul(FNV_PRIME);
        }
    }

    /// The hash of everything seen so far, as 16 hex digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.hash)
    }

    /// (simulated s, hash so far) once per simulated second.
    pub fn checkpoints(&self) -> &[(f64, u64)] {
        &self.checkpoints
    }
}

impl RunLog for TrajectoryHash {
    fn record(&mut self, sim: &Simulation) -> Result<()> {
        for i in 0..sim.robot_count() {
            let body = sim.scene.body(i);
            let p = body.translation();
            self.mix(p.x.to_bits());
            self.mix(p.y.to_bits());
            self.mix(body.rotation().angle().to_bits());
        }
        if sim.steps().is_multiple_of(self.checkpoint_every_steps) {
            self.checkpoints.push((sim.time_s(), self.hash));
        }
        Ok(())
    }
}

/// Two logs side by side: each gets every step.
pub struct BothLogs<'a, A: RunLog, B: RunLog>(pub &'a mut A, pub &'a mut B);

impl<A: RunLog, B: RunLog> RunLog for BothLogs<'_, A, B> {
    fn record(&mut self, sim: &Simulation) -> Result<()> {
        self.0.record(sim)?;
        self.1.record(sim)
    }
}
