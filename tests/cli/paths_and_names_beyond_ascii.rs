//! Paths and names that are not plain ASCII: a path that is not UTF-8 and
//! a world named outside Latin-1 run to the end like any other, with their
//! outputs whole (before, the first panicked in the command-line record and
//! the second failed after every run on the PNG's text chunk).

#[cfg(unix)]
use std::os::unix::ffi::OsStrExt;

use crate::common;

#[cfg(unix)]
#[test]
fn a_path_that_is_not_utf8_runs_and_leaves_a_finished_log() {
    let dir = common::fresh_dir("non-utf8");
    let log = dir.join(std::ffi::OsStr::from_bytes(b"x\xff.mcap"));
    let output = common::corral_command()
        .args(["run", "worlds/tiny.toml", "--duration", "1", "--out"])
        .arg(&log)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    common::run_ok(common::corral_command().arg("inspect").arg(&log));
    // Nothing half-written is left beside it.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_world_named_outside_latin1_writes_every_output() {
    let dir = common::fresh_dir("omega-world");
    let world = dir.join("Ωmega.toml");
    std::fs::copy("worlds/tiny.toml", &world).unwrap();
    let out = dir.join("out");
    common::run_ok(
        common::corral_command()
            .arg("compare")
            .arg(&world)
            .args(["--trials", "2", "--jobs", "1", "--out"])
            .arg(&out),
    );
    for file in corral::experiments::COMPARE_OUTPUTS {
        assert!(out.join(file).is_file(), "{file} missing");
    }
    // The PNG's text carries the world's name as written.
    let png = std::fs::read(out.join("time.png")).unwrap();
    assert!(
        String::from_utf8_lossy(&png).contains("Ωmega.toml"),
        "the PNG does not name the world"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
