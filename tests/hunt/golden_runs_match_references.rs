//! Golden runs: every scenario in `worlds/golden/` against its committed
//! reference in `tests/golden/<build>/<scenario>.json` (final poses, energy
//! per robot, contacts and impact speeds, capture time, and a hash of the
//! whole trajectory with a checkpoint every simulated second).
//!
//! A run that no longer matches fails with what moved, by how much, and the
//! first checkpoint where the trajectory differs. After an intended change:
//!
//!     CORRAL_UPDATE_GOLDEN=1 cargo test --release --test hunt golden_runs_match_references
//!
//! (and the same with `--features enhanced-determinism`), then review the
//! JSON diff and commit it with the change.

use std::path::{Path, PathBuf};

use corral::logging::{RunRecorder, build_name};
use corral::metrics::{BothLogs, TrajectoryHash};
use corral::{Simulation, WorldSpec};
use serde_json::{Value, json};

fn scenarios() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir("worlds/golden")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    paths
}

/// Run a scenario to its end; with `log`, also record it to memory.
fn run(world: &Path, log: bool) -> Value {
    let spec = WorldSpec::load(world).unwrap();
    let mut sim = Simulation::new(&spec, None, None).unwrap();
    let steps_per_second = (1.0 / spec.dt_s()).round() as u64;
    let mut hash = TrajectoryHash::new(steps_per_second);
    let end_step = (spec.file.timing.max_time_s / spec.dt_s()).round() as u64;
    if log {
        let mut recorder = RunRecorder::to_memory(&sim).unwrap();
        while sim.steps() < end_step
            && sim
                .step_with(&mut BothLogs(&mut hash, &mut recorder))
                .unwrap()
                .is_none()
        {}
        recorder.finish(&sim, false).unwrap();
    } else {
        while sim.steps() < end_step && sim.step_with(&mut hash).unwrap().is_none() {}
    }
    let summary = sim.summary(0.0);
    let robots: Vec<Value> = (0..sim.robot_count())
        .map(|i| {
            let body = sim.scene.body(i);
            let p = body.translation();
            let totals = sim.scene.contact_totals(i);
            json!({
                "id": i,
                "x_cm": p.x,
                "y_cm": p.y,
                "heading_rad": body.rotation().angle(),
                "energy_used": sim.energy_used(i),
                "contacts": totals.count,
                "max_impact_speed_cm_s": totals.max_impact_speed_cm_s,
            })
        })
        .collect();
    json!({
        "scenario": world.file_stem().unwrap().to_string_lossy(),
        "build": build_name(),
        "steps": sim.steps(),
        "outcome": summary.outcome.name(),
        "capture_time_s": summary.capture_time_s,
        "trajectory_hash": hash.hex(),
        "robots": robots,
        "checkpoints": hash
            .checkpoints()
            .iter()
            .map(|(t, h)| json!({ "time_s": t, "hash": format!("{h:016x}") }))
            .collect::<Vec<_>>(),
    })
}

fn reference_path(world: &Path) -> PathBuf {
    Path::new("tests/golden")
        .join(build_name())
        .join(world.file_stem().unwrap())
        .with_extension("json")
}

/// What differs between a run and its reference, in words.
fn differences(run: &Value, reference: &Value) -> Vec<String> {
    let mut out = Vec::new();
    for key in ["steps", "outcome", "capture_time_s"] {
        if run[key] != reference[key] {
            out.push(format!(
                "{key}: {} (reference {})",
                run[key], reference[key]
            ));
        }
    }
    let robots = run["robots"].as_array().unwrap();
    let expected = reference["robots"].as_array().unwrap();
    if robots.len() != expected.len() {
        out.push(format!(
            "{} robots (reference {})",
            robots.len(),
            expected.len()
        ));
    }
    for (robot, wanted) in robots.iter().zip(expected) {
        for key in [
            "x_cm",
            "y_cm",
            "heading_rad",
            "energy_used",
            "contacts",
            "max_impact_speed_cm_s",
        ] {
            let (a, b) = (robot[key].as_f64().unwrap(), wanted[key].as_f64().unwrap());
            if a.to_bits() != b.to_bits() {
                out.push(format!(
                    "robot {} {key}: {a} (reference {b}, moved by {:+e})",
                    robot["id"],
                    a - b
                ));
            }
        }
    }
    if run["trajectory_hash"] != reference["trajectory_hash"] {
        let first = run["checkpoints"]
            .as_array()
            .unwrap()
            .iter()
            .zip(reference["checkpoints"].as_array().unwrap())
            .find(|(a, b)| a["hash"] != b["hash"]);
        out.push(match first {
            Some((a, _)) => format!(
                "trajectory hash {} (reference {}): the poses differ from the second before t = {} s on",
                run["trajectory_hash"], reference["trajectory_hash"], a["time_s"]
            ),
            None => format!(
                "trajectory hash {} (reference {}): the poses differ after the last checkpoint",
                run["trajectory_hash"], reference["trajectory_hash"]
            ),
        });
    }
    out
}

#[test]
fn golden_runs_match_their_references() {
    let update = std::env::var_os("CORRAL_UPDATE_GOLDEN").is_some();
    let mut failures = Vec::new();
    let worlds = scenarios();
    assert!(worlds.len() >= 12, "{} golden scenarios", worlds.len());
    for world in worlds {
        let result = run(&world, false);
        let path = reference_path(&world);
        if update {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            let text = serde_json::to_string_pretty(&result).unwrap() + "\n";
            std::fs::write(&path, text).unwrap();
            continue;
        }
        let reference: Value = match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text).unwrap(),
            Err(e) => {
                failures.push(format!(
                    "{}: no reference {} ({e}); create it with CORRAL_UPDATE_GOLDEN=1",
                    world.display(),
                    path.display()
                ));
                continue;
            }
        };
        let moved = differences(&result, &reference);
        if !moved.is_empty() {
            failures.push(format!("{}:\n  {}", world.display(), moved.join("\n  ")));
        }
    }
    assert!(
        failures.is_empty(),
        "golden runs moved (if intended: CORRAL_UPDATE_GOLDEN=1 cargo test --release --test hunt golden_runs_match_references, then review the diff):\n{}",
        failures.join("\n")
    );
}

/// The same scenario gives the same hash whether it is logged or not, and
/// whether runs go one at a time or on two threads at once (as `--jobs 1`
/// and `--jobs 2` run them).
#[test]
fn golden_hashes_do_not_depend_on_logging_or_threads() {
    let worlds = scenarios();
    let alone: Vec<Value> = worlds.iter().map(|w| run(w, false)).collect();
    let logged: Vec<Value> = worlds.iter().map(|w| run(w, true)).collect();
    let parallel: Vec<Value> =
        corral::experiments::run_side_by_side(2, &worlds, |w| Ok(run(w, false))).unwrap();
    for ((a, b), c) in alone.iter().zip(&logged).zip(&parallel) {
        assert_eq!(a, b, "logging changed {}", a["scenario"]);
        assert_eq!(a, c, "two threads changed {}", a["scenario"]);
    }
}

/// The comparison can fail: a reference with one value nudged by one ulp and
/// one checkpoint changed is reported, with the checkpoint's time.
#[test]
fn a_moved_quantity_is_reported_with_how_much_and_from_when() {
    let world = scenarios()
        .into_iter()
        .find(|w| w.ends_with("head_on.toml"))
        .unwrap();
    let result = run(&world, false);
    let mut reference = result.clone();
    let x = reference["robots"][0]["x_cm"].as_f64().unwrap();
    reference["robots"][0]["x_cm"] = json!(f64::from_bits(x.to_bits() + 1));
    reference["checkpoints"][2]["hash"] = json!("0000000000000000");
    reference["trajectory_hash"] = json!("0000000000000000");
    let moved = differences(&result, &reference);
    assert_eq!(moved.len(), 2, "{moved:?}");
    assert!(moved[0].contains("robot 0 x_cm"), "{moved:?}");
    assert!(moved[1].contains("t = 3.0 s"), "{moved:?}");
}
