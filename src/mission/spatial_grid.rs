//! A uniform grid over points, rebuilt when the points move: "who is within r of here" without looking at everyone, in index order.
//!
//! Cells are kept as one sorted list (no hash map), so building and
//! querying are deterministic, and the buffers are reused between builds.

use nalgebra::Point2;

/// Points bucketed into square cells of one size.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpatialGrid {
    cell_cm: f64,
    /// (cell, point index), sorted.
    entries: Vec<((i64, i64), usize)>,
}

impl SpatialGrid {
    fn cell_of(&self, p: Point2<f64>) -> (i64, i64) {
        (
            (p.x / self.cell_cm).floor() as i64,
            (p.y / self.cell_cm).floor() as i64,
        )
    }

    /// Bucket the points `positions[i]` for which `keep(i)`, in cells of
    /// `cell_cm` (at least 1 cm).
    pub fn rebuild(
        &mut self,
        positions: &[Point2<f64>],
        cell_cm: f64,
        keep: impl Fn(usize) -> bool,
    ) {
        let cell_cm = if cell_cm.is_finite() {
            cell_cm.max(1.0)
        } else {
            f64::MAX
        };
        // Between control ticks the same points are kept and few change
        // cell: re-cell them in the last build's order, where the list is
        // still almost sorted, and let the run-adaptive stable sort finish
        // it. (Entries are unique, so any sort gives the one order.)
        let kept = (0..positions.len()).filter(|&i| keep(i)).count();
        let same_points = cell_cm.to_bits() == self.cell_cm.to_bits()
            && kept == self.entries.len()
            && self
                .entries
                .iter()
                .all(|&(_, i)| i < positions.len() && keep(i));
        self.cell_cm = cell_cm;
        if same_points {
            for entry in 0..self.entries.len() {
                let i = self.entries[entry].1;
                self.entries[entry].0 = self.cell_of(positions[i]);
            }
            self.entries.sort();
            return;
        }
        self.entries.clear();
        for (i, p) in positions.iter().enumerate() {
            if keep(i) {
                let cell = self.cell_of(*p);
                self.entries.push((cell, i));
            }
        }
        self.entries.sort_unstable();
    }

    /// Indices of the kept points in the cells that a disc of `radius_cm`
    /// about `centre` touches, ascending (callers still check the distance).
    pub fn near(&self, centre: Point2<f64>, radius_cm: f64, out: &mut Vec<usize>) {
        out.clear();
        let reach = (radius_cm / self.cell_cm).ceil().min(1e6) as i64;
        let (cx, cy) = self.cell_of(centre);
        if reach > 64 {
            // A disc over most of the grid: everyone is a candidate.
            out.extend(self.entries.iter().map(|(_, i)| *i));
        } else {
            for x in cx.saturating_sub(reach)..=cx.saturating_add(reach) {
                let low = (x, cy.saturating_sub(reach));
                let high = (x, cy.saturating_add(reach));
                let start = self.entries.partition_point(|(cell, _)| *cell < low);
                let end = self.entries.partition_point(|(cell, _)| *cell <= high);
                out.extend(self.entries[start..end].iter().map(|(_, i)| *i));
            }
        }
        out.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The grid finds exactly the points a full scan finds, in index order.
    #[test]
    fn near_finds_what_a_full_scan_finds() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let points: Vec<Point2<f64>> = (0..500)
            .map(|_| {
                Point2::new(
                    rng.random_range(-300.0..900.0),
                    rng.random_range(0.0..400.0),
                )
            })
            .collect();
        let mut grid = SpatialGrid::default();
        let mut found = Vec::new();
        for cell in [7.0, 50.0, 100.0, 1e9] {
            grid.rebuild(&points, cell, |i| i % 3 != 0);
            for _ in 0..200 {
                let centre = Point2::new(
                    rng.random_range(-400.0..1000.0),
                    rng.random_range(-50.0..450.0),
                );
                let radius = rng.random_range(0.0..150.0);
                grid.near(centre, radius, &mut found);
                let within: Vec<usize> = found
                    .iter()
                    .copied()
                    .filter(|&i| (points[i] - centre).norm() <= radius)
                    .collect();
                let scan: Vec<usize> = (0..points.len())
                    .filter(|&i| i % 3 != 0 && (points[i] - centre).norm() <= radius)
                    .collect();
                assert_eq!(within, scan, "cell {cell}");
            }
        }
    }

    /// Rebuilding after the points moved (the kept set the same, or not)
    /// gives the grid a fresh build gives.
    #[test]
    fn rebuilding_moved_points_matches_a_fresh_build() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut points: Vec<Point2<f64>> = (0..400)
            .map(|_| Point2::new(rng.random_range(0.0..800.0), rng.random_range(0.0..300.0)))
            .collect();
        let mut grid = SpatialGrid::default();
        for round in 0..30 {
            for p in &mut points {
                let step = if round % 7 == 0 { 300.0 } else { 15.0 };
                p.x += rng.random_range(-step..step);
                p.y += rng.random_range(-step..step);
            }
            let cell = if round % 10 == 9 { 25.0 } else { 40.0 };
            let modulus = if round % 5 == 4 { 3 } else { 4 };
            let keep = |i: usize| !i.is_multiple_of(modulus);
            grid.rebuild(&points, cell, keep);
            let mut fresh = SpatialGrid::default();
            fresh.rebuild(&points, cell, keep);
            assert_eq!(grid, fresh, "round {round}");
        }
    }
}
