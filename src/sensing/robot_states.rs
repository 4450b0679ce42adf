//! Every robot's position, velocity and disc radius at one instant, dense in robot order, for sensing neighbours.

use rapier2d::prelude::*;

use crate::physics::PhysicsScene;

/// One robot in a [`RobotStates`] snapshot, in rapier's units and precision
/// (cm, cm/s, f32): the very values its body and collider hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotState {
    /// Position, world frame, cm.
    pub position_cm: Vector,
    /// Velocity, world frame, cm/s.
    pub velocity_cm_s: Vector,
    /// The radius of the robot's disc collider.
    pub radius_cm: f32,
}

/// A snapshot of every robot's [`RobotState`], indexed like the scene's
/// robots. The sensor reads a neighbour the query pipeline found from here,
/// not from its body and shape: those lie wherever rapier put them in memory,
/// while the snapshot is one array, filled in a single pass over the robots.
/// In a crowded hunt the neighbours' bodies and shapes were each a cache miss
/// per neighbour seen.
#[derive(Debug, Clone, Default)]
pub struct RobotStates {
    states: Vec<RobotState>,
}

impl RobotStates {
    /// A snapshot of `scene` as it is now.
    pub fn of(scene: &PhysicsScene) -> Self {
        let mut states = Self::default();
        states.refresh(scene);
        states
    }

    /// Take the snapshot again, in the same memory. A robot's radius never
    /// changes, so only a snapshot of another number of robots reads the
    /// colliders' shapes again.
    pub fn refresh(&mut self, scene: &PhysicsScene) {
        if self.states.len() != scene.robots.len() {
            self.states.clear();
            self.states.extend(scene.robots.iter().map(|robot| {
                RobotState {
                    position_cm: Vector::ZERO,
                    velocity_cm_s: Vector::ZERO,
                    radius_cm: scene.world.colliders[robot.collider]
                        .shape()
                        .as_ball()
                        .expect("a robot's collider is a disc")
                        .radius,
                }
            }));
        }
        let bodies = &scene.world.bodies;
        for (state, robot) in self.states.iter_mut().zip(&scene.robots) {
            let body = &bodies[robot.body];
            state.position_cm = body.translation();
            state.velocity_cm_s = body.linvel();
        }
    }

    /// Robot `index`'s state when the snapshot was taken.
    pub fn get(&self, index: usize) -> &RobotState {
        &self.states[index]
    }

    /// Robots in the snapshot.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// No robots.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::WorldSpec;

    #[test]
    fn a_refreshed_snapshot_holds_what_the_bodies_and_colliders_hold() {
        let spec = WorldSpec::from_toml(
            std::path::Path::new("snapshot.toml"),
            "seed = 3\n[arena]\nwidth_cm = 300.0\nheight_cm = 200.0\n\
             [hunters]\ncount = 4\n[targets]\ncount = 1\n[targets.model]\nradius_cm = 7.0\n",
        )
        .expect("a valid world");
        let mut sim = crate::Simulation::new(&spec, None, None).expect("a world that builds");
        let mut states = RobotStates::of(&sim.scene);
        for _ in 0..30 {
            sim.step();
        }
        states.refresh(&sim.scene);
        assert_eq!(states.len(), 5);
        let mut moved = false;
        for (index, robot) in sim.scene.robots.iter().enumerate() {
            let body = &sim.scene.world.bodies[robot.body];
            let collider = &sim.scene.world.colliders[robot.collider];
            let state = states.get(index);
            assert_eq!(state.position_cm, body.translation());
            assert_eq!(state.position_cm, collider.translation());
            assert_eq!(state.velocity_cm_s, body.linvel());
            assert_eq!(
                state.radius_cm,
                collider.shape().as_ball().expect("a disc").radius
            );
            moved |= state.velocity_cm_s != Vector::ZERO;
        }
        assert!(moved, "the robots should have started moving");
        assert_eq!(states.get(4).radius_cm, 7.0);
        assert_eq!(states.get(0).radius_cm, 5.0);
    }
}
