//! What a rapier collider stands for in corral's world: a wall, an obstacle or a robot's body.

/// What a collider stands for, stored in its `user_data`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColliderRole {
    /// An arena wall.
    Wall,
    /// An obstacle.
    Obstacle,
    /// A robot's body (robot index).
    Robot(usize),
}

impl ColliderRole {
    /// The role as a collider's `user_data`.
    pub(crate) fn encode(self) -> u128 {
        match self {
            ColliderRole::Wall => 0,
            ColliderRole::Obstacle => 1,
            ColliderRole::Robot(index) => index as u128 + 2,
        }
    }

    /// The role stored in a collider's `user_data`.
    pub fn decode(user_data: u128) -> Self {
        match user_data {
            0 => ColliderRole::Wall,
            1 => ColliderRole::Obstacle,
            n => ColliderRole::Robot((n - 2) as usize),
        }
    }
}
