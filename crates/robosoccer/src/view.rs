//! Watching matches in the web viewer (`crates/viewer`): `match --view` plays a match in
//! real time in the page, `match --drive ROBOT` hands a home robot to the keyboard (the
//! paper's visitors driving a robot), `match --record FILE` writes our match log (the
//! viewer's messages, one JSON object a line) and `view FILE` replays one of those, or an
//! SSL log file tracked by our tracker.

use crate::game::Match;
use crate::report::MatchReport;
use field::{FieldProfile, RobotCommand, RobotFrame, RobotId, TeamColor};
use sim::{MatchEvent, MatchEventKind};
use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::net::SocketAddr;
use std::path::Path;
use std::time::{Duration, Instant};
use viewer::{Control, Detections, EventView, Frame, RobotView, Scene, Timeline, Viewer};

/// The events a frame carries, for clients that join late.
const RECENT_EVENTS: usize = 8;
/// How far ahead the ball's predicted path reaches, s, and its step.
const PREDICTION: (f64, f64) = (1.5, 0.1);
/// A joystick that has not spoken for this long lets go, s.
const JOYSTICK_TIMEOUT: f64 = 0.5;
/// A session never advances more than this much match time in one go after a stall, s.
const MAX_CATCH_UP: f64 = 0.25;

#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    #[error(transparent)]
    Viewer(#[from] viewer::ViewerError),
    #[error("{path}: {reason}")]
    Read { path: String, reason: String },
    #[error("{path}: line {line}: {reason}")]
    Line {
        path: String,
        line: usize,
        reason: String,
    },
    #[error("{0}: no frames to show")]
    Empty(String),
}

/// The scene of a match.
pub fn scene_of(game: &Match, driven: Option<RobotId>) -> Scene {
    let profile = game.profile();
    Scene {
        title: format!(
            "{} vs {}",
            game.team_name(TeamColor::Blue),
            game.team_name(TeamColor::Yellow)
        ),
        field: profile.field,
        ball_radius: profile.ball.radius(),
        teams: [
            game.team_name(TeamColor::Blue).to_string(),
            game.team_name(TeamColor::Yellow).to_string(),
        ],
        duration: game.duration(),
        source: "live".into(),
        timeline: None,
        driven,
        camera_extent: (game.config().perception == crate::Perception::Camera)
            .then(|| viewer::camera::top_view_extent(&profile.field)),
    }
}

/// The last frame of a match as the page draws it: the state the referee judged (a goal
/// shows the ball in the goal), each robot's thought, the blue tracker's prediction of
/// the ball, the latest events and what vision saw.
pub fn frame_of(game: &Match, paused: bool, speed: f64, driven: Option<RobotId>) -> Frame {
    let state = game.judged_state();
    let thoughts: HashMap<RobotId, team::Thought> = game.thoughts().into_iter().collect();
    let robots = state
        .robots
        .iter()
        .map(|r| RobotView {
            driven: driven == Some(r.id),
            ..robot_view(
                r.id,
                r.pose.position,
                Some(r.pose.heading),
                r.frame,
                thoughts.get(&r.id).cloned(),
            )
        })
        .collect();
    let predicted = game
        .world_models()
        .and_then(|[blue, _]| blue.ball)
        .map(predicted_path)
        .unwrap_or_default();
    let events = game.events();
    let recent = &events[events.len().saturating_sub(RECENT_EVENTS)..];
    Frame {
        t: state.t,
        score: [
            game.referee().score(TeamColor::Blue),
            game.referee().score(TeamColor::Yellow),
        ],
        paused,
        speed,
        robots,
        ball: Some([tenth(state.ball.position.x), tenth(state.ball.position.y)]),
        predicted,
        events: recent.iter().map(event_view).collect(),
        detections: game.last_detections().map(detections_of),
        camera: game.camera_frame().map(|_| game.frames_played()),
    }
}

/// One robot as the page draws it, rounded for the wire.
fn robot_view(
    id: RobotId,
    position: field::Vec2,
    heading: Option<f64>,
    frame: RobotFrame,
    thought: Option<team::Thought>,
) -> RobotView {
    RobotView {
        team: id.team,
        id: id.number,
        x: tenth(position.x),
        y: tenth(position.y),
        heading: heading.map(thousandth),
        length: frame.length(),
        width: frame.width(),
        thought: thought
            .map(|t| t.map_points(|p| field::Vec2::new(tenth(p.x), tenth(p.y)), thousandth)),
        driven: false,
    }
}

/// Millimetres to a tenth, radians and values to a thousandth: what a drawing needs, in
/// a third of the characters.
fn tenth(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

fn thousandth(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// The scene of a team playing over SSL (`robosoccer play --view`): the team's own
/// picture of the game, so nothing to pause or seek.
pub fn scene_of_team(profile: &field::Profile, team: TeamColor, team_name: &str) -> Scene {
    let mut teams = ["opponents".to_string(), "opponents".to_string()];
    teams[team.index()] = team_name.to_string();
    Scene {
        title: format!("{team_name} as {team} (SSL)"),
        field: profile.field,
        ball_radius: profile.ball.radius(),
        teams,
        duration: profile.rules.match_duration(),
        source: "ssl".into(),
        timeline: None,
        driven: None,
        camera_extent: None,
    }
}

/// A team's world model as the page draws it: its robots (body frames `our_frames`,
/// reasoning `thoughts`, in number order), the opponents and the ball as its tracker
/// sees them, the ball's predicted path, the score as the referee gives it.
pub fn frame_of_model(
    model: &tracking::WorldModel,
    our_frames: &[RobotFrame],
    thoughts: &[Option<team::Thought>],
) -> Frame {
    let view = |r: &tracking::RobotEstimate, frame: RobotFrame, thought| {
        robot_view(r.id, r.position, r.heading, frame, thought)
    };
    let n = |r: &tracking::RobotEstimate| r.id.number as usize;
    let mut robots: Vec<RobotView> = model
        .ours
        .iter()
        .map(|r| {
            let frame = our_frames.get(n(r)).copied().unwrap_or(RobotFrame::Base);
            view(r, frame, thoughts.get(n(r)).cloned().flatten())
        })
        .collect();
    robots.extend(
        model
            .opponents
            .iter()
            .map(|r| view(r, RobotFrame::Base, None)),
    );
    let s = model.situation;
    let score = match model.team {
        TeamColor::Blue => [s.our_goals, s.their_goals],
        TeamColor::Yellow => [s.their_goals, s.our_goals],
    };
    Frame {
        t: model.t,
        score,
        paused: false,
        speed: 1.0,
        robots,
        ball: model
            .ball
            .map(|b| [tenth(b.position.x), tenth(b.position.y)]),
        predicted: model.ball.map(predicted_path).unwrap_or_default(),
        events: Vec::new(),
        detections: None,
        camera: None,
    }
}

fn predicted_path(ball: tracking::BallEstimate) -> Vec<[f64; 2]> {
    let (horizon, step) = PREDICTION;
    let n = (horizon / step).round() as usize;
    (0..=n)
        .map(|i| {
            let p = ball.predict(i as f64 * step);
            [tenth(p.x), tenth(p.y)]
        })
        .collect()
}

fn detections_of(frame: &field::DetectionFrame) -> Detections {
    Detections {
        balls: frame
            .balls
            .iter()
            .map(|b| [b.x.round(), b.y.round()])
            .collect(),
        robots: frame
            .robots
            .iter()
            .map(|r| (r.team, [r.x.round(), r.y.round()]))
            .collect(),
    }
}

/// A match event as the page lists it.
pub fn event_view(event: &MatchEvent) -> EventView {
    let (kind, text) = match &event.kind {
        MatchEventKind::Goal {
            team,
            scorer,
            own_goal,
            passes_before,
        } => {
            let by = match (scorer, own_goal) {
                (Some(n), _) => format!(" by {n}"),
                (None, true) => " (own goal)".to_string(),
                (None, false) => String::new(),
            };
            let passes = match passes_before {
                0 => String::new(),
                1 => ", after a pass".to_string(),
                n => format!(", after {n} passes"),
            };
            ("goal", format!("goal for {team}{by}{passes}"))
        }
        MatchEventKind::Pass {
            team,
            from,
            to,
            distance_mm,
            ..
        } => (
            "pass",
            format!("{team} pass {from} to {to} ({:.0} mm)", distance_mm),
        ),
        MatchEventKind::Kickoff { team } => ("kickoff", format!("kick-off {team}")),
        MatchEventKind::StuckBall { x, y } => (
            "stuck_ball",
            format!("stuck ball placed at ({x:.0}, {y:.0})"),
        ),
        MatchEventKind::BallOut { x, y } => {
            ("ball_out", format!("ball out, placed at ({x:.0}, {y:.0})"))
        }
        MatchEventKind::HalfTime => ("half_time", "half time".to_string()),
        MatchEventKind::RoleSwitch {
            team,
            robots,
            positions,
        } => (
            "role_switch",
            format!(
                "{team}: {} takes {}, {} takes {}",
                robots[0], positions[0], robots[1], positions[1]
            ),
        ),
        MatchEventKind::FormationSwitch { team, from, to } => (
            "formation_switch",
            format!("{team}: formation {from} to {to}"),
        ),
    };
    EventView {
        t: event.t,
        kind: kind.to_string(),
        text,
    }
}

/// Our match log: the scene, then a frame a line, each the message the viewer sends,
/// except that a frame carries only the events new since the frame before (a replay
/// gives each frame its recent events back) and no raw detections (those are what
/// `match --log` writes).
pub struct Recorder<W: Write> {
    out: W,
    written: Vec<EventView>,
}

impl<W: Write> Recorder<W> {
    pub fn new(mut out: W, scene: &Scene) -> std::io::Result<Recorder<W>> {
        write_message(&mut out, &viewer::ServerMessage::Scene(scene.clone()))?;
        Ok(Recorder {
            out,
            written: Vec::new(),
        })
    }

    pub fn record(&mut self, frame: &Frame) -> std::io::Result<()> {
        let new: Vec<EventView> = frame
            .events
            .iter()
            .filter(|e| !self.written.contains(e))
            .cloned()
            .collect();
        self.written.extend(new.iter().cloned());
        let keep = self.written.len().saturating_sub(4 * RECENT_EVENTS);
        self.written.drain(..keep);
        let frame = Frame {
            events: new,
            detections: None,
            ..frame.clone()
        };
        write_message(&mut self.out, &viewer::ServerMessage::Frame(frame))
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

fn write_message(out: &mut impl Write, message: &viewer::ServerMessage) -> std::io::Result<()> {
    let line = serde_json::to_string(message).map_err(std::io::Error::other)?;
    writeln!(out, "{line}")
}

/// The keyboard's hold on one robot: the page's arrow keys (held down and up) and the
/// terminal's (a key press drives for a moment, since terminals report no key release).
#[derive(Debug, Clone, Copy)]
pub struct Joystick {
    pub robot: RobotId,
    forward: f64,
    turn: f64,
    /// Wall time of the last word, s since `origin`.
    heard: f64,
    origin: Instant,
}

impl Joystick {
    pub fn new(robot: RobotId) -> Joystick {
        Joystick {
            robot,
            forward: 0.0,
            turn: 0.0,
            heard: f64::NEG_INFINITY,
            origin: Instant::now(),
        }
    }

    pub fn set(&mut self, forward: f64, turn: f64) {
        self.forward = forward.clamp(-1.0, 1.0);
        self.turn = turn.clamp(-1.0, 1.0);
        self.heard = self.origin.elapsed().as_secs_f64();
    }

    /// The command for the robot now: full stick is 80 % of top speed and 4 rad/s; a
    /// stick that has gone quiet stops the robot.
    pub fn command(&self, top_speed: f64) -> RobotCommand {
        if self.origin.elapsed().as_secs_f64() - self.heard > JOYSTICK_TIMEOUT {
            return RobotCommand::STOP;
        }
        RobotCommand::Velocity {
            v: 0.8 * top_speed * self.forward,
            omega: 4.0 * self.turn,
        }
    }
}

/// How a live session runs.
#[derive(Debug, Clone)]
pub struct LiveOptions {
    /// Serve the page here.
    pub view: Option<SocketAddr>,
    /// The home robot handed to the keyboard.
    pub drive: Option<u8>,
    /// Read arrow keys from the terminal too.
    pub terminal_keys: bool,
    /// The starting speed, match seconds per wall second.
    pub speed: f64,
}

impl Default for LiveOptions {
    fn default() -> Self {
        LiveOptions {
            view: None,
            drive: None,
            terminal_keys: false,
            speed: 1.0,
        }
    }
}

/// Plays `game` in real time (at the page's speed), serving the viewer, calling
/// `after_frame` after every frame; returns the report and the viewer, still serving
/// (none when the match was left from the keyboard: q, Esc or Ctrl-C).
pub fn live(
    mut game: Match,
    options: &LiveOptions,
    mut after_frame: impl FnMut(&Match),
    mut announce: impl FnMut(SocketAddr),
) -> Result<(MatchReport, Option<Viewer>), ViewError> {
    let driven = options.drive.map(|n| RobotId::new(TeamColor::Blue, n));
    let viewer = match options.view {
        Some(addr) => Some(Viewer::start(addr, &scene_of(&game, driven))?),
        None => None,
    };
    if let Some(v) = &viewer {
        announce(v.addr());
    }
    let mut joystick = driven.map(Joystick::new);
    let keys = match (options.terminal_keys, driven) {
        (true, Some(robot)) => terminal::Keys::start(robot),
        _ => None,
    };
    let period = game.profile().frame_period();
    let top_speed = game.profile().robot.top_speed;
    let started = Instant::now();
    let (mut paused, mut speed) = (false, options.speed);
    let mut budget = 0.0;
    let mut last = Instant::now();
    let mut publish = true;
    let mut quit = false;
    while !game.is_finished() {
        let mut steps = 0;
        for control in viewer
            .as_ref()
            .map(|v| v.take_controls())
            .unwrap_or_default()
        {
            publish = true;
            match control {
                Control::Pause => paused = true,
                Control::Play => paused = false,
                Control::Speed { speed: s } => speed = s,
                Control::Step => {
                    paused = true;
                    steps += 1;
                }
                Control::Drive { forward, turn } => {
                    if let Some(j) = &mut joystick {
                        j.set(forward, turn);
                    }
                }
                // A live match cannot go back.
                Control::Seek { .. } => {}
            }
        }
        if let (Some(keys), Some(j)) = (&keys, &mut joystick) {
            if let Some((forward, turn)) = keys.latest() {
                j.set(forward, turn);
            }
            if keys.quit() {
                quit = true;
                break;
            }
        }
        let now = Instant::now();
        if !paused {
            budget = (budget + (now - last).as_secs_f64() * speed).min(MAX_CATCH_UP);
        } else {
            budget = 0.0;
        }
        last = now;
        while (budget >= period || steps > 0) && !game.is_finished() {
            game.drive(joystick.map(|j| (j.robot, j.command(top_speed))));
            game.step_frame();
            after_frame(&game);
            if steps > 0 {
                steps -= 1;
            } else {
                budget -= period;
            }
            publish = true;
        }
        if publish {
            if let Some(v) = &viewer {
                show(v, &game, paused, speed, driven);
            }
            publish = false;
        }
        std::thread::sleep(Duration::from_millis(4));
    }
    drop(keys);
    // Whoever quit from the keyboard wants the page gone too.
    let viewer = viewer.filter(|_| !quit);
    if let Some(v) = &viewer {
        // The final whistle: time stands still.
        show(v, &game, true, speed, driven);
    }
    let report = MatchReport::new(&game, started.elapsed().as_secs_f64());
    Ok((report, viewer))
}

fn show(v: &Viewer, game: &Match, paused: bool, speed: f64, driven: Option<RobotId>) {
    let frame = frame_of(game, paused, speed, driven);
    if let (Some(number), Some(image), Some(calibration)) =
        (frame.camera, game.camera_frame(), game.camera_calibration())
    {
        let extent = viewer::camera::top_view_extent(&game.profile().field);
        v.publish_camera(number, image, calibration, extent);
    }
    v.publish(&frame);
}

/// A recorded match, ready to replay.
#[derive(Debug, Clone)]
pub struct Recording {
    pub scene: Scene,
    /// In time order.
    pub frames: Vec<Frame>,
}

/// Reads our match log (`match --record`) or an SSL log file (`match --log`, ssl-vision,
/// the game controller), whichever `path` is.
pub fn load_recording(path: &Path) -> Result<Recording, ViewError> {
    let name = path.display().to_string();
    let read_error = |reason: String| ViewError::Read {
        path: name.clone(),
        reason,
    };
    let mut file = std::io::BufReader::new(
        std::fs::File::open(path).map_err(|e| read_error(format!("cannot read: {e}")))?,
    );
    let head = file
        .fill_buf()
        .map_err(|e| read_error(format!("cannot read: {e}")))?;
    let ssl = head.starts_with(b"SSL_LOG_FILE") || head.starts_with(&[0x1f, 0x8b]);
    let mut recording = if ssl {
        let log = ssl::log::open(path).map_err(|e| read_error(e.to_string()))?;
        ssl_recording(log, &name)?
    } else {
        our_recording(file, &name)?
    };
    if recording.frames.is_empty() {
        return Err(ViewError::Empty(name));
    }
    recording.frames.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut events: Vec<EventView> = Vec::new();
    for frame in &recording.frames {
        for e in &frame.events {
            if !events.iter().any(|k| k.t == e.t && k.text == e.text) {
                events.push(e.clone());
            }
        }
    }
    events.sort_by(|a, b| a.t.total_cmp(&b.t));
    let (start, end) = (
        recording.frames[0].t,
        recording.frames[recording.frames.len() - 1].t,
    );
    recording.scene.source = "replay".into();
    recording.scene.driven = None;
    recording.scene.camera_extent = None;
    recording.scene.timeline = Some(Timeline { start, end, events });
    Ok(recording)
}

fn our_recording(file: impl BufRead, name: &str) -> Result<Recording, ViewError> {
    let mut scene = None;
    let mut frames = Vec::new();
    for (i, line) in file.lines().enumerate() {
        let line_error = |reason: String| ViewError::Line {
            path: name.to_string(),
            line: i + 1,
            reason,
        };
        let line = line.map_err(|e| line_error(e.to_string()))?;
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str::<viewer::ServerMessage>(&line) {
            Ok(viewer::ServerMessage::Scene(s)) => scene = Some(s),
            Ok(viewer::ServerMessage::Frame(f)) if scene.is_some() => frames.push(f),
            Ok(viewer::ServerMessage::Frame(_)) => {
                return Err(line_error("a frame before the scene".into()))
            }
            Err(e) => return Err(line_error(format!("not a robosoccer match log line ({e})"))),
        }
    }
    let scene = scene.ok_or_else(|| ViewError::Empty(name.to_string()))?;
    Ok(Recording { scene, frames })
}

/// An SSL log as a recording: the detections tracked by our tracker (robots, ball and the
/// EKF's predicted path), the score and team names from the referee messages, a goal
/// event wherever a score goes up.
fn ssl_recording<R: std::io::Read>(
    log: ssl::log::LogReader<R>,
    name: &str,
) -> Result<Recording, ViewError> {
    use ssl::prost::Message;
    let read_error = |reason: String| ViewError::Read {
        path: name.to_string(),
        reason,
    };
    let mut geometry: Option<ssl::proto::SslGeometryData> = None;
    let mut teams = ["blue".to_string(), "yellow".to_string()];
    // (time, blue, yellow) whenever the score changes, and the first detection's time.
    let mut scores: Vec<(f64, [u32; 2])> = Vec::new();
    let mut camera_frames: Vec<(f64, ssl::proto::SslDetectionFrame)> = Vec::new();
    let mut t0: Option<i64> = None;
    let mut camera_ids = std::collections::BTreeSet::new();
    for record in log {
        let record = record.map_err(|e| read_error(e.to_string()))?;
        let origin = *t0.get_or_insert(record.timestamp_ns);
        let t = (record.timestamp_ns - origin) as f64 / 1e9;
        match record.kind {
            ssl::log::types::VISION_2014 => {
                let Ok(packet) = ssl::proto::SslWrapperPacket::decode(&record.payload[..]) else {
                    continue;
                };
                if packet.geometry.is_some() {
                    geometry = packet.geometry;
                }
                if let Some(d) = packet.detection {
                    camera_ids.insert(d.camera_id);
                    camera_frames.push((t, d));
                }
            }
            ssl::log::types::REFBOX_2013 => {
                let Ok(referee) = ssl::proto::Referee::decode(&record.payload[..]) else {
                    continue;
                };
                teams = [referee.blue.name.clone(), referee.yellow.name.clone()];
                let score = [referee.blue.score, referee.yellow.score];
                if scores.last().map(|(_, s)| *s) != Some(score) {
                    scores.push((t, score));
                }
            }
            _ => {}
        }
    }
    let profile = geometry
        .as_ref()
        .and_then(crate::ssl_log::profile_of)
        .unwrap_or(FieldProfile::Robocup97)
        .profile();
    // The field drawn is the one the log describes, whatever profile tracks it.
    let field = geometry
        .as_ref()
        .map_or(profile.field, |g| field_of(&g.field));
    let ball_radius = geometry
        .as_ref()
        .and_then(|g| g.field.ball_radius)
        .map(f64::from);
    // ssl-vision sends a frame per camera: the tracker gets one frame of the whole field
    // per cycle of the cameras.
    let mut merger = ssl::merge::CameraMerger::new(camera_ids.len());
    let detections: Vec<field::DetectionFrame> = camera_frames
        .into_iter()
        .filter_map(|(t, d)| merger.push(d).map(|m| (t, m)))
        .map(|(t, m)| crate::track::detection_frame_of(&m, t))
        .collect();
    let frames_in = detections
        .into_iter()
        .enumerate()
        .map(|(i, f)| Ok((i + 1, Ok(f))));
    let mut tracked = Vec::new();
    crate::track::track_frames(
        frames_in,
        &profile,
        tracking::TrackerConfig {
            use_ids: true,
            ..tracking::TrackerConfig::for_profile(&profile)
        },
        0.0,
        profile.robots_per_team,
        |f| tracked.push(f.clone()),
    )
    .map_err(|e| read_error(e.to_string()))?;
    let mut goals: Vec<EventView> = Vec::new();
    for pair in scores.windows(2) {
        let ((_, before), (t, after)) = (pair[0], pair[1]);
        for (i, team) in ["blue", "yellow"].iter().enumerate() {
            if after[i] > before[i] {
                goals.push(EventView {
                    t,
                    kind: "goal".into(),
                    text: format!("goal for {team} ({} : {})", after[0], after[1]),
                });
            }
        }
    }
    let base = RobotFrame::Base;
    let frames = tracked
        .iter()
        .map(|f| {
            let score = scores
                .iter()
                .rev()
                .find(|(t, _)| *t <= f.t)
                .map_or([0, 0], |(_, s)| *s);
            let recent: Vec<EventView> = goals.iter().filter(|g| g.t <= f.t).cloned().collect();
            Frame {
                t: f.t,
                score,
                paused: false,
                speed: 1.0,
                robots: f
                    .robots
                    .iter()
                    .map(|r| {
                        let id = RobotId::new(r.team, r.id);
                        let at = field::Vec2::new(r.x, r.y);
                        robot_view(id, at, r.orientation_rad, base, None)
                    })
                    .collect(),
                ball: f.ball.as_ref().map(|b| [b.x, b.y]),
                predicted: f
                    .ball
                    .as_ref()
                    .map(|b| {
                        predicted_path(tracking::BallEstimate {
                            position: field::Vec2::new(b.x, b.y),
                            velocity: field::Vec2::new(b.vx, b.vy),
                            lambda: b.lambda,
                            time_step: profile.frame_period(),
                            covariance: [[0.0; 5]; 5],
                        })
                    })
                    .unwrap_or_default(),
                events: recent[recent.len().saturating_sub(RECENT_EVENTS)..].to_vec(),
                detections: None,
                camera: None,
            }
        })
        .collect();
    let duration = tracked.last().map_or(0.0, |f| f.t);
    Ok(Recording {
        scene: Scene {
            title: format!("{} vs {} (SSL log)", teams[0], teams[1]),
            field,
            ball_radius: ball_radius.unwrap_or(profile.ball.radius()),
            teams,
            duration,
            source: "replay".into(),
            timeline: None,
            driven: None,
            camera_extent: None,
        },
        frames,
    })
}

/// The field an SSL geometry describes.
fn field_of(f: &ssl::proto::SslGeometryFieldSize) -> field::Field {
    field::Field {
        length: f.field_length as f64,
        width: f.field_width as f64,
        goal_width: f.goal_width as f64,
        goal_depth: f.goal_depth as f64,
        boundary: field::Boundary::RunOff {
            margin: f.boundary_width as f64,
        },
        center_circle_radius: f.center_circle_radius.unwrap_or(500) as f64,
        line_width: f.line_thickness.unwrap_or(10) as f64,
        goal_area_depth: f.penalty_area_depth.unwrap_or(0) as f64,
        goal_area_width: f.penalty_area_width.unwrap_or(0) as f64,
    }
}

/// Serves `recording` until `stop` says so: plays it from `speed` on at the page's speed,
/// pauses at its end, seeks and steps as asked. `announce` hears the address.
pub fn replay(
    recording: &Recording,
    addr: SocketAddr,
    speed: f64,
    mut announce: impl FnMut(SocketAddr),
    stop: impl Fn() -> bool,
) -> Result<(), ViewError> {
    let viewer = Viewer::start(addr, &recording.scene)?;
    announce(viewer.addr());
    let frames = &recording.frames;
    let events: &[EventView] = recording
        .scene
        .timeline
        .as_ref()
        .map_or(&[], |t| &t.events[..]);
    let (start, end) = (frames[0].t, frames[frames.len() - 1].t);
    let mut cursor = start;
    let (mut paused, mut speed) = (false, speed);
    let mut last = Instant::now();
    let mut shown: Option<(usize, bool, f64)> = None;
    // The frame showing at `t`: the last one at or before it.
    let at = |t: f64| {
        frames
            .partition_point(|f| f.t <= t + 1e-9)
            .saturating_sub(1)
    };
    while !stop() {
        for control in viewer.take_controls() {
            match control {
                Control::Pause => paused = true,
                Control::Play => {
                    if cursor >= end {
                        cursor = start;
                    }
                    paused = false;
                }
                Control::Speed { speed: s } => speed = s,
                Control::Step => {
                    paused = true;
                    cursor = frames.get(at(cursor) + 1).map_or(end, |f| f.t);
                }
                Control::Seek { t } => cursor = t.clamp(start, end),
                Control::Drive { .. } => {}
            }
        }
        let now = Instant::now();
        if !paused {
            cursor += (now - last).as_secs_f64() * speed;
            if cursor >= end {
                cursor = end;
                paused = true;
            }
        }
        last = now;
        let index = at(cursor);
        if shown != Some((index, paused, speed)) {
            let t = frames[index].t;
            let upto = events.partition_point(|e| e.t <= t + 1e-9);
            let frame = Frame {
                paused,
                speed,
                events: events[upto.saturating_sub(RECENT_EVENTS)..upto].to_vec(),
                ..frames[index].clone()
            };
            viewer.publish(&frame);
            shown = Some((index, paused, speed));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}

/// Arrow keys from the terminal (crossterm, raw mode while it lasts).
mod terminal {
    use crossterm::event::{self, Event, KeyCode, KeyEventKind, KeyModifiers};
    use std::io::IsTerminal;
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};

    /// How long one key press drives, s (terminals repeat a held key).
    const PRESS: f64 = 0.3;

    pub struct Keys {
        state: Arc<Mutex<Option<(f64, f64, Instant)>>>,
        quit: Arc<AtomicBool>,
        running: Arc<AtomicBool>,
        thread: Option<std::thread::JoinHandle<()>>,
    }

    impl Keys {
        /// Reads keys when standard input is a terminal; `None` otherwise.
        pub fn start(robot: field::RobotId) -> Option<Keys> {
            if !std::io::stdin().is_terminal() {
                return None;
            }
            eprintln!(
                "you drive {} {} with the arrow keys (q leaves)",
                robot.team, robot.number
            );
            if crossterm::terminal::enable_raw_mode().is_err() {
                return None;
            }
            let state = Arc::new(Mutex::new(None));
            let quit = Arc::new(AtomicBool::new(false));
            let running = Arc::new(AtomicBool::new(true));
            let (s, q, r) = (state.clone(), quit.clone(), running.clone());
            let thread = std::thread::spawn(move || {
                while r.load(Ordering::Relaxed) {
                    if !event::poll(Duration::from_millis(50)).unwrap_or(false) {
                        continue;
                    }
                    let Ok(Event::Key(key)) = event::read() else {
                        continue;
                    };
                    if key.kind == KeyEventKind::Release {
                        continue;
                    }
                    let stick = match key.code {
                        KeyCode::Up => (1.0, 0.0),
                        KeyCode::Down => (-1.0, 0.0),
                        KeyCode::Left => (0.0, 1.0),
                        KeyCode::Right => (0.0, -1.0),
                        KeyCode::Char('c') if key.modifiers.contains(KeyModifiers::CONTROL) => {
                            q.store(true, Ordering::Relaxed);
                            continue;
                        }
                        KeyCode::Char('q') | KeyCode::Esc => {
                            q.store(true, Ordering::Relaxed);
                            continue;
                        }
                        _ => continue,
                    };
                    if let Ok(mut state) = s.lock() {
                        *state = Some((stick.0, stick.1, Instant::now()));
                    }
                }
            });
            Some(Keys {
                state,
                quit,
                running,
                thread: Some(thread),
            })
        }

        /// The stick of the last key press, while it lasts.
        pub fn latest(&self) -> Option<(f64, f64)> {
            let state = self.state.lock().ok()?;
            let (forward, turn, at) = (*state)?;
            (at.elapsed().as_secs_f64() < PRESS).then_some((forward, turn))
        }

        /// Ctrl-C, q or Esc was pressed.
        pub fn quit(&self) -> bool {
            self.quit.load(Ordering::Relaxed)
        }
    }

    impl Drop for Keys {
        fn drop(&mut self) {
            self.running.store(false, Ordering::Relaxed);
            if let Some(thread) = self.thread.take() {
                let _ = thread.join();
            }
            let _ = crossterm::terminal::disable_raw_mode();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_writes_each_event_once_and_no_detections() {
        let profile = FieldProfile::Robocup97.profile();
        let scene = Scene {
            title: "t".into(),
            field: profile.field,
            ball_radius: profile.ball.radius(),
            teams: ["a".into(), "b".into()],
            duration: 1.0,
            source: "live".into(),
            timeline: None,
            driven: None,
            camera_extent: None,
        };
        let goal = EventView {
            t: 0.5,
            kind: "goal".into(),
            text: "goal for blue".into(),
        };
        let mut recorder = Recorder::new(Vec::new(), &scene).unwrap_or_else(|e| panic!("{e}"));
        for (t, events) in [
            (0.4, vec![]),
            (0.5, vec![goal.clone()]),
            (0.6, vec![goal.clone()]),
        ] {
            let frame = Frame {
                t,
                events,
                detections: Some(Detections::default()),
                ..Frame::default()
            };
            recorder.record(&frame).unwrap_or_else(|e| panic!("{e}"));
        }
        let out = String::from_utf8(recorder.finish().unwrap_or_default()).unwrap_or_default();
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 4);
        assert!(lines[0].starts_with(r#"{"type":"scene""#));
        assert_eq!(out.matches("goal for blue").count(), 1);
        assert!(lines[2].contains("goal for blue"));
        assert!(lines.iter().all(|l| !l.contains(r#""detections":{"#)));
    }

    #[test]
    fn a_joystick_nobody_touches_stops_its_robot() {
        let mut stick = Joystick::new(RobotId::new(TeamColor::Blue, 2));
        assert_eq!(stick.command(1000.0), RobotCommand::STOP);
        stick.set(1.0, -2.0);
        assert_eq!(
            stick.command(1000.0),
            RobotCommand::Velocity {
                v: 800.0,
                omega: -4.0
            }
        );
        stick.heard -= 2.0 * JOYSTICK_TIMEOUT;
        assert_eq!(stick.command(1000.0), RobotCommand::STOP);
    }

    #[test]
    fn events_read_as_a_person_would_say_them() {
        let goal = MatchEvent {
            t: 3.0,
            kind: MatchEventKind::Goal {
                team: TeamColor::Yellow,
                scorer: Some(4),
                own_goal: false,
                passes_before: 3,
            },
        };
        let view = event_view(&goal);
        assert_eq!(view.kind, "goal");
        assert_eq!(view.text, "goal for yellow by 4, after 3 passes");
    }
}
