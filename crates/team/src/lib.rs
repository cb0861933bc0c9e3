//! Teams: world model in, one command per robot out (paper section 4.2 builds on this).
//!
//! Each robot has its own [`Brain`] with its own call per frame, so that a brain can run
//! in its own process, as the paper's robot "minds" did; a [`Team`] says how its robots
//! are built, where they stand at kick-off and makes their brains.
//!
//! # Layout
//!
//! - [`ablation`]: switching one idea of the CMUnited-97 team off.
//! - [`evaluation`]: the obstruction-free index, and the value of passes and shots.
//! - [`formation`]: positions, formations and the locker-room agreement (TOML).
//! - [`goalkeeper`]: the goalkeeper's place on its line, ahead of a shot.
//! - [`idle`]: robots that stay where they are.
//! - [`kicker`]: when a robot with a kicker (the SSL robots) kicks: the paper's kick
//!   decision (section 4.1) faced with the ball at the front, and the chances it gives.
//! - [`modes`]: the active, auxiliary and inactive modes, with hysteresis.
//! - [`roles`]: which robot plays which position, and the paper's position switching.
//! - [`cmunited`]: the CMUnited-97 team, from the building blocks below.
//! - [`chaser`]: every robot drives at the ball and pushes it towards the opponent goal,
//!   the "chaos" baseline of the paper's section 4.2.
//! - [`goalside`]: the goal-side chaser VSS teams write first (beyond the paper): a
//!   harder baseline that steers without stopping and backs off when jammed.

pub mod ablation;
pub mod chaser;
pub mod cmunited;
pub mod evaluation;
pub mod formation;
pub mod goalkeeper;
pub mod goalside;
pub mod idle;
pub mod kicker;
pub mod modes;
pub mod roles;

pub use ablation::{Ablations, Idea};
pub use formation::LockerRoom;

use field::{Pose, Profile, RobotCommand, RobotFrame, Vec2};
use tracking::WorldModel;

/// One robot's mind.
pub trait Brain: Send {
    /// The command for this frame, given the team's world model.
    fn decide(&mut self, world: &WorldModel) -> RobotCommand;

    /// What the brain decided for the team since the last call (role and formation
    /// switches), for the match report. One brain of a team reports them.
    fn take_events(&mut self) -> Vec<TeamEvent> {
        Vec::new()
    }

    /// What the brain made of the last frame, for the viewer; `None` for brains that do
    /// not say.
    fn thought(&self) -> Option<Thought> {
        None
    }

    /// The kick to go with this frame's command, mm/s, for a robot with a kicker
    /// ([`field::RobotModel::kick_speed`]); called after [`Brain::decide`] on the same
    /// world model. `None`: no kick (the default, and always for robots without one).
    fn kick(&mut self, world: &WorldModel) -> Option<f64> {
        let _ = world;
        None
    }

    /// The command really sent for this frame, when the caller sent another than the
    /// one decided (a referee holding play stops the robots; the SSL rules keep them
    /// away from the ball at a stoppage). A brain that judges its own motion by its
    /// commands (unsticking: "commanded but not moving") must judge it by what the
    /// wheels were told, or a robot held still at a restart counts as stuck and backs
    /// away from the ball at the restart's start.
    fn sent(&mut self, command: RobotCommand) {
        let _ = command;
    }
}

/// One robot's reasoning in the last frame, in field coordinates (mm): what the viewer
/// draws over the robot.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Thought {
    /// The position (role) it plays, e.g. `left-forward`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub position: Option<String>,
    /// `active`, `auxiliary`, `inactive`, `goalkeeper`, `restart`, `defending`, `kickoff` or
    /// `no ball` (the world model has lost the ball: everyone goes to their place).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<String>,
    /// Where it is going.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<Vec2>,
    /// The intermediate target of obstacle avoidance, when it steers round someone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub intermediate: Option<Vec2>,
    /// It is backing out of a jam (unsticking).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub unsticking: bool,
    /// It drives straight through a ball that opponents crowd (`contest_radius`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub contesting: bool,
    /// It spins in place to sweep a jammed ball away (`spin_after`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub spinning: bool,
    /// The active robot's kick: the chosen one and every alternative it weighed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kick: Option<KickThought>,
}

/// A kick the active robot weighed: a shot (no receiver) or a pass, where it aims and
/// its value (obstruction-free indices, with the pass bias).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KickOption {
    pub pass_to: Option<u8>,
    pub aim: Vec2,
    pub value: f64,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KickThought {
    pub chosen: KickOption,
    pub options: Vec<KickOption>,
}

impl Thought {
    /// The same thought with every point turned by half a turn (a brain that reasons as
    /// if attacking +x, on a team attacking -x).
    pub fn turned(self, attack_sign: f64) -> Thought {
        if attack_sign >= 0.0 {
            return self;
        }
        self.map_points(|v| -v, |value| value)
    }

    /// The thought with every point passed through `point` and every kick value through
    /// `value` (turning it, rounding it for display).
    pub fn map_points(
        mut self,
        point: impl Fn(Vec2) -> Vec2,
        value: impl Fn(f64) -> f64,
    ) -> Thought {
        self.target = self.target.map(&point);
        self.intermediate = self.intermediate.map(&point);
        if let Some(k) = &mut self.kick {
            for o in std::iter::once(&mut k.chosen).chain(k.options.iter_mut()) {
                o.aim = point(o.aim);
                o.value = value(o.value);
            }
        }
        self
    }
}

/// A team decision the match report shows.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TeamEvent {
    /// `robots[0]` now plays `positions[0]` and `robots[1]` plays `positions[1]`.
    RoleSwitch {
        robots: [u8; 2],
        positions: [String; 2],
    },
    FormationSwitch {
        from: String,
        to: String,
    },
}

/// How to build a team: ideas switched off, and a locker-room agreement other than the
/// shipped one (teams without ideas refuse them; teams without an agreement ignore it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TeamOptions {
    pub without: Ablations,
    pub agreement: Option<LockerRoom>,
}

/// A team: how its robots are built, where they stand at kick-off, and their brains.
pub trait Team: Send + Sync {
    fn name(&self) -> &'static str;

    /// The body frame of each robot, in number order.
    fn frames(&self, profile: &Profile) -> Vec<RobotFrame> {
        vec![profile.frames.player; profile.robots_per_team]
    }

    /// Kick-off positions for a team attacking +x.
    fn kickoff_positions(&self, profile: &Profile, kicking: bool) -> Vec<Pose> {
        profile.default_kickoff_positions(profile.robots_per_team, kicking)
    }

    /// Kick-off positions (attacking +x) while the team plays `formation`, for teams
    /// that change formation; `None` keeps the ones of [`Team::kickoff_positions`].
    fn formation_kickoff(
        &self,
        _profile: &Profile,
        _formation: &str,
        _kicking: bool,
    ) -> Option<Vec<Pose>> {
        None
    }

    /// The brain of robot `number`.
    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain>;
}

/// The names `team_by_name` knows.
pub const TEAM_NAMES: [&str; 4] = ["idle", "chaser", "goalside", "cmunited"];

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum UnknownTeam {
    #[error("unknown team '{0}' (valid: idle, chaser, goalside, cmunited)")]
    Name(String),
    #[error("team '{0}' has no ideas to switch off (only cmunited has)")]
    NoOptions(String),
}

/// The team called `name`, built with `options`.
pub fn team_by_name(name: &str, options: &TeamOptions) -> Result<Box<dyn Team>, UnknownTeam> {
    // A locker-room agreement is for the teams that have one (`--team-config` plays every
    // cmunited team of a match or tournament); the others play as they are.
    let plain = options.without.is_none();
    match name {
        "idle" | "chaser" | "goalside" if !plain => Err(UnknownTeam::NoOptions(name.to_string())),
        "idle" => Ok(Box::new(idle::Idle)),
        "chaser" => Ok(Box::new(chaser::Chaser)),
        "goalside" => Ok(Box::new(goalside::Goalside)),
        "cmunited" => Ok(Box::new(cmunited::Cmunited::new(
            options
                .agreement
                .clone()
                .unwrap_or_else(LockerRoom::cmunited97),
            options.without,
        ))),
        other => Err(UnknownTeam::Name(other.to_string())),
    }
}
