//! What the README and docs claim, checked: quoted figures are what corral prints, and the
//! world-file reference matches the types.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

#[path = "../common/mod.rs"]
mod common;

mod quote_what_corral_prints;
mod world_file_reference_matches_the_types;
