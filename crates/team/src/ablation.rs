//! Ablations: switching off one idea of the CMUnited-97 team at a time, to measure what
//! each is worth in goals (`--home-without`, `--away-without`).

use serde::{Deserialize, Serialize};
use std::fmt;

/// One idea of the team that can be switched off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Idea {
    /// No passes: the active robot always shoots.
    Passing,
    /// The goalkeeper and the skills use the ball's current position, not its predicted one.
    Prediction,
    /// No obstacle avoidance: robots drive straight at their targets.
    Avoidance,
    /// Fixed roles: no position switching when a robot chases the ball into a teammate's region.
    RoleSwitching,
    /// One fixed formation, whatever the score and the time left.
    FormationSwitching,
}

impl Idea {
    pub const ALL: [Idea; 5] = [
        Idea::Passing,
        Idea::Prediction,
        Idea::Avoidance,
        Idea::RoleSwitching,
        Idea::FormationSwitching,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Idea::Passing => "passing",
            Idea::Prediction => "prediction",
            Idea::Avoidance => "avoidance",
            Idea::RoleSwitching => "role-switching",
            Idea::FormationSwitching => "formation-switching",
        }
    }
}

impl fmt::Display for Idea {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The ideas switched off; the default switches none off.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Ablations {
    off: [bool; 5],
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown idea '{0}' (valid: passing, prediction, avoidance, role-switching, formation-switching)")]
pub struct UnknownIdea(pub String);

impl Ablations {
    pub const NONE: Ablations = Ablations { off: [false; 5] };

    /// Parses a comma-separated list such as `passing,avoidance`; empty means none.
    pub fn parse(list: &str) -> Result<Ablations, UnknownIdea> {
        let mut ablations = Ablations::NONE;
        for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let idea = Idea::ALL
                .into_iter()
                .find(|i| i.name() == item)
                .ok_or_else(|| UnknownIdea(item.to_string()))?;
            ablations = ablations.without(idea);
        }
        Ok(ablations)
    }

    /// These ablations and `idea` switched off too.
    pub fn without(mut self, idea: Idea) -> Ablations {
        self.off[idea as usize] = true;
        self
    }

    /// True when `idea` is switched on.
    pub fn uses(&self, idea: Idea) -> bool {
        !self.off[idea as usize]
    }

    pub fn is_none(&self) -> bool {
        self.off.iter().all(|off| !off)
    }

    /// The ideas switched off, in the order of [`Idea::ALL`].
    pub fn ideas(&self) -> Vec<Idea> {
        Idea::ALL.into_iter().filter(|i| !self.uses(*i)).collect()
    }
}

impl fmt::Display for Ablations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.ideas().into_iter().map(Idea::name).collect();
        f.write_str(&names.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_parse_and_print_back() {
        let a = Ablations::parse("passing, role-switching").unwrap();
        assert!(!a.uses(Idea::Passing) && !a.uses(Idea::RoleSwitching));
        assert!(a.uses(Idea::Prediction) && a.uses(Idea::Avoidance));
        assert_eq!(a.to_string(), "passing,role-switching");
        assert!(Ablations::parse("").unwrap().is_none());
        assert_eq!(
            Ablations::parse("passing,kicking").unwrap_err(),
            UnknownIdea("kicking".into())
        );
    }
}
