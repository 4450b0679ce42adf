//! Targets seen together, clustered and hunted as one group.

use std::ops::Range;

use nalgebra::{Point2, Vector2};

use crate::sensing::SensedRobot;

/// Targets seen together, hunted as one: named by their lowest index.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct TargetGroup {
    pub(super) id: usize,
    /// Where the group's robot indices sit in [`TargetGroups::members`].
    members: Range<usize>,
    pub(super) centroid_cm: Point2<f64>,
    pub(super) velocity_cm_s: Vector2<f64>,
    pub(super) extent_cm: f64,
}

/// A hunter's grouping of the targets it senses, kept between ticks so that
/// regrouping every tick reuses its lists' memory instead of allocating.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct TargetGroups {
    groups: Vec<TargetGroup>,
    member_ids: Vec<usize>,
    labels: Vec<usize>,
}

impl TargetGroups {
    /// Cluster the sensed targets: a target within `distance_cm` of a group
    /// joins it. Groups come in the order of their first member in `targets`.
    pub(super) fn regroup(&mut self, targets: &[SensedRobot], distance_cm: f64) {
        self.groups.clear();
        self.member_ids.clear();
        let label = &mut self.labels;
        label.clear();
        label.extend(0..targets.len());
        for i in 0..targets.len() {
            for j in 0..i {
                if (targets[i].position_cm - targets[j].position_cm).norm() <= distance_cm {
                    let (old, new) = (label[i].max(label[j]), label[i].min(label[j]));
                    for l in label.iter_mut() {
                        if *l == old {
                            *l = new;
                        }
                    }
                }
            }
        }
        for root in 0..targets.len() {
            let label = &self.labels;
            push_group(&mut self.groups, &mut self.member_ids, targets, |k| {
                label[k] == root
            });
        }
    }

    pub(super) fn iter(&self) -> std::slice::Iter<'_, TargetGroup> {
        self.groups.iter()
    }

    /// The robot indices of `group`'s targets, ascending.
    pub(super) fn members(&self, group: &TargetGroup) -> &[usize] {
        &self.member_ids[group.members.clone()]
    }
}

/// Add the group of the targets `in_group` picks (none: no group).
fn push_group(
    groups: &mut Vec<TargetGroup>,
    member_ids: &mut Vec<usize>,
    targets: &[SensedRobot],
    in_group: impl Fn(usize) -> bool,
) {
    let first = member_ids.len();
    let mut position_sum = Vector2::zeros();
    let mut velocity_sum = Vector2::zeros();
    for target in (0..targets.len())
        .filter(|&k| in_group(k))
        .map(|k| &targets[k])
    {
        position_sum += target.position_cm.coords;
        velocity_sum += target.velocity_cm_s;
        member_ids.push(target.index);
    }
    let members = first..member_ids.len();
    if members.is_empty() {
        return;
    }
    let n = members.len() as f64;
    let centroid = Point2::from(position_sum / n);
    let extent = (0..targets.len())
        .filter(|&k| in_group(k))
        .map(|k| (targets[k].position_cm - centroid).norm())
        .fold(0.0, f64::max);
    let ids = &mut member_ids[members.clone()];
    ids.sort_unstable();
    groups.push(TargetGroup {
        id: ids[0],
        members,
        centroid_cm: centroid,
        velocity_cm_s: velocity_sum / n,
        extent_cm: extent,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::RobotKind;

    fn target(index: usize, x: f64, y: f64) -> SensedRobot {
        SensedRobot {
            index,
            kind: RobotKind::Target,
            position_cm: Point2::new(x, y),
            velocity_cm_s: Vector2::zeros(),
            declared_captured: false,
        }
    }

    #[test]
    fn targets_close_together_form_one_group() {
        let mut groups = TargetGroups::default();
        groups.regroup(
            &[
                target(12, 0.0, 0.0),
                target(10, 20.0, 0.0),
                target(11, 200.0, 0.0),
            ],
            25.0,
        );
        let list: Vec<&TargetGroup> = groups.iter().collect();
        assert_eq!(list.len(), 2);
        assert_eq!(groups.members(list[0]), [10, 12]);
        assert_eq!(list[0].id, 10);
        assert!((list[0].centroid_cm.x - 10.0).abs() < 1e-12);
        assert_eq!(groups.members(list[1]), [11]);
    }
}
