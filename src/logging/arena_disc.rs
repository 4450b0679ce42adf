//! A flat translucent disc drawn only where it lies inside the arena: a cylinder when it fits, else the disc's polygon clipped to the arena as triangles.

use foxglove::schemas::{Color, CylinderPrimitive, Point3, TriangleListPrimitive};

use crate::logging::scene_primitives::{CM, planar, point, scene, vector};

/// Sides of the polygon a clipped disc is drawn as.
const SIDES: usize = 64;
/// Height of the discs above the floor, m.
const DISC_Z_M: f64 = 0.0005;

/// How a disc is drawn.
#[derive(Debug, Clone, PartialEq)]
pub enum ArenaDisc {
    /// Wholly inside the arena: one cylinder.
    Whole(CylinderPrimitive),
    /// Crossing a wall: the part inside, as a triangle fan.
    Clipped(TriangleListPrimitive),
    /// Nothing of it is inside.
    Outside,
}

/// The disc of `radius_cm` about (`cx_cm`, `cy_cm`), clipped to an arena
/// `width_cm` x `height_cm` (so that a leader's radio range near a wall
/// does not spill over the walls and the legend beneath them).
pub fn arena_disc(
    (cx_cm, cy_cm): (f64, f64),
    radius_cm: f64,
    color: Option<Color>,
    (width_cm, height_cm): (f64, f64),
) -> ArenaDisc {
    let inside = cx_cm - radius_cm >= 0.0
        && cx_cm + radius_cm <= width_cm
        && cy_cm - radius_cm >= 0.0
        && cy_cm + radius_cm <= height_cm;
    if inside {
        let d = 2.0 * radius_cm * CM;
        return ArenaDisc::Whole(CylinderPrimitive {
            pose: planar(scene(cx_cm * CM), scene(cy_cm * CM), DISC_Z_M, 0.0),
            size: vector(d, d, 0.001),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color,
        });
    }
    let circle: Vec<(f64, f64)> = (0..SIDES)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / SIDES as f64;
            (cx_cm + radius_cm * a.cos(), cy_cm + radius_cm * a.sin())
        })
        .collect();
    let polygon = clip_to_rectangle(circle, width_cm, height_cm);
    if polygon.len() < 3 {
        return ArenaDisc::Outside;
    }
    // The intersection of two convex shapes is convex: a fan from its first
    // corner covers it.
    let mut points: Vec<Point3> = Vec::with_capacity(3 * (polygon.len() - 2));
    for pair in polygon[1..].windows(2) {
        for &(x, y) in [polygon[0], pair[0], pair[1]].iter() {
            points.push(point(x, y));
        }
    }
    ArenaDisc::Clipped(TriangleListPrimitive {
        pose: planar(0.0, 0.0, DISC_Z_M, 0.0),
        points,
        color,
        colors: Vec::new(),
        indices: Vec::new(),
    })
}

/// Sutherland-Hodgman: the convex `polygon` cut to `[0, w] x [0, h]`.
fn clip_to_rectangle(polygon: Vec<(f64, f64)>, w: f64, h: f64) -> Vec<(f64, f64)> {
    // Each edge as (coordinate index, bound, keep values below the bound).
    let edges = [(0, 0.0, false), (0, w, true), (1, 0.0, false), (1, h, true)];
    edges
        .iter()
        .fold(polygon, |polygon, &(axis, bound, below)| {
            let value = |p: (f64, f64)| if axis == 0 { p.0 } else { p.1 };
            let keeps = |p: (f64, f64)| {
                if below {
                    value(p) <= bound
                } else {
                    value(p) >= bound
                }
            };
            let mut out = Vec::with_capacity(polygon.len() + 2);
            for (k, &current) in polygon.iter().enumerate() {
                let previous = polygon[(k + polygon.len() - 1) % polygon.len()];
                if keeps(current) != keeps(previous) {
                    let t = (bound - value(previous)) / (value(current) - value(previous));
                    out.push((
                        previous.0 + t * (current.0 - previous.0),
                        previous.1 + t * (current.1 - previous.1),
                    ));
                }
                if keeps(current) {
                    out.push(current);
                }
            }
            out
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The area of the triangles, cm^2.
    fn area(triangles: &TriangleListPrimitive) -> f64 {
        triangles
            .points
            .chunks(3)
            .map(|t| {
                let (a, b, c) = (&t[0], &t[1], &t[2]);
                0.5 * ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)).abs()
            })
            .sum::<f64>()
            / (CM * CM)
    }

    #[test]
    fn a_disc_inside_the_arena_is_one_cylinder() {
        let disc = arena_disc((100.0, 100.0), 30.0, None, (600.0, 280.0));
        assert!(matches!(disc, ArenaDisc::Whole(_)));
    }

    #[test]
    fn a_disc_across_a_wall_keeps_only_its_inside_part() {
        // Centred on the bottom wall: the upper half is drawn.
        let ArenaDisc::Clipped(half) = arena_disc((300.0, 0.0), 70.0, None, (600.0, 280.0)) else {
            panic!("not clipped")
        };
        let polygon_area =
            0.5 * SIDES as f64 * 70.0 * 70.0 * (std::f64::consts::TAU / SIDES as f64).sin();
        assert!(
            (area(&half) - 0.5 * polygon_area).abs() < 1.0,
            "{}",
            area(&half)
        );
        for p in &half.points {
            assert!(p.y >= -1e-9 && p.x >= 0.0 && p.x <= 6.0, "{p:?}");
        }
        // In a corner, a quarter.
        let ArenaDisc::Clipped(quarter) = arena_disc((0.0, 0.0), 70.0, None, (600.0, 280.0)) else {
            panic!("not clipped")
        };
        assert!((area(&quarter) - 0.25 * polygon_area).abs() < 1.0);
        assert_eq!(
            arena_disc((-100.0, -100.0), 10.0, None, (600.0, 280.0)),
            ArenaDisc::Outside
        );
    }
}
