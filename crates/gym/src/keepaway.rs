//! Keepaway (Stone, Sutton and Kuhlmann, "Reinforcement Learning for RoboCup Soccer
//! Keepaway", Adaptive Behavior 2005) at our robots' scale: keepers try to keep the ball
//! from takers inside a square region; an episode ends when a taker touches the ball or
//! the ball leaves the region, and the reward is the time the ball was held.
//!
//! As in the benchmark, only the keeper in possession decides (a semi-Markov decision
//! process): one [`Env::step`] runs the world from one decision to the next, and its
//! reward is the simulated time that passed. The macro-actions are the benchmark's
//! *hold* and *pass to keeper k*, built on the paper's skills (section 4.1): a pass is
//! ball collection towards the teammate until the ball rolls towards it, when the passer
//! brakes and lets it go (our robots have no kicker; they push the ball), holding is
//! ball collection at walking pace away from the nearest taker. The
//! keepers not in possession play the benchmark's fixed policy: the one who can reach
//! the ball soonest (the receiver of a pass) goes to meet it, the others get open. The
//! takers are the benchmark's: the two nearest the ball go to it, any others block the
//! pass to the most open keeper.
//!
//! The observation is the benchmark's state (for 3 keepers and 2 takers its 13
//! variables), in metres and radians, with K1 the keeper in possession, the other
//! keepers sorted by their distance to K1, the takers likewise and C the region's centre:
//! `dist(Ki, C)` for every keeper, `dist(Tj, C)` for every taker, `dist(K1, Ki)` for
//! i >= 2, `dist(K1, Tj)`, `min_j dist(Ki, Tj)` for i >= 2, `min_j ang(Ki, K1, Tj)` for
//! i >= 2. Action 0 holds; action i passes to Ki+1 (the i-th nearest teammate).

use crate::env::{discrete, Env, EnvError, Seeds, Step};
use crate::frame::{act, ball_estimate, bodies, drive_to};
use field::{
    FieldProfile, Pose, Profile, RobotCommand, RobotFrame, RobotId, TeamColor, Vec2, WorldState,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use sim::{SimConfig, Simulator};
use skills::{collect, handle_ball, BallHandlingParams};
use std::f64::consts::PI;

/// The ball speed towards the receiver, as a fraction of the top speed, at which a
/// passer lets the ball go.
pub const RELEASE_SPEED: f64 = 0.85;

/// Everything that decides a keepaway task.
#[derive(Debug, Clone, PartialEq)]
pub struct KeepawayConfig {
    pub keepers: usize,
    pub takers: usize,
    /// Side of the square region, mm (centred on the field's centre).
    pub region: f64,
    pub field: FieldProfile,
    /// An episode still going after this long is cut off (truncated), seconds.
    pub max_episode_time: f64,
    /// How long one *hold* lasts before the keeper decides again, seconds (the
    /// benchmark's 100 ms simulator cycle).
    pub hold_time: f64,
    /// A pass whose ball has not left the passer after this long is given up, seconds.
    pub pass_timeout: f64,
    /// The takers' top speed as a fraction of the keepers'.
    pub taker_speed: f64,
}

impl Default for KeepawayConfig {
    fn default() -> Self {
        KeepawayConfig {
            keepers: 3,
            takers: 2,
            // About 20 robot lengths, as the benchmark's 20 m region is some 30 player
            // widths, on the SSL division B field.
            region: 2500.0,
            field: FieldProfile::SslB,
            max_episode_time: 60.0,
            hold_time: 0.1,
            pass_timeout: 1.0,
            taker_speed: 1.0,
        }
    }
}

impl KeepawayConfig {
    pub fn check(&self) -> Result<(), EnvError> {
        let bad = |m: String| Err(EnvError::Config(m));
        if !(2..=6).contains(&self.keepers) {
            return bad(format!("keepers must be 2 to 6, not {}", self.keepers));
        }
        if !(1..=6).contains(&self.takers) {
            return bad(format!("takers must be 1 to 6, not {}", self.takers));
        }
        let field = self.field.profile().field;
        let fits = field.width.min(field.length);
        if !(self.region.is_finite() && self.region >= 600.0 && self.region <= fits) {
            return bad(format!(
                "region must be 600 mm to {fits} mm on {}, not {}",
                self.field, self.region
            ));
        }
        for (name, v) in [
            ("max_episode_time", self.max_episode_time),
            ("hold_time", self.hold_time),
            ("pass_timeout", self.pass_timeout),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(format!(
                    "{name} must be a positive number of seconds, not {v}"
                ));
            }
        }
        if !(self.taker_speed > 0.0 && self.taker_speed <= 1.0) {
            return bad(format!(
                "taker_speed must be a fraction of the top speed in (0, 1], not {}",
                self.taker_speed
            ));
        }
        Ok(())
    }

    /// Numbers in one observation: `4 keepers + 2 takers - 3`.
    pub fn observation_len(&self) -> usize {
        4 * self.keepers + 2 * self.takers - 3
    }
}

/// The benchmark's fixed keeper policies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeeperPolicy {
    /// Hold or pass to any teammate, uniformly at random.
    Random,
    /// Always hold.
    AlwaysHold,
    /// The benchmark's hand-coded policy: hold while the nearest taker is farther than a
    /// fifth of the region's side, otherwise pass to the teammate with the widest open
    /// angle between it and the takers (the nearer taker breaking ties).
    HandCoded,
}

impl KeeperPolicy {
    pub const NAMES: [&'static str; 3] = ["random", "always-hold", "hand-coded"];

    pub fn parse(name: &str) -> Result<KeeperPolicy, EnvError> {
        match name {
            "random" => Ok(KeeperPolicy::Random),
            "always-hold" | "hold" => Ok(KeeperPolicy::AlwaysHold),
            "hand-coded" | "handcoded" => Ok(KeeperPolicy::HandCoded),
            _ => Err(EnvError::Config(format!(
                "unknown keeper policy '{name}' (valid: random, always-hold, hand-coded)"
            ))),
        }
    }

    /// The action for observation `obs` of `config`'s task.
    pub fn choose(self, obs: &[f32], config: &KeepawayConfig, rng: &mut ChaCha8Rng) -> usize {
        let (k, t) = (config.keepers, config.takers);
        match self {
            KeeperPolicy::Random => rng.random_range(0..k),
            KeeperPolicy::AlwaysHold => 0,
            KeeperPolicy::HandCoded => {
                let nearest_taker = obs[2 * k + t - 1];
                if nearest_taker as f64 > 0.2 * config.region / 1000.0 {
                    return 0;
                }
                let min_dist = &obs[2 * k + 2 * t - 1..3 * k + 2 * t - 2];
                let min_angle = &obs[3 * k + 2 * t - 2..4 * k + 2 * t - 3];
                (0..k - 1)
                    .max_by(|&a, &b| {
                        (min_angle[a], min_dist[a])
                            .partial_cmp(&(min_angle[b], min_dist[b]))
                            .unwrap_or(std::cmp::Ordering::Equal)
                    })
                    .map_or(0, |i| i + 1)
            }
        }
    }
}

/// What the keeper in possession is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Macro {
    Hold {
        keeper: usize,
        until: f64,
    },
    /// `released` once the passer has let the ball go.
    Pass {
        from: usize,
        to: usize,
        since: f64,
        released: bool,
    },
}

/// One keepaway task.
pub struct Keepaway {
    config: KeepawayConfig,
    profile: Profile,
    seeds: Seeds,
    rng: ChaCha8Rng,
    sim: Simulator,
    state: WorldState,
    start_t: f64,
    action: Option<Macro>,
    /// The keeper whose decision is awaited.
    deciding: Option<usize>,
    /// The last pass's receiver while the ball is on its way.
    receiver: Option<usize>,
    /// Teammates of the deciding keeper, nearest first (keeper indices).
    order: Vec<usize>,
    over: bool,
    frames: u64,
}

impl Keepaway {
    pub fn new(config: KeepawayConfig, seed: u64) -> Result<Keepaway, EnvError> {
        config.check()?;
        let profile = config.field.profile();
        let sim = Self::simulator(&config, &profile, 0);
        let mut env = Keepaway {
            state: sim.state(),
            sim,
            profile,
            seeds: Seeds::new(seed),
            rng: ChaCha8Rng::seed_from_u64(seed),
            start_t: 0.0,
            action: None,
            deciding: None,
            receiver: None,
            order: Vec::new(),
            over: true,
            frames: 0,
            config,
        };
        env.reset(Some(seed));
        Ok(env)
    }

    fn simulator(config: &KeepawayConfig, profile: &Profile, seed: u64) -> Simulator {
        let keepers = vec![RobotFrame::Base; config.keepers];
        let takers = vec![RobotFrame::Base; config.takers];
        Simulator::new(profile, [&keepers, &takers], SimConfig::default(), seed)
    }

    pub fn config(&self) -> &KeepawayConfig {
        &self.config
    }

    pub fn state(&self) -> &WorldState {
        &self.state
    }

    /// Seconds the ball has been kept this episode.
    pub fn hold_time(&self) -> f64 {
        self.state.t - self.start_t
    }

    /// Camera frames (1/30 s steps of the world) simulated since the environment was made.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    pub fn is_over(&self) -> bool {
        self.over
    }

    fn keeper_id(&self, i: usize) -> RobotId {
        RobotId::new(TeamColor::Blue, i as u8)
    }

    fn taker_id(&self, j: usize) -> RobotId {
        RobotId::new(TeamColor::Yellow, j as u8)
    }

    fn position(&self, id: RobotId) -> Vec2 {
        self.state
            .robot(id)
            .map_or(Vec2::zeros(), |r| r.pose.position)
    }

    fn pose(&self, id: RobotId) -> Pose {
        self.state
            .robot(id)
            .map_or(Pose::new(0.0, 0.0, 0.0), |r| r.pose)
    }

    fn keepers(&self) -> Vec<Vec2> {
        (0..self.config.keepers)
            .map(|i| self.position(self.keeper_id(i)))
            .collect()
    }

    fn takers(&self) -> Vec<Vec2> {
        (0..self.config.takers)
            .map(|j| self.position(self.taker_id(j)))
            .collect()
    }

    fn half(&self) -> f64 {
        self.config.region / 2.0
    }

    /// Centre to ball within which a keeper controls the ball, mm.
    fn kickable(&self) -> f64 {
        RobotFrame::Base.length() / 2.0 + self.profile.ball.radius() + 40.0
    }

    /// The keeper in possession: the one nearest the ball, when it is within reach.
    fn possessor(&self) -> Option<usize> {
        let ball = self.state.ball.position;
        let (i, d) = self
            .keepers()
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p - ball).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        (d <= self.kickable()).then_some(i)
    }

    fn place(&mut self, episode_seed: u64) {
        self.sim = Self::simulator(&self.config, &self.profile, episode_seed);
        self.rng = ChaCha8Rng::seed_from_u64(episode_seed ^ 0x6b65_6570);
        let h = self.half() - 200.0;
        let corners = [
            Vec2::new(-h, -h),
            Vec2::new(h, -h),
            Vec2::new(h, h),
            Vec2::new(-h, h),
        ];
        let jitter = |rng: &mut ChaCha8Rng, by: f64| {
            Vec2::new(rng.random_range(-by..by), rng.random_range(-by..by))
        };
        // The benchmark's start: keepers in three corners, takers in the fourth, the
        // ball with the first keeper.
        let mut k1 = corners[0];
        for i in 0..self.config.keepers {
            let at = match corners.get(i).filter(|_| i < 3) {
                Some(corner) => corner + jitter(&mut self.rng, 60.0),
                None => jitter(&mut self.rng, h),
            };
            if i == 0 {
                k1 = at;
            }
            let heading = (-at.y).atan2(-at.x);
            let _ = self
                .sim
                .place_robot(self.keeper_id(i), Pose::new(at.x, at.y, heading));
        }
        for j in 0..self.config.takers {
            let at = corners[3]
                + Vec2::new(160.0 * j as f64, -160.0 * j as f64).map(|c| c * 0.8)
                + jitter(&mut self.rng, 40.0);
            let _ = self
                .sim
                .place_robot(self.taker_id(j), Pose::new(at.x, at.y, 0.0));
        }
        // In front of K1, facing the centre, within its reach: its decision is due at once.
        let towards = (-k1).try_normalize(1e-9).unwrap_or(Vec2::new(1.0, 0.0));
        let ball =
            k1 + towards * (RobotFrame::Base.length() / 2.0 + self.profile.ball.radius() + 15.0);
        self.sim.place_ball(ball, Vec2::zeros());
        self.state = self.sim.state();
        self.start_t = self.state.t;
    }

    /// Runs the world until a keeper must decide or the episode ends.
    fn run_to_decision(&mut self) -> Step {
        let t0 = self.state.t;
        let mut step = Step::default();
        loop {
            if let Some(k) = self.decision_due() {
                self.deciding = Some(k);
                self.order = self.teammates_by_distance(k);
                break;
            }
            let ended = self.frame();
            if let Some(terminated) = ended {
                step.terminated = terminated;
                step.truncated = !terminated;
                self.over = true;
                self.deciding = None;
                break;
            }
        }
        step.reward = self.state.t - t0;
        step
    }

    /// The keeper who must decide now, if any; ends macro-actions that are done.
    fn decision_due(&mut self) -> Option<usize> {
        let t = self.state.t;
        let holder = self.possessor();
        match self.action {
            Some(Macro::Hold { keeper, until }) => {
                if t + 1e-9 < until {
                    return None;
                }
                self.action = None;
                (holder == Some(keeper)).then_some(keeper)
            }
            Some(Macro::Pass { from, since, .. }) => {
                if holder != Some(from) {
                    // The ball is on its way.
                    self.action = None;
                    return holder;
                }
                if t - since >= self.config.pass_timeout {
                    self.action = None;
                    return Some(from);
                }
                None
            }
            None => {
                if holder.is_some() {
                    self.receiver = None;
                }
                holder
            }
        }
    }

    fn teammates_by_distance(&self, k: usize) -> Vec<usize> {
        let keepers = self.keepers();
        let mut others: Vec<usize> = (0..self.config.keepers).filter(|&i| i != k).collect();
        others.sort_by(|&a, &b| {
            (keepers[a] - keepers[k])
                .norm()
                .total_cmp(&(keepers[b] - keepers[k]).norm())
        });
        others
    }

    /// One camera frame: every robot's command, physics, the ends of an episode.
    /// `Some(true)` when the episode ended by its rules, `Some(false)` when cut off.
    fn frame(&mut self) -> Option<bool> {
        self.release_pass();
        let commands = self.commands();
        for (id, command) in commands {
            let _ = self.sim.command(id, command);
        }
        self.sim.step_frame();
        self.frames += 1;
        self.state = self.sim.state();
        let taker_touched = self
            .sim
            .take_touches()
            .iter()
            .any(|touch| touch.robot.team == TeamColor::Yellow);
        let ball = self.state.ball.position;
        let outside = ball.x.abs() > self.half() || ball.y.abs() > self.half();
        if taker_touched || outside {
            return Some(true);
        }
        if self.hold_time() >= self.config.max_episode_time - 1e-9 {
            return Some(false);
        }
        None
    }

    fn commands(&self) -> Vec<(RobotId, RobotCommand)> {
        let profile = &self.profile;
        let ball = ball_estimate(&self.state, profile);
        let body = bodies(profile, RobotFrame::Base);
        let keepers = self.keepers();
        let takers = self.takers();
        let params = BallHandlingParams::default();
        let mut out = Vec::with_capacity(keepers.len() + takers.len());

        // The keeper who goes for the ball when nobody is acting on it: the receiver of
        // the last pass, else the one nearest the ball.
        let active = match self.action {
            Some(Macro::Hold { keeper, .. }) => Some(keeper),
            Some(Macro::Pass { from, .. }) => Some(from),
            None => None,
        };
        let chaser = active
            .or(self.receiver)
            .unwrap_or_else(|| nearest(&keepers, ball.position).unwrap_or(0));
        let mut taken_spots: Vec<Vec2> = Vec::new();
        for (i, &me) in keepers.iter().enumerate() {
            let id = self.keeper_id(i);
            let pose = self.pose(id);
            let command = match self.action {
                Some(Macro::Pass { from, released, .. }) if from == i && released => {
                    RobotCommand::STOP
                }
                Some(Macro::Pass { from, to, .. }) if from == i => act(
                    &pose,
                    handle_ball(
                        &pose,
                        &ball,
                        keepers[to],
                        &body,
                        profile.robot.top_speed,
                        &profile.field,
                        &params,
                    ),
                    profile,
                ),
                Some(Macro::Hold { keeper, .. }) if keeper == i => {
                    let threat =
                        nearest(&takers, ball.position).map_or(Vec2::zeros(), |j| takers[j]);
                    let away = (ball.position - threat)
                        .try_normalize(1e-9)
                        .unwrap_or(Vec2::new(1.0, 0.0));
                    let inner = self.half() * 0.7;
                    let target = (ball.position + away * 300.0).map(|c| c.clamp(-inner, inner));
                    let action = collect(&pose, &ball, target, &body, &profile.field, &params);
                    drive_to(&pose, action.point(), 250.0, profile)
                }
                _ if i == chaser => self.meet_ball(&pose, &ball, &body),
                _ => {
                    let spot = self.open_spot(me, ball.position, &keepers, &takers, &taken_spots);
                    taken_spots.push(spot);
                    drive_to(&pose, spot, f64::INFINITY, profile)
                }
            };
            out.push((id, command));
        }

        // The takers: the two nearest the ball go to it, the others block the pass to the
        // most open keeper.
        let mut by_distance: Vec<usize> = (0..takers.len()).collect();
        by_distance.sort_by(|&a, &b| {
            (takers[a] - ball.position)
                .norm()
                .total_cmp(&(takers[b] - ball.position).norm())
        });
        let holder = active.unwrap_or(chaser);
        let mut open: Vec<usize> = (0..keepers.len()).filter(|&i| i != holder).collect();
        open.sort_by(|&a, &b| {
            let gap = |i: usize| {
                takers
                    .iter()
                    .map(|t| (t - keepers[i]).norm())
                    .fold(f64::INFINITY, f64::min)
            };
            gap(b).total_cmp(&gap(a))
        });
        for (rank, &j) in by_distance.iter().enumerate() {
            let id = self.taker_id(j);
            let pose = self.pose(id);
            let target = if rank < 2 {
                let lead = ((takers[j] - ball.position).norm() / profile.robot.top_speed).min(1.0);
                ball.predict(lead)
            } else {
                let keeper = open
                    .get((rank - 2) % open.len().max(1))
                    .copied()
                    .unwrap_or(0);
                (ball.position + keepers[keeper]) / 2.0
            };
            let speed = self.config.taker_speed * profile.robot.top_speed;
            out.push((id, drive_to(&pose, target, speed, profile)));
        }
        out
    }

    /// A pass is ball collection towards the receiver (the paper's skill: our robots
    /// have no kicker and push the ball) until the ball rolls towards the receiver at
    /// [`RELEASE_SPEED`] of the top speed, ahead of the passer; from then on the passer
    /// brakes and lets it go.
    fn release_pass(&mut self) {
        let Some(Macro::Pass {
            from,
            to,
            released: false,
            ..
        }) = self.action
        else {
            return;
        };
        let ball = &self.state.ball;
        let passer = self.position(self.keeper_id(from));
        let receiver = self.position(self.keeper_id(to));
        let towards = (receiver - ball.position)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(1.0, 0.0));
        let ahead = (ball.position - passer).dot(&towards) > 0.0;
        let speed = ball.velocity.dot(&towards);
        if ahead && speed >= RELEASE_SPEED * self.profile.robot.top_speed {
            if let Some(Macro::Pass { released, .. }) = &mut self.action {
                *released = true;
            }
        }
    }

    /// The chasing keeper: stand in the ball's path when it rolls, come up to it gently
    /// when it lies still.
    fn meet_ball(
        &self,
        pose: &Pose,
        ball: &tracking::BallEstimate,
        body: &skills::Bodies,
    ) -> RobotCommand {
        let me = pose.position;
        let contact = body.robot_half_length + body.ball_radius;
        if ball.velocity.norm() > BallHandlingParams::default().still_speed {
            let (on_path, _) =
                field::geometry::closest_point_on_segment(me, ball.position, ball.stopping_point());
            return drive_to(pose, on_path, f64::INFINITY, &self.profile);
        }
        let side = (me - ball.position)
            .try_normalize(1e-9)
            .unwrap_or(Vec2::new(1.0, 0.0));
        drive_to(
            pose,
            ball.position + side * contact,
            f64::INFINITY,
            &self.profile,
        )
    }

    /// GetOpen: the point of a grid over the region whose pass lane from the ball is the
    /// most open (widest angle at the ball to any taker), away from teammates and the
    /// region's edge, and not far from where the keeper stands.
    fn open_spot(
        &self,
        me: Vec2,
        ball: Vec2,
        keepers: &[Vec2],
        takers: &[Vec2],
        taken: &[Vec2],
    ) -> Vec2 {
        let inner = self.half() * 0.75;
        let n = 5;
        let mut best = (f64::NEG_INFINITY, me);
        for a in 0..n {
            for b in 0..n {
                let c = Vec2::new(
                    -inner + 2.0 * inner * a as f64 / (n - 1) as f64,
                    -inner + 2.0 * inner * b as f64 / (n - 1) as f64,
                );
                let lane = c - ball;
                let openness = takers
                    .iter()
                    .map(|t| angle_between(lane, t - ball))
                    .fold(PI, f64::min);
                let crowded = keepers
                    .iter()
                    .chain(taken)
                    .filter(|k| {
                        (*k - me).norm() > 1.0 && (*k - c).norm() < 0.25 * self.config.region
                    })
                    .count() as f64;
                let near_ball = if lane.norm() < 0.2 * self.config.region {
                    1.0
                } else {
                    0.0
                };
                let score =
                    openness - crowded - near_ball - 0.3 * (c - me).norm() / self.config.region;
                if score > best.0 {
                    best = (score, c);
                }
            }
        }
        best.1
    }

    fn write_observation(&self, k1: usize, order: &[usize], out: &mut [f32]) {
        let m = |d: f64| (d / 1000.0) as f32;
        let keepers = self.keepers();
        let mut takers = self.takers();
        let me = keepers[k1];
        takers.sort_by(|a, b| (a - me).norm().total_cmp(&(b - me).norm()));
        let ks: Vec<Vec2> = std::iter::once(me)
            .chain(order.iter().map(|&i| keepers[i]))
            .collect();
        let mut o = Vec::with_capacity(self.config.observation_len());
        o.extend(ks.iter().map(|k| m(k.norm())));
        o.extend(takers.iter().map(|t| m(t.norm())));
        o.extend(ks[1..].iter().map(|k| m((k - me).norm())));
        o.extend(takers.iter().map(|t| m((t - me).norm())));
        o.extend(ks[1..].iter().map(|k| {
            m(takers
                .iter()
                .map(|t| (t - k).norm())
                .fold(f64::INFINITY, f64::min))
        }));
        o.extend(ks[1..].iter().map(|k| {
            takers
                .iter()
                .map(|t| angle_between(k - me, t - me))
                .fold(PI, f64::min) as f32
        }));
        out[..o.len()].copy_from_slice(&o);
    }

    /// The fixed policy's action in the current state.
    pub fn policy_action(&mut self, policy: KeeperPolicy) -> usize {
        let mut obs = vec![0.0; self.config.observation_len()];
        self.observe(&mut obs);
        policy.choose(&obs, &self.config.clone(), &mut self.rng)
    }
}

impl Env for Keepaway {
    fn observation_len(&self) -> usize {
        self.config.observation_len()
    }

    fn action_len(&self) -> usize {
        1
    }

    fn reset(&mut self, seed: Option<u64>) {
        let episode = self.seeds.episode(seed);
        self.place(episode);
        self.action = None;
        self.receiver = None;
        self.deciding = None;
        self.over = false;
        // The ball starts within K1's reach: its decision is due at once. The hold time
        // counts from the first decision, so that an episode's rewards add up to it.
        let _ = self.run_to_decision();
        self.start_t = self.state.t;
    }

    fn observe(&self, out: &mut [f32]) {
        let k1 = self
            .deciding
            .or_else(|| nearest(&self.keepers(), self.state.ball.position))
            .unwrap_or(0);
        let order = if self.deciding.is_some() {
            self.order.clone()
        } else {
            self.teammates_by_distance(k1)
        };
        self.write_observation(k1, &order, out);
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError> {
        let a = discrete(action, self.config.keepers)?;
        if self.over {
            return Err(EnvError::EpisodeOver);
        }
        let Some(k) = self.deciding.take() else {
            return Err(EnvError::EpisodeOver);
        };
        let t = self.state.t;
        self.action = Some(if a == 0 {
            Macro::Hold {
                keeper: k,
                until: t + self.config.hold_time,
            }
        } else {
            let to = self.order[a - 1];
            self.receiver = Some(to);
            Macro::Pass {
                from: k,
                to,
                since: t,
                released: false,
            }
        });
        // A decision is never due in the frame it is taken.
        if let Some(ended) = self.frame() {
            self.over = true;
            return Ok(Step {
                reward: self.state.t - t,
                terminated: ended,
                truncated: !ended,
            });
        }
        let mut step = self.run_to_decision();
        step.reward = self.state.t - t;
        Ok(step)
    }
}

fn nearest(points: &[Vec2], to: Vec2) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .min_by(|a, b| (a.1 - to).norm().total_cmp(&(b.1 - to).norm()))
        .map(|(i, _)| i)
}

/// The unsigned angle between two directions, radians in [0, pi].
fn angle_between(a: Vec2, b: Vec2) -> f64 {
    let (na, nb) = (a.norm(), b.norm());
    if na < 1e-9 || nb < 1e-9 {
        return 0.0;
    }
    (a.dot(&b) / (na * nb)).clamp(-1.0, 1.0).acos()
}

/// Hold times (seconds) of `episodes` episodes played by `policy`, episode `e` seeded
/// with `seed + e`, in parallel.
pub fn evaluate(
    config: &KeepawayConfig,
    policy: KeeperPolicy,
    episodes: u64,
    seed: u64,
) -> Result<Vec<f64>, EnvError> {
    config.check()?;
    (0..episodes)
        .into_par_iter()
        .map(|e| {
            let mut env = Keepaway::new(config.clone(), seed.wrapping_add(e))?;
            while !env.is_over() {
                let a = env.policy_action(policy);
                env.step(&[a as f64])?;
            }
            Ok(env.hold_time())
        })
        .collect()
}
