//! `corral diff` through the built binary: identical runs are within
//! tolerance (exit 0), another seed diverges (exit 1) with a CSV of the
//! deviation, a generous tolerance still fails on different captures, and
//! logs of different worlds are bad input (exit 2, one line).

use crate::common;
use crate::common::corral_command as corral;

use std::path::{Path, PathBuf};
use std::process::Output;

fn temp_dir() -> PathBuf {
    common::scratch_dir("diff")
}

fn run(world: &str, seed: &str, out: &Path) {
    let status = corral()
        .args(["run", world, "--seed", seed, "--out"])
        .arg(out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
}

fn diff(a: &Path, b: &Path, extra: &[&str]) -> Output {
    corral()
        .arg("diff")
        .arg(a)
        .arg(b)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn diff_reports_identical_runs_divergent_seeds_and_refuses_other_worlds() {
    let dir = temp_dir();
    let (a, b, c, d) = (
        dir.join("a.mcap"),
        dir.join("b.mcap"),
        dir.join("c.mcap"),
        dir.join("d.mcap"),
    );
    run("worlds/paper.toml", "1", &a);
    run("worlds/paper.toml", "1", &b);
    run("worlds/paper.toml", "2", &c);
    run("worlds/tiny.toml", "1", &d);

    let same = diff(&a, &b, &[]);
    let text = String::from_utf8_lossy(&same.stdout);
    assert_eq!(same.status.code(), Some(0), "{text}");
    assert!(
        text.contains("no divergence (bit for bit)") && text.contains("agree"),
        "{text}"
    );

    let csv = dir.join("deviation.csv");
    let other = diff(&a, &c, &["--csv", csv.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&other.stdout);
    assert_eq!(other.status.code(), Some(1), "{text}");
    assert!(
        text.contains("first divergence (bit for bit): t = 0.000000 s"),
        "{text}"
    );
    assert!(text.contains("differ"), "different capture times: {text}");
    let rows = std::fs::read_to_string(&csv).unwrap();
    let mut lines = rows.lines();
    assert_eq!(
        lines.next(),
        Some("time_s,robot,position_diff_cm,heading_diff_rad,energy_used_diff")
    );
    let largest = lines
        .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!(
        largest > 10.0,
        "another seed spawns elsewhere: {largest} cm"
    );

    // A tolerance larger than the arena passes the poses, not the captures.
    let loose = diff(&a, &c, &["--tolerance-cm", "10000"]);
    let text = String::from_utf8_lossy(&loose.stdout);
    assert_eq!(loose.status.code(), Some(1), "{text}");
    assert!(text.contains("no divergence (beyond 10000 cm)"), "{text}");

    for (x, y) in [(&a, &d), (&d, &a)] {
        let bad = diff(x, y, &[]);
        let stderr = String::from_utf8_lossy(&bad.stderr);
        assert_eq!(bad.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
        assert!(stderr.contains("not the same world"), "{stderr}");
    }
    let missing = diff(&a, &dir.join("nope.mcap"), &[]);
    assert_eq!(missing.status.code(), Some(2));
    let negative = diff(&a, &b, &["--tolerance-cm", "-1"]);
    assert_eq!(negative.status.code(), Some(2));
}

/// The same world with an edited parameter is another world: refused.
#[test]
fn diff_refuses_logs_of_an_edited_world() {
    let dir = temp_dir();
    let edited = dir.join("slower.toml");
    let text = std::fs::read_to_string("worlds/paper.toml").unwrap();
    std::fs::write(
        &edited,
        text.replace("max_wheel_speed_cm_s = 30.0", "max_wheel_speed_cm_s = 29.0"),
    )
    .unwrap();
    let (a, b) = (dir.join("paper.mcap"), dir.join("slower.mcap"));
    run("worlds/paper.toml", "1", &a);
    run(edited.to_str().unwrap(), "1", &b);
    let output = diff(&a, &b, &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("world file"), "{stderr}");
}
