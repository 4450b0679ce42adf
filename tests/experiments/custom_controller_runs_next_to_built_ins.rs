//! Your own controller on corral's physics: the example's ring-pursuit
//! hunters run a comparison next to the built-in formations through the
//! library API (the table docs/controllers.md quotes), and a custom target
//! controller replaces the world's policy.

use std::path::Path;

use crate::ring_pursuit::RingPursuit;
use corral::control::Scripted;
use corral::experiments::{Contender, contender_order, run_contenders, summarize, table};
use corral::world::Algorithm;
use corral::{NamedFactory, Simulation, WorldSpec};

#[test]
fn the_example_controller_hunts_in_a_comparison_with_the_built_ins() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let contenders = [
        Contender::BuiltIn(Algorithm::Adaptive),
        Contender::BuiltIn(Algorithm::Rigid),
        Contender::Custom(NamedFactory::new("ring-pursuit", |setup| {
            Box::new(RingPursuit::new(setup))
        })),
    ];
    let rows = run_contenders(&spec, &contenders, 1, 10, 2).unwrap();
    assert_eq!(rows.len(), 30);
    let (ours, built_in): (Vec<_>, Vec<_>) =
        rows.iter().partition(|r| r.algorithm == "ring-pursuit");
    assert_eq!(ours.len(), 10);
    let built_in: Vec<_> = built_in
        .into_iter()
        .filter(|r| r.algorithm == "adaptive")
        .collect();
    // The same seeds give the same spawn, so the arms differ only by controller.
    let seeds = |rows: &[&corral::experiments::TrialResult]| {
        rows.iter().map(|r| r.seed).collect::<Vec<_>>()
    };
    assert_eq!(seeds(&ours), seeds(&built_in));
    // It really hunts: its hunters drive, and it captures on some seeds.
    assert!(ours.iter().all(|r| r.hunter_distance_cm > 100.0));
    let captured = ours.iter().filter(|r| r.capture_time_s.is_some()).count();
    assert!(
        captured >= 1,
        "ring pursuit captured on {captured} of 10 seeds"
    );
    let text = table(&summarize(
        &rows,
        &contender_order(&contenders, None).unwrap(),
    ));
    assert!(
        text.lines().any(|l| l.starts_with("ring-pursuit ")),
        "{text}"
    );
    // docs/controllers.md quotes what the example prints with 10 trials.
    let docs = std::fs::read_to_string("docs/controllers.md").unwrap();
    let quoted = docs
        .split("```text\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("docs/controllers.md quotes the example's table");
    assert_eq!(
        quoted.lines().collect::<Vec<_>>(),
        text.lines()
            .take(quoted.lines().count())
            .collect::<Vec<_>>(),
        "docs/controllers.md quotes another table than the example prints with 10 trials"
    );
}

#[test]
fn a_custom_target_controller_replaces_the_world_policy() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let run = |still: bool| {
        let mut builder = Simulation::builder(&spec).seed(4);
        if still {
            builder = builder.target_controller(|_| Box::new(Scripted::new(Vec::new())));
        }
        let mut sim = builder.build().unwrap();
        let target = sim.robot_count() - 1;
        let start = sim.scene.body(target).translation();
        sim.run_for(10.0);
        let end = sim.scene.body(target).translation();
        ((end.x - start.x).powi(2) + (end.y - start.y).powi(2)).sqrt()
    };
    let (escaping, still) = (run(false), run(true));
    assert!(
        escaping > 20.0,
        "the world's escaping target moved {escaping} cm"
    );
    assert!(
        still < 5.0,
        "the standing target moved {still} cm (pushed at most)"
    );
}
