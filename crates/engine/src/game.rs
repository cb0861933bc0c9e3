//! One match, frame by frame: camera frame -> perception -> tracking -> world model ->
//! brains -> commands -> physics, with the referee watching (the paper's Figure 2).

use crate::agents::{AgentError, AgentSpec, Agents, ProcessAgents};
use crate::report::MatchReport;
use field::{
    CameraFrame, DetectionFrame, FieldProfile, Pose, Profile, RobotCommand, RobotId, TeamColor,
    WorldState,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use sim::latency::InOrderLink;
use sim::{
    perception, DetectionNoise, Latency, MatchEvent, MatchEventKind, Referee, SimConfig, Simulator,
};
use std::time::{Duration, Instant};
use team::{team_by_name, Brain, Idea, Team, TeamEvent, TeamOptions, Thought, UnknownTeam};
use tracking::dead_reckoning::{predicted_with_commands, SentCommand};
use tracking::{Association, IdentityAudit, Situation, Tracker, TrackerConfig, WorldModel};

/// What the agents perceive the world through.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Perception {
    /// The simulator's exact state.
    Truth,
    /// A noisy vision system's detections, through each team's tracker.
    Detections,
    /// Every frame rendered by the simulated camera and passed through colour vision,
    /// then through each team's tracker.
    Camera,
}

impl Perception {
    pub fn name(self) -> &'static str {
        match self {
            Perception::Truth => "truth",
            Perception::Detections => "detections",
            Perception::Camera => "camera",
        }
    }
}

/// Everything that decides a match. The same config gives the same match, bit for bit.
#[derive(Debug, Clone)]
pub struct MatchConfig {
    /// Plays blue and kicks off.
    pub home: String,
    pub away: String,
    pub seed: u64,
    /// Seconds; `None` for the profile's full match.
    pub duration: Option<f64>,
    pub field: FieldProfile,
    pub perception: Perception,
    /// Pace the match to the wall clock.
    pub realtime: bool,
    pub sim: SimConfig,
    pub noise: DetectionNoise,
    /// How the trackers match detections to robots (`detections` perception).
    pub association: Association,
    /// How each team is built (ideas switched off, agreement): home, away.
    pub teams: [TeamOptions; 2],
    /// Where the brains run: in this process, or one process per robot behind the
    /// command server.
    pub agents: Agents,
    /// Faults injected into the home team's camera feed, radio and brains (`--faults`).
    pub faults: faults::FaultSpec,
    /// The delays from a camera exposure to the world models and from the commands to
    /// the wheels, for both teams (`--latency`); `truth` perception has none.
    pub latency: Latency,
}

impl Default for MatchConfig {
    fn default() -> Self {
        MatchConfig {
            home: "chaser".into(),
            away: "chaser".into(),
            seed: 1,
            duration: None,
            field: FieldProfile::Robocup97,
            perception: Perception::Detections,
            realtime: false,
            sim: SimConfig::default(),
            noise: DetectionNoise::default(),
            association: Association::Gated,
            teams: Default::default(),
            agents: Agents::InProcess,
            faults: faults::FaultSpec::default(),
            latency: Latency::NONE,
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MatchError {
    #[error(transparent)]
    UnknownTeam(#[from] UnknownTeam),
    #[error("duration must be a positive number of seconds, not {0}")]
    BadDuration(f64),
    #[error("camera perception needs a field one 640x480 camera sees whole (robocup97, vss-3v3, vss-5v5), not {0}")]
    CameraField(FieldProfile),
    #[error("{0}")]
    Agents(String),
    #[error("--faults: {0}")]
    Faults(String),
    #[error("--latency {0}: truth perception is the exact state now; latency needs a camera feed (--perception detections or camera)")]
    TruthLatency(Latency),
}

impl From<AgentError> for MatchError {
    fn from(e: AgentError) -> MatchError {
        MatchError::Agents(e.to_string())
    }
}

/// A match in progress.
pub struct Match {
    config: MatchConfig,
    profile: Profile,
    sim: Simulator,
    referee: Referee,
    teams: [Box<dyn Team>; 2],
    brains: [Vec<Box<dyn Brain>>; 2],
    trackers: [Tracker; 2],
    perception_rng: ChaCha8Rng,
    seen_resets: u64,
    events: Vec<MatchEvent>,
    /// Commands a brain produced that the simulator refused (not finite).
    refused_commands: u64,
    /// Each team's tracker checked against the truth (`detections` perception).
    audits: [IdentityAudit; 2],
    /// The last frame's detections (`detections` perception).
    last_detections: Option<DetectionFrame>,
    /// The camera and vision of `camera` perception.
    camera: Option<(sim::Renderer, vision::Vision)>,
    /// The command server and agents, when the brains run in their own processes.
    agents: Option<ProcessAgents>,
    /// Camera frames played.
    frame: u64,
    /// Frames in which the command server's socket failed.
    server_errors: u64,
    /// The state the referee judged in the last frame (before any restart it made).
    judged: WorldState,
    /// The world models the teams decided the last frame on (blue, yellow).
    models: Option<[WorldModel; 2]>,
    /// A robot driven from outside (the joystick), and its command.
    driven: Option<(RobotId, RobotCommand)>,
    /// The faults struck on the home team (`--faults`), and how its tracker came back.
    injector: Option<faults::Injector>,
    recoveries: Vec<Recovery>,
    /// Camera frames between exposure and tracker (`--latency`).
    frames_in_flight: faults::DelayLine<DetectionFrame>,
    /// Commands (with the kick they carry) between team and wheels, and each team's radio.
    commands_in_flight: faults::DelayLine<(RobotId, RobotCommand, Option<f64>)>,
    radios: [InOrderLink; 2],
    /// Each team's commands sent lately, with when they act: its own robots are carried
    /// on through them.
    sent: [Vec<(RobotId, SentCommand)>; 2],
    /// The latency's jitter, apart from every other random stream.
    latency_rng: ChaCha8Rng,
}

/// How long after a camera fault ended the home team's tracker had found the ball and
/// every robot again (a track within [`RECOVERED_MM`] of each), and had every robot under
/// its right number again. The paper's vision sees identical robots (Section 3.2): after
/// a long enough blackout two of ours may come back swapped, until the next kick-off
/// places them where the tracker knows them to be.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Recovery {
    pub fault: String,
    pub ended_s: f64,
    /// Seconds from the end of the fault until the ball and every robot had a track
    /// (of the robot's team) on them. `None`: not within [`RECOVERY_WINDOW_S`].
    pub found_after_s: Option<f64>,
    /// Seconds until, also, each of our robots was tracked under its own number (the
    /// opponents' numbers are the tracker's own labels). `None`: not within the window.
    pub identified_after_s: Option<f64>,
}

/// Frame and step times are sums of steps: what is due within this of now has arrived.
const ARRIVAL_SLACK_S: f64 = 1e-9;

/// What a team's own decisions add to its perception: the commands it sent lately
/// (oldest first) and the drive they act through.
struct OwnCommands<'a> {
    sent: &'a [(RobotId, SentCommand)],
    robot: &'a field::RobotModel,
}

/// One team's world model from the frames that reached its tracker now (oldest first):
/// predicted on to `acts_at`, when its commands will act, by a team that predicts (the
/// EKF's propagate step for the ball, paper Section 3.3, and its own robots carried on
/// through the commands it sent since the frame's exposure); as of its newest frame by
/// one without prediction. Without latency the model is the newest frame's.
fn perceive(
    tracker: &mut Tracker,
    frames: &[DetectionFrame],
    acts_at: f64,
    predicts: bool,
    attack_sign: f64,
    own: OwnCommands<'_>,
) -> WorldModel {
    let mut newest = None;
    for frame in frames {
        newest = Some(tracker.update(frame, attack_sign));
    }
    let ahead = acts_at > tracker.time();
    match newest {
        Some(model) if !(predicts && ahead) => model,
        _ if predicts && ahead => {
            predicted_with_commands(tracker, acts_at, attack_sign, own.sent, own.robot)
        }
        _ => tracker.current(attack_sign),
    }
}

/// A track this close to the truth has found its object again.
pub const RECOVERED_MM: f64 = 100.0;
/// How long a recovery is waited for.
pub const RECOVERY_WINDOW_S: f64 = 10.0;

impl Match {
    pub fn new(config: MatchConfig) -> Result<Match, MatchError> {
        let profile = config.field.profile();
        let duration = config.duration.unwrap_or(profile.rules.match_duration());
        if !(duration.is_finite() && duration > 0.0) {
            return Err(MatchError::BadDuration(duration));
        }
        if config.perception == Perception::Camera && config.field.profile().camera.is_none() {
            return Err(MatchError::CameraField(config.field));
        }
        if config.perception == Perception::Truth && !config.latency.is_none() {
            return Err(MatchError::TruthLatency(config.latency));
        }
        if config.perception == Perception::Truth && config.faults.strikes_vision() {
            return Err(MatchError::Faults(
                "camera faults need a camera feed (--perception detections or camera), not truth"
                    .into(),
            ));
        }
        let teams = [
            team_by_name(&config.home, &config.teams[0])?,
            team_by_name(&config.away, &config.teams[1])?,
        ];
        let frames = [teams[0].frames(&profile), teams[1].frames(&profile)];
        if let Some(robot) = config
            .faults
            .robots()
            .find(|&n| n as usize >= frames[0].len())
        {
            return Err(MatchError::Faults(format!(
                "robot {robot} is not in the home team (robots 0 to {})",
                frames[0].len().saturating_sub(1)
            )));
        }
        // Independent streams for physics and perception, both from the one seed.
        let sim = Simulator::new(&profile, [&frames[0], &frames[1]], config.sim, config.seed);
        let perception_rng = ChaCha8Rng::seed_from_u64(config.seed ^ 0x5eed_0fc0_ffee);
        let kickoff = |t: &dyn Team| {
            [
                t.kickoff_positions(&profile, false),
                t.kickoff_positions(&profile, true),
            ]
        };
        let referee = Referee::new(
            &profile,
            duration,
            [kickoff(&*teams[0]), kickoff(&*teams[1])],
        );
        let brains = [0, 1].map(|i| {
            (0..frames[i].len())
                .map(|n| teams[i].brain(n as u8, &profile))
                .collect::<Vec<_>>()
        });
        let tracker_config = TrackerConfig {
            association: config.association,
            ..TrackerConfig::for_profile(&profile)
        };
        let trackers = TeamColor::BOTH.map(|c| Tracker::new(c, &profile, tracker_config));
        let latency_seed = config.seed ^ 0x1a7e_0c10_0b5e;
        let mut game = Match {
            judged: sim.state(),
            config,
            profile,
            sim,
            referee,
            teams,
            brains,
            trackers,
            perception_rng,
            seen_resets: 0,
            events: Vec::new(),
            refused_commands: 0,
            audits: Default::default(),
            last_detections: None,
            camera: None,
            agents: None,
            frame: 0,
            server_errors: 0,
            models: None,
            driven: None,
            injector: None,
            recoveries: Vec::new(),
            frames_in_flight: faults::DelayLine::new(),
            commands_in_flight: faults::DelayLine::new(),
            radios: Default::default(),
            sent: Default::default(),
            latency_rng: ChaCha8Rng::seed_from_u64(latency_seed),
        };
        if !game.config.faults.is_empty() {
            let spec = game.config.faults.clone();
            game.recoveries = spec
                .faults
                .iter()
                .filter(|f| f.strikes_vision())
                .filter_map(|f| {
                    f.ends().map(|ended_s| Recovery {
                        fault: f.to_string(),
                        ended_s,
                        found_after_s: None,
                        identified_after_s: None,
                    })
                })
                .collect();
            game.injector = Some(faults::Injector::new(spec, game.config.seed));
        }
        if game.config.agents != Agents::InProcess {
            let mut specs = Vec::new();
            for color in TeamColor::BOTH {
                let i = color.index();
                let name = if i == 0 {
                    &game.config.home
                } else {
                    &game.config.away
                };
                for n in 0..frames[i].len() {
                    specs.push(AgentSpec {
                        robot: RobotId::new(color, n as u8),
                        team_name: name.clone(),
                        field: game.config.field,
                        options: game.config.teams[i].clone(),
                    });
                }
            }
            game.agents = Some(ProcessAgents::start(
                &game.config.agents,
                specs,
                game.profile.robot,
                game.config.seed,
            )?);
        }
        if game.config.perception == Perception::Camera {
            let vision_config = vision::VisionConfig::for_profile(&game.profile)
                .ok_or(MatchError::CameraField(game.config.field))?;
            let renderer = sim::Renderer::new(
                &game.profile,
                vision_config.camera,
                sim::CameraNoise::default(),
                game.config.seed ^ 0x00ca_3e7a,
            );
            game.camera = Some((renderer, vision::Vision::new(vision_config)));
        }
        let events = game.referee.start(&mut game.sim);
        game.events.extend(events);
        game.judged = game.sim.state();
        Ok(game)
    }

    pub fn config(&self) -> &MatchConfig {
        &self.config
    }

    pub fn profile(&self) -> &Profile {
        &self.profile
    }

    pub fn time(&self) -> f64 {
        self.sim.time()
    }

    pub fn duration(&self) -> f64 {
        self.referee.duration()
    }

    pub fn is_finished(&self) -> bool {
        self.referee.is_finished(self.sim.time())
    }

    pub fn referee(&self) -> &Referee {
        &self.referee
    }

    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    pub fn events(&self) -> &[MatchEvent] {
        &self.events
    }

    pub fn team_name(&self, color: TeamColor) -> &'static str {
        self.teams[color.index()].name()
    }

    /// Plays one camera frame: perceive, decide, act, simulate, referee.
    pub fn step_frame(&mut self) {
        let state = self.sim.state();
        if self.referee.resets() != self.seen_resets {
            // The referee placed robots and ball: the trackers know the start positions.
            self.seen_resets = self.referee.resets();
            let poses: Vec<(RobotId, Pose)> = state.robots.iter().map(|r| (r.id, r.pose)).collect();
            for tracker in &mut self.trackers {
                tracker.reset(state.t, &poses, Some(state.ball.position));
            }
            if let Some(injector) = &mut self.injector {
                injector.restart();
            }
            // Frames exposed before the restart show robots where they no longer are.
            self.frames_in_flight = faults::DelayLine::new();
        }
        let models: [WorldModel; 2] = match self.config.perception {
            Perception::Truth => TeamColor::BOTH.map(|c| {
                WorldModel::from_truth(&state, &self.profile, c, self.referee.attack_sign(c))
            }),
            Perception::Detections | Perception::Camera => {
                let frame = match &mut self.camera {
                    Some((renderer, vision)) => {
                        let (image, _, _) = renderer.render_frame(&state);
                        // The renderer makes frames of the configured size.
                        vision
                            .process(image)
                            .map(|seen| seen.detection_frame(state.t))
                            .unwrap_or_else(|_| DetectionFrame {
                                t: state.t,
                                ..Default::default()
                            })
                    }
                    // The paper's vision reads no robot numbers: the trackers must tell
                    // the robots apart themselves.
                    None => perception::detect(
                        &state,
                        &self.profile.field,
                        &self.config.noise,
                        &mut self.perception_rng,
                    )
                    .without_ids(),
                };
                let signs = TeamColor::BOTH.map(|c| self.referee.attack_sign(c));
                let arrived = self.frames_arrived(&frame);
                // The home team's feed goes through the faults: a frame lost or still on
                // its way leaves the team deciding on its tracker's prediction.
                let home_frames: Vec<DetectionFrame> = match &mut self.injector {
                    None => arrived.clone(),
                    Some(injector) => arrived
                        .iter()
                        .filter_map(|f| injector.perceive(f.clone()))
                        .collect(),
                };
                // Each team decides for the moment its commands will reach the wheels.
                let acts_at = state.t
                    + self.decision_wait()
                    + self.config.latency.command
                    + self.config.latency.jitter / 2.0;
                let predicts = TeamColor::BOTH
                    .map(|c| self.config.teams[c.index()].without.uses(Idea::Prediction));
                let [blue, yellow] = &mut self.trackers;
                let own = |i: usize| OwnCommands {
                    sent: &self.sent[i],
                    robot: &self.profile.robot,
                };
                let models = [
                    perceive(blue, &home_frames, acts_at, predicts[0], signs[0], own(0)),
                    perceive(yellow, &arrived, acts_at, predicts[1], signs[1], own(1)),
                ];
                for (audit, model) in self.audits.iter_mut().zip(&models) {
                    audit.observe(model, &state);
                }
                self.last_detections = Some(frame);
                models
            }
        };
        let mut models = models;
        for color in TeamColor::BOTH {
            models[color.index()].situation = Situation {
                our_goals: self.referee.score(color),
                their_goals: self.referee.score(color.opponent()),
                time_left: Some((self.referee.duration() - state.t).max(0.0)),
            };
        }
        self.frame += 1;
        self.strike_brains(state.t);
        let mut decided: Vec<(RobotId, RobotCommand)> = Vec::with_capacity(state.robots.len());
        let mut team_events: Vec<(TeamColor, TeamEvent)> = Vec::new();
        // Kicks asked for by brains in this process (robots without a kicker never ask);
        // brains in agent processes send motion commands only.
        let mut kicks: Vec<(RobotId, f64)> = Vec::new();
        match &mut self.agents {
            None => {
                for color in TeamColor::BOTH {
                    let model = &models[color.index()];
                    for (number, brain) in self.brains[color.index()].iter_mut().enumerate() {
                        let id = RobotId::new(color, number as u8);
                        decided.push((id, brain.decide(model)));
                        kicks.extend(brain.kick(model).map(|speed| (id, speed)));
                        team_events.extend(brain.take_events().into_iter().map(|e| (color, e)));
                    }
                }
            }
            Some(agents) => {
                let period = self.profile.frame_period();
                let payload =
                    |c: TeamColor| serde_json::to_vec(&models[c.index()]).unwrap_or_default();
                match agents.server.exchange(self.frame, state.t, period, payload) {
                    Ok(exchange) => {
                        decided = exchange.commands.clone();
                        team_events.extend(
                            ProcessAgents::decode_events(&exchange.events)
                                .into_iter()
                                .map(|(robot, e)| (robot.team, e)),
                        );
                    }
                    // The socket failed: the robots hold their commands until they time out.
                    Err(_) => self.server_errors += 1,
                }
            }
        }
        for (color, event) in team_events {
            self.team_event(color, event, state.t);
        }
        if let Some((robot, command)) = self.driven {
            // The joystick replaces the brain's command; the brain still thinks.
            for (id, c) in &mut decided {
                if *id == robot {
                    *c = command;
                }
            }
        }
        if let Some(injector) = &mut self.injector {
            // The home team's radio: lost commands and dead robots; a robot that hears
            // nothing holds its last command until its command timeout stops it.
            let (mut home, away): (Vec<_>, Vec<_>) = decided
                .into_iter()
                .partition(|(id, _)| id.team == TeamColor::Blue);
            injector.deliver(state.t, &mut home);
            decided = home;
            decided.extend(away);
        }
        self.watch_recovery(&models[0], &state);
        self.models = Some(models);
        self.send_commands(state.t, decided, &kicks);
        for _ in 0..self.sim.steps_per_frame() {
            self.deliver_commands();
            self.sim.step();
        }
        self.judged = self.sim.state();
        let events = self.referee.update(&mut self.sim);
        self.events.extend(events);
    }

    /// The frames whose detections reach the trackers now: this frame at once without
    /// latency; otherwise those exposed long enough ago, oldest first.
    fn frames_arrived(&mut self, frame: &DetectionFrame) -> Vec<DetectionFrame> {
        let (frames, _) = self
            .config
            .latency
            .split_vision(self.profile.frame_period());
        if frames == 0 {
            return vec![frame.clone()];
        }
        let due = frame.t + frames as f64 * self.profile.frame_period();
        self.frames_in_flight.push(due, frame.clone());
        // Frame times are sums of physics steps: a frame due exactly now has arrived.
        self.frames_in_flight.arrived(frame.t + ARRIVAL_SLACK_S)
    }

    /// Puts this frame's commands on each team's radio; a kick travels with its robot's
    /// command (none for a command the radio lost).
    fn send_commands(
        &mut self,
        now: f64,
        decided: Vec<(RobotId, RobotCommand)>,
        kicks: &[(RobotId, f64)],
    ) {
        let latency = self.config.latency;
        let delay = self.decision_wait() + latency.command;
        let mut due = [now; 2];
        if delay != 0.0 || latency.jitter != 0.0 {
            for color in TeamColor::BOTH {
                let draw = self.latency_rng.random::<f64>();
                due[color.index()] =
                    self.radios[color.index()].due(now, delay, latency.jitter, draw);
            }
        }
        let latency_free = latency.is_none();
        // What a team must remember to carry its robots on from its newest frame: the
        // commands that may still act after that frame's exposure.
        let memory = latency.vision + latency.command + latency.jitter + 0.2;
        for sent in &mut self.sent {
            sent.retain(|(_, s)| s.acts_at >= now - memory);
        }
        for (id, command) in decided {
            let kick = kicks
                .iter()
                .find(|(robot, _)| *robot == id)
                .map(|(_, s)| *s);
            let acts_at = due[id.team.index()];
            self.commands_in_flight.push(acts_at, (id, command, kick));
            if !latency_free {
                self.sent[id.team.index()].push((id, SentCommand { acts_at, command }));
            }
        }
    }

    /// The part of the vision delay short of a whole frame: the teams decide this much
    /// after the frame tick, so their commands leave that much later.
    fn decision_wait(&self) -> f64 {
        self.config
            .latency
            .split_vision(self.profile.frame_period())
            .1
    }

    /// Hands the robots the commands (and kicks) that have reached them by now.
    fn deliver_commands(&mut self) {
        let now = self.sim.time() + ARRIVAL_SLACK_S;
        for (id, command, kick) in self.commands_in_flight.arrived(now) {
            if let Some(speed) = kick {
                self.sim.kick(id, speed);
            }
            if self.sim.command(id, command).is_err() {
                self.refused_commands += 1;
                let _ = self.sim.command(id, RobotCommand::STOP);
            }
        }
    }

    /// Camera frames played so far.
    pub fn frames_played(&self) -> u64 {
        self.frame
    }

    /// The state the referee judged in the last frame: where a goal was scored, before
    /// the kick-off reset that followed it.
    pub fn judged_state(&self) -> &WorldState {
        &self.judged
    }

    /// The world models the teams decided the last frame on (blue, yellow).
    pub fn world_models(&self) -> Option<&[WorldModel; 2]> {
        self.models.as_ref()
    }

    /// The last frame of the simulated camera (`camera` perception).
    pub fn camera_frame(&self) -> Option<&CameraFrame> {
        self.camera.as_ref().and_then(|(r, _)| r.last_frame())
    }

    /// The camera's calibration (`camera` perception).
    pub fn camera_calibration(&self) -> Option<&field::Calibration> {
        self.camera.as_ref().map(|(r, _)| r.calibration())
    }

    /// What each in-process brain made of the last frame (brains in agent processes do
    /// not say).
    pub fn thoughts(&self) -> Vec<(RobotId, Thought)> {
        let mut out = Vec::new();
        for color in TeamColor::BOTH {
            for (n, brain) in self.brains[color.index()].iter().enumerate() {
                if let Some(t) = brain.thought() {
                    out.push((RobotId::new(color, n as u8), t));
                }
            }
        }
        out
    }

    /// Hands `robot` to an outside driver: from the next frame on it gets `command`
    /// instead of its brain's (`None` gives it back).
    pub fn drive(&mut self, robot: Option<(RobotId, RobotCommand)>) {
        self.driven = robot;
    }

    /// Crashes the home brains whose time has come and starts them again, memory lost:
    /// a fresh brain in this process, or the agent process killed and spawned again.
    fn strike_brains(&mut self, t: f64) {
        let Some(injector) = &mut self.injector else {
            return;
        };
        for number in injector.crashes_due(t) {
            let robot = RobotId::new(TeamColor::Blue, number);
            match &mut self.agents {
                None => {
                    if let Some(brain) = self.brains[0].get_mut(number as usize) {
                        *brain = self.teams[0].brain(number, &self.profile);
                    }
                }
                Some(agents) => {
                    agents.kill(robot);
                    // A brain that cannot start again stays dead: its robot times out.
                    if agents.spawn(robot).is_err() {
                        self.server_errors += 1;
                    }
                }
            }
        }
    }

    /// Notes when the home tracker, after a camera fault ended, has found the ball and
    /// every robot again, and when every robot is under its right number again.
    fn watch_recovery(&mut self, model: &WorldModel, state: &WorldState) {
        let t = state.t;
        let watching = |r: &Recovery| {
            r.identified_after_s.is_none() && t >= r.ended_s && t <= r.ended_s + RECOVERY_WINDOW_S
        };
        if !self.recoveries.iter().any(watching) {
            return;
        }
        let near = |a: field::Vec2, b: field::Vec2| (a - b).norm() <= RECOVERED_MM;
        let tracks = || model.ours.iter().chain(&model.opponents);
        let ball = model
            .ball
            .as_ref()
            .is_some_and(|b| near(b.position, state.ball.position));
        let found = ball
            && state.robots.iter().all(|truth| {
                tracks()
                    .any(|r| r.id.team == truth.id.team && near(r.position, truth.pose.position))
            });
        let identified = found
            && state
                .robots
                .iter()
                .filter(|truth| truth.id.team == model.team)
                .all(|truth| {
                    model
                        .ours
                        .iter()
                        .any(|r| r.id == truth.id && near(r.position, truth.pose.position))
                });
        for r in self.recoveries.iter_mut().filter(|r| watching(r)) {
            if found && r.found_after_s.is_none() {
                r.found_after_s = Some(t - r.ended_s);
            }
            if identified {
                r.identified_after_s = Some(t - r.ended_s);
            }
        }
    }

    /// What the faults injected (`None` without `--faults`).
    pub fn fault_counts(&self) -> Option<faults::FaultCounts> {
        self.injector.as_ref().map(|i| i.counts())
    }

    /// How the home tracker came back after each camera fault that ends.
    pub fn recoveries(&self) -> &[Recovery] {
        &self.recoveries
    }

    /// Records a team decision as a match event; a formation change also changes the
    /// team's kick-off spots.
    fn team_event(&mut self, color: TeamColor, event: TeamEvent, t: f64) {
        let kind = match event {
            TeamEvent::RoleSwitch { robots, positions } => MatchEventKind::RoleSwitch {
                team: color,
                robots,
                positions,
            },
            TeamEvent::FormationSwitch { from, to } => {
                let team = &self.teams[color.index()];
                let spots = [false, true]
                    .map(|kicking| team.formation_kickoff(&self.profile, &to, kicking));
                if let [Some(receiving), Some(kicking)] = spots {
                    self.referee.set_kickoff(color, [receiving, kicking]);
                }
                MatchEventKind::FormationSwitch {
                    team: color,
                    from,
                    to,
                }
            }
        };
        self.events.push(MatchEvent { t, kind });
    }

    /// The command server and agent processes (`--agents process` or `external`).
    pub fn agents(&self) -> Option<&ProcessAgents> {
        self.agents.as_ref()
    }

    pub fn agents_mut(&mut self) -> Option<&mut ProcessAgents> {
        self.agents.as_mut()
    }

    /// The detections the trackers saw in the last frame (`detections` perception).
    pub fn last_detections(&self) -> Option<&DetectionFrame> {
        self.last_detections.as_ref()
    }

    /// Plays to the end, calling `after_frame` after every frame.
    pub fn run(mut self, mut after_frame: impl FnMut(&Match)) -> MatchReport {
        let started = Instant::now();
        while !self.is_finished() {
            self.step_frame();
            after_frame(&self);
            if self.config.realtime {
                let ahead = self.sim.time() - started.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(Duration::from_secs_f64(ahead));
                }
            }
        }
        MatchReport::new(&self, started.elapsed().as_secs_f64())
    }

    /// How each team's tracker kept identities (blue, yellow); all zero in `truth`.
    pub fn audits(&self) -> &[IdentityAudit; 2] {
        &self.audits
    }

    pub fn refused_commands(&self) -> u64 {
        self.refused_commands
    }
}
