//! Experiments: the paper's comparison with paired seeds, contenders in any order, and a
//! controller of one's own next to the built-in ones.
//!
//! One test binary per folder: each binary links the whole library, so
//! modules named for what they prove share one instead of a binary each.

/// The example's controller, tested where the example builds it.
#[path = "../../examples/custom_controller/ring_pursuit.rs"]
mod ring_pursuit;

mod comparison_adaptive_vs_rigid;
mod contenders_compare_in_the_order_given;
mod custom_controller_runs_next_to_built_ins;
mod each_column_keeps_one_time_window;
