//! Your own encirclement strategy on corral's physics, next to the paper's
//! two: `cargo run --release --example custom_controller [TRIALS]`.
//!
//! [`RingPursuit`] (in `ring_pursuit.rs`) implements corral's `Controller`
//! trait; `Contender::Custom` puts it into the same comparison as the
//! built-in adaptive and rigid formations, on the same seeds, and the table
//! is the one `corral compare` prints.

mod ring_pursuit;

use std::path::Path;

use corral::experiments::{Contender, contender_order, run_contenders, summarize, table};
use corral::world::Algorithm;
use corral::{NamedFactory, WorldSpec};
use ring_pursuit::RingPursuit;

fn main() -> corral::Result<()> {
    let trials: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(20);
    let spec = WorldSpec::load(Path::new("worlds/paper.toml"))?;
    let ring_pursuit = NamedFactory::new("ring-pursuit", |setup| Box::new(RingPursuit::new(setup)));
    let contenders = [
        Contender::BuiltIn(Algorithm::Adaptive),
        Contender::BuiltIn(Algorithm::Rigid),
        Contender::Custom(ring_pursuit),
    ];
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows = run_contenders(&spec, &contenders, 1, trials, jobs)?;
    let order = contender_order(&contenders, None)?;
    print!("{}", table(&summarize(&rows, &order)));
    Ok(())
}
