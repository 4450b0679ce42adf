//! The run's summary: what `corral run` prints and writes as JSON.

use serde::{Deserialize, Serialize};

use crate::metrics::outcome::Outcome;
use crate::mission::BreakOut;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// How one run went: its outcome, contacts, energy and every robot.
pub struct RunSummary {
    /// The world's file name.
    pub world: String,
    /// The run's seed.
    pub seed: u64,
    /// The hunters' contender name.
    pub algorithm: String,
    /// How it ended.
    pub outcome: Outcome,
    /// When the last target was captured, s.
    pub capture_time_s: Option<f64>,
    /// Simulated time at the end, s.
    pub sim_time_s: f64,
    /// Wall-clock time the run took, s.
    pub wall_time_s: f64,
    /// Physics steps taken.
    pub steps: u64,
    /// Contact starts, by what touched what.
    pub collisions: CollisionSummary,
    /// The fastest impact of the run (closing speed along the normal), cm/s.
    pub max_impact_speed_cm_s: f64,
    /// Mean energy used by hunters, as a fraction of the budget.
    pub hunter_energy_used_mean: f64,
    /// The same at the last capture, when the run went on after it (targets
    /// that keep escaping): what the capture itself cost.
    #[serde(default)]
    pub hunter_energy_used_at_capture_mean: Option<f64>,
    /// Contact starts up to the last capture, when the run went on after
    /// it: the capture's own window, as for the energy above.
    #[serde(default)]
    pub collisions_at_capture: Option<CollisionSummary>,
    /// The fastest impact up to the last capture, cm/s, when the run went
    /// on after it.
    #[serde(default)]
    pub max_impact_speed_at_capture_cm_s: Option<f64>,
    /// Each target.
    pub targets: Vec<TargetSummary>,
    /// Each robot, in index order.
    pub robots: Vec<RobotSummary>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
/// Contact starts in a run, by what touched what.
pub struct CollisionSummary {
    /// Robot against robot, of any kinds (the sum of the three below).
    pub robot_robot: u64,
    /// Robot against an arena wall.
    pub robot_wall: u64,
    /// Robot against an obstacle.
    #[serde(default)]
    pub robot_obstacle: u64,
    #[serde(default)]
    /// Hunter against hunter.
    pub hunter_hunter: u64,
    #[serde(default)]
    /// Hunter against target.
    pub hunter_target: u64,
    #[serde(default)]
    /// Target against target.
    pub target_target: u64,
}

impl CollisionSummary {
    /// Every contact start: robot-robot, robot-wall and robot-obstacle.
    pub fn contact_starts(&self) -> u64 {
        self.robot_robot + self.robot_wall + self.robot_obstacle
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// One target's fate.
pub struct TargetSummary {
    /// The target (robot index).
    pub id: usize,
    /// Captured by the end of the run.
    pub captured: bool,
    /// When, s.
    pub capture_time_s: Option<f64>,
    /// The leader of the team that captured it (robot index).
    pub leader: Option<usize>,
    /// From the target's centre to the nearest wall or obstacle at its
    /// capture, cm.
    #[serde(default)]
    pub capture_clearance_cm: Option<f64>,
    /// With `capture.captured_target = "keeps_escaping"`: whether it stayed
    /// in for `capture.contained_for_s` (unknown when the run ended first).
    #[serde(default)]
    pub contained: Option<bool>,
    /// How it got out, if it did.
    #[serde(default)]
    pub break_out: Option<BreakOut>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
/// One robot's totals.
pub struct RobotSummary {
    /// Robot index.
    pub id: usize,
    /// `hunter` or `target`.
    pub kind: String,
    /// Fraction of the energy budget drawn (may exceed 1 by the last
    /// step's draw). Named `energy_used` before corral 0.2 (still read).
    #[serde(alias = "energy_used")]
    pub energy_used_fraction: f64,
    /// Distance driven, cm (`distance` before corral 0.2, still read).
    #[serde(alias = "distance")]
    pub distance_cm: f64,
    /// The fastest the robot went, cm/s (`max_speed_seen` before 0.2).
    #[serde(alias = "max_speed_seen")]
    pub max_speed_seen_cm_s: f64,
    /// When its energy ran out, s (`None`: it did not).
    pub energy_exhausted_at_s: Option<f64>,
    /// Its role at the end.
    pub role: String,
    /// Contacts this robot took part in (with robots, walls and obstacles).
    pub contacts: usize,
    /// Its fastest impact, cm/s (0 without contacts).
    pub max_impact_speed_cm_s: f64,
    /// The normal impulse it received over all its contacts, N s.
    pub contact_impulse_n_s: f64,
}

/// Simulated over wall-clock time, with digits where they matter: 731,
/// 12, 0.25, 0.0013.
fn real_time_factor(sim_time_s: f64, wall_time_s: f64) -> String {
    if wall_time_s <= 0.0 {
        return "inf".to_owned();
    }
    let factor = sim_time_s / wall_time_s;
    if factor >= 100.0 {
        format!("{factor:.0}")
    } else {
        // Two significant digits.
        let digits = (1.0 - factor.max(1e-12).log10().floor()).max(0.0) as usize;
        format!("{factor:.digits$}")
    }
}

impl RunSummary {
    /// A short human-readable report.
    pub fn to_text(&self) -> String {
        let mut text = format!(
            "world {}  seed {}  algorithm {}\noutcome {}{}\nsimulated {:.2} s in {} steps, wall {:.3} s ({}x real time)\ncollisions: robot-robot {}, robot-wall {}, fastest impact {:.1} cm/s\nhunter energy used (mean): {:.1}% of budget\n",
            self.world,
            self.seed,
            self.algorithm,
            self.outcome.name(),
            self.capture_time_s
                .map(|t| format!(" at {t:.2} s"))
                .unwrap_or_default(),
            self.sim_time_s,
            self.steps,
            self.wall_time_s,
            real_time_factor(self.sim_time_s, self.wall_time_s),
            self.collisions.robot_robot,
            self.collisions.robot_wall,
            self.max_impact_speed_cm_s,
            100.0 * self.hunter_energy_used_mean,
        );
        for target in &self.targets {
            text.push_str(&format!(
                "target {}: {}{}\n",
                target.id,
                if target.captured { "captured" } else { "free" },
                target
                    .capture_time_s
                    .map(|t| format!(" at {t:.2} s"))
                    .unwrap_or_default()
            ));
            match (target.contained, target.break_out) {
                (_, Some(out)) => text.push_str(&format!(
                    "  broke out at {:.2} s through a {:.1} cm gap\n",
                    out.time_s, out.gap_cm
                )),
                (Some(true), None) => text.push_str("  contained to the end of the window\n"),
                _ => {}
            }
        }
        let exhausted = self
            .robots
            .iter()
            .filter(|r| r.energy_exhausted_at_s.is_some())
            .count();
        if exhausted > 0 {
            text.push_str(&format!(
                "{exhausted} robot(s) exhausted their energy budget\n"
            ));
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::real_time_factor;

    #[test]
    fn slow_runs_show_their_real_time_factor() {
        assert_eq!(real_time_factor(731.0, 1.0), "731");
        assert_eq!(real_time_factor(12.4, 1.0), "12");
        assert_eq!(real_time_factor(1.0, 4.0), "0.25");
        assert_eq!(real_time_factor(1.0, 800.0), "0.0013");
        assert_eq!(real_time_factor(1.0, 0.0), "inf");
    }
}
