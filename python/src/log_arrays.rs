//! A corral log's tables as columns for numpy: robot states, contacts, events and metrics, decoded with the schemas the log embeds.

use std::collections::BTreeMap;

use corral::logging::{LogFile, contact_rows};

/// One table: column name to values (numbers as f64, text as strings).
pub enum Column {
    Number(Vec<f64>),
    Text(Vec<String>),
}

pub type Table = BTreeMap<String, Column>;

fn push_number(table: &mut Table, name: &str, value: f64) {
    match table
        .entry(name.to_owned())
        .or_insert_with(|| Column::Number(Vec::new()))
    {
        Column::Number(v) => v.push(value),
        Column::Text(v) => v.push(value.to_string()),
    }
}

fn push_text(table: &mut Table, name: &str, value: String) {
    match table
        .entry(name.to_owned())
        .or_insert_with(|| Column::Text(Vec::new()))
    {
        Column::Text(v) => v.push(value),
        Column::Number(v) => v.push(f64::NAN),
    }
}

/// Flatten one decoded message's scalar fields into `table` (a field the
/// message leaves out, such as an error with no formation, is NaN).
fn push_fields(table: &mut Table, value: &serde_json::Value, names: &[String]) {
    for name in names {
        match &value[name.as_str()] {
            serde_json::Value::Number(n) => {
                push_number(table, name, n.as_f64().unwrap_or(f64::NAN))
            }
            serde_json::Value::Bool(b) => push_number(table, name, f64::from(u8::from(*b))),
            serde_json::Value::String(s) => push_text(table, name, s.clone()),
            _ => push_number(table, name, f64::NAN),
        }
    }
}

fn scalar_names(value: &serde_json::Value) -> Vec<String> {
    value
        .as_object()
        .map(|o| {
            o.iter()
                .filter(|(_, v)| !v.is_array() && !v.is_object())
                .map(|(k, _)| k.clone())
                .collect()
        })
        .unwrap_or_default()
}

/// The log at `path` as four tables: `robot_states` (one row per robot
/// per frame), `contacts` (one per contact), `events` and `metrics`.
pub fn read_tables(path: &std::path::Path) -> Result<BTreeMap<&'static str, Table>, String> {
    let log = LogFile::open(path).map_err(|e| e.to_string())?;
    let mut tables = BTreeMap::new();

    // Every column any robot has (a follower's `leader`, a driven robot's
    // `cmd_v_cm_s`), NaN in the rows of robots without it: each column
    // one row per robot per frame. (Taken row by row, the fields only some
    // roles carry came out shorter than `time_s`, and out of line.)
    let mut states = Table::new();
    let frames = log
        .messages_json("/robot_states")
        .map_err(|e| e.to_string())?;
    fn robots(frame: &serde_json::Value) -> &[serde_json::Value] {
        frame["robots"].as_array().map_or(&[], Vec::as_slice)
    }
    let names: Vec<String> = {
        let mut all: Vec<String> = frames
            .iter()
            .flat_map(|(_, frame)| robots(frame))
            .flat_map(scalar_names)
            .collect();
        all.sort();
        all.dedup();
        all
    };
    for (_, frame) in &frames {
        let time_s = frame["time_s"].as_f64().unwrap_or(f64::NAN);
        for robot in robots(frame) {
            push_number(&mut states, "time_s", time_s);
            push_fields(&mut states, robot, &names);
        }
    }
    tables.insert("robot_states", states);

    let mut contacts = Table::new();
    for r in contact_rows(&log).map_err(|e| e.to_string())? {
        for (name, value) in [
            ("id", r.id as f64),
            ("start_time_s", r.start_time_s),
            ("duration_s", r.duration_s),
            ("robot", r.robot as f64),
            ("other_robot", r.other_robot.map_or(f64::NAN, |j| j as f64)),
            ("x_cm", r.x_cm),
            ("y_cm", r.y_cm),
            ("normal_x", r.normal_x),
            ("normal_y", r.normal_y),
            ("impact_speed_cm_s", r.impact_speed_cm_s),
            ("peak_force_n", r.peak_force_n),
            ("total_impulse_n_s", r.total_impulse_n_s),
        ] {
            push_number(&mut contacts, name, value);
        }
        push_text(&mut contacts, "other", r.other.to_owned());
        push_text(&mut contacts, "state", r.state.to_owned());
    }
    tables.insert("contacts", contacts);

    let mut events = Table::new();
    for (time_ns, event) in log.messages_json("/events").map_err(|e| e.to_string())? {
        push_number(&mut events, "time_s", time_ns as f64 * 1e-9);
        push_number(
            &mut events,
            "level",
            event["level"].as_f64().unwrap_or(f64::NAN),
        );
        push_text(
            &mut events,
            "name",
            event["name"].as_str().unwrap_or_default().to_owned(),
        );
        push_text(
            &mut events,
            "message",
            event["message"].as_str().unwrap_or_default().to_owned(),
        );
    }
    tables.insert("events", events);

    let mut metrics = Table::new();
    let frames = log.messages_json("/metrics").map_err(|e| e.to_string())?;
    let names: Vec<String> = {
        let mut all: Vec<String> = frames.iter().flat_map(|(_, m)| scalar_names(m)).collect();
        all.sort();
        all.dedup();
        all
    };
    for (_, frame) in &frames {
        push_fields(&mut metrics, frame, &names);
    }
    tables.insert("metrics", metrics);
    Ok(tables)
}
