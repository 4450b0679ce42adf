//! What the README and docs claim, checked: quoted figures are what corral prints, the
//! world-file reference matches the types, and the architecture is as docs/architecture.md says.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

#[path = "../common/mod.rs"]
mod common;

mod architecture_lists_the_step_stages;
mod no_file_holds_too_much;
mod no_two_files_import_each_other;
mod quote_what_corral_prints;
mod world_file_reference_matches_the_types;
