//! A long fuzz campaign over world files: `cargo run --release --example
//! fuzz_worlds -- SECONDS [SEED]`. Generates hostile worlds and mutates the
//! shipped ones, as the bounded property test does, until time runs out;
//! prints how many inputs it tried, how many were accepted, and saves any
//! input that panicked to `fuzz-crash-<n>.toml`.

#[path = "../tests/common/fuzz.rs"]
mod fuzz;

use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};

fn main() {
    let mut args = std::env::args().skip(1);
    let seconds: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(60);
    let seed: u64 = args.next().and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let worlds = fuzz::shipped_worlds();
    let deadline = Instant::now() + Duration::from_secs(seconds);
    std::panic::set_hook(Box::new(|_| {}));
    let (mut tried, mut accepted, mut crashes) = (0_u64, 0_u64, 0_u64);
    while Instant::now() < deadline {
        let text = if rng.random_bool(0.5) {
            let settings: Vec<(usize, usize)> = (0..rng.random_range(1..8))
                .map(|_| (rng.random_range(0..64), rng.random_range(0..64)))
                .collect();
            fuzz::world_with(&settings)
        } else {
            let mut text = worlds[rng.random_range(0..worlds.len())].clone();
            for _ in 0..rng.random_range(1..4) {
                let (at, len) = (rng.random::<u64>() as usize, rng.random::<u64>() as usize);
                text = fuzz::mutate(&text, rng.random(), at, len, rng.random());
            }
            text
        };
        tried += 1;
        match std::panic::catch_unwind(|| fuzz::exercise(&text)) {
            Ok(true) => accepted += 1,
            Ok(false) => {}
            Err(_) => {
                crashes += 1;
                let _ = std::fs::write(format!("fuzz-crash-{crashes}.toml"), &text);
            }
        }
    }
    println!(
        "{tried} inputs in {seconds} s (seed {seed}): {accepted} accepted and run, {} refused, {crashes} panicked",
        tried - accepted - crashes
    );
    if crashes > 0 {
        std::process::exit(1);
    }
}
