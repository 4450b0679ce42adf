//! World loading: the strict TOML world file, its validation and the initial spawn.

mod exact_array;
mod obstacle_geometry;
mod shape_index;
mod spawn;
mod world_file;
mod world_spec;

pub use obstacle_geometry::obstacle_shape;
pub use shape_index::ShapeIndex;
pub use spawn::{SpawnPlan, SpawnPose, plan_spawn};
pub use world_file::*;
pub use world_spec::{WorldSpec, fault_name};
