//! The contacts a log holds as a table: one row per contact with its totals, decoded with the log's own schema, names carrying their units.

use crate::error::Result;
use crate::logging::log_reader::LogFile;

/// The columns of [`contact_csv`].
pub const CONTACT_CSV_HEADER: &str = "id,start_time_s,duration_s,robot,other,other_robot,x_cm,y_cm,normal_x,normal_y,impact_speed_cm_s,peak_force_n,total_impulse_n_s,state";

/// One contact: its start (where, how fast) and, where the log has it,
/// its totals (how long, the peak force, the impulse).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRow {
    /// The contact's id, as on `/contacts`.
    pub id: u64,
    /// When it started, s.
    pub start_time_s: f64,
    /// How long it lasted, s.
    pub duration_s: f64,
    /// The robot (index).
    pub robot: u64,
    /// `robot`, `wall` or `obstacle`.
    pub other: &'static str,
    /// The other robot, for a robot-robot contact.
    pub other_robot: Option<u64>,
    /// Where the first touch was, world frame, cm.
    pub x_cm: f64,
    /// The same, y.
    pub y_cm: f64,
    /// Unit normal from `robot` towards `other`, world frame.
    pub normal_x: f64,
    /// The contact normal's y component.
    pub normal_y: f64,
    /// Closing speed along the normal when it started, cm/s.
    pub impact_speed_cm_s: f64,
    /// The largest normal force during the contact, N.
    pub peak_force_n: f64,
    /// The normal impulse summed over the contact, N s.
    pub total_impulse_n_s: f64,
    /// `ended`, `open` (still touching when the run ended) or `started`
    /// (the log stops before the contact's totals).
    pub state: &'static str,
}

/// Every contact in `log`'s `/contacts`, in the order they started; a
/// contact's last message (its end, or its totals at the run's end) wins.
pub fn contact_rows(log: &LogFile) -> Result<Vec<ContactRow>> {
    let mut rows: std::collections::BTreeMap<u64, ContactRow> = std::collections::BTreeMap::new();
    for (_, m) in log.messages_json("/contacts")? {
        let number = |key: &str| m[key].as_f64().unwrap_or(0.0);
        let id = m["id"].as_u64().unwrap_or(0);
        let row = ContactRow {
            id,
            start_time_s: number("start_time_s"),
            duration_s: number("duration_s"),
            robot: m["robot"].as_u64().unwrap_or(0),
            other: match m["other"].as_u64() {
                Some(1) => "wall",
                Some(2) => "obstacle",
                _ => "robot",
            },
            other_robot: m["other_robot"]
                .as_u64()
                .filter(|_| m["other"].as_u64() == Some(0)),
            x_cm: number("x_cm"),
            y_cm: number("y_cm"),
            normal_x: number("normal_x"),
            normal_y: number("normal_y"),
            impact_speed_cm_s: number("impact_speed_cm_s"),
            peak_force_n: number("peak_force_n"),
            total_impulse_n_s: number("total_impulse_n_s"),
            state: match m["phase"].as_u64() {
                Some(1) => "ended",
                Some(2) => "open",
                _ => "started",
            },
        };
        rows.insert(id, row);
    }
    let mut rows: Vec<ContactRow> = rows.into_values().collect();
    rows.sort_by(|a, b| {
        a.start_time_s
            .total_cmp(&b.start_time_s)
            .then(a.id.cmp(&b.id))
    });
    Ok(rows)
}

/// `rows` as CSV under [`CONTACT_CSV_HEADER`] (floats in Rust's shortest
/// round-trip form).
pub fn contact_csv(rows: &[ContactRow]) -> String {
    let mut csv = String::from(CONTACT_CSV_HEADER);
    csv.push('\n');
    for r in rows {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            r.id,
            r.start_time_s,
            r.duration_s,
            r.robot,
            r.other,
            r.other_robot.map_or_else(String::new, |j| j.to_string()),
            r.x_cm,
            r.y_cm,
            r.normal_x,
            r.normal_y,
            r.impact_speed_cm_s,
            r.peak_force_n,
            r.total_impulse_n_s,
            r.state
        ));
    }
    csv
}
