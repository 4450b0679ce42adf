//! A Foxglove layout for corral runs: top-down 3D view with contact markers, plots of energy, errors and impacts, the event log.

use serde_json::{Value, json};

/// The layout `corral layout` prints.
pub fn foxglove_layout() -> Value {
    let plot_path =
        |value: &str| json!({ "value": value, "enabled": true, "timestampMethod": "receiveTime" });
    json!({
        "configById": {
            "3D!corral": {
                "followTf": "world",
                "followMode": "follow-none",
                "scene": { "enableStats": false, "backgroundColor": "#f4f4f0" },
                "cameraState": {
                    "perspective": false,
                    "distance": 7.5,
                    "phi": 0.0,
                    "thetaOffset": 0.0,
                    "targetOffset": [3.0, 1.4, 0.0],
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
                "transforms": { "editable": false },
                "layers": {
                    "grid": {
                        "layerId": "foxglove.Grid",
                        "visible": true,
                        "frameId": "world",
                        "size": 10,
                        "divisions": 20,
                        "position": [3.0, 1.4, 0.0]
                    }
                }
            },
            "Plot!energy": {
                "title": "Energy used (fraction of budget)",
                "paths": [
                    plot_path("/metrics.hunter_energy_used_mean"),
                    plot_path("/robot/0/state.energy_used")
                ],
                "showLegend": true,
                "xAxisVal": "timestamp"
            },
            "Plot!errors": {
                "title": "Formation errors",
                "paths": [
                    plot_path("/metrics.formation_center_error_cm"),
                    plot_path("/metrics.radius_error_cm"),
                    plot_path("/metrics.angle_error_rad")
                ],
                "showLegend": true,
                "xAxisVal": "timestamp"
            },
            "Plot!contacts": {
                "title": "Impact speed at each contact start (cm/s)",
                "paths": [
                    {
                        "value": "/contacts{phase==\"start\"}.impact_speed_cm_s",
                        "enabled": true,
                        "timestampMethod": "receiveTime",
                        "showLine": false
                    }
                ],
                "showLegend": false,
                "xAxisVal": "timestamp"
            },
            "RosOut!events": {
                "searchTerms": [],
                "minLogLevel": 1,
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
                        "first": "Plot!errors",
                        "second": "Plot!contacts",
                        "direction": "column",
                        "splitPercentage": 50
                    },
                    "direction": "column",
                    "splitPercentage": 33
                },
                "second": "RosOut!events",
                "direction": "column",
                "splitPercentage": 66
            },
            "direction": "row",
            "splitPercentage": 62
        }
    })
}
