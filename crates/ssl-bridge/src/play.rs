//! A team as an SSL client (`robosoccer play`): vision from an `SSL_WrapperPacket` stream,
//! the referee from the game controller's stream, one brain per robot, and commands to a
//! simulator as the simulation protocol's local velocity (forward, left, angular: `left` is
//! 0 for a differential drive, which obeys its non-holonomic constraint, and the omni
//! robots' sideways part otherwise) or as grSim packets. With `record` it writes the
//! game as our match log ([`viewer::game_log`]).

use field::{DetectionFrame, FieldProfile, RobotCommand, TeamColor};
use serde::Serialize;
use sim::Latency;
use ssl::prost::Message;
use ssl::proto;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use team::{team_by_name, Brain, Idea, TeamOptions};
use tracking::dead_reckoning::{predicted_with_commands, SentCommand, SENT_MEMORY_S};
use tracking::recorded::start_positions;
use tracking::{PlayObserver, PlayStats, Restart, Situation, Tracker, TrackerConfig};
use viewer::game_log::{GameLog, RecordedFrame};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimulatorKind {
    /// The SSL simulation protocol (RobotControl on the team's control port).
    SslSim,
    /// grSim's own packets (grSim_Packet on 20011).
    Grsim,
}

#[derive(Debug, Clone)]
pub struct PlayConfig {
    pub team: TeamColor,
    pub team_name: String,
    pub options: TeamOptions,
    pub vision: SocketAddr,
    pub referee: Option<SocketAddr>,
    pub commands: SocketAddr,
    pub simulator: SimulatorKind,
    /// The field until the vision's geometry says otherwise.
    pub field: FieldProfile,
    /// Stop after this many seconds of vision time (tests); play on when `None`.
    pub duration: Option<f64>,
    /// Stop when no vision came for this long.
    pub vision_timeout: Duration,
    /// The network interface for multicast (any when `None`).
    pub interface: Option<std::net::Ipv4Addr>,
    /// Serve the web viewer here: the team's own picture of the game.
    pub view: Option<SocketAddr>,
    /// Use the robots' kicker (SSL robots have one; the paper's had none) when the
    /// brains ask for a kick ([`team::Brain::kick`]); `false` plays as the paper's
    /// robots did, knocking the ball by driving through it.
    pub kick: bool,
    /// The loop's delays the team predicts over (`play --latency`): it decides on its
    /// world model predicted to when its commands act, `vision` (at least the packet's
    /// own capture-to-send time) plus `command` plus half of `jitter` after the frame's
    /// capture. [`Latency::NONE`] decides on the frame as it was captured.
    pub latency: Latency,
    /// Write the game as our match log here (`play --record`, `robosoccer view FILE`).
    pub record: Option<PathBuf>,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct PlayReport {
    pub vision_packets: u64,
    pub bad_packets: u64,
    pub referee_packets: u64,
    pub commands_sent: u64,
    /// Commands that asked the kicker to kick (one kick may take a few frames' asking).
    pub kick_commands: u64,
    /// Detection frames per second of vision time.
    pub vision_rate_hz: f64,
    pub field: String,
    /// True when no referee stream was heard (played as after FORCE_START).
    pub no_referee: bool,
    /// Frames written to the match log (`record`).
    pub recorded_frames: u64,
    /// Why the match log stopped being written, if it did (the game played on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_error: Option<String>,
    /// What our world model saw of our play.
    #[serde(flatten)]
    pub seen: PlayStats,
}

/// The distance the rules ask robots to keep from the ball at stoppages, mm (plus room).
pub const STOP_DISTANCE: f64 = 500.0 + 100.0;

/// For robot `n` nearer the ball than [`STOP_DISTANCE`], a command that takes it away
/// from the ball; `None` when it is far enough (or unseen).
fn keep_distance(
    model: &tracking::WorldModel,
    n: usize,
    profile: &field::Profile,
) -> Option<RobotCommand> {
    let me = model.robot(n as u8)?;
    let ball = model.ball?;
    let away = me.position - ball.position;
    if away.norm() >= STOP_DISTANCE {
        return None;
    }
    let direction = away
        .try_normalize(1e-6)
        .unwrap_or(field::Vec2::new(-model.attack_sign, 0.0));
    let target = ball.position + direction * (STOP_DISTANCE + 100.0);
    let pose = field::Pose {
        position: me.position,
        heading: me.heading?,
    };
    skills::go_to_point(
        &pose,
        target,
        &skills::ControlGains::for_robot(&profile.robot),
    )
    .ok()
    .map(|c| skills::within_limits(c, &profile.robot))
}

/// The restart a game controller's command leaves to the teams to line up for: its
/// kick-offs (`PREPARE_KICKOFF_*`, until `NORMAL_START`).
fn restart_of(command: proto::referee::Command, team: TeamColor) -> Option<Restart> {
    use proto::referee::Command;
    let kicking = match command {
        Command::PrepareKickoffBlue => TeamColor::Blue,
        Command::PrepareKickoffYellow => TeamColor::Yellow,
        _ => return None,
    };
    Some(Restart::Kickoff {
        ours: kicking == team,
    })
}

/// A capture-to-send time above this is a clock gone wrong, not vision, s.
const MAX_PROCESSING_S: f64 = 0.5;

/// Plays until the vision stops (or `duration` is reached); `announce` hears where the
/// viewer is served (`config.view`).
pub fn play(
    config: &PlayConfig,
    mut announce: impl FnMut(SocketAddr),
) -> std::io::Result<PlayReport> {
    let vision = ssl::net::receiver(config.vision, config.interface)?;
    let referee = match config.referee {
        Some(addr) => Some(ssl::net::receiver(addr, config.interface)?),
        None => None,
    };
    let out = ssl::net::sender(config.commands, config.interface, 1)?;
    let mut field = config.field;
    let mut profile = field.profile();
    let built = team_by_name(&config.team_name, &config.options)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e.to_string()))?;
    // Neither grSim nor the game controller places a stuck ball as the 1997 rules did.
    let brain_profile = |p: &field::Profile| field::Profile {
        rules: p.rules.without_stuck_ball(),
        ..*p
    };
    let mut brains: Vec<Box<dyn Brain>> = (0..profile.robots_per_team)
        .map(|n| built.brain(n as u8, &brain_profile(&profile)))
        .collect();
    let mut frames = built.frames(&profile);
    // SSL vision reads each robot's number: the tracker believes it.
    let tracker_config = |p: &field::Profile| TrackerConfig {
        use_ids: true,
        ..TrackerConfig::for_profile(p)
    };
    let mut tracker = Tracker::new(config.team, &profile, tracker_config(&profile));
    let predicts = config.options.without.uses(Idea::Prediction);
    // The commands sent lately, with when they act: the team's own robots are carried
    // on through them.
    let mut sent: Vec<(field::RobotId, SentCommand)> = Vec::new();
    let mut opening: Vec<DetectionFrame> = Vec::new();
    let scene = |p: &field::Profile| viewer::live::scene_of_team(p, config.team, built.name());
    let viewer = match config.view {
        Some(addr) => {
            let v = viewer::Viewer::start(addr, &scene(&profile)).map_err(std::io::Error::other)?;
            announce(v.addr());
            Some(v)
        }
        None => None,
    };
    let mut report = PlayReport {
        no_referee: true,
        ..PlayReport::default()
    };
    let simulator_name = match config.simulator {
        SimulatorKind::SslSim => "SSL simulator",
        SimulatorKind::Grsim => "grSim",
    };
    let mut log = match &config.record {
        Some(path) => Some(
            GameLog::create(path, config.team, built.name(), simulator_name)
                .map_err(|e| std::io::Error::new(e.source.kind(), e.to_string()))?,
        ),
        None => None,
    };
    // The referee's last command, to log each new one once.
    let mut last_command = None;
    // The log starts once the field is known: from the geometry, or after a second
    // without one (its scene is written with the first frame).
    let mut geometry_seen = false;
    let mut buf = vec![0u8; 65_536];
    let (mut first_t, mut last_t) = (None, 0.0);
    let mut last_vision = Instant::now();
    // No referee: blue defends -x, yellow +x (grSim's and the game controller's default).
    let mut attack_sign = match config.team {
        TeamColor::Blue => 1.0,
        TeamColor::Yellow => -1.0,
    };
    let mut restart = None;
    let mut situation = Situation::default();
    let mut halted = false;
    let mut keep_away = false;
    // Cameras: learnt from the stream (grSim's geometry lists one calibration a packet).
    let mut merger = ssl::merge::CameraMerger::new(0);
    let mut observer = PlayObserver::new();
    loop {
        // The referee first: sides, score, and whether to stop.
        if let Some(socket) = &referee {
            while let Some((len, _)) = ssl::net::receive(socket, &mut buf, Duration::ZERO)? {
                let Ok(r) = proto::Referee::decode(&buf[..len]) else {
                    report.bad_packets += 1;
                    continue;
                };
                report.referee_packets += 1;
                report.no_referee = false;
                let blue_on_positive = r.blue_team_on_positive_half.unwrap_or(false);
                let ours_on_positive = (config.team == TeamColor::Blue) == blue_on_positive;
                attack_sign = if ours_on_positive { -1.0 } else { 1.0 };
                let (ours, theirs) = match config.team {
                    TeamColor::Blue => (&r.blue, &r.yellow),
                    TeamColor::Yellow => (&r.yellow, &r.blue),
                };
                situation = Situation {
                    our_goals: ours.score,
                    their_goals: theirs.score,
                    time_left: r.stage_time_left.map(|us| us.max(0) as f64 / 1e6),
                };
                use proto::referee::Command;
                halted = r.command() == Command::Halt;
                // While play is stopped, and at the opponents' set pieces, robots keep
                // their distance from the ball.
                let theirs = |blue: Command, yellow: Command| match config.team {
                    TeamColor::Blue => yellow,
                    TeamColor::Yellow => blue,
                };
                let c = r.command();
                if let Some(log) = log.as_mut().filter(|_| last_command != Some(c)) {
                    log.event(last_t, "referee", c.as_str_name().to_string());
                }
                last_command = Some(c);
                // The game controller leaves the kick-off line-up to the teams.
                restart = restart_of(c, config.team);
                keep_away = c == Command::Stop
                    || c == theirs(Command::PrepareKickoffBlue, Command::PrepareKickoffYellow)
                    || c == theirs(Command::DirectFreeBlue, Command::DirectFreeYellow)
                    || c == theirs(Command::PreparePenaltyBlue, Command::PreparePenaltyYellow)
                    || c == theirs(Command::BallPlacementBlue, Command::BallPlacementYellow);
            }
        }
        let Some((len, _)) = ssl::net::receive(&vision, &mut buf, Duration::from_millis(50))?
        else {
            if last_vision.elapsed() > config.vision_timeout {
                break;
            }
            continue;
        };
        last_vision = Instant::now();
        let Ok(packet) = proto::SslWrapperPacket::decode(&buf[..len]) else {
            report.bad_packets += 1;
            continue;
        };
        if let Some(g) = &packet.geometry {
            if let Some(p) = ssl::convert::profile_of(g) {
                geometry_seen = true;
                if p != field {
                    field = p;
                    profile = field.profile();
                    brains = (0..profile.robots_per_team)
                        .map(|n| built.brain(n as u8, &brain_profile(&profile)))
                        .collect();
                    frames = built.frames(&profile);
                    tracker = Tracker::new(config.team, &profile, tracker_config(&profile));
                    sent.clear();
                    opening.clear();
                    if let Some(v) = &viewer {
                        v.set_scene(&scene(&profile));
                    }
                }
            }
        }
        let Some(d) = packet.detection.and_then(|d| merger.push(d)) else {
            continue;
        };
        report.vision_packets += 1;
        let t0 = *first_t.get_or_insert(d.t_capture);
        let t = d.t_capture - t0;
        if t < last_t {
            continue;
        }
        last_t = t;
        let frame = ssl::convert::detection_frame_of(&d, t);
        if opening.len() < 5 {
            opening.push(frame);
            if opening.len() == 5 {
                let (start, ball) = start_positions(&opening, profile.robots_per_team);
                tracker.reset(opening[0].t, &start, ball);
            }
            continue;
        }
        let mut model = tracker.update(&frame, attack_sign);
        // Decide for the moment the commands will act: the frame is already as old as
        // the vision took, and the commands have the radio still to cross.
        let acts_at = if predicts && !config.latency.is_none() {
            let processing = (d.t_sent - d.t_capture).clamp(0.0, MAX_PROCESSING_S);
            t + config.latency.vision.max(processing)
                + config.latency.command
                + config.latency.jitter / 2.0
        } else {
            t
        };
        if acts_at > t {
            sent.retain(|(_, s)| s.acts_at >= t - SENT_MEMORY_S);
            model = predicted_with_commands(&tracker, acts_at, attack_sign, &sent, &profile.robot);
        }
        model.situation = situation;
        model.restart = restart;
        observer.observe(&model, profile.robots_per_team);
        let mut commands = Vec::new();
        let mut sent_now = Vec::new();
        for (n, brain) in brains.iter_mut().enumerate() {
            let decided = brain.decide(&model);
            let command = if halted {
                RobotCommand::STOP
            } else if keep_away {
                keep_distance(&model, n, &profile).unwrap_or(decided)
            } else {
                decided
            };
            if command != decided {
                // Held or kept away: the brain judges its motion by what was sent.
                brain.sent(command);
            }
            let (forward, left, omega) = command.local_velocity(profile.robot.wheel_base);
            let kick = if config.kick && !(halted || keep_away) {
                brain.kick(&model).map(|mm_per_s| mm_per_s / 1000.0)
            } else {
                None
            };
            report.kick_commands += u64::from(kick.is_some());
            if log.is_some() {
                sent_now.push(command);
            }
            if acts_at > t {
                let id = field::RobotId::new(config.team, n as u8);
                sent.push((id, SentCommand { acts_at, command }));
            }
            commands.push((n as u32, forward / 1000.0, left / 1000.0, omega, kick));
        }
        let bytes = match config.simulator {
            SimulatorKind::SslSim => proto::RobotControl {
                robot_commands: commands
                    .iter()
                    .map(|&(id, forward, left, angular, kick)| proto::RobotCommand {
                        id,
                        move_command: Some(proto::RobotMoveCommand {
                            command: Some(proto::robot_move_command::Command::LocalVelocity(
                                proto::MoveLocalVelocity {
                                    forward: forward as f32,
                                    left: left as f32,
                                    angular: angular as f32,
                                },
                            )),
                        }),
                        kick_speed: kick.map(|k| k as f32),
                        kick_angle: None,
                        dribbler_speed: None,
                    })
                    .collect(),
            }
            .encode_to_vec(),
            SimulatorKind::Grsim => proto::GrSimPacket {
                commands: Some(proto::GrSimCommands {
                    timestamp: d.t_capture,
                    isteamyellow: config.team == TeamColor::Yellow,
                    robot_commands: commands
                        .iter()
                        .map(
                            |&(id, forward, left, angular, kick)| proto::GrSimRobotCommand {
                                id,
                                kickspeedx: kick.unwrap_or(0.0) as f32,
                                kickspeedz: 0.0,
                                veltangent: forward as f32,
                                velnormal: left as f32,
                                velangular: angular as f32,
                                spinner: false,
                                wheelsspeed: false,
                                ..Default::default()
                            },
                        )
                        .collect(),
                }),
                replacement: None,
            }
            .encode_to_vec(),
        };
        let _ = out.send_to(&bytes, config.commands);
        report.commands_sent += commands.len() as u64;
        if let Some(log) = log.as_mut().filter(|_| geometry_seen || t > 1.0) {
            let thoughts: Vec<_> = brains.iter().map(|b| b.thought()).collect();
            // The referee's score, or without one the goals our world model saw.
            let (ours, theirs) = if report.no_referee {
                let seen = observer.stats().goals_seen;
                (seen[0], seen[1])
            } else {
                (situation.our_goals, situation.their_goals)
            };
            let score = match config.team {
                TeamColor::Blue => [ours, theirs],
                TeamColor::Yellow => [theirs, ours],
            };
            log.frame(
                &profile,
                RecordedFrame {
                    model: &model,
                    frames: &frames,
                    thoughts: &thoughts,
                    sent: &sent_now,
                    detections: &frame,
                    score,
                },
            );
        }
        if let Some(v) = &viewer {
            // Nothing to pause in someone else's simulator: controls are dropped.
            let _ = v.take_controls();
            let thoughts: Vec<_> = brains.iter().map(|b| b.thought()).collect();
            v.publish(&viewer::live::frame_of_model(&model, &frames, &thoughts));
        }
        if config.duration.is_some_and(|d| t >= d) {
            break;
        }
    }
    report.vision_rate_hz = if last_t > 0.0 {
        report.vision_packets as f64 / last_t
    } else {
        0.0
    };
    report.field = field.name().to_string();
    report.seen = observer.stats().clone();
    if let Some(log) = log {
        report.recorded_frames = log.frames();
        match log.finish() {
            Ok(frames) => report.recorded_frames = frames,
            Err(e) => report.record_error = Some(e.to_string()),
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_game_controllers_kickoffs_are_lined_up_for() {
        use proto::referee::Command;
        let ours = Some(Restart::Kickoff { ours: true });
        let theirs = Some(Restart::Kickoff { ours: false });
        assert_eq!(
            restart_of(Command::PrepareKickoffBlue, TeamColor::Blue),
            ours
        );
        assert_eq!(
            restart_of(Command::PrepareKickoffBlue, TeamColor::Yellow),
            theirs
        );
        assert_eq!(
            restart_of(Command::PrepareKickoffYellow, TeamColor::Yellow),
            ours
        );
        assert_eq!(restart_of(Command::NormalStart, TeamColor::Blue), None);
        assert_eq!(restart_of(Command::Stop, TeamColor::Blue), None);
    }

    #[test]
    fn at_a_stoppage_a_robot_near_the_ball_backs_away_and_a_far_one_plays_on() {
        let profile = FieldProfile::Robocup97.profile();
        let state = field::WorldState {
            t: 0.0,
            ball: field::BallState {
                position: field::Vec2::new(0.0, 0.0),
                velocity: field::Vec2::zeros(),
            },
            robots: vec![
                field::RobotState {
                    id: field::RobotId::new(TeamColor::Blue, 0),
                    pose: field::Pose::new(-200.0, 0.0, 0.0),
                    velocity: field::Vec2::zeros(),
                    angular_velocity: 0.0,
                    frame: field::RobotFrame::Base,
                },
                field::RobotState {
                    id: field::RobotId::new(TeamColor::Blue, 1),
                    pose: field::Pose::new(-900.0, 0.0, 0.0),
                    velocity: field::Vec2::zeros(),
                    angular_velocity: 0.0,
                    frame: field::RobotFrame::Base,
                },
            ],
        };
        let model = tracking::WorldModel::from_truth(&state, &profile, TeamColor::Blue, 1.0);
        // Facing the ball 200 mm away: it backs off (negative forward speed).
        let command = keep_distance(&model, 0, &profile).expect("too near");
        let (v, _, _) = command.local_velocity(profile.robot.wheel_base);
        assert!(v < 0.0, "{command:?}");
        assert!(keep_distance(&model, 1, &profile).is_none());
    }
}
