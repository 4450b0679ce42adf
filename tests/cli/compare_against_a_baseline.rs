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
            // Paired over the seeds both runs captured: most of the 40.
            let paired: usize = line
                .split(" over ")
                .nth(1)
                .and_then(|rest| rest.split(|c: char| !c.is_ascii_digit()).next())
                .and_then(|n| n.parse().ok())
                .unwrap_or_else(|| panic!("no pair count: {line}"));
            assert!((35..=40).contains(&paired), "{line}");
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

/// A baseline whose summary.json is cut short, empty, nested past any
/// reader's depth, or from another study than its shard.json is refused
/// with one line naming the file, before the run.
#[test]
fn a_damaged_or_foreign_baseline_summary_is_refused() {
    let dir = common::fresh_dir("baseline-summary");
    let baseline = dir.join("baseline");
    common::run_ok(
        corral()
            .args([
                "compare",
                "worlds/tiny.toml",
                "--trials",
                "2",
                "--jobs",
                "1",
                "--out",
            ])
            .arg(&baseline),
    );
    let summary_path = baseline.join("summary.json");
    let whole = std::fs::read_to_string(&summary_path).unwrap();
    let other_version = whole.replacen(env!("CARGO_PKG_VERSION"), "9.9.9", 1);
    assert_ne!(other_version, whole);
    for (what, text) in [
        ("cut short", whole[..whole.len() / 2].to_owned()),
        ("empty", String::new()),
        ("nested", "[".repeat(100_000)),
        ("another version", other_version),
    ] {
        std::fs::write(&summary_path, &text).unwrap();
        let out = dir.join("rerun");
        let output = corral()
            .args([
                "compare",
                "worlds/tiny.toml",
                "--trials",
                "2",
                "--jobs",
                "1",
                "--out",
            ])
            .arg(&out)
            .arg("--baseline")
            .arg(&baseline)
            .output()
            .unwrap();
        let line = common::assert_bad_input(&output, &["summary.json"]);
        assert!(!out.exists(), "{what}: ran anyway ({line})");
    }
    // A sweep into a finished compare output would replace its summary.
    std::fs::write(&summary_path, &whole).unwrap();
    let output = corral()
        .args([
            "sweep",
            "worlds/tiny.toml",
            "--set",
            "hunters.count=3",
            "--trials",
            "1",
            "--out",
        ])
        .arg(&baseline)
        .output()
        .unwrap();
    common::assert_bad_input(&output, &["finished compare output"]);
    assert_eq!(std::fs::read_to_string(&summary_path).unwrap(), whole);
    let _ = std::fs::remove_dir_all(&dir);
}
