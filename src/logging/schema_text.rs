//! The JSON schemas embedded in every log: Foxglove's official ones and corral's own.

pub const SCENE_UPDATE: &str = include_str!("schemas/foxglove.SceneUpdate.json");
pub const FRAME_TRANSFORMS: &str = include_str!("schemas/foxglove.FrameTransforms.json");
pub const LOG: &str = include_str!("schemas/foxglove.Log.json");
pub const ROBOT_STATE: &str = include_str!("schemas/corral.RobotState.json");
pub const METRICS: &str = include_str!("schemas/corral.Metrics.json");
pub const CONTACT: &str = include_str!("schemas/corral.Contact.json");
