//! Targets seen together, clustered and hunted as one group.

use nalgebra::{Point2, Vector2};

use crate::sensing::SensedRobot;

/// Targets seen together, hunted as one: named by their lowest index.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct TargetGroup {
    pub(super) id: usize,
    pub(super) members: Vec<usize>,
    pub(super) centroid_cm: Point2<f64>,
    pub(super) velocity_cm_s: Vector2<f64>,
    pub(super) extent_cm: f64,
}

/// Cluster the sensed targets: a target within `distance_cm` of a group joins it.
pub(super) fn group_targets(targets: &[SensedRobot], distance_cm: f64) -> Vec<TargetGroup> {
    let mut label: Vec<usize> = (0..targets.len()).collect();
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
    let mut groups = Vec::new();
    for root in 0..targets.len() {
        let members: Vec<&SensedRobot> = (0..targets.len())
            .filter(|&k| label[k] == root)
            .map(|k| &targets[k])
            .collect();
        if members.is_empty() {
            continue;
        }
        let n = members.len() as f64;
        let centroid = Point2::from(
            members
                .iter()
                .map(|t| t.position_cm.coords)
                .sum::<Vector2<f64>>()
                / n,
        );
        let velocity = members
            .iter()
            .map(|t| t.velocity_cm_s)
            .sum::<Vector2<f64>>()
            / n;
        let extent = members
            .iter()
            .map(|t| (t.position_cm - centroid).norm())
            .fold(0.0, f64::max);
        let mut ids: Vec<usize> = members.iter().map(|t| t.index).collect();
        ids.sort_unstable();
        groups.push(TargetGroup {
            id: ids[0],
            members: ids,
            centroid_cm: centroid,
            velocity_cm_s: velocity,
            extent_cm: extent,
        });
    }
    groups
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
        }
    }

    #[test]
    fn targets_close_together_form_one_group() {
        let groups = group_targets(
            &[
                target(12, 0.0, 0.0),
                target(10, 20.0, 0.0),
                target(11, 200.0, 0.0),
            ],
            25.0,
        );
        assert_eq!(groups.len(), 2);
        assert_eq!(groups[0].members, vec![10, 12]);
        assert_eq!(groups[0].id, 10);
        assert!((groups[0].centroid_cm.x - 10.0).abs() < 1e-12);
        assert_eq!(groups[1].members, vec![11]);
    }
}
