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

static SHARD: std::sync::LazyLock<(String, String)> =
    std::sync::LazyLock::new(common::fuzz::shard_files);
static LOG: std::sync::LazyLock<Vec<u8>> = std::sync::LazyLock::new(common::fuzz::tiny_log);

#[test]
fn the_fuzz_seeds_themselves_are_accepted() {
    let (trials, manifest) = SHARD.clone();
    assert!(common::fuzz::exercise_shard(&trials, &manifest));
    assert!(common::fuzz::exercise_log(LOG.clone()));
    assert!(common::fuzz::exercise_fault_string(
        "kind = \"stop\", robot = 2, at_s = 1"
    ));
}
