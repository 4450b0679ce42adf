//! The figures the README and docs quote are what corral prints today: the
//! paper comparison's table in docs/experiments.md and the tour's capture
//! in the README are re-run and compared line for line, and so is every
//! row of docs/world-files.md's table of hunts under each fault.

use crate::common;

fn corral(args: &[&str]) -> String {
    common::run_ok(common::corral_command().args(args))
}

#[test]
fn the_experiments_table_is_what_compare_prints() {
    let dir = common::fresh_dir("docs");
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

/// "captured/trials at median s" of an algorithm's line in a compare table.
fn captures(printed: &str, algorithm: &str) -> String {
    let line = printed
        .lines()
        .find(|l| l.starts_with(&format!("{algorithm} ")))
        .unwrap_or_else(|| panic!("no {algorithm} line in:\n{printed}"));
    let cells: Vec<&str> = line.split_whitespace().collect();
    // algorithm, team, trials, captured, rate, median, "s", ...
    format!("{}/{} at {} s", cells[3], cells[2], cells[5])
}

#[test]
fn the_fault_table_is_what_compare_prints() {
    let docs = std::fs::read_to_string("docs/world-files.md").unwrap();
    let rows: Vec<Vec<String>> = docs
        .lines()
        .skip_while(|l| !l.starts_with("| fault (`--fault`)"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split(" | ")
                .map(|c| c.trim().to_owned())
                .collect()
        })
        .collect();
    assert!(
        rows.len() >= 8,
        "fault rows in docs/world-files.md: {}",
        rows.len()
    );
    for (n, row) in rows.iter().enumerate() {
        let fault = row[0].trim_matches('`');
        let dir = common::fresh_dir(&format!("fault-{n}"));
        let mut args = vec![
            "compare",
            "worlds/paper.toml",
            "--trials",
            "20",
            "--jobs",
            "2",
        ];
        if fault != "none" {
            args.extend(["--fault", fault]);
        }
        args.extend(["--out", dir.to_str().unwrap()]);
        let printed = corral(&args);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(
            [row[1].clone(), row[2].clone()],
            [captures(&printed, "adaptive"), captures(&printed, "rigid")],
            "docs/world-files.md, fault {fault}: the table says otherwise than corral prints"
        );
    }
}
