//! Replays a logged run from its stored world and seed and checks every logged pose bit for bit.

use std::collections::BTreeMap;
use std::path::Path;

use crate::error::{CorralError, Result};
use crate::logging::corral_messages::RobotState;
use crate::logging::log_reader::LogFile;
use crate::logging::run_recorder::RunRecorder;
use crate::simulation::Simulation;
use crate::world::{Algorithm, WorldSpec};

/// The verdict of a replay.
#[derive(Debug, Clone, PartialEq)]
pub enum Verification {
    /// Every logged pose matched: how many frames and pose records were compared.
    Identical {
        /// Frames compared.
        frames: usize,
        /// Pose records compared.
        poses: usize,
    },
    /// The first logged pose that the replay does not reproduce.
    Diverged {
        /// Simulated time of the first divergence, s.
        time_s: f64,
        /// The robot that diverged (index).
        robot: usize,
        /// What differed.
        detail: String,
        /// Why bits may differ beyond the simulation: the log was written
        /// by another build, or one without enhanced determinism.
        build_note: Option<String>,
    },
    /// The log does not hold what a verification needs: no robot states, a
    /// frame without every robot, or frames that stop before the run's
    /// recorded end.
    Incomplete {
        /// What is missing.
        detail: String,
    },
}

fn parse_algorithm(name: &str) -> Option<Algorithm> {
    [
        Algorithm::Adaptive,
        Algorithm::Rigid,
        Algorithm::Patrol,
        Algorithm::Scripted,
    ]
    .into_iter()
    .find(|a| a.name() == name)
}

/// What to say about a divergence given the build that wrote the log.
fn build_note(written_by: Option<&str>) -> Option<String> {
    let this = crate::logging::run_info::build_name();
    match written_by {
        Some(build) if build != this => Some(format!(
            "the log was written by a {build} build and this is a {this} build: \
             the two do not give the same bits"
        )),
        Some("enhanced-determinism") => None,
        Some(_) => Some(
            "written by a build without enhanced determinism: its results hold \
             bit for bit only on the machine that ran it"
                .to_owned(),
        ),
        None => Some("the log does not say which build wrote it".to_owned()),
    }
}

/// Re-run the simulation the log records (from the attached world, or
/// `world_override` if given) and compare every pose on `/robot_states`.
pub fn verify(log: &LogFile, world_override: Option<&Path>) -> Result<Verification> {
    let overview = log.overview()?;
    let missing = |key: &str| CorralError::Log {
        path: log.path.clone(),
        message: format!("metadata `corral` lacks `{key}`"),
    };
    let corral = overview
        .metadata
        .get("corral")
        .ok_or_else(|| missing("corral"))?;
    let seed: u64 = corral
        .get("seed")
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| missing("seed"))?;
    let named = corral
        .get("algorithm")
        .ok_or_else(|| missing("algorithm"))?;
    let algorithm = parse_algorithm(named).ok_or_else(|| CorralError::Log {
        path: log.path.clone(),
        message: format!(
            "its hunters ran `{named}`, a controller from outside corral's built-ins (your own, or Python's), which corral cannot re-run; verify replays logs of adaptive, rigid, patrol and scripted hunters"
        ),
    })?;
    let mut spec = match world_override {
        Some(path) => WorldSpec::load(path)?,
        None => {
            let (name, text) = log.world()?;
            WorldSpec::from_toml(Path::new(&name), &text)?
        }
    };
    // Replay under the time limit the run had (`--duration` replaces the world's).
    if let Some(limit) = corral.get("max_time_s").and_then(|t| t.parse::<f64>().ok()) {
        if !(limit.is_finite() && limit > 0.0) {
            return Err(CorralError::Log {
                path: log.path.clone(),
                message: format!("metadata `corral.max_time_s` = {limit} is not a time limit"),
            });
        }
        spec.file.timing.max_time_s = limit;
    }
    let mut recorded: BTreeMap<u64, Vec<RobotState>> = BTreeMap::new();
    for (time, state) in log.robot_states()? {
        recorded.entry(time).or_default().push(state);
    }
    let steps = overview
        .metadata
        .get("corral.outcome")
        .and_then(|m| m.get("steps"))
        .and_then(|s| s.parse::<u64>().ok());
    let last_ns = recorded.keys().next_back().copied().unwrap_or(0);
    if recorded.is_empty() {
        return Ok(Verification::Incomplete {
            detail: "the log holds no /robot_states messages: there is nothing to verify"
                .to_owned(),
        });
    }
    let end_s = overview
        .metadata
        .get("corral.outcome")
        .and_then(|m| m.get("sim_time_s"))
        .and_then(|s| s.parse::<f64>().ok());
    if let Some(end_s) = end_s
        && crate::logging::frame::time_ns(end_s) != last_ns
    {
        return Ok(Verification::Incomplete {
            detail: format!(
                "the frames stop at {:.6} s but the run ended at {end_s:.6} s",
                last_ns as f64 * 1e-9
            ),
        });
    }

    let build_note = build_note(corral.get("build").map(String::as_str));
    let mut sim = Simulation::new(&spec, Some(seed), Some(algorithm))?;
    let robot_count = sim.robot_count();
    // Each frame names each robot once: robots 0 .. robot_count.
    let names_each_robot_once = |states: &Vec<RobotState>| {
        let mut ids: Vec<u64> = states.iter().map(|s| u64::from(s.id)).collect();
        ids.sort_unstable();
        ids.len() == robot_count && ids.iter().enumerate().all(|(k, &id)| id == k as u64)
    };
    if let Some((time, states)) = recorded.iter().find(|(_, s)| !names_each_robot_once(s)) {
        let mut ids: Vec<u64> = states.iter().map(|s| u64::from(s.id)).collect();
        ids.sort_unstable();
        let repeated = ids.windows(2).find(|w| w[0] == w[1]).map(|w| w[0]);
        return Ok(Verification::Incomplete {
            detail: match repeated {
                Some(id) => format!(
                    "the frame at {:.6} s names robot {id} more than once; each of the world's {robot_count} robots must appear once",
                    *time as f64 * 1e-9
                ),
                None => format!(
                    "the frame at {:.6} s holds {} states, not one for each of the world's {robot_count} robots",
                    *time as f64 * 1e-9,
                    states.len()
                ),
            },
        });
    }
    let mut recorder = RunRecorder::to_memory(&sim)?;
    // The replay goes no further than the log's own frames, whatever its
    // metadata claims (a crafted step count must not replay for ever).
    let steps_per_frame = ((1.0 / (spec.file.logging.rate_hz * spec.dt_s())).round() as u64).max(1);
    let most_steps = (recorded.len() as u64 + 1).saturating_mul(steps_per_frame);
    loop {
        let past_frames =
            crate::logging::frame::time_ns(sim.time_s()) >= last_ns || sim.steps() >= most_steps;
        let done = past_frames || steps.is_some_and(|steps| sim.steps() >= steps);
        if done || sim.step_with(&mut recorder)?.is_some() {
            break;
        }
    }
    let bytes = recorder
        .finish(&sim, false)?
        .expect("a log in memory comes back");
    let mut replayed: BTreeMap<u64, Vec<RobotState>> = BTreeMap::new();
    for (time, state) in LogFile::from_bytes("<replay>", bytes).robot_states()? {
        replayed.entry(time).or_default().push(state);
    }
    let mut poses = 0;
    for (time, states) in &recorded {
        let time_s = *time as f64 * 1e-9;
        let Some(replay) = replayed.get(time) else {
            let robot = states.first().map_or(0, |s| s.id as usize);
            return Ok(Verification::Diverged {
                time_s,
                build_note: build_note.clone(),
                robot,
                detail: "the replay has no frame at this time".to_owned(),
            });
        };
        for state in states {
            let Some(again) = replay.iter().find(|r| r.id == state.id) else {
                return Ok(Verification::Diverged {
                    time_s,
                    build_note: build_note.clone(),
                    robot: state.id as usize,
                    detail: "robot missing from the replay".to_owned(),
                });
            };
            let same = [
                (state.x_cm, again.x_cm),
                (state.y_cm, again.y_cm),
                (state.heading_rad, again.heading_rad),
            ]
            .iter()
            .all(|(a, b)| a.to_bits() == b.to_bits());
            if !same {
                return Ok(Verification::Diverged {
                    time_s,
                    build_note: build_note.clone(),
                    robot: state.id as usize,
                    detail: format!(
                        "logged ({}, {}, {}) but replayed ({}, {}, {})",
                        state.x_cm,
                        state.y_cm,
                        state.heading_rad,
                        again.x_cm,
                        again.y_cm,
                        again.heading_rad
                    ),
                });
            }
            poses += 1;
        }
    }
    Ok(Verification::Identical {
        frames: recorded.len(),
        poses,
    })
}
