//! Live matches in the viewer: `match --view` plays a match in real time in the page,
//! `match --drive ROBOT` hands a home robot to the keyboard (the paper's visitors driving a
//! robot), `match --record FILE` writes our match log (the viewer's messages, one JSON
//! object a line), and a team playing elsewhere (`play --view`) shows its own world model.

use crate::{Control, Detections, EventView, Frame, RobotView, Scene, Viewer};
use engine::{Match, MatchReport};
use field::{RobotCommand, RobotFrame, RobotId, TeamColor};
use sim::{MatchEvent, MatchEventKind};
use std::collections::HashMap;
use std::io::Write;
use std::net::SocketAddr;
use std::time::{Duration, Instant};

/// The events a frame carries, for clients that join late.
pub(crate) const RECENT_EVENTS: usize = 8;
/// How far ahead the ball's predicted path reaches, s, and its step.
const PREDICTION: (f64, f64) = (1.5, 0.1);
/// A joystick that has not spoken for this long lets go, s.
const JOYSTICK_TIMEOUT: f64 = 0.5;
/// A session never advances more than this much match time in one go after a stall, s.
pub(crate) const MAX_CATCH_UP: f64 = 0.25;

#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    #[error(transparent)]
    Viewer(#[from] crate::ViewerError),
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
        camera_extent: (game.config().perception == engine::Perception::Camera)
            .then(|| crate::camera::top_view_extent(&profile.field)),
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
pub(crate) fn robot_view(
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
        wheels: None,
        sideways: None,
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

pub(crate) fn predicted_path(ball: tracking::BallEstimate) -> Vec<[f64; 2]> {
    let (horizon, step) = PREDICTION;
    let n = (horizon / step).round() as usize;
    (0..=n)
        .map(|i| {
            let p = ball.predict(i as f64 * step);
            [tenth(p.x), tenth(p.y)]
        })
        .collect()
}

/// What vision reported in `frame`, as the page draws it (rounded to the millimetre).
pub fn detections_of(frame: &field::DetectionFrame) -> Detections {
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
/// `match --log` writes) unless [`Recorder::keeping_detections`] asks for them.
pub struct Recorder<W: Write> {
    out: W,
    written: Vec<EventView>,
    keep_detections: bool,
}

impl<W: Write> Recorder<W> {
    pub fn new(mut out: W, scene: &Scene) -> std::io::Result<Recorder<W>> {
        write_message(&mut out, &crate::ServerMessage::Scene(scene.clone()))?;
        Ok(Recorder {
            out,
            written: Vec::new(),
            keep_detections: false,
        })
    }

    /// Frames keep their detections (a team playing elsewhere, whose log has no other
    /// record of what the simulator reported: `play --record`).
    pub fn keeping_detections(self) -> Recorder<W> {
        Recorder {
            keep_detections: true,
            ..self
        }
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
            detections: if self.keep_detections {
                frame.detections.clone()
            } else {
                None
            },
            ..frame.clone()
        };
        write_message(&mut self.out, &crate::ServerMessage::Frame(frame))?;
        // Each frame handed to the file: a killed match leaves a recording that reads
        // to its last frame.
        self.out.flush()
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Our match log of a match of the engine (`match --record`): its scene, then each frame
/// as the viewer draws it.
pub struct MatchLog<W: Write> {
    recorder: Recorder<W>,
    driven: Option<RobotId>,
}

impl<W: Write> MatchLog<W> {
    pub fn new(out: W, game: &Match, driven: Option<RobotId>) -> std::io::Result<MatchLog<W>> {
        Ok(MatchLog {
            recorder: Recorder::new(out, &scene_of(game, driven))?,
            driven,
        })
    }
}

impl<W: Write> engine::writers::FrameWriter for MatchLog<W> {
    fn write_frame(&mut self, game: &Match) -> std::io::Result<()> {
        self.recorder
            .record(&frame_of(game, false, 1.0, self.driven))
    }

    fn finish(self: Box<Self>) -> std::io::Result<()> {
        self.recorder.finish().map(|_| ())
    }
}

/// One message, one line, in one write (a torn write leaves at most the last line cut).
fn write_message(out: &mut impl Write, message: &crate::ServerMessage) -> std::io::Result<()> {
    let mut line = serde_json::to_string(message).map_err(std::io::Error::other)?;
    line.push('\n');
    out.write_all(line.as_bytes())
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
        let extent = crate::camera::top_view_extent(&game.profile().field);
        v.publish_camera(number, image, calibration, extent);
    }
    v.publish(&frame);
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
                    // An error means the terminal is gone (hung up, closed): nobody is
                    // left to drive, and polling it again would spin at a full core.
                    let key = match event::poll(Duration::from_millis(50)) {
                        Ok(false) => continue,
                        Ok(true) => event::read(),
                        Err(e) => Err(e),
                    };
                    let key = match key {
                        Ok(Event::Key(key)) => key,
                        Ok(_) => continue,
                        Err(_) => {
                            q.store(true, Ordering::Relaxed);
                            break;
                        }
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

        /// Ctrl-C, q or Esc was pressed, or the terminal went away.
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
    use field::FieldProfile;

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
