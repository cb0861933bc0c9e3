//! Team colours and robot identities.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The colour of a team's circles. Blue is the home team and attacks +x in the first half.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TeamColor {
    Blue,
    Yellow,
}

impl TeamColor {
    pub const BOTH: [TeamColor; 2] = [TeamColor::Blue, TeamColor::Yellow];

    pub fn opponent(self) -> TeamColor {
        match self {
            TeamColor::Blue => TeamColor::Yellow,
            TeamColor::Yellow => TeamColor::Blue,
        }
    }

    /// 0 for blue, 1 for yellow: an index into per-team arrays.
    pub fn index(self) -> usize {
        self as usize
    }

    pub fn name(self) -> &'static str {
        match self {
            TeamColor::Blue => "blue",
            TeamColor::Yellow => "yellow",
        }
    }
}

impl fmt::Display for TeamColor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One robot: its team and its number within the team (0-based; 0 plays goalkeeper in
/// teams that have one).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct RobotId {
    pub team: TeamColor,
    pub number: u8,
}

impl RobotId {
    pub fn new(team: TeamColor, number: u8) -> Self {
        RobotId { team, number }
    }
}

impl fmt::Display for RobotId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}", self.team, self.number)
    }
}
