//! Property tests over generated and mutated world files: every one is
//! either refused with an error or builds and runs; none panics or hangs.
//! The suite runs a bounded number of cases; `cargo run --release --example
//! fuzz_worlds -- SECONDS` runs a long campaign.

mod common;

use common::fuzz::{exercise, mutate, shipped_worlds, world_with};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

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
