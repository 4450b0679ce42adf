//! The paper's claims, tested on real physics with paired seeds: the
//! adaptive formation captures faster, more steadily and with less energy
//! than the rigid baseline. Each claim is a paired comparison that can fail:
//! a Wilcoxon signed-rank test (capture times are skewed) and the sign of
//! the mean difference, not a count that both algorithms reach.

use std::path::Path;

use corral::WorldSpec;
use corral::experiments::{Shard, plan_trials, run_trials, summarize};
use corral::world::Algorithm;

fn compare(spec: &WorldSpec, seeds: usize) -> corral::experiments::ComparisonSummary {
    let plan = plan_trials(
        &[Algorithm::Adaptive, Algorithm::Rigid],
        1,
        seeds,
        Shard::WHOLE,
    );
    let rows = run_trials(spec, &plan, 2, &|| {}).unwrap();
    let names = ["adaptive".to_owned(), "rigid".to_owned()];
    summarize(
        &rows,
        &corral::experiments::ContenderOrder::new(&names, None).unwrap(),
    )
}

fn load(path: &str) -> WorldSpec {
    WorldSpec::load(Path::new(path)).unwrap()
}

/// Faster (paired capture time lower, Wilcoxon p < 0.05), cheaper (paired
/// energy lower, p < 0.05) and steadier (smaller spread of capture times).
fn assert_paper_claims(name: &str, summary: &corral::experiments::ComparisonSummary) {
    let [adaptive, rigid] = [&summary.algorithms[0], &summary.algorithms[1]];
    assert_eq!(
        (adaptive.algorithm.as_str(), rigid.algorithm.as_str()),
        ("adaptive", "rigid")
    );
    let paired = summary.paired.first().expect("paired seeds");
    let time = &paired.capture_time_s;
    let energy = &paired.energy_used;
    eprintln!(
        "{name}: capture {}/{} vs {}/{}; time diff {:?} s (p {:?}); energy diff {:?} (p {:?}); std {:?} vs {:?}",
        adaptive.captured,
        adaptive.trials,
        rigid.captured,
        rigid.trials,
        time.mean_difference,
        time.wilcoxon_p,
        energy.mean_difference,
        energy.wilcoxon_p,
        adaptive.capture_time_s.std,
        rigid.capture_time_s.std
    );
    assert!(adaptive.captured >= rigid.captured, "{name}: capture rate");
    assert!(
        time.pairs >= 15,
        "{name}: {} seeds where both captured",
        time.pairs
    );
    assert!(
        time.mean_difference.unwrap() < 0.0,
        "{name}: adaptive is not faster"
    );
    assert!(
        time.wilcoxon_p.unwrap() < 0.05,
        "{name}: faster, but not beyond noise"
    );
    assert!(
        energy.mean_difference.unwrap() < 0.0,
        "{name}: adaptive uses more energy"
    );
    assert!(
        energy.wilcoxon_p.unwrap() < 0.05,
        "{name}: cheaper, but not beyond noise"
    );
    assert!(
        adaptive.capture_time_s.std.unwrap() < rigid.capture_time_s.std.unwrap(),
        "{name}: adaptive capture times spread more"
    );
}

#[test]
fn on_the_paper_platform_adaptive_is_faster_steadier_and_cheaper_than_rigid() {
    assert_paper_claims("paper.toml", &compare(&load("worlds/paper.toml"), 20));
}

#[test]
fn at_a_border_with_equal_teams_adaptive_is_faster_steadier_and_cheaper() {
    // Eight hunters for both: the rigid octagon has the hunters it wants
    // (some of its vertices lie in the wall), the adaptive formation uses
    // five real slots and leaves the rest virtual.
    let spec = load("worlds/border.toml");
    assert_eq!(spec.file.hunters.count, 8);
    assert_paper_claims("border with 8", &compare(&spec, 20));
}

#[test]
fn at_a_border_with_five_hunters_the_rigid_pentagon_leaves_gaps() {
    // This shows geometry more than the algorithm: five rigid hunters stand
    // 72 degrees apart on the 20 cm circle, 23.5 cm between centres, a 13.5
    // cm gap between bodies that a 10 cm target passes, wherever the
    // pentagon is turned; the adaptive formation packs its five real slots
    // 45 degrees apart on the open side and lets the wall close the rest.
    let summary = compare(&load("worlds/border_team_of_five.toml"), 10);
    let [adaptive, rigid] = [&summary.algorithms[0], &summary.algorithms[1]];
    eprintln!(
        "border with 5: adaptive {}/10, rigid {}/10",
        adaptive.captured, rigid.captured
    );
    assert!(
        adaptive.captured >= 8,
        "adaptive captured {}",
        adaptive.captured
    );
    assert!(rigid.captured <= 1, "rigid captured {}", rigid.captured);
}
