//! The legend of the role colours, drawn on `/arena` below the arena, so that the 3D view explains its own colours.

use foxglove::schemas::{CylinderPrimitive, SceneEntity, TextPrimitive};

use crate::logging::corral_messages::Role;
use crate::logging::scene_primitives::{CM, entity, planar, rgba, role_color, vector};

/// The legend's rows: a heading and the roles it lists.
const ROWS: [(&str, &[Role]); 2] = [
    (
        "hunters:",
        &[
            Role::Patrolling,
            Role::Leader,
            Role::Follower,
            Role::Failed,
            Role::Exhausted,
        ],
    ),
    ("targets:", &[Role::Free, Role::Captured]),
];
/// Row pitch and the gap above the first row, in font heights.
const ROW_PITCH: f64 = 1.6;
const TOP_GAP: f64 = 1.0;
/// Width of one character, in font heights (the 3D panel's sans-serif, roughly).
const CHARACTER_WIDTH: f64 = 0.6;

/// The legend's font height for an arena `width_cm` wide: 2% of the width,
/// about 12 px at the fitted camera whatever the arena's size.
pub fn legend_font_cm(width_cm: f64) -> f64 {
    0.02 * width_cm
}

/// How far below the arena's outer wall edge the legend reaches, cm.
pub fn legend_depth_cm(width_cm: f64) -> f64 {
    legend_font_cm(width_cm) * (TOP_GAP + ROW_PITCH * ROWS.len() as f64)
}

/// The legend entity: per row a heading, then a disc in each role's colour
/// and the role's name, below the wall of an arena `width_cm` wide whose
/// walls are `wall_thickness_cm` thick.
pub fn role_legend(time_ns: u64, width_cm: f64, wall_thickness_cm: f64) -> SceneEntity {
    let font = legend_font_cm(width_cm);
    let mut legend = entity(time_ns, "legend".to_owned());
    let text = |x_cm: f64, y_cm: f64, text: &str| TextPrimitive {
        // The text's anchor is its middle: shift it by half its width.
        pose: planar(
            (x_cm + 0.5 * CHARACTER_WIDTH * font * text.len() as f64) * CM,
            y_cm * CM,
            0.01,
            0.0,
        ),
        billboard: true,
        font_size: font * CM,
        scale_invariant: false,
        color: rgba(0.1, 0.1, 0.1, 1.0),
        text: text.to_owned(),
    };
    for (row, (heading, roles)) in ROWS.iter().enumerate() {
        let y = -wall_thickness_cm - font * (TOP_GAP + ROW_PITCH * row as f64) - 0.5 * font;
        let mut x = -wall_thickness_cm;
        legend.texts.push(text(x, y, heading));
        x += CHARACTER_WIDTH * font * (heading.len() as f64 + 1.0);
        for &role in *roles {
            let d = font * CM;
            legend.cylinders.push(CylinderPrimitive {
                pose: planar((x + 0.5 * font) * CM, y * CM, 0.005, 0.0),
                size: vector(d, d, 0.01),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: role_color(role),
            });
            x += 1.4 * font;
            legend.texts.push(text(x, y, role.name()));
            x += CHARACTER_WIDTH * font * (role.name().len() as f64 + 2.0);
        }
    }
    legend
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_role_has_a_disc_and_a_name_below_the_arena() {
        let legend = role_legend(0, 600.0, 20.0);
        let roles = ROWS.iter().map(|(_, roles)| roles.len()).sum::<usize>();
        assert_eq!(roles, 7, "every role is listed");
        assert_eq!(legend.cylinders.len(), roles);
        assert_eq!(legend.texts.len(), roles + ROWS.len());
        for text in &legend.texts {
            let y_cm = text.pose.as_ref().unwrap().position.as_ref().unwrap().y / CM;
            assert!(y_cm < -20.0, "{} at {y_cm} cm overlaps the wall", text.text);
            assert!(
                y_cm > -20.0 - legend_depth_cm(600.0),
                "{} below the depth",
                text.text
            );
        }
        for role in [Role::Leader, Role::Captured] {
            assert!(legend.texts.iter().any(|t| t.text == role.name()));
        }
    }
}
