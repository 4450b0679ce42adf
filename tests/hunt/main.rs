//! The hunt on real physics: captures, teams and roles, the target's escape, faults, events,
//! invariants, determinism, golden runs and fuzzed worlds.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

#[path = "../common/mod.rs"]
mod common;

mod captured_targets_hold_or_break_out;
mod determinism_same_seed_same_run;
mod enclosure_agrees_with_free_space;
mod events_are_worth_reading;
mod exhausted_hunters_leave_the_hunt;
mod faults_during_a_hunt;
mod formation_center_converges_on_the_target;
mod fuzz_worlds_are_refused_or_run;
mod golden_runs_match_references;
mod hunt_captures_targets;
mod invariants_hold_over_hunts;
mod target_escapes_along_walls;
mod targets_against_walls_are_enclosed;
mod teams_take_the_minimum_and_roles_are_kept;
