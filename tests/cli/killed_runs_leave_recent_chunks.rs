//! A run killed outright (SIGKILL, a machine that stops) leaves all but its
//! last simulated second recoverable: chunks are closed every simulated
//! second, not only when they fill (a size-limited chunk held 19 to 37 s of
//! the paper world, so a live run killed in its first half-minute left an
//! empty file).

use std::io::BufRead;
use std::time::Duration;

use crate::common;

/// The latest message time in an MCAP file, s.
fn last_message_s(bytes: &[u8]) -> f64 {
    let last_ns = mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| m.unwrap().log_time)
        .max()
        .unwrap();
    last_ns as f64 * 1e-9
}

#[test]
fn chunks_close_every_simulated_second() {
    let dir = common::fresh_dir("chunk-span");
    let log = dir.join("tiny.mcap");
    common::run_ok(
        common::corral_command()
            .args([
                "run",
                "worlds/tiny.toml",
                "--algorithm",
                "patrol",
                "--duration",
                "5",
                "--out",
            ])
            .arg(&log),
    );
    let bytes = std::fs::read(&log).unwrap();
    let chunks = mcap::Summary::read(&bytes).unwrap().unwrap().chunk_indexes;
    // A 5 s tiny log is far below the size limit: before, it was one chunk.
    assert!(chunks.len() >= 5, "{} chunks", chunks.len());
    for chunk in &chunks {
        let span_s = (chunk.message_end_time - chunk.message_start_time) as f64 * 1e-9;
        assert!(span_s <= 1.0 + 1e-9, "a chunk spans {span_s} s");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_live_run_killed_after_two_seconds_is_recoverable_to_within_one_second() {
    let dir = common::fresh_dir("killed-live");
    let log = dir.join("live.mcap");
    let mut child = common::corral_command()
        .args(["run", "worlds/paper.toml", "--live", "--port", "0", "--out"])
        .arg(&log)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // The run is paced from the moment it prints where to connect.
    let mut stdout = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    stdout.read_line(&mut line).unwrap();
    assert!(line.starts_with("live:"), "{line}");
    std::thread::sleep(Duration::from_secs(2));
    child.kill().unwrap();
    child.wait().unwrap();
    let partial: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().contains(".partial-"))
        .collect();
    assert_eq!(partial.len(), 1, "{partial:?}");
    let recovered = dir.join("recovered.mcap");
    common::run_ok(
        common::corral_command()
            .arg("recover")
            .arg(&partial[0])
            .arg("--out")
            .arg(&recovered),
    );
    // Paced at 1x, the run had simulated at most about 2 s when killed.
    let kept_s = last_message_s(&std::fs::read(&recovered).unwrap());
    assert!(kept_s >= 1.0, "recovered up to {kept_s} s of about 2 s");
    let _ = std::fs::remove_dir_all(&dir);
}
