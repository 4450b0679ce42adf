//! Initial placement of hunters and targets: explicit poses, or random without overlap.

use rand::Rng;
use rapier2d::prelude::*;

use crate::error::{CorralError, Result};
use crate::world::obstacle_geometry::obstacle_shape;
use crate::world::shape_index::ShapeIndex;
use crate::world::team_file::SpawnFile;
use crate::world::world_spec::WorldSpec;

/// Where one robot starts: position (cm) and heading (rad) in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpawnPose {
    /// x, cm.
    pub x_cm: f64,
    /// y, cm.
    pub y_cm: f64,
    /// Heading from +x, rad.
    pub heading_rad: f64,
}

/// Start poses of every robot: targets first are placed, then hunters.
#[derive(Debug, Clone, PartialEq)]
pub struct SpawnPlan {
    /// Hunters' poses, in index order.
    pub hunters: Vec<SpawnPose>,
    /// Targets' poses.
    pub targets: Vec<SpawnPose>,
}

/// Extra gap kept between randomly placed bodies and between bodies and walls.
const SPAWN_CLEARANCE_CM: f64 = 1.0;
/// Random tries per robot before giving up on a region.
const TRIES_PER_ROBOT: usize = 2_000;

/// Place all robots. Explicit poses are taken as given; random ones avoid
/// walls, obstacles and every robot placed before them, and are numbered
/// tile by tile over 10 m tiles.
pub fn plan_spawn(spec: &WorldSpec, rng: &mut impl Rng) -> Result<SpawnPlan> {
    let file = &spec.file;
    let obstacles = ShapeIndex::new(file.obstacles.iter().map(obstacle_shape).collect());
    let mut placed: Vec<(f64, f64, f64)> = Vec::new();
    let mut grid = OccupancyGrid::new(
        2.0 * file
            .hunters
            .model
            .radius_cm
            .max(file.targets.model.radius_cm)
            + SPAWN_CLEARANCE_CM,
    );
    let targets = place_group(
        spec,
        "targets",
        &file.targets.spawn,
        file.targets.count,
        file.targets.model.radius_cm,
        &obstacles,
        &mut placed,
        &mut grid,
        rng,
    )?;
    let hunters = place_group(
        spec,
        "hunters",
        &file.hunters.spawn,
        file.hunters.count,
        file.hunters.model.radius_cm,
        &obstacles,
        &mut placed,
        &mut grid,
        rng,
    )?;
    Ok(SpawnPlan { hunters, targets })
}

#[allow(clippy::too_many_arguments)]
fn place_group(
    spec: &WorldSpec,
    prefix: &str,
    spawn: &SpawnFile,
    count: usize,
    radius_cm: f64,
    obstacles: &ShapeIndex,
    placed: &mut Vec<(f64, f64, f64)>,
    grid: &mut OccupancyGrid,
    rng: &mut impl Rng,
) -> Result<Vec<SpawnPose>> {
    if let Some(poses) = &spawn.poses {
        let poses: Vec<SpawnPose> = poses
            .iter()
            .map(|[x, y, heading_deg]| SpawnPose {
                x_cm: *x,
                y_cm: *y,
                heading_rad: heading_deg.to_radians(),
            })
            .collect();
        let arena = &spec.file.arena;
        for (k, pose) in poses.iter().enumerate() {
            let refuse = |problem: String| CorralError::Spawn {
                path: spec.path.clone(),
                key: format!("{prefix}.spawn.poses[{k}]"),
                problem,
            };
            let (x, y) = (pose.x_cm, pose.y_cm);
            // Bodies may touch (within a micrometre), never overlap.
            const TOUCH_CM: f64 = 1e-4;
            if x < radius_cm - TOUCH_CM
                || y < radius_cm - TOUCH_CM
                || x > arena.width_cm - radius_cm + TOUCH_CM
                || y > arena.height_cm - radius_cm + TOUCH_CM
            {
                return Err(refuse(format!(
                    "a body of radius {radius_cm} cm at ({x}, {y}) crosses the arena's walls"
                )));
            }
            let point = Vector::new(x as f32, y as f32);
            if obstacles.clearance_up_to_cm(point, radius_cm) < radius_cm - TOUCH_CM {
                return Err(refuse(format!(
                    "a body of radius {radius_cm} cm at ({x}, {y}) overlaps an obstacle"
                )));
            }
            if let Some(j) = grid.near(x, y).find(|&j| {
                let (px, py, pr) = placed[j];
                crate::math::hypot(px - x, py - y) < pr + radius_cm - TOUCH_CM
            }) {
                let (px, py, _) = placed[j];
                return Err(refuse(format!(
                    "the body at ({x}, {y}) overlaps the one placed at ({px}, {py})"
                )));
            }
            grid.insert(placed.len(), x, y);
            placed.push((x, y, radius_cm));
        }
        return Ok(poses);
    }
    let arena = &spec.file.arena;
    let [x0, y0, x1, y1] = spawn
        .region_cm
        .unwrap_or([0.0, 0.0, arena.width_cm, arena.height_cm]);
    let margin = radius_cm + SPAWN_CLEARANCE_CM;
    let (lo_x, hi_x, lo_y, hi_y) = (x0 + margin, x1 - margin, y0 + margin, y1 - margin);
    let too_many = |placed_count: usize| CorralError::Spawn {
        path: spec.path.clone(),
        key: format!("{prefix}.count"),
        problem: format!(
            "cannot place {count} robots of radius {radius_cm} cm without overlap in region [{x0}, {y0}, {x1}, {y1}] (placed {placed_count})"
        ),
    };
    if count > 0 && (lo_x >= hi_x || lo_y >= hi_y) {
        return Err(too_many(0));
    }
    // Random discs cannot pack denser than about 55% (random sequential adsorption).
    let disc_area = count as f64 * std::f64::consts::PI * margin * margin;
    if disc_area > 0.55 * (x1 - x0) * (y1 - y0) {
        return Err(too_many(0));
    }
    let mut poses = Vec::with_capacity(count);
    for placed_count in 0..count {
        let mut found = None;
        for _ in 0..TRIES_PER_ROBOT {
            let x = rng.random_range(lo_x..hi_x);
            let y = rng.random_range(lo_y..hi_y);
            let heading_rad = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
            let clear_of_robots = grid.near(x, y).all(|j| {
                let (px, py, pr) = placed[j];
                crate::math::hypot(px - x, py - y) >= pr + radius_cm + SPAWN_CLEARANCE_CM
            });
            let point = Vector::new(x as f32, y as f32);
            let clear_of_obstacles = obstacles.clearance_up_to_cm(point, margin) >= margin;
            if clear_of_robots && clear_of_obstacles {
                found = Some(SpawnPose {
                    x_cm: x,
                    y_cm: y,
                    heading_rad,
                });
                break;
            }
        }
        let pose = found.ok_or_else(|| too_many(placed_count))?;
        grid.insert(placed.len(), pose.x_cm, pose.y_cm);
        placed.push((pose.x_cm, pose.y_cm, radius_cm));
        poses.push(pose);
    }
    // Number the robots tile by tile, so that robots near each other are
    // near in memory too (rapier's sets and corral's lists follow the
    // numbering). Arenas within one tile keep the order they were placed in.
    poses.sort_by_key(|pose| tile_order(pose.x_cm, pose.y_cm));
    Ok(poses)
}

/// Side of the square tiles random spawns are numbered by, cm: about 60
/// robots at the paper's density, and every shipped arena but the swarms
/// fits in one.
const SPAWN_TILE_CM: f64 = 1000.0;

/// Where the tile of (x, y) comes along a Z-order curve over the tiles
/// (tiles interleave their column and row bits, so nearby tiles get nearby
/// numbers).
fn tile_order(x_cm: f64, y_cm: f64) -> u64 {
    let tile = |v: f64| (v / SPAWN_TILE_CM).floor().clamp(0.0, f64::from(u32::MAX)) as u32;
    let spread = |v: u32| {
        let mut v = u64::from(v);
        v = (v | (v << 16)) & 0x0000_FFFF_0000_FFFF;
        v = (v | (v << 8)) & 0x00FF_00FF_00FF_00FF;
        v = (v | (v << 4)) & 0x0F0F_0F0F_0F0F_0F0F;
        v = (v | (v << 2)) & 0x3333_3333_3333_3333;
        (v | (v << 1)) & 0x5555_5555_5555_5555
    };
    spread(tile(x_cm)) | (spread(tile(y_cm)) << 1)
}

/// Placed robot indices hashed by cell, so random placement stays linear in
/// the robot count and its memory grows with the robots, not the arena (a
/// dense grid over a 1 km arena took 1.9 GB for ten robots).
struct OccupancyGrid {
    cell_cm: f64,
    cells: std::collections::BTreeMap<(i64, i64), Vec<usize>>,
}

impl OccupancyGrid {
    fn new(cell_cm: f64) -> Self {
        Self {
            cell_cm,
            cells: std::collections::BTreeMap::new(),
        }
    }

    fn cell_of(&self, x: f64, y: f64) -> (i64, i64) {
        (
            (x / self.cell_cm).floor() as i64,
            (y / self.cell_cm).floor() as i64,
        )
    }

    fn insert(&mut self, index: usize, x: f64, y: f64) {
        let cell = self.cell_of(x, y);
        self.cells.entry(cell).or_default().push(index);
    }

    /// Indices in the 3 x 3 block of cells around (x, y).
    fn near(&self, x: f64, y: f64) -> impl Iterator<Item = usize> + '_ {
        let (c, r) = self.cell_of(x, y);
        (r - 1..=r + 1)
            .flat_map(move |row| (c - 1..=c + 1).map(move |col| (col, row)))
            .filter_map(move |cell| self.cells.get(&cell))
            .flat_map(|indices| indices.iter().copied())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_are_numbered_along_a_z_order_curve() {
        let at = |column: f64, row: f64| {
            tile_order((column + 0.5) * SPAWN_TILE_CM, (row + 0.5) * SPAWN_TILE_CM)
        };
        assert_eq!(
            [
                at(0.0, 0.0),
                at(1.0, 0.0),
                at(0.0, 1.0),
                at(1.0, 1.0),
                at(2.0, 0.0)
            ],
            [0, 1, 2, 3, 4]
        );
        // One tile, one number: a small arena keeps its placement order.
        assert_eq!(tile_order(1.0, 999.0), tile_order(999.0, 1.0));
    }

    /// Random spawns in a large arena come numbered tile by tile. (In the
    /// paper's arena, one tile, the numbering is the placement order: the
    /// golden references of the paper hunts would change otherwise.)
    #[test]
    fn random_spawns_are_numbered_tile_by_tile() {
        use rand::SeedableRng;
        let spec = |width: f64, height: f64, hunters: usize| {
            WorldSpec::from_toml(
                std::path::Path::new("spawn-test.toml"),
                &format!(
                    "[arena]\nwidth_cm = {width}\nheight_cm = {height}\n\
                     [hunters]\ncount = {hunters}\n[targets]\ncount = {}\n",
                    hunters / 10
                ),
            )
            .unwrap()
        };
        let large = spec(6000.0, 2800.0, 1000);
        let plan = plan_spawn(&large, &mut rand_chacha::ChaCha8Rng::seed_from_u64(3)).unwrap();
        for group in [&plan.hunters, &plan.targets] {
            let orders: Vec<u64> = group.iter().map(|p| tile_order(p.x_cm, p.y_cm)).collect();
            assert!(orders.is_sorted(), "numbered out of tile order");
            assert!(orders.first() < orders.last(), "all in one tile");
        }
    }

    /// Among thousands of obstacles (looked up through the index, not
    /// all of them per try), every random spawn clears every obstacle.
    #[test]
    fn random_spawns_clear_every_obstacle() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut text = String::from("[arena]\nwidth_cm = 3000.0\nheight_cm = 2000.0\n");
        for _ in 0..3000 {
            text += &format!(
                "[[obstacles]]\nshape = \"disc\"\nx_cm = {}\ny_cm = {}\nradius_cm = {}\n",
                rng.random_range(0.0..3000.0),
                rng.random_range(0.0..2000.0),
                rng.random_range(2.0..9.0)
            );
        }
        text += "[hunters]\ncount = 500\n[targets]\ncount = 50\n";
        let spec = WorldSpec::from_toml(std::path::Path::new("rocks.toml"), &text).unwrap();
        let plan = plan_spawn(&spec, &mut rng).unwrap();
        let obstacles: Vec<(Pose, SharedShape)> =
            spec.file.obstacles.iter().map(obstacle_shape).collect();
        for (group, radius_cm) in [
            (&plan.hunters, spec.file.hunters.model.radius_cm),
            (&plan.targets, spec.file.targets.model.radius_cm),
        ] {
            assert!(!group.is_empty());
            for pose in group {
                let point = Vector::new(pose.x_cm as f32, pose.y_cm as f32);
                for (shape_pose, shape) in &obstacles {
                    let distance = f64::from(shape.distance_to_point(shape_pose, point, true));
                    assert!(
                        distance >= radius_cm + SPAWN_CLEARANCE_CM,
                        "a robot at ({}, {}) is {distance} cm from an obstacle",
                        pose.x_cm,
                        pose.y_cm
                    );
                }
            }
        }
    }
}
