//! The capture predicate decides enclosure as free space does: hunters and
//! walls close a ring only where the target cannot pass, pressed-in hunters
//! never count twice, and a flood fill of the target's free space agrees.

use corral::mission::{StaticMap, is_enclosed};
use corral::nalgebra::{self, Point2};
use rapier2d::prelude::{Pose, SharedShape};

fn map() -> StaticMap {
    StaticMap::new(600.0, 280.0, 20.0, Vec::new())
}

fn ring(center: Point2<f64>, radius: f64, angles_deg: &[f64]) -> Vec<(Point2<f64>, f64)> {
    angles_deg
        .iter()
        .map(|a| {
            let a = a.to_radians();
            (
                center
                    + nalgebra::Vector2::new(corral::math::cos(a), corral::math::sin(a)) * radius,
                5.0,
            )
        })
        .collect()
}

#[test]
fn eight_hunters_around_enclose() {
    let c = Point2::new(300.0, 140.0);
    let angles: Vec<f64> = (0..8).map(|k| 45.0 * k as f64).collect();
    assert!(is_enclosed(c, 5.0, &ring(c, 20.0, &angles), &map(), 30.0));
}

#[test]
fn one_missing_hunter_opens_a_gap() {
    let c = Point2::new(300.0, 140.0);
    let angles: Vec<f64> = (0..7).map(|k| 45.0 * k as f64).collect();
    assert!(!is_enclosed(c, 5.0, &ring(c, 20.0, &angles), &map(), 30.0));
}

#[test]
fn far_hunters_do_not_count() {
    let c = Point2::new(300.0, 140.0);
    let angles: Vec<f64> = (0..8).map(|k| 45.0 * k as f64).collect();
    assert!(!is_enclosed(c, 5.0, &ring(c, 60.0, &angles), &map(), 30.0));
}

#[test]
fn wall_closes_the_gap_at_a_border() {
    // Target 10 cm from the bottom wall; five hunters on the open side.
    let c = Point2::new(300.0, 10.0);
    let open_side = ring(c, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]);
    assert!(is_enclosed(c, 5.0, &open_side, &map(), 30.0));
    // The same five hunters in open space leave the bottom open.
    let free = Point2::new(300.0, 140.0);
    assert!(!is_enclosed(
        free,
        5.0,
        &ring(free, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]),
        &map(),
        30.0
    ));
}

#[test]
fn corner_needs_three() {
    let c = Point2::new(10.0, 10.0);
    assert!(is_enclosed(
        c,
        5.0,
        &ring(c, 20.0, &[0.0, 45.0, 90.0]),
        &map(),
        30.0
    ));
    assert!(!is_enclosed(
        c,
        5.0,
        &ring(c, 20.0, &[0.0, 90.0]),
        &map(),
        30.0
    ));
}

#[test]
fn obstacle_closes_a_gap() {
    let c = Point2::new(300.0, 140.0);
    let hunters = ring(c, 20.0, &[0.0, 45.0, 90.0, 135.0, 180.0]);
    assert!(!is_enclosed(c, 5.0, &hunters, &map(), 30.0));
    // A slab under the target whose top is 9 cm below the outer hunters'
    // bodies closes the gap; 12 cm below, the target slips between.
    let slab = |y: f32| {
        let slab = (Pose::translation(300.0, y), SharedShape::cuboid(40.0, 5.0));
        StaticMap::new(600.0, 280.0, 20.0, vec![slab])
    };
    assert!(is_enclosed(c, 5.0, &hunters, &slab(121.0), 30.0));
    assert!(!is_enclosed(c, 5.0, &hunters, &slab(118.0), 30.0));
}

/// Hunters at `distance_cm` from the target's centre at the given bearings.
fn at(c: Point2<f64>, distance_cm: f64, angles_deg: &[f64]) -> Vec<(Point2<f64>, f64)> {
    ring(c, distance_cm, angles_deg)
}

#[test]
fn one_hunter_touching_or_pressing_never_encloses() {
    let c = Point2::new(300.0, 140.0);
    // Touching (centres 10 apart), and pressed 2 cm into the target.
    assert!(!is_enclosed(c, 5.0, &at(c, 10.0, &[0.0]), &map(), 30.0));
    assert!(!is_enclosed(c, 5.0, &at(c, 8.0, &[0.0]), &map(), 30.0));
}

#[test]
fn two_opposite_hunters_touching_or_pressing_never_enclose() {
    let c = Point2::new(300.0, 140.0);
    for distance in [10.0, 9.0, 6.0] {
        for bearing in [0.0, 33.0, 90.0] {
            let hunters = at(c, distance, &[bearing, bearing + 180.0]);
            assert!(
                !is_enclosed(c, 5.0, &hunters, &map(), 30.0),
                "{distance} cm at {bearing} deg"
            );
        }
    }
    // Two hunters side by side, touching each other and the target.
    assert!(!is_enclosed(
        c,
        5.0,
        &at(c, 10.0, &[0.0, 60.0]),
        &map(),
        30.0
    ));
}

#[test]
fn three_hunters_pressing_in_close_the_gaps_between_them() {
    // 120 degrees apart at contact the gaps between bodies are 7.3 cm, less
    // than the target's 10 cm: it cannot get out.
    let c = Point2::new(300.0, 140.0);
    assert!(is_enclosed(
        c,
        5.0,
        &at(c, 10.0, &[0.0, 120.0, 240.0]),
        &map(),
        30.0
    ));
    assert!(is_enclosed(
        c,
        5.0,
        &at(c, 8.0, &[0.0, 120.0, 240.0]),
        &map(),
        30.0
    ));
    // Four at 90 degrees, 30 cm out: gaps of 32 cm let it through.
    assert!(!is_enclosed(
        c,
        5.0,
        &at(c, 30.0, &[0.0, 90.0, 180.0, 270.0]),
        &map(),
        30.0
    ));
}

#[test]
fn a_gap_wider_than_the_target_lets_it_out() {
    let c = Point2::new(300.0, 140.0);
    // Eight slots at 45 degrees on radius 20: 5.3 cm gaps between bodies.
    let full: Vec<f64> = (0..8).map(|k| 45.0 * f64::from(k)).collect();
    assert!(is_enclosed(c, 5.0, &at(c, 20.0, &full), &map(), 30.0));
    // Seven hunters, six gaps of equal width and one that is just over
    // the target's diameter between bodies (centres 20.2 apart), then
    // just under (19.8).
    let with_gap = |chord_cm: f64| {
        let gap_deg = 2.0 * corral::math::asin(chord_cm / 40.0_f64).to_degrees();
        let spacing = (360.0 - gap_deg) / 6.0;
        let angles: Vec<f64> = (0..7).map(|k| f64::from(k) * spacing).collect();
        at(c, 20.0, &angles)
    };
    assert!(!is_enclosed(c, 5.0, &with_gap(20.2), &map(), 30.0));
    assert!(is_enclosed(c, 5.0, &with_gap(19.8), &map(), 30.0));
}

#[test]
fn a_ring_is_closed_by_a_wall_only_where_the_wall_is_near() {
    // Target 9 cm above the bottom wall: hunters at 0 and 180 deg are 9 cm
    // from it, so the wall closes the gap under each.
    let c = Point2::new(300.0, 9.0);
    let arc = [0.0, 45.0, 90.0, 135.0, 180.0];
    assert!(is_enclosed(c, 5.0, &at(c, 20.0, &arc), &map(), 30.0));
    // Lifted 12 cm further from the wall, a 10 cm target slips under.
    let lifted = Point2::new(300.0, 21.0);
    assert!(!is_enclosed(
        lifted,
        5.0,
        &at(lifted, 20.0, &arc),
        &map(),
        30.0
    ));
    // One hunter touching a target against the wall is not a capture.
    assert!(!is_enclosed(c, 5.0, &at(c, 10.0, &[90.0]), &map(), 30.0));
    // Nor two pressing on either side along the wall.
    assert!(!is_enclosed(
        Point2::new(300.0, 5.5),
        5.0,
        &at(Point2::new(300.0, 5.5), 9.0, &[0.0, 180.0]),
        &map(),
        30.0
    ));
}

#[test]
fn a_corner_is_closed_by_three_hunters_even_pressed_in() {
    let c = Point2::new(9.0, 9.0);
    assert!(is_enclosed(
        c,
        5.0,
        &at(c, 20.0, &[0.0, 45.0, 90.0]),
        &map(),
        30.0
    ));
    assert!(is_enclosed(
        c,
        5.0,
        &at(c, 9.0, &[0.0, 45.0, 90.0]),
        &map(),
        30.0
    ));
    // Without the middle one the diagonal is open.
    assert!(!is_enclosed(
        c,
        5.0,
        &at(c, 20.0, &[0.0, 90.0]),
        &map(),
        30.0
    ));
    // Thick walls meet far from the target: the corner still counts.
    let thick = StaticMap::new(600.0, 280.0, 200.0, Vec::new());
    assert!(is_enclosed(
        c,
        5.0,
        &at(c, 20.0, &[0.0, 45.0, 90.0]),
        &thick,
        30.0
    ));
}

/// Reference: flood-fill the target's free configuration space on a fine
/// grid and see whether its centre reaches the edge of a box that holds
/// every blocker near it. Independent of the loop-finding above.
fn escapes_by_flood_fill(
    target: Point2<f64>,
    r_t: f64,
    hunters: &[(Point2<f64>, f64)],
    map: &StaticMap,
    cell_cm: f64,
    half_box_cm: f64,
) -> bool {
    let n = (2.0 * half_box_cm / cell_cm) as i64;
    // The start cell's centre is the target's centre.
    let half = half_box_cm - 0.5 * cell_cm;
    let origin = target - nalgebra::Vector2::new(half, half);
    let point =
        |i: i64, j: i64| origin + nalgebra::Vector2::new(i as f64 + 0.5, j as f64 + 0.5) * cell_cm;
    let free = |p: Point2<f64>| {
        hunters.iter().all(|(h, r)| (p - h).norm() >= r + r_t) && map.clearance_cm(p) >= r_t
    };
    let start = ((target - origin) / cell_cm).map(|x| x.floor() as i64);
    assert!((point(start.x, start.y) - target).norm() < 1e-9);
    let mut seen = vec![false; (n * n) as usize];
    let mut stack = vec![(start.x, start.y)];
    seen[(start.y * n + start.x) as usize] = true;
    while let Some((i, j)) = stack.pop() {
        if i == 0 || j == 0 || i == n - 1 || j == n - 1 {
            return true;
        }
        for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let (a, b) = (i + di, j + dj);
            let k = (b * n + a) as usize;
            if !seen[k] && free(point(a, b)) {
                seen[k] = true;
                stack.push((a, b));
            }
        }
    }
    false
}

#[test]
fn agrees_with_a_flood_fill_of_free_space() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let map = map();
    let (r_t, r_h, cell) = (5.0, 5.0, 0.1);
    let (mut enclosed, mut compared) = (0, 0);
    while compared < 150 {
        // In open space, or against the bottom wall (far from corners).
        let y = if rng.random_bool(0.5) {
            140.0
        } else {
            rng.random_range(5.5..20.0)
        };
        let target = Point2::new(300.0, y);
        let n = rng.random_range(1..10);
        let hunters: Vec<(Point2<f64>, f64)> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64 + rng.random_range(-0.4..0.4);
                let d = rng.random_range(10.5..24.0);
                (
                    target + nalgebra::Vector2::new(corral::math::cos(a), corral::math::sin(a)) * d,
                    r_h,
                )
            })
            .filter(|(p, _)| map.clearance_cm(*p) >= r_h - 1.0)
            .collect();
        let reference_hunters = &hunters;
        // Skip configurations a grid cannot decide: gaps within a few
        // cells of the target's diameter.
        let margin = 3.0 * cell;
        let ambiguous = reference_hunters.iter().enumerate().any(|(i, (a, _))| {
            reference_hunters[i + 1..]
                .iter()
                .any(|(b, _)| ((a - b).norm() - 2.0 * (r_h + r_t)).abs() < margin)
                || (map.clearance_cm(*a) - r_h - 2.0 * r_t).abs() < margin
        });
        if ambiguous {
            continue;
        }
        let fast = is_enclosed(target, r_t, &hunters, &map, 30.0);
        let reference = !escapes_by_flood_fill(target, r_t, reference_hunters, &map, cell, 60.0);
        assert_eq!(fast, reference, "{target} {hunters:?}");
        compared += 1;
        enclosed += usize::from(fast);
    }
    assert!(
        enclosed > 15 && enclosed < 135,
        "both cases exercised: {enclosed}"
    );
}
