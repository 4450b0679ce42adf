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

/// Whether `bytes` hold a character that acts on a terminal: NUL, ESC or
/// any other control byte apart from the newline ending a line.
fn holds_a_control_byte(bytes: &[u8]) -> bool {
    bytes
        .iter()
        .any(|&b| (b < 0x20 && b != b'\n' && b != b'\t') || b == 0x7f)
}

#[test]
fn control_bytes_from_a_world_file_are_shown_escaped_in_its_error() {
    let dir = common::fresh_dir("control-bytes-error");
    let world = dir.join("world.toml");
    // An ESC sequence and a NUL inside a bad value: before, both went to the
    // terminal as they were (the ESC turned the rest of the line red).
    std::fs::write(
        &world,
        "algorithm = \"\\u001b[31mred\\u0000\"\n[arena]\nwidth_cm = 200.0\nheight_cm = 150.0\n",
    )
    .unwrap();
    let output = common::corral_command()
        .arg("check")
        .arg(&world)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(
        !holds_a_control_byte(&output.stderr),
        "{:?}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("\\u{1b}[31mred"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn a_world_named_with_an_escape_sequence_prints_its_log_line_escaped() {
    let dir = common::fresh_dir("control-bytes-name");
    let world = dir.join("a\u{1b}[2Jb.toml");
    std::fs::copy("worlds/tiny.toml", &world).unwrap();
    let log = dir.join("x\u{1b}]0;title\u{7}.mcap");
    let output = common::corral_command()
        .arg("run")
        .arg(&world)
        .args(["--duration", "1", "--out"])
        .arg(&log)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    assert!(!holds_a_control_byte(&output.stdout), "{stdout:?}");
    assert!(
        stdout.contains("log: ") && stdout.contains("x\\u{1b}]0;title\\u{7}.mcap"),
        "{stdout}"
    );
    // The log itself is written where it was asked for, name and all.
    assert!(log.is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
