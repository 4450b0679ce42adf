//! The paper's comparison on real physics: adaptive captures at least as
//! often as the rigid baseline, and at borders and corners it captures where
//! the rigid polygon leaves a blind angle.

use std::path::Path;

use corral::metrics::Outcome;
use corral::world::Algorithm;
use corral::{Simulation, WorldSpec};

fn captured(spec: &WorldSpec, seed: u64, algorithm: Algorithm) -> bool {
    let mut sim = Simulation::new(spec, Some(seed), Some(algorithm)).unwrap();
    sim.run_to_end(None).outcome == Outcome::Captured
}

#[test]
fn adaptive_capture_rate_is_at_least_rigid_on_twenty_paper_seeds() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let (mut adaptive, mut rigid) = (0, 0);
    for seed in 1..=20 {
        adaptive += usize::from(captured(&spec, seed, Algorithm::Adaptive));
        rigid += usize::from(captured(&spec, seed, Algorithm::Rigid));
    }
    eprintln!("paper.toml, 20 seeds: adaptive captured {adaptive}, rigid {rigid}");
    assert!(adaptive >= rigid, "adaptive {adaptive} < rigid {rigid}");
}

#[test]
fn at_border_and_corner_adaptive_captures_where_rigid_leaves_a_blind_angle() {
    for world in ["worlds/border.toml", "worlds/corner.toml"] {
        let spec = WorldSpec::load(Path::new(world)).unwrap();
        let seeds = 1..=10;
        let total = seeds.clone().count();
        let (mut adaptive_only, mut adaptive, mut rigid) = (0, 0, 0);
        for seed in seeds {
            let a = captured(&spec, seed, Algorithm::Adaptive);
            let r = captured(&spec, seed, Algorithm::Rigid);
            adaptive += usize::from(a);
            rigid += usize::from(r);
            adaptive_only += usize::from(a && !r);
        }
        eprintln!(
            "{world}: adaptive {adaptive}/{total}, rigid {rigid}/{total}, adaptive-only {adaptive_only}"
        );
        assert!(
            adaptive > rigid,
            "{world}: adaptive {adaptive} vs rigid {rigid}"
        );
        if world.contains("border") {
            assert!(
                2 * adaptive_only > total,
                "{world}: adaptive alone captured in {adaptive_only} of {total}"
            );
        }
    }
}
