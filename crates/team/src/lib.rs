//! Teams: world model in, one command per robot out (paper section 4.2 builds on this).
//!
//! Each robot has its own [`Brain`] with its own call per frame, so that a brain can run
//! in its own process, as the paper's robot "minds" did; a [`Team`] says how its robots
//! are built, where they stand at kick-off and makes their brains.
//!
//! # Layout
//!
//! - [`evaluation`]: the obstruction-free index, and the value of passes and shots.
//! - [`formation`]: positions, formations and the locker-room agreement (TOML).
//! - [`goalkeeper`]: the goalkeeper's place on its line, ahead of a shot.
//! - [`idle`]: robots that stay where they are.
//! - [`modes`]: the active, auxiliary and inactive modes, with hysteresis.
//! - [`roles`]: which robot plays which position, and the paper's position switching.
//! - [`cmunited`]: the CMUnited-97 team, from the building blocks below.
//! - [`chaser`]: every robot drives at the ball and pushes it towards the opponent goal,
//!   the "chaos" baseline of the paper's section 4.2.

pub mod chaser;
pub mod cmunited;
pub mod evaluation;
pub mod formation;
pub mod goalkeeper;
pub mod idle;
pub mod modes;
pub mod roles;

use field::{Pose, Profile, RobotCommand, RobotFrame};
use tracking::WorldModel;

/// One robot's mind.
pub trait Brain: Send {
    /// The command for this frame, given the team's world model.
    fn decide(&mut self, world: &WorldModel) -> RobotCommand;
}

/// A team: how its robots are built, where they stand at kick-off, and their brains.
pub trait Team: Send + Sync {
    fn name(&self) -> &'static str;

    /// The body frame of each robot, in number order.
    fn frames(&self, profile: &Profile) -> Vec<RobotFrame> {
        vec![RobotFrame::Base; profile.robots_per_team]
    }

    /// Kick-off positions for a team attacking +x.
    fn kickoff_positions(&self, profile: &Profile, kicking: bool) -> Vec<Pose> {
        profile.default_kickoff_positions(profile.robots_per_team, kicking)
    }

    /// The brain of robot `number`.
    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain>;
}

/// The names `team_by_name` knows.
pub const TEAM_NAMES: [&str; 3] = ["idle", "chaser", "cmunited"];

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown team '{0}' (valid: idle, chaser, cmunited)")]
pub struct UnknownTeam(pub String);

/// The team called `name`.
pub fn team_by_name(name: &str) -> Result<Box<dyn Team>, UnknownTeam> {
    match name {
        "idle" => Ok(Box::new(idle::Idle)),
        "chaser" => Ok(Box::new(chaser::Chaser)),
        "cmunited" => Ok(Box::new(cmunited::Cmunited::default())),
        other => Err(UnknownTeam(other.to_string())),
    }
}
