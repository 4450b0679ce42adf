//! The command line through the built binary: every subcommand's outputs and inputs, bad input,
//! provenance, baselines, and the Kubernetes job's arguments.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

#[path = "../common/mod.rs"]
mod common;

mod compare_against_a_baseline;
mod compare_stops_at_a_precision;
mod compare_sweep_merge;
mod damaged_logs_are_refused_and_recovered;
mod diff_compares_two_logs;
mod every_world_keeps_its_invariants;
mod killed_runs_leave_recent_chunks;
mod kubernetes_job_matches_the_shard_arguments;
mod logs_inspect_verify;
mod outputs_and_inputs_are_checked;
mod outputs_carry_their_provenance;
mod paths_and_names_beyond_ascii;
mod rejects_bad_input;
mod reproduce_judges_the_claims;

/// The tests of a binary share a process: a directory name one test takes
/// cannot be handed to another, which would empty it under the first.
#[test]
#[should_panic(expected = "is taken by another test")]
fn a_fresh_directory_name_serves_one_test() {
    common::fresh_dir("taken-once");
    common::scratch_dir("taken-once");
}
