//! `corral reproduce` judges the paper's claims per condition: one
//! condition's row is what docs/experiments.md quotes, its report links
//! the condition's figures, and bad flags are bad input.

use crate::common;

#[test]
fn the_corner_row_is_what_the_docs_quote() {
    let dir = common::fresh_dir("reproduce");
    let printed = common::run_ok(
        common::corral_command()
            .args(["reproduce", "--only", "corner", "--jobs", "2", "--out"])
            .arg(&dir),
    );
    let row = printed
        .lines()
        .find(|l| l.starts_with("| corner"))
        .unwrap_or_else(|| panic!("no corner row in:\n{printed}"));
    let docs = std::fs::read_to_string("docs/experiments.md").unwrap();
    assert!(
        docs.lines().any(|l| l == row),
        "docs/experiments.md does not quote the row `corral reproduce` prints:\n{row}"
    );
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(report.contains(row), "{report}");
    assert!(report.contains("corner/survival.svg"), "{report}");
    assert!(dir.join("corner/survival.svg").is_file());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        summary["conditions"][0]["claims"][3]["claim"],
        "blind_angle"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn impossible_reproduce_flags_are_bad_input() {
    let dir = common::fresh_dir("reproduce-bad");
    for (args, words) in [
        (vec!["--only", "moon"], vec!["--only", "moon"]),
        (vec!["--precision-s=-1"], vec!["--precision-s", "positive"]),
        (vec!["--worlds", "no/such/dir"], vec!["no/such/dir"]),
    ] {
        let output = common::corral_command()
            .arg("reproduce")
            .args(&args)
            .arg("--out")
            .arg(&dir)
            .output()
            .unwrap();
        common::assert_bad_input(&output, &words);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
