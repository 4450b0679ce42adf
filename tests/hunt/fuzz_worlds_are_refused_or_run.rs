//! Property tests over generated and mutated world files: every one is
//! either refused with an error or builds and runs; none panics or hangs.
//! The suite runs a bounded number of cases; `cargo run --release --example
//! fuzz_worlds -- SECONDS` runs a long campaign.

use crate::common;

use common::fuzz::{exercise, mutate, shipped_worlds, world_with};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// `cases` cases, with failures kept beside this file (proptest's default
/// would look for them beside the binary's main.rs).
fn cases(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(cases(300))]

    #[test]
    fn generated_hostile_worlds_never_panic(settings in proptest::collection::vec((0usize..64, 0usize..64), 1..8)) {
        exercise(&world_with(&settings));
    }

    #[test]
    fn mutated_shipped_worlds_never_panic(
        world in 0usize..16,
        edits in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<u8>()), 1..4),
    ) {
        let worlds = shipped_worlds();
        let mut text = worlds[world % worlds.len()].clone();
        for (kind, at, len, byte) in edits {
            text = mutate(&text, kind, at, len, byte);
        }
        exercise(&text);
    }
}

#[test]
fn the_shipped_worlds_themselves_are_accepted() {
    for world in shipped_worlds() {
        assert!(exercise(&world), "{world}");
    }
}

proptest! {
    #![proptest_config(cases(150))]

    #[test]
    fn fault_tables_never_panic(picks in proptest::collection::vec((0usize..64, 0usize..64), 1..8)) {
        common::fuzz::exercise(&common::fuzz::fault_table(&picks));
    }

    #[test]
    fn fault_strings_never_panic(picks in proptest::collection::vec((0usize..64, 0usize..64), 1..8)) {
        common::fuzz::exercise_fault_string(&common::fuzz::fault_string(&picks));
    }
}

proptest! {
    #![proptest_config(cases(100))]

    #[test]
    fn mutated_shards_and_baselines_never_panic(
        in_manifest in any::<bool>(),
        edits in proptest::collection::vec((any::<u8>(), any::<usize>(), any::<usize>(), any::<u8>()), 1..4),
    ) {
        let (mut trials, mut manifest) = SHARD.clone();
        for (kind, at, len, byte) in edits {
            if in_manifest {
                manifest = common::fuzz::mutate(&manifest, kind, at, len, byte);
            } else {
                trials = common::fuzz::mutate(&trials, kind, at, len, byte);
            }
        }
        common::fuzz::exercise_shard(&trials, &manifest);
    }

    #[test]
    fn crafted_protobuf_logs_never_panic(
        target in any::<usize>(), kind in any::<u8>(), at in any::<usize>(), len in any::<usize>(), byte in any::<u8>(),
    ) {
        common::fuzz::exercise_log(common::fuzz::mutate_log(&LOG, target, kind, at, len, byte));
    }
}

proptest! {
    #![proptest_config(cases(60))]

    /// Truncations and bit flips of a real multi-chunk log: recover never
    /// panics and never writes a message the log did not hold.
    #[test]
    fn damaged_logs_recover_without_panic_or_invented_messages(
        cut in prop_oneof![Just(1.0), 0.0..1.0f64],
        flips in proptest::collection::vec((0.0..1.0f64, any::<u8>()), 0..3),
    ) {
        let dir = common::scratch_dir("fuzz-recover");
        let bytes = common::fuzz::damage(&PATROL.0, cut, &flips);
        let name = format!("{:016x}", fnv(&bytes));
        common::fuzz::exercise_recover(&bytes, &PATROL.1, &dir, &name);
    }
}

/// A name for a damaged log's scratch files, from its bytes.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x100_0000_01b3)
    })
}

/// A 60 s patrol log (four chunks) and its messages.
static PATROL: std::sync::LazyLock<(Vec<u8>, common::fuzz::MessageSet)> =
    std::sync::LazyLock::new(|| {
        let log = common::fuzz::patrol_log(60.0);
        let messages = common::fuzz::message_set(&log);
        (log, messages)
    });

static SHARD: std::sync::LazyLock<(String, String)> =
    std::sync::LazyLock::new(common::fuzz::shard_files);
static LOG: std::sync::LazyLock<Vec<u8>> = std::sync::LazyLock::new(common::fuzz::tiny_log);

#[test]
fn the_fuzz_seeds_themselves_are_accepted() {
    let (trials, manifest) = SHARD.clone();
    assert!(common::fuzz::exercise_shard(&trials, &manifest));
    assert!(common::fuzz::exercise_log(LOG.clone()));
    let dir = common::scratch_dir("fuzz-recover");
    assert_eq!(
        common::fuzz::exercise_recover(&PATROL.0, &PATROL.1, &dir, "undamaged"),
        Some(PATROL.1.len())
    );
    assert!(common::fuzz::exercise_fault_string(
        "kind = \"stop\", robot = 2, at_s = 1"
    ));
}
