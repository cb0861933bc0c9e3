//! A whole match for many agents: every robot of one side (or of both, for self-play) is
//! an agent, the other side plays a built-in team, the embedded referee runs the match
//! (goals, kick-offs, halves, stuck and out balls). Perception is the truth.
//!
//! Actions are either the two wheel speeds (fractions of the top speed, in [-1, 1]) or
//! one of the paper's skills as a macro-action, one row `[kind, x, y, k]` per agent:
//! 0 go to the point (x, y); 1 collect the ball towards (x, y); 2 intercept it towards
//! (x, y) (collecting when no interception is possible, the paper's choice); 3 pass to
//! teammate k (the k-th of the agent's teammates in number order); 4 shoot at the goal
//! attacked. Points are normalised by the field's half sizes in the agent's own view.
//!
//! Each agent observes, in its own team's view (attacking +x) and normalised as
//! rSoccer's observations are (positions by the half sizes, speeds by the top speeds,
//! clipped to +-1.2): the ball's x, y, vx, vy; its own x, y, sin and cos of the heading,
//! vx, vy, angular velocity; the same seven for each teammate in number order, then for
//! each opponent in number order. The reward of a frame is +1 for each goal the agent's
//! team scored in it and -1 for each it conceded.

use crate::env::{continuous, EnvError, Seeds};
use crate::frame::{act, ball_estimate, bodies, drive_to, wheels, Normaliser};
use field::{FieldProfile, Profile, RobotCommand, RobotFrame, RobotId, TeamColor, WorldState};
use sim::{Referee, SimConfig, Simulator};
use skills::{collect, handle_ball, BallHandlingParams};
use team::{team_by_name, Brain, Team, TeamOptions};
use tracking::{Situation, WorldModel};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Controlled {
    /// The home team (blue) is the agents'; the away team is built in.
    Home,
    Away,
    /// Both teams are agents (self-play).
    Both,
}

impl Controlled {
    pub fn parse(name: &str) -> Result<Controlled, EnvError> {
        match name {
            "home" | "blue" => Ok(Controlled::Home),
            "away" | "yellow" => Ok(Controlled::Away),
            "both" => Ok(Controlled::Both),
            _ => Err(EnvError::Config(format!(
                "controlled must be home, away or both, not '{name}'"
            ))),
        }
    }

    fn includes(self, color: TeamColor) -> bool {
        match self {
            Controlled::Home => color == TeamColor::Blue,
            Controlled::Away => color == TeamColor::Yellow,
            Controlled::Both => true,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ActionMode {
    Wheels,
    Macro,
}

impl ActionMode {
    pub fn parse(name: &str) -> Result<ActionMode, EnvError> {
        match name {
            "wheels" => Ok(ActionMode::Wheels),
            "macro" => Ok(ActionMode::Macro),
            _ => Err(EnvError::Config(format!(
                "action mode must be wheels or macro, not '{name}'"
            ))),
        }
    }

    pub fn action_len(self) -> usize {
        match self {
            ActionMode::Wheels => 2,
            ActionMode::Macro => 4,
        }
    }
}

/// The macro-actions, by their number in an action row.
pub const MACRO_NAMES: [&str; 5] = ["go_to_point", "collect", "intercept", "pass", "shoot"];

#[derive(Debug, Clone, PartialEq)]
pub struct SoccerConfig {
    /// Team names (see `team::TEAM_NAMES`): the built-in team of a side the agents do not
    /// control, and the robot frames and kick-off spots of a side they do.
    pub home: String,
    pub away: String,
    pub controlled: Controlled,
    pub mode: ActionMode,
    pub field: FieldProfile,
    /// Match length, seconds.
    pub duration: f64,
}

impl Default for SoccerConfig {
    fn default() -> Self {
        SoccerConfig {
            home: "chaser".into(),
            away: "chaser".into(),
            controlled: Controlled::Home,
            mode: ActionMode::Wheels,
            field: FieldProfile::Robocup97,
            duration: 60.0,
        }
    }
}

pub struct Soccer {
    config: SoccerConfig,
    profile: Profile,
    seeds: Seeds,
    teams: [Box<dyn Team>; 2],
    frames: [Vec<RobotFrame>; 2],
    sim: Simulator,
    referee: Referee,
    /// Brains of the built-in side(s), by team index.
    brains: [Vec<Box<dyn Brain>>; 2],
    agents: Vec<RobotId>,
    state: WorldState,
    over: bool,
}

impl Soccer {
    pub fn new(config: SoccerConfig, seed: u64) -> Result<Soccer, EnvError> {
        if !(config.duration.is_finite() && config.duration > 0.0) {
            return Err(EnvError::Config(format!(
                "duration must be a positive number of seconds, not {}",
                config.duration
            )));
        }
        let profile = config.field.profile();
        let make = |name: &str| {
            team_by_name(name, &TeamOptions::default()).map_err(|e| EnvError::Config(e.to_string()))
        };
        let teams = [make(&config.home)?, make(&config.away)?];
        let frames = [teams[0].frames(&profile), teams[1].frames(&profile)];
        let agents = TeamColor::BOTH
            .into_iter()
            .filter(|c| config.controlled.includes(*c))
            .flat_map(|c| (0..frames[c.index()].len()).map(move |n| RobotId::new(c, n as u8)))
            .collect();
        let (sim, referee) = Self::kick_off(&profile, &teams, &frames, config.duration, 0);
        let mut env = Soccer {
            state: sim.state(),
            sim,
            referee,
            brains: [Vec::new(), Vec::new()],
            agents,
            frames,
            teams,
            profile,
            seeds: Seeds::new(seed),
            over: true,
            config,
        };
        env.reset(Some(seed));
        Ok(env)
    }

    fn kick_off(
        profile: &Profile,
        teams: &[Box<dyn Team>; 2],
        frames: &[Vec<RobotFrame>; 2],
        duration: f64,
        seed: u64,
    ) -> (Simulator, Referee) {
        let mut sim = Simulator::new(
            profile,
            [&frames[0], &frames[1]],
            SimConfig::default(),
            seed,
        );
        let kickoff = |t: &dyn Team| {
            [
                t.kickoff_positions(profile, false),
                t.kickoff_positions(profile, true),
            ]
        };
        let mut referee = Referee::new(
            profile,
            duration,
            [kickoff(&*teams[0]), kickoff(&*teams[1])],
        );
        referee.start(&mut sim);
        (sim, referee)
    }

    /// Starts a match; `None` goes on with the seed stream.
    pub fn reset(&mut self, seed: Option<u64>) {
        let episode = self.seeds.episode(seed);
        let (sim, referee) = Self::kick_off(
            &self.profile,
            &self.teams,
            &self.frames,
            self.config.duration,
            episode,
        );
        self.sim = sim;
        self.referee = referee;
        let controlled = self.config.controlled;
        let (profile, teams, frames) = (&self.profile, &self.teams, &self.frames);
        self.brains = [0, 1].map(|i| {
            if controlled.includes(TeamColor::BOTH[i]) {
                Vec::new()
            } else {
                (0..frames[i].len())
                    .map(|n| teams[i].brain(n as u8, profile))
                    .collect()
            }
        });
        self.state = self.sim.state();
        self.over = false;
    }

    pub fn config(&self) -> &SoccerConfig {
        &self.config
    }

    pub fn agents(&self) -> &[RobotId] {
        &self.agents
    }

    pub fn state(&self) -> &WorldState {
        &self.state
    }

    pub fn is_over(&self) -> bool {
        self.over
    }

    pub fn score(&self) -> [u32; 2] {
        TeamColor::BOTH.map(|c| self.referee.score(c))
    }

    /// Robots per side: (blue, yellow).
    fn sizes(&self) -> [usize; 2] {
        [self.frames[0].len(), self.frames[1].len()]
    }

    pub fn observation_len(&self) -> usize {
        4 + 7 * (self.sizes()[0] + self.sizes()[1])
    }

    pub fn action_len(&self) -> usize {
        self.config.mode.action_len()
    }

    /// Every agent's observation, one row each in agent order.
    pub fn observe(&self, out: &mut [f32]) {
        let len = self.observation_len();
        for (row, id) in out.chunks_mut(len).zip(&self.agents) {
            let n = Normaliser::new(&self.profile, self.referee.attack_sign(id.team));
            let mut o = Vec::with_capacity(len);
            n.ball(&self.state, &mut o);
            let mine = |r: &&field::RobotState| r.id == *id;
            let mates = |r: &&field::RobotState| r.id.team == id.team && r.id != *id;
            let theirs = |r: &&field::RobotState| r.id.team != id.team;
            for r in self.state.robots.iter().filter(mine) {
                n.robot(r, &mut o);
            }
            for r in self.state.robots.iter().filter(mates) {
                n.robot(r, &mut o);
            }
            for r in self.state.robots.iter().filter(theirs) {
                n.robot(r, &mut o);
            }
            o.resize(len, 0.0);
            row.copy_from_slice(&o);
        }
    }

    fn macro_command(&self, id: RobotId, row: &[f64]) -> Result<RobotCommand, EnvError> {
        let kind = row[0];
        if kind.fract() != 0.0 || !(0.0..MACRO_NAMES.len() as f64).contains(&kind) {
            return Err(EnvError::BadAction(kind, MACRO_NAMES.len()));
        }
        let Some(me) = self.state.robot(id) else {
            return Ok(RobotCommand::STOP);
        };
        let sign = self.referee.attack_sign(id.team);
        let n = Normaliser::new(&self.profile, sign);
        let point = n.point(row[1], row[2]);
        let ball = ball_estimate(&self.state, &self.profile);
        let body = bodies(&self.profile, me.frame);
        let params = BallHandlingParams::default();
        let top = self.profile.robot.top_speed;
        let field = &self.profile.field;
        let handle = |target| handle_ball(&me.pose, &ball, target, &body, top, field, &params);
        Ok(match kind as usize {
            0 => drive_to(&me.pose, point, f64::INFINITY, &self.profile),
            1 => act(
                &me.pose,
                collect(&me.pose, &ball, point, &body, field, &params),
                &self.profile,
            ),
            2 => act(&me.pose, handle(point), &self.profile),
            3 => {
                let mates: Vec<_> = self
                    .state
                    .robots
                    .iter()
                    .filter(|r| r.id.team == id.team && r.id != id)
                    .collect();
                let k = row[3];
                if k.fract() != 0.0 || !(0.0..mates.len() as f64).contains(&k) {
                    return Err(EnvError::BadAction(k, mates.len()));
                }
                act(
                    &me.pose,
                    handle(mates[k as usize].pose.position),
                    &self.profile,
                )
            }
            _ => act(&me.pose, handle(field.goal_center(sign)), &self.profile),
        })
    }

    /// Plays one camera frame with one action row per agent (agent order); gives each
    /// agent's reward and whether the match is over (time up).
    pub fn step(&mut self, actions: &[f64]) -> Result<(Vec<f64>, bool), EnvError> {
        let width = self.action_len();
        if actions.len() != width * self.agents.len() {
            return Err(EnvError::ActionLength(
                actions.len(),
                width * self.agents.len(),
            ));
        }
        continuous(actions, actions.len())?;
        if self.over {
            return Err(EnvError::EpisodeOver);
        }
        let mut commands = Vec::with_capacity(self.state.robots.len());
        for (id, row) in self.agents.iter().zip(actions.chunks(width)) {
            let command = match self.config.mode {
                ActionMode::Wheels => wheels(row[0], row[1], &self.profile),
                ActionMode::Macro => self.macro_command(*id, row)?,
            };
            commands.push((*id, command));
        }
        for color in TeamColor::BOTH {
            if self.brains[color.index()].is_empty() {
                continue;
            }
            let mut model = WorldModel::from_truth(
                &self.state,
                &self.profile,
                color,
                self.referee.attack_sign(color),
            );
            model.situation = Situation {
                our_goals: self.referee.score(color),
                their_goals: self.referee.score(color.opponent()),
                time_left: Some((self.referee.duration() - self.state.t).max(0.0)),
            };
            for (n, brain) in self.brains[color.index()].iter_mut().enumerate() {
                commands.push((RobotId::new(color, n as u8), brain.decide(&model)));
            }
        }
        for (id, command) in commands {
            if self.sim.command(id, command).is_err() {
                let _ = self.sim.command(id, RobotCommand::STOP);
            }
        }
        let before = self.score();
        self.sim.step_frame();
        self.referee.update(&mut self.sim);
        self.state = self.sim.state();
        let after = self.score();
        let rewards = self
            .agents
            .iter()
            .map(|id| {
                let (us, them) = (id.team.index(), id.team.opponent().index());
                (after[us] - before[us]) as f64 - (after[them] - before[them]) as f64
            })
            .collect();
        self.over = self.referee.is_finished(self.state.t);
        Ok((rewards, self.over))
    }
}
