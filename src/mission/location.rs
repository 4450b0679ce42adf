//! Where a target is on the platform (Center, Border, Corner) and how many hunters that needs.

use nalgebra::Point2;

/// The paper's three target locations (section 3, Fig. 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Location {
    /// Away from the walls.
    Center,
    /// Against one wall.
    Border,
    /// In a corner, against two walls.
    Corner,
}

impl Location {
    /// Its name in logs: `center`, `border`, `corner`.
    pub fn name(self) -> &'static str {
        match self {
            Location::Center => "center",
            Location::Border => "border",
            Location::Corner => "corner",
        }
    }
}

/// Classify from the distances to the four walls: a wall closer than the
/// formation radius (plus a hunter's radius, the room a hunter needs) cuts
/// the circle. Two such walls make a corner.
pub fn classify(
    target_cm: Point2<f64>,
    width_cm: f64,
    height_cm: f64,
    formation_radius_cm: f64,
    hunter_radius_cm: f64,
) -> Location {
    let reach = formation_radius_cm + hunter_radius_cm;
    let near_x = target_cm.x < reach || width_cm - target_cm.x < reach;
    let near_y = target_cm.y < reach || height_cm - target_cm.y < reach;
    match (near_x, near_y) {
        (true, true) => Location::Corner,
        (true, false) | (false, true) => Location::Border,
        (false, false) => Location::Center,
    }
}

/// The minimum team for a location (the paper's 8, 5, 3 by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MinimumTeam {
    /// Minimum team at the center (also the adaptive formation's slot count).
    pub center: usize,
    /// Minimum team at a border.
    pub border: usize,
    /// Minimum team in a corner.
    pub corner: usize,
}

impl MinimumTeam {
    /// The smallest team for `location`.
    pub fn for_location(&self, location: Location) -> usize {
        match location {
            Location::Center => self.center,
            Location::Border => self.border,
            Location::Corner => self.corner,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: f64, y: f64) -> Location {
        classify(Point2::new(x, y), 600.0, 280.0, 20.0, 5.0)
    }

    #[test]
    fn center_border_corner() {
        assert_eq!(at(300.0, 140.0), Location::Center);
        assert_eq!(at(30.0, 30.0), Location::Center);
        assert_eq!(at(300.0, 10.0), Location::Border);
        assert_eq!(at(590.0, 140.0), Location::Border);
        assert_eq!(at(300.0, 270.0), Location::Border);
        assert_eq!(at(10.0, 10.0), Location::Corner);
        assert_eq!(at(590.0, 265.0), Location::Corner);
        assert_eq!(at(10.0, 260.0), Location::Corner);
    }

    #[test]
    fn minimum_team_follows_location() {
        let team = MinimumTeam {
            center: 8,
            border: 5,
            corner: 3,
        };
        assert_eq!(team.for_location(at(300.0, 140.0)), 8);
        assert_eq!(team.for_location(at(300.0, 8.0)), 5);
        assert_eq!(team.for_location(at(8.0, 8.0)), 3);
    }
}
