//! Follows every contact through a run from rapier's collision events and contact pairs.

use std::collections::BTreeMap;
use std::sync::Mutex;

use rapier2d::prelude::*;

use crate::physics::collider_role::ColliderRole;
use crate::physics::contact_record::{ContactParty, ContactRecord};
use crate::physics::robot_body::RobotBody;

/// Contact starts counted during one physics step.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct CollisionCounts {
    /// Robot against robot.
    pub robot_robot: u64,
    /// Robot against an arena wall.
    pub robot_wall: u64,
    /// Robot against an obstacle.
    pub robot_obstacle: u64,
}

/// Contacts that started and ended in the last step, with their numbers in
/// the run (from 0, in the order they started).
#[derive(Debug, Default, Clone, PartialEq)]
pub struct ContactChanges {
    /// Contacts that started this step: (id, record).
    pub started: Vec<(usize, ContactRecord)>,
    /// Contacts that ended this step: (id, record).
    pub ended: Vec<(usize, ContactRecord)>,
}

/// One robot's contacts so far: how many, the fastest impact, and the
/// normal impulse it received.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
pub struct ContactTotals {
    /// Contacts.
    pub count: usize,
    /// The fastest impact, cm/s.
    pub max_impact_speed_cm_s: f64,
    /// Normal impulse summed, N s.
    pub impulse_n_s: f64,
}

/// One physical contact is one record: a pair that stops touching and
/// touches again within this long, s, goes on with the same contact (a
/// bounce of a few steps, or rapier dropping and remaking a contact
/// between two steps), and its end is when it last stopped. Without it the
/// number of contacts in a rigid border hunt went from a median of 6 at dt
/// 1/60 to 4 at 1/240.
pub const CONTACT_REJOIN_S: f64 = 0.05;

/// Impulses are kg cm/s inside; N s is kg m/s.
const NEWTON_SECONDS_PER_IMPULSE: f64 = 0.01;

/// The run's contacts: rapier reports starts and stops through its event
/// handler; after each step the tracker measures new contacts (point,
/// normal, impact speed from the velocities before the step) and adds the
/// step's normal impulse of every open one from its contact pair.
///
/// Memory stays flat over long runs: only open contacts are kept, with
/// per-robot totals; the whole history is kept only when asked for.
#[derive(Default)]
pub struct ContactTracker {
    /// (started, collider, collider) in the order rapier reports them
    /// (deterministic on one thread).
    events: Mutex<Vec<(bool, ColliderHandle, ColliderHandle)>>,
    /// Open contacts by collider pair: the pair and the contact's number.
    open: BTreeMap<(u64, u64), (ColliderHandle, ColliderHandle, usize)>,
    /// Open contacts whose pair has stopped touching, with when: each
    /// closes once it has not touched again for [`CONTACT_REJOIN_S`].
    ending: BTreeMap<(u64, u64), f64>,
    open_records: BTreeMap<usize, ContactRecord>,
    next_id: usize,
    totals: Vec<ContactTotals>,
    changes: ContactChanges,
    /// Every ended contact with its number, when kept (tests, short studies).
    history: Option<Vec<(usize, ContactRecord)>>,
    /// Robot velocities just before the current step.
    velocities_before: Vec<Vector>,
}

impl EventHandler for ContactTracker {
    fn handle_collision_event(
        &self,
        _bodies: &RigidBodySet,
        _colliders: &ColliderSet,
        event: CollisionEvent,
        _contact_pair: Option<&ContactPair>,
    ) {
        let entry = match event {
            CollisionEvent::Started(a, b, _) => (true, a, b),
            CollisionEvent::Stopped(a, b, _) => (false, a, b),
        };
        self.events.lock().expect("contact event lock").push(entry);
    }

    fn handle_contact_force_event(
        &self,
        _dt: Real,
        _bodies: &RigidBodySet,
        _colliders: &ColliderSet,
        _contact_pair: &ContactPair,
        _total_force_magnitude: Real,
    ) {
    }

    fn handle_soft_body_tear_event(&self, _soft_bodies: &SoftBodySet, _event: &SoftBodyTearEvent) {}
}

fn party(role: ColliderRole) -> ContactParty {
    match role {
        ColliderRole::Robot(i) => ContactParty::Robot(i),
        ColliderRole::Wall => ContactParty::Wall,
        ColliderRole::Obstacle => ContactParty::Obstacle,
    }
}

/// A collider pair as a key that does not depend on the order of the two.
fn pair_key(a: ColliderHandle, b: ColliderHandle) -> (u64, u64) {
    let bits = |h: ColliderHandle| {
        let (index, generation) = h.into_raw_parts();
        (u64::from(index) << 32) | u64::from(generation)
    };
    let (x, y) = (bits(a), bits(b));
    (x.min(y), x.max(y))
}

/// Add one step's normal impulse of `pair` to `record`.
fn add_impulse(record: &mut ContactRecord, pair: &ContactPair, dt_s: f64) {
    let impulse_n_s = f64::from(pair.total_impulse_magnitude()) * NEWTON_SECONDS_PER_IMPULSE;
    record.total_impulse_n_s += impulse_n_s;
    record.peak_force_n = record.peak_force_n.max(impulse_n_s / dt_s);
}

impl ContactTracker {
    /// Keep every contact record (for tests and short studies).
    pub fn keep_history(&mut self) {
        self.history.get_or_insert_with(Vec::new);
    }

    /// Every contact so far, in the order they started (open ones as they
    /// stand), if the history is kept.
    pub fn history(&self) -> Option<Vec<ContactRecord>> {
        self.history.as_ref().map(|closed| {
            let mut records: Vec<(usize, ContactRecord)> = closed.clone();
            records.extend(self.open_records.iter().map(|(id, r)| (*id, r.clone())));
            records.sort_by_key(|(id, _)| *id);
            records.into_iter().map(|(_, r)| r).collect()
        })
    }

    pub fn changes(&self) -> &ContactChanges {
        &self.changes
    }

    /// Contacts still open, with their numbers.
    pub fn open_contacts(&self) -> impl Iterator<Item = (usize, &ContactRecord)> {
        self.open_records.iter().map(|(id, r)| (*id, r))
    }

    /// How deep each open contact's bodies overlap now, cm (0 when they
    /// only touch): (robot, what it touches, depth).
    pub fn open_depths<'a>(
        &'a self,
        world: &'a PhysicsWorld,
    ) -> impl Iterator<Item = (usize, ContactParty, f64)> + 'a {
        self.open.values().filter_map(move |&(a, b, id)| {
            let record = self.open_records.get(&id)?;
            let pair = world.narrow_phase.contact_pair(a, b)?;
            let deepest = pair
                .manifolds()
                .iter()
                .flat_map(|m| m.points.iter())
                .map(|p| -f64::from(p.dist))
                .fold(0.0, f64::max);
            Some((record.robot, record.other, deepest))
        })
    }

    /// Contacts started so far.
    pub fn count(&self) -> usize {
        self.next_id
    }

    /// Robot `index`'s totals, open contacts' impulses included.
    pub fn totals(&self, index: usize) -> ContactTotals {
        let mut totals = self.totals.get(index).copied().unwrap_or_default();
        totals.impulse_n_s += self
            .open_records
            .values()
            .filter(|r| r.involves(index))
            .map(|r| r.total_impulse_n_s)
            .sum::<f64>();
        totals
    }

    /// Remember the robots' velocities before rapier steps.
    pub fn before_step(&mut self, world: &PhysicsWorld, robots: &[RobotBody]) {
        self.velocities_before.clear();
        self.velocities_before
            .extend(robots.iter().map(|r| world.bodies[r.body].linvel()));
        self.make_room(robots.len());
    }

    /// Remember robot `index`'s velocity before rapier steps, for a caller
    /// that visits every robot anyway ([`PhysicsScene::actuate_all`](crate::physics::PhysicsScene::actuate_all)):
    /// the same as [`before_step`](Self::before_step) without another pass
    /// over the bodies.
    pub fn remember_velocity(&mut self, index: usize, robot_count: usize, velocity: Vector) {
        if self.velocities_before.len() != robot_count {
            self.velocities_before.resize(robot_count, Vector::ZERO);
            self.make_room(robot_count);
        }
        self.velocities_before[index] = velocity;
    }

    fn make_room(&mut self, robot_count: usize) {
        if self.totals.len() < robot_count {
            self.totals.resize(robot_count, ContactTotals::default());
        }
    }

    /// Forget the last step's starts and ends: a new step begins (its
    /// substeps, when it is split, add to one list).
    pub fn begin_step(&mut self) {
        self.changes.started.clear();
        self.changes.ended.clear();
    }

    /// Take in the rapier step that ended at `time_after_s`; returns the starts counted.
    pub fn after_step(
        &mut self,
        world: &PhysicsWorld,
        robots: &[RobotBody],
        time_after_s: f64,
    ) -> CollisionCounts {
        let events = std::mem::take(&mut *self.events.lock().expect("contact event lock"));
        let mut counts = CollisionCounts::default();
        let dt = f64::from(world.integration_parameters.dt);
        for &(a, b, id) in self.open.values() {
            if let (Some(pair), Some(record)) = (
                world.narrow_phase.contact_pair(a, b),
                self.open_records.get_mut(&id),
            ) {
                add_impulse(record, pair, dt);
            }
        }
        for (started, a, b) in events {
            let key = pair_key(a, b);
            if started {
                if self.ending.remove(&key).is_some() {
                    // Touching again soon after it stopped: the same contact.
                    continue;
                }
                let Some(mut record) = self.measure(world, robots, a, b, time_after_s) else {
                    continue;
                };
                if let Some(pair) = world.narrow_phase.contact_pair(a, b) {
                    add_impulse(&mut record, pair, dt);
                }
                match record.other {
                    ContactParty::Robot(_) => counts.robot_robot += 1,
                    ContactParty::Wall => counts.robot_wall += 1,
                    ContactParty::Obstacle => counts.robot_obstacle += 1,
                }
                let id = self.next_id;
                self.next_id += 1;
                for index in std::iter::once(record.robot).chain(match record.other {
                    ContactParty::Robot(j) => Some(j),
                    _ => None,
                }) {
                    let totals = &mut self.totals[index];
                    totals.count += 1;
                    totals.max_impact_speed_cm_s =
                        totals.max_impact_speed_cm_s.max(record.impact_speed_cm_s);
                }
                self.changes.started.push((id, record.clone()));
                self.open_records.insert(id, record);
                if let Some((_, _, old)) = self.open.insert(key, (a, b, id)) {
                    self.close(old, time_after_s);
                }
            } else if self.open.contains_key(&key) {
                self.ending.entry(key).or_insert(time_after_s);
            }
        }
        // Contacts that have not touched again for the rejoin time end, at
        // the time they stopped.
        let expired: Vec<((u64, u64), f64)> = self
            .ending
            .iter()
            .filter(|(_, stopped_s)| time_after_s - **stopped_s >= CONTACT_REJOIN_S - 1e-9)
            .map(|(key, stopped_s)| (*key, *stopped_s))
            .collect();
        for (key, stopped_s) in expired {
            self.ending.remove(&key);
            if let Some((_, _, id)) = self.open.remove(&key) {
                self.close(id, stopped_s);
            }
        }
        counts
    }

    fn close(&mut self, id: usize, end_s: f64) {
        let Some(mut record) = self.open_records.remove(&id) else {
            return;
        };
        record.end_s = Some(end_s);
        // Kept per robot for ended contacts; open ones are added when asked.
        self.totals[record.robot].impulse_n_s += record.total_impulse_n_s;
        if let ContactParty::Robot(j) = record.other {
            self.totals[j].impulse_n_s += record.total_impulse_n_s;
        }
        if let Some(history) = &mut self.history {
            history.push((id, record.clone()));
        }
        self.changes.ended.push((id, record));
    }

    /// A contact starting between colliders `a` and `b`; `None` unless one is a robot.
    fn measure(
        &self,
        world: &PhysicsWorld,
        robots: &[RobotBody],
        a: ColliderHandle,
        b: ColliderHandle,
        start_s: f64,
    ) -> Option<ContactRecord> {
        let role = |h: ColliderHandle| {
            world
                .colliders
                .get(h)
                .map(|c| ColliderRole::decode(c.user_data))
        };
        let (robot, other, other_handle) = match (role(a)?, role(b)?) {
            (ColliderRole::Robot(i), ColliderRole::Robot(j)) => {
                let (low, high) = (i.min(j), i.max(j));
                (low, ContactParty::Robot(high), robots[high].collider)
            }
            (ColliderRole::Robot(i), other) => (i, party(other), b),
            (other, ColliderRole::Robot(i)) => (i, party(other), a),
            _ => return None,
        };
        let centre = world.bodies[robots[robot].body].translation();
        let radius = robots[robot].drive.limits.radius_cm;
        let towards = match other {
            ContactParty::Robot(j) => world.bodies[robots[j].body].translation() - centre,
            _ => {
                let collider = &world.colliders[other_handle];
                collider
                    .shape()
                    .project_point(collider.position(), centre, true)
                    .point
                    - centre
            }
        };
        let normal = towards.normalize_or_zero();
        let other_velocity = match other {
            ContactParty::Robot(j) => self.velocities_before[j],
            _ => Vector::ZERO,
        };
        let closing = (self.velocities_before[robot] - other_velocity).dot(normal);
        let point = centre + normal * radius;
        Some(ContactRecord {
            start_s,
            end_s: None,
            robot,
            other,
            point_cm: nalgebra::Point2::new(f64::from(point.x), f64::from(point.y)),
            normal: nalgebra::Vector2::new(f64::from(normal.x), f64::from(normal.y)),
            impact_speed_cm_s: f64::from(closing).max(0.0),
            peak_force_n: 0.0,
            total_impulse_n_s: 0.0,
        })
    }
}
