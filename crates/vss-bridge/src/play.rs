//! A team as a FIRASim client (`robosoccer play --simulator firasim`): the state from
//! FIRASim's `Environment` (robots with their numbers, so the tracker believes them), the
//! field from its `Field`, one brain per robot (the paper's team), and each command as the
//! two wheel speeds FIRASim takes (rad/s). Under VSSReferee it stops at STOP and HALT,
//! plays at GAME_ON, and answers each restart with a placement of its robots.

use crate::placement::{kickoff_from_spots, placement, placement_message, Restart};
use field::{DetectionFrame, FieldProfile, Pose, RobotCommand, RobotId, TeamColor};
use serde::Serialize;
use std::net::SocketAddr;
use std::time::{Duration, Instant};
use team::{team_by_name, Brain, TeamOptions};
use tracking::{Situation, Tracker, TrackerConfig};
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
}

impl Squad {
    fn new(team: &dyn team::Team, color: TeamColor, profile: field::Profile) -> Squad {
        let config = TrackerConfig {
            use_ids: true,
            ..TrackerConfig::for_profile(&profile)
        };
        Squad {
            brains: (0..profile.robots_per_team)
                .map(|n| team.brain(n as u8, &profile))
                .collect(),
            tracker: Tracker::new(color, &profile, config),
            started: false,
            profile,
        }
    }

    /// The commands for this frame.
    fn decide(
        &mut self,
        frame: DetectionFrame,
        attack_sign: f64,
        situation: Situation,
    ) -> Vec<RobotCommand> {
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
        let mut model = self.tracker.update(&frame, attack_sign);
        model.situation = situation;
        self.brains.iter_mut().map(|b| b.decide(&model)).collect()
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
    let mut squad = Squad::new(built.as_ref(), config.team, field.profile());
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
        let Ok(env) = vss::Environment::decode(&buf[..len]) else {
            report.bad_packets += 1;
            continue;
        };
        report.environments += 1;
        if let Some(p) = env.field.as_ref().and_then(vss::convert::profile_of) {
            if p != field {
                field = p;
                squad = Squad::new(built.as_ref(), config.team, field.profile());
            }
        }
        let Some(frame) = env.frame.as_ref() else {
            continue;
        };
        // Simulated time from the step (ms); a step that goes back is a restarted
        // simulator: start over with fresh filters.
        if last_step.is_some_and(|s| env.step < s) {
            squad = Squad::new(built.as_ref(), config.team, field.profile());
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
        let (ours, theirs) = match config.team {
            TeamColor::Blue => (env.goals_blue, env.goals_yellow),
            TeamColor::Yellow => (env.goals_yellow, env.goals_blue),
        };
        report.goals = [ours, theirs];
        let situation = Situation {
            our_goals: ours,
            their_goals: theirs,
            time_left: None,
        };
        let decided = squad.decide(detections, sign, situation);
        let commands: Vec<vss::Command> = decided
            .into_iter()
            .enumerate()
            .map(|(n, c)| {
                let c = if state == RefState::Still {
                    RobotCommand::STOP
                } else {
                    c
                };
                wheel_command(n, config.team, c, &squad.profile)
            })
            .collect();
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
    report.field = field.name().to_string();
    report.defended = -attack_sign.unwrap_or(1.0);
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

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
