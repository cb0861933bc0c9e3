//! The search space: which numbers of the locker-room agreement are tuned, and within
//! which bounds; and the agreement a point of the space stands for.
//!
//! A search-space file is TOML, one `[[param]]` table per number:
//!
//! ```toml
//! [[param]]
//! key = "tactics.mode_hysteresis"   # a dotted path into the agreement; array items by index
//! min = 0.0
//! max = 300.0
//! ```
//!
//! Keys name any number of the agreement, the skills' parameters included even where the
//! agreement file leaves them at their defaults (`goalkeeper.shot_horizon`), and numbers in
//! arrays (`positions.defender.home.0`). A number that is whole in the agreement
//! (`tactics.support_team_size`) is rounded.

use serde::{Deserialize, Serialize};
use team::LockerRoom;

/// One tuned number.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Param {
    pub key: String,
    pub min: f64,
    pub max: f64,
}

/// The tuned numbers, in file order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SearchSpace {
    #[serde(default)]
    pub param: Vec<Param>,
}

/// Why a search space or one of its points cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpaceError {
    #[error("not a search space: {0}")]
    Syntax(String),
    #[error("no [[param]]: nothing to tune")]
    Empty,
    #[error("{0}: named twice")]
    Duplicate(String),
    #[error("{key}: min {min} and max {max} must be numbers with min < max")]
    Bounds { key: String, min: f64, max: f64 },
    #[error("{key}: {reason}")]
    Key { key: String, reason: String },
    #[error("{key}: the agreement's value {value} is outside [{min}, {max}]")]
    Outside {
        key: String,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("the tuned agreement is refused: {0}")]
    Agreement(String),
}

impl SearchSpace {
    /// Parses a search-space file and checks it against the agreement `base`: every key
    /// names a number of it, and that number lies within its bounds.
    pub fn parse(text: &str, base: &LockerRoom) -> Result<SearchSpace, SpaceError> {
        let space: SearchSpace =
            toml::from_str(text).map_err(|e| SpaceError::Syntax(e.message().to_string()))?;
        if space.param.is_empty() {
            return Err(SpaceError::Empty);
        }
        for (i, p) in space.param.iter().enumerate() {
            if space.param[..i].iter().any(|q| q.key == p.key) {
                return Err(SpaceError::Duplicate(p.key.clone()));
            }
            if !(p.min.is_finite() && p.max.is_finite() && p.min < p.max) {
                return Err(SpaceError::Bounds {
                    key: p.key.clone(),
                    min: p.min,
                    max: p.max,
                });
            }
        }
        let values = space.values_of(base)?;
        for (p, &value) in space.param.iter().zip(&values) {
            if !(p.min..=p.max).contains(&value) {
                return Err(SpaceError::Outside {
                    key: p.key.clone(),
                    value,
                    min: p.min,
                    max: p.max,
                });
            }
        }
        Ok(space)
    }

    pub fn len(&self) -> usize {
        self.param.len()
    }

    pub fn is_empty(&self) -> bool {
        self.param.is_empty()
    }

    /// The tuned numbers of `agreement`, in parameter order.
    pub fn values_of(&self, agreement: &LockerRoom) -> Result<Vec<f64>, SpaceError> {
        let tree = as_tree(agreement)?;
        self.param
            .iter()
            .map(|p| match leaf(&tree, &p.key)? {
                toml::Value::Float(f) => Ok(*f),
                toml::Value::Integer(i) => Ok(*i as f64),
                other => Err(SpaceError::Key {
                    key: p.key.clone(),
                    reason: format!("is a {}, not a number", other.type_str()),
                }),
            })
            .collect()
    }

    /// `base` with the tuned numbers set to `values` (clamped to their bounds; whole
    /// numbers rounded), checked as any agreement file is.
    pub fn agreement(&self, base: &LockerRoom, values: &[f64]) -> Result<LockerRoom, SpaceError> {
        let mut tree = as_tree(base)?;
        for (p, &v) in self.param.iter().zip(values) {
            let v = v.clamp(p.min, p.max);
            let slot = leaf_mut(&mut tree, &p.key)?;
            *slot = match slot {
                toml::Value::Integer(_) => toml::Value::Integer(v.round() as i64),
                _ => toml::Value::Float(v),
            };
        }
        let text = toml::to_string(&tree).map_err(|e| SpaceError::Agreement(e.to_string()))?;
        LockerRoom::parse(&text, 5).map_err(|e| SpaceError::Agreement(e.to_string()))
    }

    /// Maps values to the unit cube the search runs in (each bound to 0 and 1).
    pub fn to_unit(&self, values: &[f64]) -> Vec<f64> {
        self.param
            .iter()
            .zip(values)
            .map(|(p, v)| (v - p.min) / (p.max - p.min))
            .collect()
    }

    /// Maps a point of the unit cube back to values, clamped to the bounds.
    pub fn from_unit(&self, unit: &[f64]) -> Vec<f64> {
        self.param
            .iter()
            .zip(unit)
            .map(|(p, u)| p.min + u.clamp(0.0, 1.0) * (p.max - p.min))
            .collect()
    }
}

/// The agreement as a TOML tree, every default written out.
fn as_tree(agreement: &LockerRoom) -> Result<toml::Value, SpaceError> {
    toml::Value::try_from(agreement).map_err(|e| SpaceError::Agreement(e.to_string()))
}

fn leaf<'a>(tree: &'a toml::Value, key: &str) -> Result<&'a toml::Value, SpaceError> {
    let mut node = tree;
    for part in key.split('.') {
        node = step(node, part).ok_or_else(|| not_found(key, part))?;
    }
    Ok(node)
}

fn leaf_mut<'a>(tree: &'a mut toml::Value, key: &str) -> Result<&'a mut toml::Value, SpaceError> {
    let mut node = tree;
    for part in key.split('.') {
        node = match node {
            toml::Value::Table(t) => t.get_mut(part),
            toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        }
        .ok_or_else(|| not_found(key, part))?;
    }
    Ok(node)
}

fn step<'a>(node: &'a toml::Value, part: &str) -> Option<&'a toml::Value> {
    match node {
        toml::Value::Table(t) => t.get(part),
        toml::Value::Array(a) => part.parse::<usize>().ok().and_then(|i| a.get(i)),
        _ => None,
    }
}

fn not_found(key: &str, part: &str) -> SpaceError {
    SpaceError::Key {
        key: key.to_string(),
        reason: format!("the agreement has no '{part}' there"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPACE: &str = r#"
[[param]]
key = "tactics.mode_hysteresis"
min = 0.0
max = 300.0

[[param]]
key = "positions.defender.home.0"
min = -1200.0
max = -300.0

[[param]]
key = "tactics.support_team_size"
min = 0.0
max = 11.0

[[param]]
key = "goalkeeper.shot_horizon"
min = 0.0
max = 4.0
"#;

    #[test]
    fn reads_numbers_anywhere_in_the_agreement_defaults_included() {
        let base = LockerRoom::cmunited97();
        let space = SearchSpace::parse(SPACE, &base).unwrap();
        let values = space.values_of(&base).unwrap();
        assert_eq!(values[0], base.tactics.mode_hysteresis);
        assert_eq!(values[1], base.positions["defender"].home[0]);
        assert_eq!(values[2], base.tactics.support_team_size as f64);
        assert_eq!(values[3], base.goalkeeper.shot_horizon);
    }

    #[test]
    fn the_base_values_give_the_base_agreement_back() {
        let base = LockerRoom::cmunited97();
        let space = SearchSpace::parse(SPACE, &base).unwrap();
        let values = space.values_of(&base).unwrap();
        assert_eq!(space.agreement(&base, &values).unwrap(), base);
        let unit = space.to_unit(&values);
        let back = space.from_unit(&unit);
        for (a, b) in back.iter().zip(&values) {
            assert!((a - b).abs() < 1e-9, "{a} {b}");
        }
    }

    #[test]
    fn sets_clamps_and_rounds() {
        let base = LockerRoom::cmunited97();
        let space = SearchSpace::parse(SPACE, &base).unwrap();
        let tuned = space.agreement(&base, &[500.0, -700.0, 3.4, 0.25]).unwrap();
        assert_eq!(tuned.tactics.mode_hysteresis, 300.0);
        assert_eq!(tuned.positions["defender"].home[0], -700.0);
        assert_eq!(tuned.tactics.support_team_size, 3);
        assert_eq!(tuned.goalkeeper.shot_horizon, 0.25);
        // The rest is untouched.
        assert_eq!(tuned.formations, base.formations);
    }

    #[test]
    fn refuses_bad_spaces_with_the_key() {
        let base = LockerRoom::cmunited97();
        let bad = |text: &str| SearchSpace::parse(text, &base).unwrap_err().to_string();
        assert!(bad("param = []").contains("nothing to tune"));
        assert!(
            bad("[[param]]\nkey = \"tactics.nope\"\nmin = 0\nmax = 1").starts_with("tactics.nope")
        );
        assert!(
            bad("[[param]]\nkey = \"default_formation\"\nmin = 0\nmax = 1")
                .contains("not a number")
        );
        assert!(
            bad("[[param]]\nkey = \"tactics.near_ball\"\nmin = 5\nmax = 1").contains("min < max")
        );
        assert!(
            bad("[[param]]\nkey = \"tactics.near_ball\"\nmin = 0\nmax = 1").contains("outside")
        );
        assert!(
            bad("[[param]]\nkey = \"positions.defender.home.7\"\nmin = 0\nmax = 1")
                .contains("no '7'")
        );
        assert!(bad("[[param]]\nkey = 3").starts_with("not a search space"));
        let twice = "[[param]]\nkey = \"tactics.near_ball\"\nmin = 0\nmax = 900\n".repeat(2);
        assert!(bad(&twice).contains("named twice"));
    }

    #[test]
    fn a_point_the_agreement_refuses_is_an_error_not_a_panic() {
        let base = LockerRoom::cmunited97();
        // A region whose minimum passes its maximum is refused by the agreement's check.
        let text = "[[param]]\nkey = \"positions.defender.region.0\"\nmin = -1300\nmax = 1300";
        let space = SearchSpace::parse(text, &base).unwrap();
        let err = space.agreement(&base, &[1300.0]).unwrap_err();
        assert!(err.to_string().contains("refused"), "{err}");
    }
}
