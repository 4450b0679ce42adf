//! A Foxglove layout for corral logs: a top-down 3D view fitted to the arena, plots with one unit per axis, the event log.

use serde_json::{Value, json};

use crate::logging::robot_points::{ROBOT_POINT_PX, drawn_as_points};
use crate::logging::role_legend::legend_depth_cm;

/// The arena the 3D view is fitted to, cm, and how many robots it holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArenaExtent {
    /// Platform width, cm.
    pub width_cm: f64,
    /// Platform height, cm.
    pub height_cm: f64,
    /// Wall thickness, cm.
    pub wall_thickness_cm: f64,
    /// Robots in the world.
    pub robot_count: usize,
}

impl Default for ArenaExtent {
    /// The paper's arena and robots.
    fn default() -> Self {
        Self {
            width_cm: 600.0,
            height_cm: 280.0,
            wall_thickness_cm: 20.0,
            robot_count: 11,
        }
    }
}

/// How far the orthographic camera stands per metre of arena width, and per
/// metre of height: measured in the Foxglove app with the layout's panel
/// split and the 3D settings sidebar open, with a margin.
const DISTANCE_PER_WIDTH: f64 = 1.5;
const DISTANCE_PER_HEIGHT: f64 = 2.3;

/// The layout `corral layout` prints, with the 3D view fitted to `arena`
/// and the legend of role colours below it. The plots read only `/metrics`
/// and `/contacts`, small topics, so that they load as fast for a swarm as
/// for ten robots (`/robot_states` holds every robot in every frame).
pub fn foxglove_layout(arena: ArenaExtent) -> Value {
    let w_m = arena.width_cm * 0.01;
    // From the legend's bottom to the top wall's outer edge.
    let below_m = (arena.wall_thickness_cm + legend_depth_cm(arena.width_cm)) * 0.01;
    let above_m = arena.wall_thickness_cm * 0.01;
    let h_m = arena.height_cm * 0.01 + below_m + above_m;
    let center_y_m = 0.5 * h_m - below_m;
    let distance = (DISTANCE_PER_WIDTH * w_m).max(DISTANCE_PER_HEIGHT * h_m);
    // A swarm's robots are points (see `robot_points`): no tf frames, no
    // bodies, no labels. Other worlds preload every /tf message when the
    // log opens, for smooth scrubbing.
    let points = drawn_as_points(arena.robot_count);
    let mut topics = json!({
        "/arena": { "visible": true },
        "/formation": { "visible": true },
        "/contact_markers": { "visible": true }
    });
    if points {
        topics["/robot_points"] = json!({
            "visible": true,
            "pointSize": ROBOT_POINT_PX,
            "pointShape": "circle",
            "colorMode": "rgba",
            "colorField": "rgba"
        });
    } else {
        topics["/robots"] = json!({ "visible": true });
        topics["/labels"] = json!({ "visible": true });
    }
    let plot_path = |value: &str, label: &str| json!({ "value": value, "enabled": true, "timestampMethod": "receiveTime", "label": label });
    let plot = |title: &str, paths: Vec<Value>, unit: &str| {
        json!({
            "title": title,
            "paths": paths,
            "showLegend": true,
            "legendDisplay": "floating",
            "xAxisVal": "timestamp",
            "yAxisLabel": unit,
        })
    };
    json!({
        "configById": {
            "3D!corral": {
                "followTf": "world",
                "followMode": "follow-none",
                "scene": {
                    "enableStats": false,
                    "backgroundColor": "#f4f4f0",
                    "transforms": {
                        "showLabel": false,
                        "axisScale": 0.0,
                        "editable": false,
                        "enablePreloading": !points
                    }
                },
                "cameraState": {
                    "perspective": false,
                    "distance": distance,
                    "phi": 0.0,
                    "thetaOffset": 0.0,
                    "targetOffset": [0.5 * w_m, center_y_m, 0.0],
                    "target": [0.0, 0.0, 0.0],
                    "targetOrientation": [0.0, 0.0, 0.0, 1.0],
                    "fovy": 45.0,
                    "near": 0.01,
                    "far": 5000.0
                },
                "topics": topics,
                "layers": {}
            },
            "Plot!energy": plot(
                "Energy used (fraction of budget)",
                vec![
                    plot_path("/metrics.hunter_energy_used_mean", "hunters, mean"),
                    plot_path("/metrics.hunter_energy_used_max", "hunters, most used"),
                ],
                "fraction of budget",
            ),
            "Plot!distances": plot(
                "Formation errors (cm)",
                vec![
                    plot_path("/metrics.formation_center_error_cm", "|l_avg - l_tar|"),
                    plot_path("/metrics.radius_error_cm", "radius"),
                ],
                "cm",
            ),
            "Plot!angles": plot(
                "Slot angle error (rad)",
                vec![plot_path("/metrics.angle_error_rad", "angle")],
                "rad",
            ),
            "Plot!contacts": {
                "title": "Impact speed at each contact start (cm/s)",
                "paths": [
                    {
                        "value": "/contacts{phase==0}.impact_speed_cm_s",
                        "enabled": true,
                        "timestampMethod": "receiveTime",
                        "showLine": false,
                        "label": "impact"
                    }
                ],
                "showLegend": false,
                "xAxisVal": "timestamp",
                "yAxisLabel": "cm/s"
            },
            "RosOut!events": {
                "searchTerms": [],
                "minLogLevel": 2,
                "topicToRender": "/events"
            }
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": {
            "first": "3D!corral",
            "second": {
                "first": {
                    "first": "Plot!energy",
                    "second": {
                        "first": {
                            "first": "Plot!distances",
                            "second": "Plot!angles",
                            "direction": "column",
                            "splitPercentage": 50
                        },
                        "second": "Plot!contacts",
                        "direction": "column",
                        "splitPercentage": 67
                    },
                    "direction": "column",
                    "splitPercentage": 25
                },
                "second": "RosOut!events",
                "direction": "column",
                "splitPercentage": 72
            },
            "direction": "row",
            "splitPercentage": 60
        }
    })
}

/// Every message path the layout plots, for checking against a log.
pub fn plotted_paths(layout: &Value) -> Vec<String> {
    let mut paths = Vec::new();
    if let Some(panels) = layout["configById"].as_object() {
        for (id, config) in panels {
            if id.starts_with("Plot!") {
                for path in config["paths"].as_array().into_iter().flatten() {
                    if let Some(value) = path["value"].as_str() {
                        paths.push(value.to_owned());
                    }
                }
            }
        }
    }
    paths
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_swarm_layout_draws_points_and_other_layouts_bodies() {
        let panel = |robots: usize| {
            let layout = foxglove_layout(ArenaExtent {
                robot_count: robots,
                ..ArenaExtent::default()
            });
            layout["configById"]["3D!corral"].clone()
        };
        let paper = panel(11);
        assert_eq!(paper["scene"]["transforms"]["enablePreloading"], true);
        assert_eq!(paper["topics"]["/robots"]["visible"], true);
        assert_eq!(paper["topics"]["/labels"]["visible"], true);
        assert!(paper["topics"]["/robot_points"].is_null());
        let swarm = panel(1_100);
        assert_eq!(swarm["scene"]["transforms"]["enablePreloading"], false);
        assert_eq!(swarm["topics"]["/robot_points"]["visible"], true);
        assert_eq!(swarm["topics"]["/robot_points"]["colorMode"], "rgba");
        assert_eq!(swarm["topics"]["/robot_points"]["colorField"], "rgba");
        assert!(swarm["topics"]["/robots"].is_null());
        assert!(swarm["topics"]["/labels"].is_null());
    }

    #[test]
    fn no_plot_gives_its_legend_a_row_of_its_own() {
        // A legend at the top took the panel: in Foxglove 1.48 at
        // 1600x1000 the energy, formation-error and slot-angle plots kept a
        // 10 px strip with a single "0" tick. Floating, it sits over the
        // drawing's corner.
        let layout = foxglove_layout(ArenaExtent::default());
        let plots: Vec<_> = layout["configById"]
            .as_object()
            .unwrap()
            .iter()
            .filter(|(id, _)| id.starts_with("Plot!"))
            .collect();
        assert_eq!(plots.len(), 4);
        for (id, plot) in plots {
            let hidden = plot["showLegend"] == false;
            assert!(
                hidden || plot["legendDisplay"] == "floating",
                "{id}: legend {}",
                plot["legendDisplay"]
            );
        }
    }
}
