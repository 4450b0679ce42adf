//! Helpers shared by the behaviour tests: worlds from inline TOML, body readings, fuzzing.
#![allow(dead_code)]

pub mod fuzz;

use std::path::Path;

use corral::{Simulation, WorldSpec};

pub fn world(toml: &str) -> WorldSpec {
    WorldSpec::from_toml(Path::new("inline-test-world.toml"), toml).expect("test world is valid")
}

pub fn simulation(toml: &str) -> Simulation {
    Simulation::new(&world(toml), None, None).expect("test world spawns")
}

/// Position (cm) of robot `index`.
pub fn position(sim: &Simulation, index: usize) -> (f64, f64) {
    let p = sim.scene.body(index).translation();
    (f64::from(p.x), f64::from(p.y))
}

/// Velocity (cm/s) of robot `index`.
pub fn velocity(sim: &Simulation, index: usize) -> (f64, f64) {
    let v = sim.scene.body(index).linvel();
    (f64::from(v.x), f64::from(v.y))
}

/// Forward speed along the heading (cm/s).
pub fn forward_speed(sim: &Simulation, index: usize) -> f64 {
    let body = sim.scene.body(index);
    let r = body.rotation();
    let v = body.linvel();
    f64::from(v.x * r.cos() + v.y * r.sin())
}

/// A scripted world with one table of extra TOML appended.
pub fn scripted_world(hunter_poses: &str, segments: &str, extra: &str) -> String {
    format!(
        r#"
algorithm = "scripted"
[arena]
width_cm = 1000.0
height_cm = 1000.0
[hunters]
count = {count}
spawn.poses = {hunter_poses}
[targets]
count = 0
[timing]
max_time_s = 1000.0
[scripted]
segments = {segments}
{extra}
"#,
        count = hunter_poses.matches('[').count() - 1,
    )
}

/// The built `corral` binary, for tests through the command line.
pub fn corral_command() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_corral"))
}

/// Whether a scratch name is one test's own (`fresh_dir`) or shared by a
/// module's tests (`scratch_dir`).
#[derive(PartialEq)]
enum DirUse {
    OneTest,
    Shared,
}

/// `corral-{name}-{pid}` under the temporary directory, after checking the
/// name against every other use in this process: the tests of one binary
/// run in one process at once, so a name shared by accident would let one
/// test remove or overwrite another's files.
fn claimed_dir(name: &str, use_: DirUse) -> std::path::PathBuf {
    static TAKEN: std::sync::Mutex<std::collections::BTreeMap<String, DirUse>> =
        std::sync::Mutex::new(std::collections::BTreeMap::new());
    // The lock is released before a refusal panics, so the refusal fails
    // one test and leaves the table to the others.
    let free = {
        let mut taken = TAKEN
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        match taken.get(name) {
            None => {
                taken.insert(name.to_owned(), use_);
                true
            }
            Some(used) => *used == DirUse::Shared && use_ == DirUse::Shared,
        }
    };
    assert!(
        free,
        "the scratch directory name {name:?} is taken by another test"
    );
    std::env::temp_dir().join(format!("corral-{name}-{}", std::process::id()))
}

/// A fresh, empty directory for one test's files; its name may be used
/// once in a test binary.
pub fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = claimed_dir(name, DirUse::OneTest);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A directory the tests of one module share, each writing files of its
/// own name: made if missing, never emptied.
pub fn scratch_dir(name: &str) -> std::path::PathBuf {
    let dir = claimed_dir(name, DirUse::Shared);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Assert `output` is the shape of bad input: exit 2, one line on stderr
/// mentioning each of `words`, no panic. Returns the line.
pub fn assert_bad_input(output: &std::process::Output, words: &[&str]) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).to_string();
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "not one line: {stderr}"
    );
    for word in words {
        assert!(stderr.contains(word), "`{word}` not in: {stderr}");
    }
    stderr
}

/// Make a FIFO at `path` (with mkfifo(1)).
pub fn make_fifo(path: &Path) {
    let made = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .unwrap();
    assert!(made.success(), "mkfifo {}", path.display());
}

/// Run `command`, assert it succeeded (showing its stderr otherwise), and
/// return its stdout.
pub fn run_ok(command: &mut std::process::Command) -> String {
    let output = command.output().unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}
