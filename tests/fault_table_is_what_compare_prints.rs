//! docs/world-files.md's table of hunts under each fault is what
//! `corral compare worlds/paper.toml --trials 20 --fault F` prints today:
//! each row is re-run through the binary and compared cell by cell.

use std::process::Command;

/// (captured, median capture time) of each algorithm's table line.
fn captures(printed: &str, algorithm: &str) -> String {
    let line = printed
        .lines()
        .find(|l| l.starts_with(&format!("{algorithm} ")))
        .unwrap_or_else(|| panic!("no {algorithm} line in:\n{printed}"));
    let cells: Vec<&str> = line.split_whitespace().collect();
    // algorithm, team, trials, captured, rate, median, "s", ...
    format!("{}/{} at {} s", cells[3], cells[2], cells[5])
}

fn compare(fault: &str) -> String {
    let dir = std::env::temp_dir().join(format!(
        "corral-fault-table-{}-{}",
        std::process::id(),
        fault.len()
    ));
    let mut command = Command::new(env!("CARGO_BIN_EXE_corral"));
    command.args([
        "compare",
        "worlds/paper.toml",
        "--trials",
        "20",
        "--jobs",
        "2",
    ]);
    if fault != "none" {
        command.args(["--fault", fault]);
    }
    let output = command.arg("--out").arg(&dir).output().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout).unwrap()
}

#[test]
fn every_row_of_the_fault_table_is_what_compare_prints() {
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
    for row in rows {
        let fault = row[0].trim_matches('`');
        let printed = compare(fault);
        let actual = [captures(&printed, "adaptive"), captures(&printed, "rigid")];
        assert_eq!(
            [row[1].as_str(), row[2].as_str()],
            [actual[0].as_str(), actual[1].as_str()],
            "docs/world-files.md, fault {fault}: the table says otherwise than corral prints"
        );
    }
}
