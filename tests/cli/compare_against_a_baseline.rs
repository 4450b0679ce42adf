//! `corral compare --baseline DIR` through the built binary: an identical
//! rerun reports no change beyond noise; the same world with slower wheels
//! reports slower captures beyond noise, with paired tests on the seeds,
//! and docs/regression.md quotes those lines as corral prints them.

use crate::common;
use crate::common::corral_command as corral;

use std::path::PathBuf;

fn temp_dir() -> PathBuf {
    common::scratch_dir("compare-baseline")
}

fn compare(world: &str, out: &PathBuf, baseline: Option<&PathBuf>) -> String {
    let mut command = corral();
    command
        .args(["compare", world, "--trials", "40", "--jobs", "2", "--out"])
        .arg(out);
    if let Some(dir) = baseline {
        command.arg("--baseline").arg(dir);
    }
    let output = command.output().unwrap();
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    text
}

/// The baseline lines of one algorithm.
fn section<'a>(text: &'a str, algorithm: &str) -> Vec<&'a str> {
    text.lines()
        .skip_while(|l| !l.starts_with(&format!("{algorithm} against the baseline")))
        .skip(1)
        .take(4)
        .collect()
}

#[test]
fn a_rerun_shows_no_change_and_slower_wheels_show_slower_captures() {
    let dir = temp_dir();
    let base = dir.join("base");
    compare("worlds/paper.toml", &base, None);

    let again = compare("worlds/paper.toml", &dir.join("again"), Some(&base));
    for algorithm in ["adaptive", "rigid"] {
        let lines = section(&again, algorithm);
        assert_eq!(lines.len(), 4, "{again}");
        for line in &lines {
            assert!(!line.ends_with('*'), "an identical rerun changed: {line}");
            assert!(line.contains("over 40"), "{line}");
        }
    }

    // The same world, edited: a baseline is a run of the same world file
    // (by name), whose text may have changed.
    std::fs::create_dir_all(dir.join("edited")).unwrap();
    let slow = dir.join("edited").join("paper.toml");
    let text = std::fs::read_to_string("worlds/paper.toml").unwrap();
    std::fs::write(
        &slow,
        text.replace("max_wheel_speed_cm_s = 30.0", "max_wheel_speed_cm_s = 15.0"),
    )
    .unwrap();
    let changed = compare(slow.to_str().unwrap(), &dir.join("slow"), Some(&base));
    let docs = std::fs::read_to_string("docs/regression.md").unwrap();
    for algorithm in ["adaptive", "rigid"] {
        let time = section(&changed, algorithm)
            .into_iter()
            .find(|l| l.contains("median capture time"))
            .unwrap_or_else(|| panic!("{changed}"));
        assert!(
            time.ends_with('*'),
            "half the wheel speed is beyond noise: {time}"
        );
        let paired: f64 = time
            .split("(paired ")
            .nth(1)
            .and_then(|rest| rest.split(' ').next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{time}"));
        assert!(paired > 5.0, "captures are slower: {time}");
        assert!(
            docs.contains(time.trim()),
            "docs/regression.md does not quote what corral prints: {time}"
        );
    }
}

#[test]
fn a_missing_baseline_is_refused_before_the_run() {
    let dir = temp_dir();
    let output = corral()
        .args(["compare", "worlds/paper.toml", "--trials", "2", "--out"])
        .arg(dir.join("x"))
        .arg("--baseline")
        .arg(dir.join("no-such-dir"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no-such-dir"), "{stderr}");
    assert!(stderr.contains("not a directory"), "{stderr}");
    assert!(!dir.join("x").exists(), "nothing was run");
}
