//! Parameter sweeps: `--set key=v1,v2` over dotted world-file keys, one CSV row per run.

use std::path::Path;

use crate::error::{CorralError, Result};
use crate::world::WorldSpec;

/// One `--set key=v1,v2,...`.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepAxis {
    /// Dotted world-file key, e.g. `hunters.count`.
    pub key: String,
    /// The values it takes, as written on the command line.
    pub values: Vec<String>,
}

impl SweepAxis {
    /// Parse one `--set key=v1,v2,...`.
    pub fn parse(text: &str) -> Result<Self> {
        let bad = |problem: &str| CorralError::Argument {
            what: format!("--set {text}"),
            problem: problem.to_owned(),
        };
        let (key, values) = text
            .split_once('=')
            .ok_or_else(|| bad("expected key=v1,v2,..."))?;
        let key = key.trim();
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(bad(
                "the key must be a dotted world-file key such as hunters.count",
            ));
        }
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_owned()).collect();
        if values.iter().any(String::is_empty) {
            return Err(bad("empty value in the list"));
        }
        Ok(Self {
            key: key.to_owned(),
            values,
        })
    }
}

/// A TOML value for `text`: integer, float, boolean, else string.
fn toml_value(text: &str) -> toml::Value {
    if let Ok(i) = text.parse::<i64>() {
        toml::Value::Integer(i)
    } else if let Ok(f) = text.parse::<f64>() {
        toml::Value::Float(f)
    } else if let Ok(b) = text.parse::<bool>() {
        toml::Value::Boolean(b)
    } else {
        toml::Value::String(text.to_owned())
    }
}

/// The world with `key` set to `value`, parsed and validated again (so an
/// unknown key or an impossible value is reported like in a world file).
pub fn with_setting(spec: &WorldSpec, settings: &[(String, String)]) -> Result<WorldSpec> {
    let mut document: toml::Table =
        toml::from_str(&spec.source).map_err(|e| CorralError::Parse {
            path: spec.path.clone(),
            message: e.message().to_owned(),
        })?;
    for (key, value) in settings {
        let parts: Vec<&str> = key.split('.').collect();
        let mut table = &mut document;
        for part in &parts[..parts.len() - 1] {
            let entry = table
                .entry((*part).to_owned())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            table = entry.as_table_mut().ok_or_else(|| CorralError::Argument {
                what: format!("--set {key}"),
                problem: format!("`{part}` is not a table in {}", spec.path.display()),
            })?;
        }
        let mut parsed = toml_value(value);
        // Integers go where the world has floats (`targets.max_speed_cm_s=15`).
        if let (toml::Value::Integer(i), Some(toml::Value::Float(_)) | None) =
            (&parsed, table.get(parts[parts.len() - 1]))
            && !key.ends_with("count")
            && !key.ends_with("seed")
            && !key.contains("min_hunters")
        {
            parsed = toml::Value::Float(*i as f64);
        }
        table.insert(parts[parts.len() - 1].to_owned(), parsed);
    }
    let text = toml::to_string(&document).expect("a TOML table serialises");
    let label = settings
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ");
    let path = Path::new(&format!("{} [{label}]", spec.path.display())).to_owned();
    WorldSpec::from_toml(&path, &text)
}

/// Every combination of the axes' values, first axis slowest.
pub fn combinations(axes: &[SweepAxis]) -> Vec<Vec<(String, String)>> {
    let mut all: Vec<Vec<(String, String)>> = vec![Vec::new()];
    for axis in axes {
        all = all
            .into_iter()
            .flat_map(|prefix| {
                axis.values.iter().map(move |v| {
                    let mut next = prefix.clone();
                    next.push((axis.key.clone(), v.clone()));
                    next
                })
            })
            .collect();
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_set_and_combine() {
        let a = SweepAxis::parse("hunters.count=5,8").unwrap();
        let b = SweepAxis::parse("targets.max_speed_cm_s=15,20,25").unwrap();
        assert_eq!(combinations(&[a, b]).len(), 6);
        for bad in [
            "hunters.count",
            "=3",
            "hunters.count=",
            "hunters..count=3",
            "a=1,,2",
        ] {
            assert!(SweepAxis::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn settings_are_validated_like_world_files() {
        let spec = WorldSpec::load(Path::new("worlds/tiny.toml")).unwrap();
        let fast = with_setting(&spec, &[("targets.max_speed_cm_s".into(), "25".into())]).unwrap();
        assert_eq!(fast.file.targets.max_speed_cm_s, 25.0);
        let more = with_setting(&spec, &[("hunters.count".into(), "6".into())]).unwrap();
        assert_eq!(more.file.hunters.count, 6);
        let unknown = with_setting(&spec, &[("hunters.colour".into(), "3".into())])
            .unwrap_err()
            .to_string();
        assert!(unknown.contains("colour"), "{unknown}");
        let impossible = with_setting(&spec, &[("communication.range_cm".into(), "10".into())])
            .unwrap_err()
            .to_string();
        assert!(
            impossible.contains("communication.range_cm"),
            "{impossible}"
        );
    }
}
