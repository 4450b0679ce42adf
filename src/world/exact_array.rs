//! Fixed-length number lists in world files, read strictly: `[x, y]` must have two numbers, not "at least two".

use serde::Deserialize;
use serde::de::{Deserializer, Error};

fn exact<const N: usize, E: Error>(values: Vec<f64>, what: &str) -> Result<[f64; N], E> {
    let count = values.len();
    values
        .try_into()
        .map_err(|_| E::custom(format!("expected {N} numbers {what}, got {count}")))
}

/// `spawn.region_cm`: exactly `[x_min, y_min, x_max, y_max]`.
pub fn region<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<[f64; 4]>, D::Error> {
    Option::<Vec<f64>>::deserialize(deserializer)?
        .map(|v| exact(v, "[x_min, y_min, x_max, y_max]"))
        .transpose()
}

/// A fault's `random_at_s = [from, to]`: exactly two numbers.
pub fn window<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Option<[f64; 2]>, D::Error> {
    Option::<Vec<f64>>::deserialize(deserializer)?
        .map(|v| exact(v, "[from, to]"))
        .transpose()
}

/// `spawn.poses`: each exactly `[x_cm, y_cm, heading_deg]`.
pub fn poses<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<Vec<[f64; 3]>>, D::Error> {
    Option::<Vec<Vec<f64>>>::deserialize(deserializer)?
        .map(|list| {
            list.into_iter()
                .map(|v| exact(v, "[x_cm, y_cm, heading_deg] per pose"))
                .collect()
        })
        .transpose()
}

/// `points_cm`: each exactly `[x, y]`.
pub fn points<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
    Option::<Vec<Vec<f64>>>::deserialize(deserializer)?
        .map(|list| {
            list.into_iter()
                .map(|v| exact(v, "[x, y] per point"))
                .collect()
        })
        .transpose()
}
