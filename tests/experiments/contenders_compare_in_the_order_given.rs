//! Any set of contenders is compared correctly: the order given decides the
//! table, the reference decides the pairs, and a contender's name never
//! changes what is compared. A custom controller named to sort before,
//! between and after the built-ins gives the same rows and pairings.

use std::path::Path;
use std::sync::Arc;

use crate::ring_pursuit::RingPursuit;
use corral::experiments::{Contender, contender_order, run_contenders, summarize, table};
use corral::world::Algorithm;
use corral::{NamedFactory, WorldSpec};

fn custom(name: &str) -> Contender {
    Contender::Custom(NamedFactory {
        name: name.to_owned(),
        factory: Arc::new(|setup| Box::new(RingPursuit::new(setup))),
    })
}

#[test]
fn a_third_contender_sorting_before_between_or_after_the_built_ins_changes_nothing_else() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let mut tables = Vec::new();
    // "aardvark" < "adaptive" < "quokka" < "rigid" < "zebra".
    for name in ["aardvark", "quokka", "zebra"] {
        let contenders = [
            Contender::BuiltIn(Algorithm::Adaptive),
            Contender::BuiltIn(Algorithm::Rigid),
            custom(name),
        ];
        let rows = run_contenders(&spec, &contenders, 1, 6, 2).unwrap();
        let summary = summarize(&rows, &contender_order(&contenders, None).unwrap());
        let listed: Vec<&str> = summary
            .algorithms
            .iter()
            .map(|a| a.algorithm.as_str())
            .collect();
        assert_eq!(listed, ["adaptive", "rigid", name]);
        let pairs: Vec<(&str, &str)> = summary
            .paired
            .iter()
            .map(|p| (p.first.as_str(), p.second.as_str()))
            .collect();
        assert_eq!(pairs, [("adaptive", "rigid"), ("adaptive", name)]);
        let text = table(&summary);
        assert!(text.contains("Holm"), "three contenders, two pairs: {text}");
        tables.push((name, summary, text));
    }
    // The built-ins' rows and their pair are the same whatever the third is called.
    let (_, first, first_text) = &tables[0];
    for (name, summary, text) in &tables[1..] {
        assert_eq!(summary.algorithms[..2], first.algorithms[..2], "{name}");
        assert_eq!(
            summary.paired[0].capture_time_s.mean_difference,
            first.paired[0].capture_time_s.mean_difference
        );
        let built_in_lines = |t: &str| {
            t.lines()
                .filter(|l| {
                    l.starts_with("adaptive ")
                        || l.starts_with("rigid ")
                        || l.contains("adaptive - rigid")
                })
                .map(str::to_owned)
                .collect::<Vec<_>>()
        };
        assert_eq!(built_in_lines(text), built_in_lines(first_text), "{name}");
    }
}

#[test]
fn the_reference_is_paired_with_every_other_contender_in_the_order_given() {
    let spec = WorldSpec::load(Path::new("worlds/paper.toml")).unwrap();
    let contenders = [
        custom("nearest-chase"),
        Contender::BuiltIn(Algorithm::Rigid),
        Contender::BuiltIn(Algorithm::Adaptive),
    ];
    let rows = run_contenders(&spec, &contenders, 1, 4, 2).unwrap();
    let order = contender_order(&contenders, Some("rigid")).unwrap();
    let summary = summarize(&rows, &order);
    let listed: Vec<&str> = summary
        .algorithms
        .iter()
        .map(|a| a.algorithm.as_str())
        .collect();
    assert_eq!(listed, ["nearest-chase", "rigid", "adaptive"]);
    let pairs: Vec<(&str, &str)> = summary
        .paired
        .iter()
        .map(|p| (p.first.as_str(), p.second.as_str()))
        .collect();
    assert_eq!(pairs, [("rigid", "nearest-chase"), ("rigid", "adaptive")]);
    assert!(contender_order(&contenders, Some("patrol")).is_err());
}
