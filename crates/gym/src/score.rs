//! Scoring against our goalkeeper: one attacker driven by its two wheel speeds against
//! the CMUnited goalkeeper (paper section 4.2, Figure 8) in front of the goal at +x.
//!
//! Each step is one camera frame (1/30 s). The action is the attacker's left and right
//! wheel speeds as fractions of the top speed, in [-1, 1]. The episode ends with a goal
//! (reward 1) or when the ball is back in the attacker's own half (the keeper cleared
//! it); it is cut off after `max_episode_time`. Every step also rewards the ball's
//! progress towards the goal's centre, as a fraction of the field's length, so that a
//! learner finds the goal at all.
//!
//! The observation is 18 numbers normalised as rSoccer's are (positions by the field's
//! half sizes, speeds by the top speeds, clipped to +-1.2): the ball's x, y, vx, vy;
//! the attacker's x, y, sin and cos of its heading, vx, vy, angular velocity; the same
//! seven for the goalkeeper.

use crate::env::{continuous, Env, EnvError, Seeds, Step};
use crate::frame::{wheels, Normaliser};
use field::{FieldProfile, Pose, Profile, RobotFrame, RobotId, TeamColor, Vec2, WorldState};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::{SimConfig, Simulator};
use team::{team_by_name, Brain, Team, TeamOptions};
use tracking::WorldModel;

#[derive(Debug, Clone, PartialEq)]
pub struct ScoreConfig {
    pub field: FieldProfile,
    /// Seconds.
    pub max_episode_time: f64,
}

impl Default for ScoreConfig {
    fn default() -> Self {
        ScoreConfig {
            field: FieldProfile::Robocup97,
            max_episode_time: 15.0,
        }
    }
}

pub const OBSERVATION_LEN: usize = 18;

const ATTACKER: RobotId = RobotId {
    team: TeamColor::Blue,
    number: 0,
};
const KEEPER: RobotId = RobotId {
    team: TeamColor::Yellow,
    number: 0,
};

pub struct Score {
    config: ScoreConfig,
    profile: Profile,
    seeds: Seeds,
    sim: Simulator,
    /// The goalkeeper's team, built once (reading its locker-room agreement is the
    /// slow part); each episode gets a fresh brain from it.
    team: Box<dyn Team>,
    keeper: Box<dyn Brain>,
    keeper_frame: RobotFrame,
    state: WorldState,
    start_t: f64,
    over: bool,
    frames: u64,
}

impl Score {
    pub fn new(config: ScoreConfig, seed: u64) -> Result<Score, EnvError> {
        if !(config.max_episode_time.is_finite() && config.max_episode_time > 0.0) {
            return Err(EnvError::Config(format!(
                "max_episode_time must be a positive number of seconds, not {}",
                config.max_episode_time
            )));
        }
        let profile = config.field.profile();
        let team = team_by_name("cmunited", &TeamOptions::default())
            .map_err(|e| EnvError::Config(e.to_string()))?;
        let keeper_frame = team
            .frames(&profile)
            .first()
            .copied()
            .unwrap_or(RobotFrame::Base);
        let sim = Self::simulator(&profile, keeper_frame, 0);
        let mut env = Score {
            state: sim.state(),
            sim,
            keeper: team.brain(0, &profile),
            team,
            keeper_frame,
            profile,
            seeds: Seeds::new(seed),
            start_t: 0.0,
            over: true,
            frames: 0,
            config,
        };
        env.reset(Some(seed));
        Ok(env)
    }

    fn simulator(profile: &Profile, keeper: RobotFrame, seed: u64) -> Simulator {
        Simulator::new(
            profile,
            [&[RobotFrame::Base], &[keeper]],
            SimConfig::default(),
            seed,
        )
    }

    pub fn state(&self) -> &WorldState {
        &self.state
    }

    pub fn frames(&self) -> u64 {
        self.frames
    }

    fn goal_distance(&self) -> f64 {
        (self.state.ball.position - self.profile.field.goal_center(1.0)).norm()
    }
}

impl Env for Score {
    fn observation_len(&self) -> usize {
        OBSERVATION_LEN
    }

    fn action_len(&self) -> usize {
        2
    }

    fn reset(&mut self, seed: Option<u64>) {
        let episode = self.seeds.episode(seed);
        let mut rng = ChaCha8Rng::seed_from_u64(episode);
        self.sim = Self::simulator(&self.profile, self.keeper_frame, episode);
        self.keeper = self.team.brain(0, &self.profile);
        let f = self.profile.field;
        let (hl, hw) = (f.half_length(), f.half_width());
        let ball = Vec2::new(
            rng.random_range(0.1 * hl..0.6 * hl),
            rng.random_range(-0.7 * hw..0.7 * hw),
        );
        // Behind the ball (never an empty range: the ball is at least 0.1 hl up field).
        let attacker = Vec2::new(
            rng.random_range(-0.2 * hl..ball.x - 150.0),
            rng.random_range(-0.8 * hw..0.8 * hw),
        );
        let heading = rng.random_range(-std::f64::consts::PI..std::f64::consts::PI);
        let _ = self
            .sim
            .place_robot(ATTACKER, Pose::new(attacker.x, attacker.y, heading));
        let _ = self.sim.place_robot(
            KEEPER,
            Pose::new(hl - 70.0, 0.0, std::f64::consts::FRAC_PI_2),
        );
        self.sim.place_ball(ball, Vec2::zeros());
        self.state = self.sim.state();
        self.start_t = self.state.t;
        self.over = false;
    }

    fn observe(&self, out: &mut [f32]) {
        let n = Normaliser::new(&self.profile, 1.0);
        let mut o = Vec::with_capacity(OBSERVATION_LEN);
        n.ball(&self.state, &mut o);
        for id in [ATTACKER, KEEPER] {
            if let Some(r) = self.state.robot(id) {
                n.robot(r, &mut o);
            }
        }
        o.resize(OBSERVATION_LEN, 0.0);
        out[..OBSERVATION_LEN].copy_from_slice(&o);
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let a = continuous(action, 2)?;
        if self.over {
            return Err(EnvError::EpisodeOver);
        }
        let before = self.goal_distance();
        // The keeper defends the goal at +x: it attacks -x.
        let model = WorldModel::from_truth(&self.state, &self.profile, TeamColor::Yellow, -1.0);
        let keeper = self.keeper.decide(&model);
        let _ = self.sim.command(KEEPER, keeper);
        let _ = self
            .sim
            .command(ATTACKER, wheels(a[0], a[1], &self.profile));
        self.sim.step_frame();
        self.frames += 1;
        self.state = self.sim.state();
        let f = self.profile.field;
        let ball = self.state.ball.position;
        let goal = ball.x > f.half_length() + self.profile.ball.radius()
            && ball.y.abs() < f.goal_width / 2.0;
        let cleared = ball.x < 0.0;
        let mut step = Step {
            reward: (before - self.goal_distance()) / f.length,
            terminated: goal || cleared,
            truncated: false,
        };
        if goal {
            step.reward += 1.0;
        }
        if !step.terminated && self.state.t - self.start_t >= self.config.max_episode_time - 1e-9 {
            step.truncated = true;
        }
        self.over = step.terminated || step.truncated;
        Ok(step)
    }
}
