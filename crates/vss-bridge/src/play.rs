//! A team as a FIRASim client (`robosoccer play --simulator firasim`): the state from
//! FIRASim's `Environment` (robots with their numbers, so the tracker believes them), the
//! field from its `Field`, one brain per robot (the paper's team), and each command as the
//! two wheel speeds FIRASim takes (rad/s). Under VSSReferee it stops at STOP and HALT,
//! plays at GAME_ON, and answers each restart with a placement of its robots. With
//! `record` it writes the game as our match log ([`viewer::game_log`]).

use crate::placement::{kickoff_from_spots, placement, placement_message, Restart};
use field::{DetectionFrame, FieldProfile, Pose, RobotCommand, RobotId, TeamColor};
use serde::Serialize;
use sim::Latency;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use team::{team_by_name, Brain, Idea, TeamOptions};
use tracking::dead_reckoning::{predicted_with_commands, SentCommand, SENT_MEMORY_S};
use tracking::{Situation, Tracker, TrackerConfig};
use viewer::game_log::{GameLog, RecordedFrame};
use vss::prost::Message;

/// The half a team defends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The -x half (attacks +x).
    Negative,
    /// The +x half.
    Positive,
}

#[derive(Debug, Clone)]
pub struct PlayConfig {
    pub team: TeamColor,
    pub team_name: String,
    pub options: TeamOptions,
    /// FIRASim's `Environment` stream.
    pub environment: SocketAddr,
    /// Where commands go (FIRASim's 20011).
    pub commands: SocketAddr,
    /// VSSReferee's commands, and where our placements go.
    pub referee: Option<(SocketAddr, SocketAddr)>,
    /// The half we defend; when `None`, VSSReferee's sides under a referee (blue -x),
    /// otherwise the half our robots stand in at the first frame.
    pub defend: Option<Side>,
    /// The field until the environment's `Field` says otherwise.
    pub field: FieldProfile,
    /// Stop after this many seconds of simulated time (tests); play on when `None`.
    pub duration: Option<f64>,
    /// Stop when no environment came for this long.
    pub timeout: Duration,
    /// The network interface for multicast (any when `None`).
    pub interface: Option<std::net::Ipv4Addr>,
    /// The loop's delays the team predicts over (`play --latency`): it decides on its
    /// world model predicted `vision` plus `command` plus half of `jitter` past the
    /// frame's step. [`Latency::NONE`] decides on the frame as it was.
    pub latency: Latency,
    /// Write the game as our match log here (`play --record`, `robosoccer view FILE`).
    pub record: Option<PathBuf>,
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct PlayReport {
    pub environments: u64,
    pub bad_packets: u64,
    pub referee_commands: u64,
    pub placements_sent: u64,
    pub commands_sent: u64,
    pub field: String,
    /// The half we defended: -1 for -x, +1 for +x.
    pub defended: f64,
    /// Goals as the simulator counted them (ours, theirs), where it counts them.
    pub goals: [u32; 2],
    /// Simulated seconds played.
    pub seconds: f64,
    /// How far our robots travelled in the frames, metres.
    pub distance_m: f64,
    /// Frames written to the match log (`record`).
    pub recorded_frames: u64,
    /// Why the match log stopped being written, if it did (the game played on).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record_error: Option<String>,
}

/// What the referee last said.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RefState {
    /// No referee, or GAME_ON.
    Play,
    /// STOP, HALT, or a restart being set up (until GAME_ON).
    Still,
}

/// One team's brains and tracker, rebuilt when the field changes.
struct Squad {
    profile: field::Profile,
    brains: Vec<Box<dyn Brain>>,
    tracker: Tracker,
    started: bool,
    color: TeamColor,
    /// How far past a frame the team decides for (0: on the frame as it was), s.
    lookahead: f64,
    /// When this frame's commands act.
    acts_at: f64,
    /// The commands sent lately, with when they act: the team's own robots are carried
    /// on through them.
    sent: Vec<(RobotId, SentCommand)>,
}

/// The field as the brains are told it. Under VSSReferee a ball that stops moving is
/// restarted as a free ball on its quadrant's mark with the robots where the teams place
/// them (our placements), not on the centre line as by our simulator's referee, whose
/// rule the profile carries: told of that rule, the team's stuck-ball set play would take
/// a field robot off a jammed ball 1 s after it stopped (the rule's 5 s less the set
/// play's 4 s lead) to stand at the centre line for a restart that never comes there
/// (docs/vss.md, 22 December 2026). Refereed, the brains are told of no such restart.
fn brains_profile(profile: field::Profile, refereed: bool) -> field::Profile {
    if !refereed {
        return profile;
    }
    field::Profile {
        rules: field::Rules {
            stuck_ball_time: f64::INFINITY,
            ..profile.rules
        },
        ..profile
    }
}

impl Squad {
    fn new(
        team: &dyn team::Team,
        color: TeamColor,
        profile: field::Profile,
        lookahead: f64,
        refereed: bool,
    ) -> Squad {
        let config = TrackerConfig {
            use_ids: true,
            ..TrackerConfig::for_profile(&profile)
        };
        let told = brains_profile(profile, refereed);
        Squad {
            brains: (0..profile.robots_per_team)
                .map(|n| team.brain(n as u8, &told))
                .collect(),
            tracker: Tracker::new(color, &profile, config),
            started: false,
            color,
            lookahead,
            acts_at: 0.0,
            sent: Vec::new(),
            profile,
        }
    }

    /// The commands for this frame, and the world model they were decided on.
    fn decide(
        &mut self,
        frame: DetectionFrame,
        attack_sign: f64,
        situation: Situation,
    ) -> (tracking::WorldModel, Vec<RobotCommand>) {
        let model = self.model(frame, attack_sign, situation);
        let commands = self.brains.iter_mut().map(|b| b.decide(&model)).collect();
        (model, commands)
    }

    /// The world model the brains decide on this frame.
    fn model(
        &mut self,
        frame: DetectionFrame,
        attack_sign: f64,
        situation: Situation,
    ) -> tracking::WorldModel {
        let mut model = self.observe(&frame, attack_sign);
        self.acts_at = frame.t + self.lookahead;
        if self.lookahead > 0.0 {
            self.sent
                .retain(|(_, s)| s.acts_at >= frame.t - SENT_MEMORY_S);
            model = predicted_with_commands(
                &self.tracker,
                self.acts_at,
                attack_sign,
                &self.sent,
                &self.profile.robot,
            );
        }
        model.situation = situation;
        model
    }

    /// The tracker takes a frame (one the team will not decide on, or the one it will).
    fn observe(&mut self, frame: &DetectionFrame, attack_sign: f64) -> tracking::WorldModel {
        if !self.started {
            // FIRASim reports every robot with its number and heading: the first frame
            // is where everyone starts.
            let start: Vec<(RobotId, Pose)> = frame
                .robots
                .iter()
                .filter_map(|r| {
                    Some((
                        RobotId::new(r.team, r.id?),
                        Pose::new(r.x, r.y, r.orientation_rad?),
                    ))
                })
                .collect();
            let ball = frame.balls.first().map(|b| field::Vec2::new(b.x, b.y));
            self.tracker.reset(frame.t, &start, ball);
            self.started = true;
        }
        self.tracker.update(frame, attack_sign)
    }

    /// Robot `n`'s command of this frame went out.
    fn sent(&mut self, n: usize, command: RobotCommand) {
        if self.lookahead > 0.0 {
            let id = RobotId::new(self.color, n as u8);
            let acts_at = self.acts_at;
            self.sent.push((id, SentCommand { acts_at, command }));
        }
    }
}

/// The wheel speeds FIRASim takes (rad/s) for our robot `n`'s command.
fn wheel_command(
    n: usize,
    color: TeamColor,
    command: RobotCommand,
    profile: &field::Profile,
) -> vss::Command {
    // FIRASim's wheels turn these robots, whatever our profile's robot has.
    let radius = vss::convert::WHEEL_RADIUS;
    let (left, right) = command.wheel_speeds(profile.robot.wheel_base);
    vss::Command {
        id: n as u32,
        yellowteam: color == TeamColor::Yellow,
        wheel_left: vss::convert::wheel_speed(left, radius),
        wheel_right: vss::convert::wheel_speed(right, radius),
    }
}

/// A VSSReferee command as the match log shows it: the foul, and for a restart the team
/// and the quadrant.
fn referee_text(command: &vss::VssRefCommand) -> String {
    let mut text = command.foul().as_str_name().to_string();
    if matches!(
        command.foul(),
        vss::Foul::Kickoff | vss::Foul::PenaltyKick | vss::Foul::GoalKick | vss::Foul::FreeBall
    ) {
        text.push_str(&format!(
            " {} {}",
            command.teamcolor().as_str_name(),
            command.foul_quadrant().as_str_name()
        ));
    }
    text
}

/// Plays until the environment stops (or `duration` is reached).
pub fn play(config: &PlayConfig) -> std::io::Result<PlayReport> {
    let environment = vss::net::receiver(config.environment, config.interface)?;
    let referee = match config.referee {
        Some((commands, placements)) => Some((
            vss::net::receiver(commands, config.interface)?,
            vss::net::sender(placements, config.interface, 1)?,
            placements,
        )),
        None => None,
    };
    let out = vss::net::sender(config.commands, config.interface, 1)?;
    let built = team_by_name(&config.team_name, &config.options)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e.to_string()))?;
    let mut field = config.field;
    // A team without prediction decides on the frame as it was, whatever the loop.
    let lookahead = if config.options.without.uses(Idea::Prediction) {
        config.latency.mean_loop()
    } else {
        0.0
    };
    let refereed = config.referee.is_some();
    // A squad with fresh filters for a field: at the start, on a new field, after a
    // restarted simulator.
    let new_squad = |field: FieldProfile| {
        Squad::new(
            built.as_ref(),
            config.team,
            field.profile(),
            lookahead,
            refereed,
        )
    };
    let mut squad = new_squad(field);
    let mut log = match &config.record {
        Some(path) => Some(
            GameLog::create(path, config.team, built.name(), "FIRASim")
                .map_err(|e| std::io::Error::new(e.source.kind(), e.to_string()))?,
        ),
        None => None,
    };
    // The time of the last frame, for the referee's commands in the log.
    let mut log_t = 0.0;
    let our_color = match config.team {
        TeamColor::Blue => vss::Color::Blue,
        TeamColor::Yellow => vss::Color::Yellow,
    };
    // Under VSSReferee blue defends -x (its default, never swapped); with no referee the
    // half our robots stand in at the first frame; a flag overrides either.
    let defend = config.defend.or(match (config.referee, config.team) {
        (Some(_), TeamColor::Blue) => Some(Side::Negative),
        (Some(_), TeamColor::Yellow) => Some(Side::Positive),
        (None, _) => None,
    });
    let mut attack_sign = defend.map(|side| match side {
        Side::Negative => 1.0,
        Side::Positive => -1.0,
    });
    let mut report = PlayReport::default();
    let mut state = RefState::Play;
    let mut buf = vec![0u8; 65_536];
    let mut last_heard = Instant::now();
    let mut last_step = None;
    let mut first_step = None;
    let mut last_seen: Vec<(u8, field::Vec2)> = Vec::new();
    loop {
        if let Some((socket, sender, to)) = &referee {
            while let Some((len, _)) = vss::net::receive(socket, &mut buf, Duration::ZERO)? {
                let Ok(command) = vss::VssRefCommand::decode(&buf[..len]) else {
                    report.bad_packets += 1;
                    continue;
                };
                report.referee_commands += 1;
                if let Some(log) = &mut log {
                    log.event(log_t, "referee", referee_text(&command));
                }
                state = if command.foul() == vss::Foul::GameOn {
                    RefState::Play
                } else {
                    RefState::Still
                };
                if let (Some(restart), Some(sign)) = (Restart::of(&command, our_color), attack_sign)
                {
                    let count = squad.profile.robots_per_team;
                    let own_line_up = (restart.foul == vss::Foul::Kickoff)
                        .then(|| built.kickoff_positions(&squad.profile, restart.ours))
                        .and_then(|spots| {
                            kickoff_from_spots(&spots, restart.ours, count, sign, &squad.profile)
                        });
                    let poses = own_line_up
                        .unwrap_or_else(|| placement(restart, count, sign, &squad.profile));
                    let message = placement_message(&poses, our_color);
                    let _ = sender.send_to(&message.encode_to_vec(), to);
                    report.placements_sent += 1;
                }
            }
        }
        let Some((len, _)) = vss::net::receive(&environment, &mut buf, Duration::from_millis(50))?
        else {
            if last_heard.elapsed() > config.timeout {
                break;
            }
            continue;
        };
        last_heard = Instant::now();
        // Every Environment queued: the tracker takes each, the team decides on the
        // newest. A client that fell behind (a burst at the start of a lock-step serve, a
        // stall) catches up at once; answering each stale frame in turn would keep it
        // that far behind for good, since a lock-step serve steps on each answer.
        let (queued, bad) = queued_environments(&environment, &mut buf, len)?;
        report.bad_packets += bad;
        let mut newest: Option<(DetectionFrame, f64)> = None;
        for env in queued {
            report.environments += 1;
            if env.frame.is_some() {
                if let Some((older, sign)) = newest.take() {
                    squad.observe(&older, sign);
                }
            }
            if let Some(p) = env.field.as_ref().and_then(vss::convert::profile_of) {
                if p != field {
                    field = p;
                    squad = new_squad(field);
                }
            }
            let Some(frame) = env.frame.as_ref() else {
                continue;
            };
            // Simulated time from the step (ms); a step that goes back is a restarted
            // simulator: start over with fresh filters.
            if last_step.is_some_and(|s| env.step < s) {
                squad = new_squad(field);
                first_step = None;
            }
            last_step = Some(env.step);
            let t0 = *first_step.get_or_insert(env.step);
            let t = (env.step - t0) as f64 / 1000.0;
            let detections = vss::convert::detection_frame(frame, t);
            for r in detections.robots.iter().filter(|r| r.team == config.team) {
                let (Some(id), at) = (r.id, field::Vec2::new(r.x, r.y)) else {
                    continue;
                };
                match last_seen.iter_mut().find(|(n, _)| *n == id) {
                    Some(entry) => {
                        // A jump no robot can drive in a step is a teleport, not travel.
                        let step = (at - entry.1).norm();
                        if step < 100.0 {
                            report.distance_m += step / 1000.0;
                        }
                        entry.1 = at;
                    }
                    None => last_seen.push((id, at)),
                }
            }
            let sign = *attack_sign.get_or_insert_with(|| {
                // Defend the half our robots stand in.
                let xs: Vec<f64> = detections
                    .robots
                    .iter()
                    .filter(|r| r.team == config.team)
                    .map(|r| r.x)
                    .collect();
                let mean = xs.iter().sum::<f64>() / xs.len().max(1) as f64;
                if mean <= 0.0 {
                    1.0
                } else {
                    -1.0
                }
            });
            report.goals = match config.team {
                TeamColor::Blue => [env.goals_blue, env.goals_yellow],
                TeamColor::Yellow => [env.goals_yellow, env.goals_blue],
            };
            newest = Some((detections, sign));
        }
        let Some((detections, sign)) = newest else {
            continue;
        };
        let t = detections.t;
        log_t = t;
        let seen = log.as_ref().map(|_| detections.clone());
        let situation = Situation {
            our_goals: report.goals[0],
            their_goals: report.goals[1],
            time_left: None,
        };
        let (model, decided) = squad.decide(detections, sign, situation);
        let sent: Vec<RobotCommand> = decided
            .into_iter()
            .map(|c| {
                if state == RefState::Still {
                    RobotCommand::STOP
                } else {
                    c
                }
            })
            .collect();
        if state == RefState::Still {
            // Held still: the brains judge their motion by the stop really sent.
            for (brain, &c) in squad.brains.iter_mut().zip(&sent) {
                brain.sent(c);
            }
        }
        let commands: Vec<vss::Command> = sent
            .iter()
            .enumerate()
            .map(|(n, &c)| {
                squad.sent(n, c);
                wheel_command(n, config.team, c, &squad.profile)
            })
            .collect();
        if let (Some(log), Some(seen)) = (&mut log, &seen) {
            let thoughts: Vec<_> = squad.brains.iter().map(|b| b.thought()).collect();
            let score = match config.team {
                TeamColor::Blue => report.goals,
                TeamColor::Yellow => [report.goals[1], report.goals[0]],
            };
            log.frame(
                &squad.profile,
                RecordedFrame {
                    model: &model,
                    frames: &built.frames(&squad.profile),
                    thoughts: &thoughts,
                    sent: &sent,
                    detections: seen,
                    score,
                },
            );
        }
        report.commands_sent += commands.len() as u64;
        let packet = vss::Packet {
            cmd: Some(vss::Commands {
                robot_commands: commands,
            }),
            replace: None,
        };
        let _ = out.send_to(&packet.encode_to_vec(), config.commands);
        report.seconds = t;
        if config.duration.is_some_and(|d| t >= d) {
            break;
        }
    }
    if let Some(log) = log {
        report.recorded_frames = log.frames();
        match log.finish() {
            Ok(frames) => report.recorded_frames = frames,
            Err(e) => report.record_error = Some(e.to_string()),
        }
    }
    report.field = field.name().to_string();
    report.defended = -attack_sign.unwrap_or(1.0);
    Ok(report)
}

/// The Environment in `buf[..len]` and every one queued behind it on `socket`, oldest
/// first, and how many datagrams did not decode.
fn queued_environments(
    socket: &std::net::UdpSocket,
    buf: &mut [u8],
    len: usize,
) -> std::io::Result<(Vec<vss::Environment>, u64)> {
    let (mut queued, mut bad) = (Vec::new(), 0);
    let mut next = Some(len);
    while let Some(len) = next {
        match vss::Environment::decode(&buf[..len]) {
            Ok(env) => queued.push(env),
            Err(_) => bad += 1,
        }
        next = vss::net::receive(socket, buf, Duration::ZERO)?.map(|(n, _)| n);
    }
    Ok((queued, bad))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_queued_environment_is_read_oldest_first_and_bad_ones_counted() {
        let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        let sender = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        let to = socket.local_addr().unwrap();
        for step in 1..=5u32 {
            let env = vss::Environment {
                step,
                ..Default::default()
            };
            sender.send_to(&env.encode_to_vec(), to).unwrap();
            if step == 3 {
                sender.send_to(&[0xff; 7], to).unwrap();
            }
        }
        let mut buf = vec![0u8; 65_536];
        let (len, _) = vss::net::receive(&socket, &mut buf, Duration::from_secs(2))
            .unwrap()
            .unwrap();
        // Loopback delivers in order; give the last datagrams time to land.
        std::thread::sleep(Duration::from_millis(50));
        let (queued, bad) = queued_environments(&socket, &mut buf, len).unwrap();
        let steps: Vec<u32> = queued.iter().map(|e| e.step).collect();
        assert_eq!(steps, [1, 2, 3, 4, 5]);
        assert_eq!(bad, 1);
    }

    #[test]
    fn over_a_loop_delay_the_team_decides_where_its_commands_will_have_taken_it() {
        let profile = FieldProfile::Vss3v3.profile();
        let built = team_by_name("cmunited", &TeamOptions::default()).unwrap();
        let frame = |t: f64| DetectionFrame {
            t,
            robots: vec![field::RobotDetection {
                team: TeamColor::Blue,
                id: Some(0),
                x: -300.0,
                y: 0.0,
                orientation_rad: Some(0.0),
            }],
            balls: vec![field::BallDetection { x: 0.0, y: 0.0 }],
        };
        let ahead_after_a_forward_command = |lookahead: f64| {
            let mut squad = Squad::new(built.as_ref(), TeamColor::Blue, profile, lookahead, false);
            // Ten frames of forward commands; the camera still sees the robot standing.
            for k in 0..10 {
                let _ = squad.model(frame(k as f64 / 60.0), 1.0, Situation::default());
                squad.sent(
                    0,
                    RobotCommand::Velocity {
                        v: 500.0,
                        omega: 0.0,
                    },
                );
            }
            let model = squad.model(frame(10.0 / 60.0), 1.0, Situation::default());
            model.robot(0).map_or(f64::NAN, |r| r.position.x + 300.0)
        };
        // Deciding on the frame as it was, the robot is where the camera saw it; 100 ms
        // ahead, it is where the commands acting by then will have carried it (the
        // first acts from 0.1 s: 0.1 s of the wheels' 1.25 m/s^2 is 6 mm).
        assert!(ahead_after_a_forward_command(0.0).abs() < 1.0);
        assert!(ahead_after_a_forward_command(0.1) > 3.0);
    }

    #[test]
    fn under_vssreferee_no_robot_leaves_a_still_ball_for_the_centre_line() {
        let profile = FieldProfile::Vss3v3.profile();
        let built = team_by_name("cmunited", &TeamOptions::default()).unwrap();
        // A ball held still in our corner, our robots standing round it.
        let frame = |t: f64| DetectionFrame {
            t,
            robots: [(0, -700.0, 0.0), (1, -560.0, -420.0), (2, -300.0, 100.0)]
                .into_iter()
                .map(|(id, x, y)| field::RobotDetection {
                    team: TeamColor::Blue,
                    id: Some(id),
                    x,
                    y,
                    orientation_rad: Some(0.0),
                })
                .collect(),
            balls: vec![field::BallDetection {
                x: -620.0,
                y: -560.0,
            }],
        };
        let modes_after_3_s = |refereed: bool| {
            let mut squad = Squad::new(built.as_ref(), TeamColor::Blue, profile, 0.0, refereed);
            let mut modes = Vec::new();
            for k in 0..180 {
                let _ = squad.decide(frame(k as f64 / 60.0), 1.0, Situation::default());
                modes = squad
                    .brains
                    .iter()
                    .map(|b| b.thought().and_then(|t| t.mode))
                    .collect();
            }
            modes
        };
        // Our simulator's referee puts such a ball on the centre line after 5 s: a robot
        // goes to wait there. VSSReferee calls a free ball elsewhere, with placements.
        let restart = Some("restart".to_string());
        assert!(modes_after_3_s(false).contains(&restart));
        let refereed = modes_after_3_s(true);
        assert!(!refereed.contains(&restart), "{refereed:?}");
        assert!(
            refereed.contains(&Some("active".to_string())),
            "{refereed:?}"
        );
    }

    #[test]
    fn a_turn_on_the_spot_is_opposite_wheel_speeds_in_rad_per_s() {
        let profile = FieldProfile::Vss3v3.profile();
        let c = wheel_command(
            2,
            TeamColor::Yellow,
            RobotCommand::Wheels {
                left: -200.0,
                right: 200.0,
            },
            &profile,
        );
        assert!(c.yellowteam && c.id == 2);
        let radius = vss::convert::WHEEL_RADIUS;
        assert!((c.wheel_right - 200.0 / radius).abs() < 1e-9);
        assert!((c.wheel_left + 200.0 / radius).abs() < 1e-9);
    }
}
