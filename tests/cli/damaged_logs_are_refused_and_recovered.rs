//! A log with one flipped byte in a chunk: every reader refuses it,
//! naming the chunk by its offset and pointing to `recover`; `recover`
//! keeps every intact chunk before and after the damaged one, writes none
//! of the damaged chunk's messages, reports what it skipped and exits 1.

use std::path::Path;

use crate::common;

fn messages(path: &Path) -> common::fuzz::MessageSet {
    common::fuzz::message_set(&std::fs::read(path).unwrap())
}

#[test]
fn a_flipped_chunk_is_refused_by_readers_and_skipped_by_recover() {
    let dir = common::fresh_dir("damaged-log");
    let (log, damaged, recovered) = (
        dir.join("run.mcap"),
        dir.join("damaged.mcap"),
        dir.join("recovered.mcap"),
    );
    common::run_ok(
        common::corral_command()
            .args([
                "run",
                "worlds/paper.toml",
                "--algorithm",
                "patrol",
                "--duration",
                "60",
                "--out",
            ])
            .arg(&log),
    );
    let bytes = std::fs::read(&log).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    assert!(
        summary.chunk_indexes.len() >= 3,
        "{} chunks",
        summary.chunk_indexes.len()
    );
    // One bit in the middle of the second chunk's compressed records.
    let chunk = &summary.chunk_indexes[1];
    let mut flipped = bytes.clone();
    let at = (chunk.chunk_start_offset + chunk.chunk_length / 2) as usize;
    flipped[at] ^= 0x10;
    std::fs::write(&damaged, &flipped).unwrap();
    for args in [
        vec!["inspect"],
        vec!["verify"],
        vec!["contacts"],
        vec!["diff", log.to_str().unwrap()],
    ] {
        let output = common::corral_command()
            .args(&args)
            .arg(&damaged)
            .output()
            .unwrap();
        let line = common::assert_bad_input(&output, &["recover"]);
        assert!(
            line.contains(&format!("chunk 1 at byte {}", chunk.chunk_start_offset)),
            "{args:?}: {line}"
        );
    }
    let output = common::corral_command()
        .arg("recover")
        .arg(&damaged)
        .arg("--out")
        .arg(&recovered)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!("skipped bytes {} ..", chunk.chunk_start_offset)),
        "{stderr}"
    );
    // Kept: every message outside the damaged chunk, none inside it.
    let in_chunk: common::fuzz::MessageSet = summary
        .stream_chunk(&bytes, chunk)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.log_time, m.data.to_vec())
        })
        .collect();
    let original = messages(&log);
    let expected: std::collections::BTreeSet<_> = original.difference(&in_chunk).cloned().collect();
    assert!(!in_chunk.is_empty());
    assert_eq!(messages(&recovered), expected);
    // The recovered log reads, and says what it lost.
    let inspected = common::run_ok(common::corral_command().arg("inspect").arg(&recovered));
    assert!(inspected.contains("corral.recovered"), "{inspected}");
    let _ = std::fs::remove_dir_all(&dir);
}
