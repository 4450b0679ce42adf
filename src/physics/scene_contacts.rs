//! The scene's record of contacts: what started and ended in the last step, what is still open, each robot's totals.

use crate::physics::contact_record::{ContactParty, ContactRecord};
use crate::physics::contact_tracker::{ContactChanges, ContactTotals};
use crate::physics::physics_scene::PhysicsScene;

impl PhysicsScene {
    /// The contacts that started and ended in the last step (in all its parts).
    pub fn contact_changes(&self) -> &ContactChanges {
        self.contacts.changes()
    }

    /// Contacts still open, with their numbers.
    pub fn open_contacts(&self) -> impl Iterator<Item = (usize, &ContactRecord)> {
        self.contacts.open_contacts()
    }

    /// How deep each open contact's bodies overlap now, cm: (robot, what
    /// it touches, depth).
    pub fn open_depths(&self) -> impl Iterator<Item = (usize, ContactParty, f64)> + '_ {
        self.contacts.open_depths(&self.world)
    }

    /// Robot `index`'s contact totals so far.
    pub fn contact_totals(&self, index: usize) -> ContactTotals {
        self.contacts.totals(index)
    }

    /// Contacts started so far.
    pub fn contact_count(&self) -> usize {
        self.contacts.count()
    }

    /// Keep every contact record from now on ([`PhysicsScene::contact_history`]).
    pub fn keep_contact_history(&mut self) {
        self.contacts.keep_history();
    }

    /// Every contact so far, in the order they started, if kept.
    pub fn contact_history(&self) -> Option<Vec<ContactRecord>> {
        self.contacts.history()
    }
}
