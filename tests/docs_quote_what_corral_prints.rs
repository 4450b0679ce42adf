//! The figures the README and docs quote are what corral prints today: the
//! paper comparison's table in docs/experiments.md and the tour's capture
//! in the README are re-run and compared line for line.

use std::process::Command;

fn corral(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_corral"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

#[test]
fn the_experiments_table_is_what_compare_prints() {
    let dir = std::env::temp_dir().join(format!("corral-docs-{}", std::process::id()));
    let printed = corral(&[
        "compare",
        "worlds/paper.toml",
        "--trials",
        "40",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let docs = std::fs::read_to_string("docs/experiments.md").unwrap();
    let quoted = docs
        .split("```\n")
        .nth(1)
        .expect("the first code block of docs/experiments.md");
    let table: Vec<&str> = printed.lines().take(quoted.lines().count()).collect();
    assert_eq!(
        quoted.lines().collect::<Vec<_>>(),
        table,
        "docs/experiments.md quotes another table than `corral compare worlds/paper.toml --trials 40` prints"
    );
}

#[test]
fn the_tour_quotes_the_capture_corral_run_prints() {
    let printed = corral(&["run", "worlds/paper.toml", "--seed", "3", "--no-log"]);
    let readme = std::fs::read_to_string("README.md").unwrap();
    let quote = readme
        .split('`')
        .find(|q| q.starts_with("target 10: captured at"))
        .expect("the README quotes a capture");
    assert!(
        printed.contains(quote),
        "the README says `{quote}`; corral run printed:\n{printed}"
    );
}
