//! A Foxglove layout for corral logs: a top-down 3D view fitted to the arena, plots with one unit per axis, the event log.

use serde_json::{Value, json};

/// The arena the 3D view is fitted to, cm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArenaExtent {
    pub width_cm: f64,
    pub height_cm: f64,
}

impl Default for ArenaExtent {
    /// The paper's arena.
    fn default() -> Self {
        Self {
            width_cm: 600.0,
            height_cm: 280.0,
        }
    }
}

/// How far the orthographic camera stands per metre of arena width, and per
/// metre of height: measured in the Foxglove app with the layout's panel
/// split and the 3D settings sidebar open, with a margin.
const DISTANCE_PER_WIDTH: f64 = 1.5;
const DISTANCE_PER_HEIGHT: f64 = 2.3;

/// The layout `corral layout` prints, with the 3D view fitted to `arena`.
pub fn foxglove_layout(arena: ArenaExtent) -> Value {
    let (w_m, h_m) = (arena.width_cm * 0.01, arena.height_cm * 0.01);
    let distance = (DISTANCE_PER_WIDTH * w_m).max(DISTANCE_PER_HEIGHT * h_m);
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
                    "transforms": { "showLabel": false, "axisScale": 0.0, "editable": false }
                },
                "cameraState": {
                    "perspective": false,
                    "distance": distance,
                    "phi": 0.0,
                    "thetaOffset": 0.0,
                    "targetOffset": [0.5 * w_m, 0.5 * h_m, 0.0],
                    "target": [0.0, 0.0, 0.0],
                    "targetOrientation": [0.0, 0.0, 0.0, 1.0],
                    "fovy": 45.0,
                    "near": 0.01,
                    "far": 5000.0
                },
                "topics": {
                    "/arena": { "visible": true },
                    "/robots": { "visible": true },
                    "/formation": { "visible": true },
                    "/contact_markers": { "visible": true }
                },
                "layers": {}
            },
            "Plot!energy": plot(
                "Energy used (fraction of budget)",
                vec![
                    plot_path("/metrics.hunter_energy_used_mean", "hunters, mean"),
                    plot_path("/robot_states.robots[:]{id==0}.energy_used", "robot 0"),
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
