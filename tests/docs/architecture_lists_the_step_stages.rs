//! docs/architecture.md's stage table names each stage's file and method:
//! each method is defined in that file, `Simulation::step_with` (through
//! `step_timed`) calls them in the table's order, and the stage clock is
//! told of each stage, under the table's name, as it ends.

use std::fs;

/// The table's rows: (stage, file, method), in the table's order.
fn stage_rows() -> Vec<(String, String, String)> {
    let doc = fs::read_to_string("docs/architecture.md").expect("docs/architecture.md");
    doc.lines()
        .filter(|line| {
            line.starts_with("| ") && line.chars().nth(2).is_some_and(|c| c.is_ascii_digit())
        })
        .map(|line| {
            let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
            assert_eq!(cells.len(), 5, "a stage row has 5 cells: {line}");
            (
                cells[1].to_owned(),
                cells[3].to_owned(),
                cells[4].trim_matches('`').to_owned(),
            )
        })
        .collect()
}

/// The body of `pub fn step_timed` in src/simulation/step.rs, which
/// `step_with` calls with a clock that notes nothing.
fn step_with_body() -> String {
    let code = fs::read_to_string("src/simulation/step.rs").expect("src/simulation/step.rs");
    assert!(
        code.contains("self.step_timed(log, &mut NoClock)"),
        "step_with is step_timed with no clock"
    );
    let start = code
        .find("pub fn step_timed")
        .expect("step_timed is in step.rs");
    let end = start + code[start..].find("\n    }\n").expect("step_with ends");
    code[start..end].to_owned()
}

#[test]
fn every_stage_is_defined_where_the_table_says() {
    let rows = stage_rows();
    assert!(
        rows.len() >= 12,
        "the table lists the step's stages: {rows:?}"
    );
    for (stage, file, method) in &rows {
        if !file.starts_with("src/") {
            // The log stage is whatever RunLog the caller passes.
            assert_eq!(stage, "log");
            continue;
        }
        let code = fs::read_to_string(file).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(
            code.contains(&format!("fn {method}(")),
            "stage {stage}: no fn {method} in {file}"
        );
    }
}

#[test]
fn step_with_calls_the_stages_in_the_tables_order() {
    let body = step_with_body();
    let lines = body.lines().count();
    assert!(
        lines <= 50,
        "step_timed is {lines} lines: it should read as its stages"
    );
    let rows = stage_rows();
    assert_eq!(rows.len(), corral::simulation::Stage::ALL.len());
    let mut from = 0;
    for ((stage, _, method), named) in rows.iter().zip(corral::simulation::Stage::ALL) {
        assert_eq!(
            stage,
            &named.name().replace('_', " "),
            "the table and Stage::ALL name the stages alike, in order"
        );
        let call = if stage == "log" {
            format!("log.{method}(self)")
        } else {
            format!("self.{method}(")
        };
        let at = body[from..]
            .find(&call)
            .unwrap_or_else(|| panic!("step_with does not call {call} after the stage before"));
        from += at + call.len();
        let lap = format!("clock.lap(Stage::{named:?});");
        let at = body[from..]
            .find(&lap)
            .unwrap_or_else(|| panic!("no {lap} after {call}"));
        from += at + lap.len();
    }
}
