//! Where each robot's label goes: beside its body, inside the arena, clear of every body and every label placed before it.
//!
//! Greedy placement, as map labelling does it: robots in id order, each
//! label tried at [`CANDIDATES`] positions round its body, nearest first to
//! the side away from the robot's neighbours, then on [`RINGS`] - 1 rings
//! further out; the first spot that leaves the label whole inside the
//! arena and covers no body and no label already placed is taken. When
//! none is free (a crowd), the spot beside the body that covers the least
//! is. Labels are boxes as wide as their text is drawn.

use crate::logging::corral_messages::RobotState;

/// Positions tried round a body, on each ring.
const CANDIDATES: usize = 16;
/// Rings of positions, each a font height further out than the one
/// before: a label leaves its body's side only when that side is full.
const RINGS: usize = 4;
/// A drawn character's width as a share of the font size (Foxglove's
/// label font, with a margin).
const CHAR_WIDTH_PER_FONT: f64 = 0.62;
/// Neighbours within this many body radii push a label to their far side.
const CROWD_RADII: f64 = 6.0;

/// A label's box, centred on `(x, y)`, cm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LabelBox {
    pub x_cm: f64,
    pub y_cm: f64,
    pub half_width_cm: f64,
    pub half_height_cm: f64,
}

impl LabelBox {
    fn overlap_area(&self, other: &LabelBox) -> f64 {
        let dx = (self.half_width_cm + other.half_width_cm) - (self.x_cm - other.x_cm).abs();
        let dy = (self.half_height_cm + other.half_height_cm) - (self.y_cm - other.y_cm).abs();
        dx.max(0.0) * dy.max(0.0)
    }

    /// How deep a disc reaches into the box: 0 when they do not touch.
    fn covers_disc(&self, x_cm: f64, y_cm: f64, radius_cm: f64) -> f64 {
        let nearest_x = x_cm.clamp(
            self.x_cm - self.half_width_cm,
            self.x_cm + self.half_width_cm,
        );
        let nearest_y = y_cm.clamp(
            self.y_cm - self.half_height_cm,
            self.y_cm + self.half_height_cm,
        );
        let depth = radius_cm - (x_cm - nearest_x).hypot(y_cm - nearest_y);
        depth.max(0.0) * 2.0 * radius_cm
    }

    /// The area outside the arena `(0..width) x (0..height)`.
    fn outside(&self, arena_cm: (f64, f64)) -> f64 {
        let (left, right) = (
            self.x_cm - self.half_width_cm,
            self.x_cm + self.half_width_cm,
        );
        let (bottom, top) = (
            self.y_cm - self.half_height_cm,
            self.y_cm + self.half_height_cm,
        );
        if left >= 0.0 && bottom >= 0.0 && right <= arena_cm.0 && top <= arena_cm.1 {
            return 0.0;
        }
        let inside_w = right.min(arena_cm.0) - left.max(0.0);
        let inside_h = top.min(arena_cm.1) - bottom.max(0.0);
        (4.0 * self.half_width_cm * self.half_height_cm - inside_w.max(0.0) * inside_h.max(0.0))
            .max(f64::MIN_POSITIVE)
    }
}

/// Each robot's label box (in `robots`' order), for labels of
/// `text_chars[i]` characters in a font `font_cm` tall, beside bodies of
/// `radii_cm`, in an arena `arena_cm` wide and high.
pub fn place_labels(
    robots: &[RobotState],
    radii_cm: &[f64],
    text_chars: &[usize],
    font_cm: f64,
    arena_cm: (f64, f64),
) -> Vec<LabelBox> {
    let mut placed: Vec<LabelBox> = Vec::with_capacity(robots.len());
    let gap_cm = 0.25 * font_cm;
    for (i, robot) in robots.iter().enumerate() {
        let (x, y) = (f64::from(robot.x_cm), f64::from(robot.y_cm));
        let radius = radii_cm[i];
        let half_width_cm = 0.5 * CHAR_WIDTH_PER_FONT * font_cm * text_chars[i] as f64;
        let half_height_cm = 0.5 * font_cm;
        let away_rad = away_from_neighbours(robots, radii_cm, i);
        let mut best: Option<(f64, LabelBox)> = None;
        'rings: for ring in 0..RINGS {
            for k in 0..CANDIDATES {
                // away, then alternately either side of it, further each time.
                let step = k.div_ceil(2) as f64 * if k % 2 == 1 { 1.0 } else { -1.0 };
                let angle = away_rad + step * std::f64::consts::TAU / CANDIDATES as f64;
                let (sin, cos) = angle.sin_cos();
                // Far enough along `angle` that the box clears the body.
                let reach = radius
                    + gap_cm
                    + ring as f64 * font_cm
                    + (half_width_cm * cos.abs()).max(half_height_cm * sin.abs());
                let candidate = LabelBox {
                    x_cm: x + reach * cos,
                    y_cm: y + reach * sin,
                    half_width_cm,
                    half_height_cm,
                };
                let covered = candidate.outside(arena_cm) * 4.0
                    + robots
                        .iter()
                        .zip(radii_cm)
                        .map(|(r, radius)| {
                            candidate.covers_disc(f64::from(r.x_cm), f64::from(r.y_cm), *radius)
                        })
                        .sum::<f64>()
                    + placed
                        .iter()
                        .map(|p| candidate.overlap_area(p))
                        .sum::<f64>();
                if covered == 0.0 {
                    best = Some((0.0, candidate));
                    break 'rings;
                }
                // Further rings only for a free spot.
                if ring == 0 && best.is_none_or(|(least, _)| covered < least) {
                    best = Some((covered, candidate));
                }
            }
        }
        placed.push(best.expect("at least one candidate").1);
    }
    placed
}

/// The direction (rad) from robot `i` away from its neighbours within
/// [`CROWD_RADII`] body radii, nearer ones counting more; behind the robot
/// (against its heading) when it has none.
fn away_from_neighbours(robots: &[RobotState], radii_cm: &[f64], i: usize) -> f64 {
    let (x, y) = (f64::from(robots[i].x_cm), f64::from(robots[i].y_cm));
    let reach = CROWD_RADII * radii_cm[i];
    let (mut push_x, mut push_y) = (0.0, 0.0);
    for (j, other) in robots.iter().enumerate() {
        if j == i {
            continue;
        }
        let (dx, dy) = (x - f64::from(other.x_cm), y - f64::from(other.y_cm));
        let distance = dx.hypot(dy);
        if distance > 0.0 && distance < reach {
            let weight = (reach - distance) / (reach * distance);
            push_x += dx * weight;
            push_y += dy * weight;
        }
    }
    if push_x == 0.0 && push_y == 0.0 {
        f64::from(robots[i].heading_rad) + std::f64::consts::PI
    } else {
        push_y.atan2(push_x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logging::corral_messages::Role;

    fn robot(id: u32, x_cm: f32, y_cm: f32) -> RobotState {
        RobotState::resting_hunter(id, Role::Patrolling, x_cm, y_cm)
    }

    /// No two labels overlap and no label covers a body.
    fn assert_clear(robots: &[RobotState], radii: &[f64], boxes: &[LabelBox]) {
        assert_eq!(overlapping_pairs(boxes), 0, "{boxes:?}");
        for label in boxes {
            for (r, radius) in robots.iter().zip(radii) {
                assert_eq!(
                    label.covers_disc(f64::from(r.x_cm), f64::from(r.y_cm), *radius),
                    0.0,
                    "{label:?} covers robot {}",
                    r.id
                );
            }
        }
    }

    fn overlapping_pairs(boxes: &[LabelBox]) -> usize {
        let mut pairs = 0;
        for (a, first) in boxes.iter().enumerate() {
            for second in &boxes[a + 1..] {
                if first.overlap_area(second) > 0.0 {
                    pairs += 1;
                }
            }
        }
        pairs
    }

    #[test]
    fn a_tight_ring_gets_labels_that_overlap_nothing() {
        // Eight 5 cm hunters on a 20 cm ring round a target: bodies 5.6 cm
        // apart at the edge, labels 10 cm tall and 19 cm wide ("H10").
        let mut robots: Vec<RobotState> = (0..8)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 8.0;
                robot(k, 300.0 + 20.0 * a.cos(), 140.0 + 20.0 * a.sin())
            })
            .collect();
        robots.push(robot(10, 300.0, 140.0));
        let radii = vec![5.0; robots.len()];
        let chars = vec![3; robots.len()];
        let boxes = place_labels(&robots, &radii, &chars, 10.0, (600.0, 280.0));
        assert_clear(&robots, &radii, &boxes);
    }

    #[test]
    fn hunters_pressed_round_a_target_get_labels_clear_of_every_body() {
        // Six 5 cm hunters touching a 5 cm target: no gap between them fits
        // a label, so the target's goes beyond the ring.
        let mut robots: Vec<RobotState> = (0..6)
            .map(|k| {
                let a = k as f32 * std::f32::consts::TAU / 6.0;
                robot(k, 300.0 + 10.5 * a.cos(), 140.0 + 10.5 * a.sin())
            })
            .collect();
        robots.push(robot(10, 300.0, 140.0));
        let radii = vec![5.0; robots.len()];
        let chars: Vec<usize> = robots.iter().map(|r| 1 + r.id.to_string().len()).collect();
        let boxes = place_labels(&robots, &radii, &chars, 10.0, (600.0, 280.0));
        assert_clear(&robots, &radii, &boxes);
    }

    #[test]
    fn a_label_beside_a_wall_stays_inside_the_arena() {
        // A robot 6 cm from the left wall, facing away from it: a label
        // behind it would cross the wall.
        let robots = [robot(3, 6.0, 140.0)];
        let boxes = place_labels(&robots, &[5.0], &[2], 10.0, (600.0, 280.0));
        assert_eq!(boxes[0].outside((600.0, 280.0)), 0.0, "{boxes:?}");
    }

    #[test]
    fn a_lone_robot_is_labelled_behind_itself() {
        let mut lone = robot(1, 300.0, 140.0);
        lone.heading_rad = 0.0;
        let boxes = place_labels(&[lone], &[5.0], &[2], 10.0, (600.0, 280.0));
        assert!(
            boxes[0].x_cm < 300.0 && (boxes[0].y_cm - 140.0).abs() < 1e-9,
            "{boxes:?}"
        );
    }
}
