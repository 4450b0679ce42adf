//! Which contenders a comparison holds, in the order the user gave them, and the reference every other is paired against.

use serde::{Deserialize, Serialize};

use crate::error::{CorralError, Result};

/// The contenders of a comparison in the order given (tables, rows and
/// plots follow it, never the names' alphabetical order), and the one
/// the paired statistics set every other against.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ContenderOrder {
    names: Vec<String>,
    reference: String,
}

impl ContenderOrder {
    /// `names` in this order; the reference is `reference` or, without
    /// one, the first name. Names must be distinct and the reference one of them.
    pub fn new(names: &[String], reference: Option<&str>) -> Result<Self> {
        let bad = |problem: String| CorralError::Argument {
            what: "contenders".to_owned(),
            problem,
        };
        let Some(first) = names.first() else {
            return Err(bad("give at least one contender".to_owned()));
        };
        for (k, name) in names.iter().enumerate() {
            if names[..k].contains(name) {
                return Err(bad(format!("`{name}` is given twice")));
            }
        }
        let reference = reference.unwrap_or(first);
        if !names.iter().any(|n| n == reference) {
            return Err(CorralError::Argument {
                what: "--reference".to_owned(),
                problem: format!(
                    "`{reference}` is not one of the contenders ({})",
                    names.join(", ")
                ),
            });
        }
        Ok(Self {
            names: names.to_vec(),
            reference: reference.to_owned(),
        })
    }

    /// The contenders, in the order given.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The contender every other is paired against.
    pub fn reference(&self) -> &str {
        &self.reference
    }

    /// Every contender but the reference, in the order given: the second
    /// member of each paired comparison.
    pub fn others(&self) -> impl Iterator<Item = &str> {
        self.names
            .iter()
            .map(String::as_str)
            .filter(|n| *n != self.reference)
    }

    /// Where `name` sorts: its place in the order given, and names not in
    /// it after every listed one (then by name).
    pub fn rank(&self, name: &str) -> usize {
        self.names
            .iter()
            .position(|n| n == name)
            .unwrap_or(self.names.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn the_reference_defaults_to_the_first_and_must_be_a_contender() {
        let order = ContenderOrder::new(&names(&["rigid", "adaptive"]), None).unwrap();
        assert_eq!(order.reference(), "rigid");
        assert_eq!(order.others().collect::<Vec<_>>(), ["adaptive"]);
        let order =
            ContenderOrder::new(&names(&["zebra", "adaptive", "rigid"]), Some("adaptive")).unwrap();
        assert_eq!(order.others().collect::<Vec<_>>(), ["zebra", "rigid"]);
        assert_eq!(order.rank("rigid"), 2);
        assert_eq!(order.rank("unknown"), 3);
        let error = ContenderOrder::new(&names(&["adaptive"]), Some("rigid")).unwrap_err();
        assert!(error.to_string().contains("--reference"), "{error}");
        assert!(ContenderOrder::new(&names(&["a", "a"]), None).is_err());
        assert!(ContenderOrder::new(&[], None).is_err());
    }
}
