//! Our simulator as a drop-in FIRASim (`robosoccer sim --serve --protocol firasim`): one
//! `Environment` per 16 ms step (frame, field, and the goals our embedded referee counts,
//! which FIRASim leaves at 0) to its multicast group, `Packet`s taken on its port 20011:
//! wheel speeds in rad/s held until the next command, replacements with the orientation in
//! degrees, `turnon` false taking a robot out of play. Real time, `speed` times faster, or
//! lock-step (each step waits for the commands of the teams heard from). The same seed
//! plays the same game; a datagram that is not a `Packet` is counted and dropped.

use field::{FieldProfile, Pose, RobotCommand, RobotFrame, RobotId, TeamColor, Vec2};
use serde::Serialize;
use sim::{Referee, SimConfig, Simulator};
use std::net::SocketAddr;
use std::time::{Duration, Instant};
use vss::prost::Message;

/// FIRASim's step, seconds.
pub const STEP: f64 = 0.016;

/// FIRASim's steps a wall-clock second at real time (so its simulated time runs at
/// 0.96 of the wall's: served at the same rate, a client sees the same stream).
pub const RATE: f64 = 60.0;

#[derive(Debug, Clone)]
pub struct ServeConfig {
    pub field: FieldProfile,
    pub seed: u64,
    /// Where each `Environment` goes (FIRASim: 224.0.0.1:10002).
    pub environment_to: Vec<SocketAddr>,
    /// Where `Packet`s are received (FIRASim: port 20011 on any address).
    pub commands: SocketAddr,
    /// How many times FIRASim's rate (60 steps of 16 ms a wall second).
    pub speed: f64,
    /// Each step waits (up to 200 ms) for the commands of every team heard from so far;
    /// the first, once, up to a second for both teams.
    pub lockstep: bool,
    /// Seconds to play; on until stopped when `None` (FIRASim has no end).
    pub duration: Option<f64>,
    /// The network interface for multicast (any when `None`).
    pub interface: Option<std::net::Ipv4Addr>,
    /// Faults struck on the published `Environment`s and on blue's commands (`--faults`;
    /// no `brain-crash`: the brains are the clients').
    pub faults: faults::FaultSpec,
}

/// What the server did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ServeReport {
    pub steps: u64,
    /// `Environment`s sent (one a step, less what `--faults` lost).
    pub environments: u64,
    /// Wheel commands applied, blue and yellow.
    pub commands: [u64; 2],
    /// Datagrams that were not a `Packet`, or commands for robots that are not there.
    pub bad_datagrams: u64,
    pub replacements: u64,
    pub goals: [u32; 2],
    /// How far each team's robots travelled, metres.
    pub distance_m: [f64; 2],
    /// Simulated steps per wall-clock second.
    pub steps_per_second: f64,
    /// What `--faults` injected.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<faults::FaultCounts>,
}

/// One `Environment` on its way to the clients, as the faults see it: captured at `t`
/// (match time); a blackout empties its frame.
#[derive(Debug, Clone)]
struct Published {
    t: f64,
    environment: vss::Environment,
}

impl faults::Feed for Published {
    fn t(&self) -> f64 {
        self.t
    }

    fn black_out(&mut self) -> bool {
        let Some(frame) = self.environment.frame.as_mut() else {
            return false;
        };
        let seen = frame.ball.is_some()
            || !frame.robots_blue.is_empty()
            || !frame.robots_yellow.is_empty();
        frame.ball = None;
        frame.robots_blue.clear();
        frame.robots_yellow.clear();
        seen
    }
}

/// The simulation and what FIRASim keeps beside it: the held wheel speeds and the
/// robots switched off.
struct Game {
    profile: field::Profile,
    sim: Simulator,
    referee: Referee,
    held: Vec<(RobotId, RobotCommand)>,
    off: Vec<RobotId>,
    wheel_radius: f64,
    /// The faults on blue's radio and on the published frames.
    injector: Option<faults::Injector<Published>>,
}

impl Game {
    fn new(config: &ServeConfig, duration: f64) -> Game {
        let profile = config.field.profile();
        let n = profile.robots_per_team;
        let frames = team_frames(&profile);
        // Two physics steps of 8 ms make FIRASim's 16 ms step.
        let sim_config = SimConfig {
            physics_rate: 2.0 / STEP,
            ..SimConfig::default()
        };
        let mut sim = Simulator::new(&profile, [&frames, &frames], sim_config, config.seed);
        let kickoff = [false, true].map(|k| profile.default_kickoff_positions(n, k));
        // FIRASim has no halves: the embedded referee plays the whole serve as one half,
        // so blue defends -x throughout (as under VSSReferee). With the profile's two
        // halves it swapped the sides at half the duration.
        let one_half = field::Profile {
            rules: field::Rules {
                halves: 1,
                ..profile.rules
            },
            ..profile
        };
        let mut referee = Referee::new(&one_half, duration, [kickoff.clone(), kickoff]);
        referee.start(&mut sim);
        Game {
            wheel_radius: vss::convert::WHEEL_RADIUS,
            profile,
            sim,
            referee,
            held: Vec::new(),
            off: Vec::new(),
            injector: (!config.faults.is_empty())
                .then(|| faults::Injector::new(config.faults.clone(), config.seed)),
        }
    }

    /// Acts on one datagram; false when it was not a usable `Packet`.
    fn take(&mut self, bytes: &[u8], report: &mut ServeReport, heard: &mut [bool; 2]) -> bool {
        let Ok(packet) = vss::Packet::decode(bytes) else {
            return false;
        };
        let mut good = true;
        for c in packet.cmd.map(|c| c.robot_commands).unwrap_or_default() {
            let team = if c.yellowteam {
                TeamColor::Yellow
            } else {
                TeamColor::Blue
            };
            heard[team.index()] = true;
            // NaN or infinite speeds are ignored, as FIRASim ignores NaN.
            if !(c.wheel_left.is_finite() && c.wheel_right.is_finite()) || c.id > 255 {
                good = false;
                continue;
            }
            let id = RobotId::new(team, c.id as u8);
            if self.sim.robot_ids().all(|r| r != id) {
                good = false;
                continue;
            }
            // Blue's radio: a command lost in a burst leaves the robot on its held wheel
            // speeds, as FIRASim's robots keep them; a dead robot hears nothing.
            let t = self.sim.time();
            if let (Some(injector), TeamColor::Blue) = (self.injector.as_mut(), team) {
                if !injector.reaches(t, id.number) {
                    continue;
                }
            }
            let command = RobotCommand::Wheels {
                left: vss::convert::rim_speed(c.wheel_left, self.wheel_radius),
                right: vss::convert::rim_speed(c.wheel_right, self.wheel_radius),
            };
            match self.held.iter_mut().find(|(r, _)| *r == id) {
                Some(entry) => entry.1 = command,
                None => self.held.push((id, command)),
            }
            report.commands[team.index()] += 1;
        }
        if let Some(replace) = packet.replace {
            if let Some(b) = replace.ball {
                if [b.x, b.y, b.vx, b.vy].iter().all(|v| v.is_finite()) {
                    self.sim.place_ball(
                        Vec2::new(b.x * 1000.0, b.y * 1000.0),
                        Vec2::new(b.vx * 1000.0, b.vy * 1000.0),
                    );
                    report.replacements += 1;
                } else {
                    good = false;
                }
            }
            for r in replace.robots {
                let team = if r.yellowteam {
                    TeamColor::Yellow
                } else {
                    TeamColor::Blue
                };
                let Some(p) = r.position.filter(|p| {
                    p.robot_id <= 255 && [p.x, p.y, p.orientation].iter().all(|v| v.is_finite())
                }) else {
                    good = false;
                    continue;
                };
                let id = RobotId::new(team, p.robot_id as u8);
                if !r.turnon {
                    // Switched off: out of the frames, parked off the field.
                    if !self.off.contains(&id) {
                        self.off.push(id);
                    }
                    let parked = self.parking_spot(id);
                    let _ = self.sim.place_robot(id, parked);
                    report.replacements += 1;
                    continue;
                }
                self.off.retain(|o| *o != id);
                let pose = Pose::new(p.x * 1000.0, p.y * 1000.0, p.orientation.to_radians());
                if self.sim.place_robot(id, pose).is_ok() {
                    report.replacements += 1;
                } else {
                    good = false;
                }
            }
        }
        good
    }

    /// Where a robot switched off waits: beyond the side line, one place per robot.
    fn parking_spot(&self, id: RobotId) -> Pose {
        let f = self.profile.field;
        let slot = (id.team.index() * self.profile.robots_per_team + id.number as usize) as f64;
        Pose::new(
            -f.half_length() + 150.0 * (slot + 1.0),
            f.half_width() + 400.0,
            0.0,
        )
    }

    /// One FIRASim step: the held commands, two physics steps, the referee.
    fn step(&mut self) {
        let t = self.sim.time();
        for (id, command) in &self.held {
            if !self.off.contains(id) {
                let dead = id.team == TeamColor::Blue
                    && self
                        .injector
                        .as_ref()
                        .is_some_and(|i| i.is_dead(t, id.number));
                let command = if dead { RobotCommand::STOP } else { *command };
                let _ = self.sim.command(*id, command);
            }
        }
        self.sim.step_frame();
        self.referee.update(&mut self.sim);
    }

    fn environment(&self, step_ms: u32) -> vss::Environment {
        let mut state = self.sim.state();
        state.robots.retain(|r| !self.off.contains(&r.id));
        vss::Environment {
            step: step_ms,
            frame: Some(vss::convert::frame_message(
                &state,
                self.profile.ball.radius(),
            )),
            field: Some(vss::convert::field_message(&self.profile)),
            goals_blue: self.referee.score(TeamColor::Blue),
            goals_yellow: self.referee.score(TeamColor::Yellow),
        }
    }
}

/// The body of each robot: the profile's goalkeeper frame for robot 0, players after.
fn team_frames(profile: &field::Profile) -> Vec<RobotFrame> {
    (0..profile.robots_per_team)
        .map(|n| {
            if n == 0 {
                profile.frames.goalkeeper
            } else {
                profile.frames.player
            }
        })
        .collect()
}

/// Serves until `duration` (forever when `None`).
pub fn serve(config: &ServeConfig) -> std::io::Result<ServeReport> {
    config
        .faults
        .for_served_simulator()
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    let duration = config.duration.unwrap_or(f64::INFINITY);
    // The embedded referee plays one half as long as the serve (FIRASim has no halves).
    let mut game = Game::new(config, duration.min(1e9));
    let first = config
        .environment_to
        .first()
        .copied()
        .unwrap_or(SocketAddr::from(([224, 0, 0, 1], 10002)));
    let out = vss::net::sender(first, config.interface, 1)?;
    let commands = vss::net::receiver(config.commands, config.interface)?;
    let mut report = ServeReport::default();
    let mut heard = [false, false];
    let mut buf = vec![0u8; 65_536];
    let speed = config.speed.max(1e-3);
    let started = Instant::now();
    let mut last_positions: Vec<(RobotId, Vec2)> = Vec::new();
    while (report.steps as f64) * STEP < duration - 1e-9 {
        // In lock-step, the commands of each team heard from before stepping. Before
        // anyone is heard, once the first Environment is out: both teams, for up to a
        // second, so that clients slow to start (a loaded machine) do not find a burst
        // of steps played without them.
        let starting = config.lockstep && report.steps == 1 && heard == [false, false];
        let mut waiting = if starting {
            [true, true]
        } else if config.lockstep && report.steps > 0 {
            heard
        } else {
            [false, false]
        };
        let deadline = Instant::now() + Duration::from_millis(if starting { 1000 } else { 200 });
        loop {
            let wait = if waiting.iter().any(|w| *w) {
                deadline.saturating_duration_since(Instant::now())
            } else {
                Duration::ZERO
            };
            let Some((len, _)) = vss::net::receive(&commands, &mut buf, wait)? else {
                break;
            };
            let mut from = [false, false];
            if !game.take(&buf[..len], &mut report, &mut from) {
                report.bad_datagrams += 1;
            }
            for team in 0..2 {
                heard[team] |= from[team];
                waiting[team] &= !from[team];
            }
            if waiting.iter().all(|w| !*w) && wait > Duration::ZERO {
                // Everyone answered: take whatever else is queued, then step.
                waiting = [false, false];
            }
            if Instant::now() >= deadline {
                waiting = [false, false];
            }
        }
        game.step();
        report.steps += 1;
        let state = game.sim.state();
        for r in &state.robots {
            let p = r.pose.position;
            match last_positions.iter_mut().find(|(id, _)| *id == r.id) {
                Some(entry) => {
                    report.distance_m[r.id.team.index()] += (p - entry.1).norm() / 1000.0;
                    entry.1 = p;
                }
                None => last_positions.push((r.id, p)),
            }
        }
        let step_ms = (report.steps as f64 * STEP * 1000.0)
            .round()
            .min(u32::MAX as f64) as u32;
        let environment = game.environment(step_ms);
        // The faults: an Environment lost, blacked out or late sends nothing this step,
        // or an older one.
        let environment = match game.injector.as_mut() {
            None => Some(environment),
            Some(injector) => injector
                .perceive(Published {
                    t: state.t,
                    environment,
                })
                .map(|p| p.environment),
        };
        if let Some(environment) = environment {
            let bytes = environment.encode_to_vec();
            for to in &config.environment_to {
                let _ = out.send_to(&bytes, to);
            }
            report.environments += 1;
        }
        if !config.lockstep {
            let due = report.steps as f64 / RATE / speed;
            let ahead = due - started.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead));
            }
        }
    }
    report.goals = [
        game.referee.score(TeamColor::Blue),
        game.referee.score(TeamColor::Yellow),
    ];
    report.steps_per_second = report.steps as f64 / started.elapsed().as_secs_f64().max(1e-9);
    report.faults = game.injector.as_ref().map(|i| i.counts());
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vss_field() -> FieldProfile {
        FieldProfile::Vss3v3
    }

    fn config() -> ServeConfig {
        ServeConfig {
            field: vss_field(),
            seed: 7,
            environment_to: Vec::new(),
            commands: "127.0.0.1:0".parse().unwrap(),
            speed: 1.0,
            lockstep: false,
            duration: Some(1.0),
            interface: None,
            faults: faults::FaultSpec::default(),
        }
    }

    #[test]
    fn wheel_commands_are_held_and_drive_the_robot() {
        let mut game = Game::new(&config(), 10.0);
        let mut report = ServeReport::default();
        let mut heard = [false; 2];
        let id = RobotId::new(TeamColor::Yellow, 1);
        let before = game.sim.state().robot(id).unwrap().pose;
        let packet = vss::Packet {
            cmd: Some(vss::Commands {
                robot_commands: vec![vss::Command {
                    id: 1,
                    yellowteam: true,
                    wheel_left: 20.0,
                    wheel_right: 20.0,
                }],
            }),
            replace: None,
        };
        assert!(game.take(&packet.encode_to_vec(), &mut report, &mut heard));
        assert_eq!(heard, [false, true]);
        // One command, then a second of steps: it keeps driving (held, no timeout).
        for _ in 0..62 {
            game.step();
        }
        let after = game.sim.state().robot(id).unwrap().pose;
        let moved = (after.position - before.position).norm();
        assert!(moved > 200.0, "moved {moved} mm");
    }

    #[test]
    fn blue_defends_minus_x_for_the_whole_serve() {
        // A serve of 4 s: past its middle (where a two-half match swaps sides) a ball in
        // the -x goal is still yellow's goal, and blue still attacks +x.
        let mut game = Game::new(&config(), 4.0);
        for _ in 0..150 {
            game.step();
        }
        assert!(game.sim.time() > 2.0);
        assert_eq!(game.referee.attack_sign(TeamColor::Blue), 1.0);
        let f = game.profile.field;
        game.sim
            .place_ball(Vec2::new(-f.half_length() - 60.0, 0.0), Vec2::zeros());
        game.step();
        assert_eq!(game.referee.score(TeamColor::Yellow), 1);
        assert_eq!(game.referee.score(TeamColor::Blue), 0);
        assert_eq!(game.environment(0).goals_yellow, 1);
    }

    #[test]
    fn replacements_read_degrees_and_turnon_false_takes_a_robot_out() {
        let mut game = Game::new(&config(), 10.0);
        let mut report = ServeReport::default();
        let mut heard = [false; 2];
        let replace = |turnon: bool| vss::Packet {
            cmd: None,
            replace: Some(vss::Replacement {
                ball: Some(vss::BallReplacement {
                    x: 0.3,
                    y: 0.2,
                    ..Default::default()
                }),
                robots: vec![vss::RobotReplacement {
                    position: Some(vss::Robot {
                        robot_id: 2,
                        x: -0.45,
                        y: 0.25,
                        orientation: 90.0,
                        ..Default::default()
                    }),
                    yellowteam: false,
                    turnon,
                }],
            }),
        };
        assert!(game.take(&replace(true).encode_to_vec(), &mut report, &mut heard));
        let env = game.environment(16);
        let frame = env.frame.unwrap();
        let robot = frame.robots_blue.iter().find(|r| r.robot_id == 2).unwrap();
        assert!(
            (robot.x + 0.45).abs() < 1e-6
                && (robot.orientation - std::f64::consts::FRAC_PI_2).abs() < 1e-6
        );
        assert!((frame.ball.unwrap().x - 0.3).abs() < 1e-6);
        assert!(game.take(&replace(false).encode_to_vec(), &mut report, &mut heard));
        let frame = game.environment(32).frame.unwrap();
        assert!(frame.robots_blue.iter().all(|r| r.robot_id != 2));
        assert_eq!(frame.robots_blue.len(), game.profile.robots_per_team - 1);
    }

    #[test]
    fn garbage_is_refused_and_changes_nothing() {
        let mut game = Game::new(&config(), 10.0);
        let before = game.environment(0);
        let mut report = ServeReport::default();
        let mut heard = [false; 2];
        assert!(!game.take(&[0xff, 0xff, 0xff], &mut report, &mut heard));
        let nan = vss::Packet {
            cmd: Some(vss::Commands {
                robot_commands: vec![vss::Command {
                    id: 0,
                    wheel_left: f64::NAN,
                    ..Default::default()
                }],
            }),
            replace: None,
        };
        assert!(!game.take(&nan.encode_to_vec(), &mut report, &mut heard));
        assert!(game.held.is_empty());
        assert_eq!(game.environment(0), before);
    }

    /// Every blue robot gets wheel speeds `left`, `right` (rad/s).
    fn blue_drives(game: &mut Game, left: f64, right: f64) {
        let packet = vss::Packet {
            cmd: Some(vss::Commands {
                robot_commands: (0..3)
                    .map(|id| vss::Command {
                        id,
                        yellowteam: false,
                        wheel_left: left,
                        wheel_right: right,
                    })
                    .collect(),
            }),
            replace: None,
        };
        let (mut report, mut heard) = (ServeReport::default(), [false; 2]);
        assert!(game.take(&packet.encode_to_vec(), &mut report, &mut heard));
    }

    #[test]
    fn a_dead_robot_stops_and_hears_nothing_while_the_others_drive_on() {
        let faults = faults::FaultSpec::parse("dead-robot=1@0.5s").unwrap();
        let mut game = Game::new(&ServeConfig { faults, ..config() }, 10.0);
        blue_drives(&mut game, 20.0, 20.0);
        let pose = |game: &Game, n| {
            game.sim
                .state()
                .robot(RobotId::new(TeamColor::Blue, n))
                .unwrap()
                .pose
                .position
        };
        for _ in 0..45 {
            game.step();
        }
        let (dead_at, alive_at) = (pose(&game, 1), pose(&game, 2));
        // Commands again after its death: they never reach it. (Within 0.4 s, before
        // robot 2, driving up behind it, pushes it.)
        blue_drives(&mut game, 20.0, 20.0);
        for _ in 0..25 {
            game.step();
        }
        let rolled = (pose(&game, 1) - dead_at).norm();
        let drove = (pose(&game, 2) - alive_at).norm();
        assert!(rolled < 30.0, "the dead robot coasted {rolled} mm");
        assert!(drove > 120.0, "the live one drove {drove} mm");
        let counts = game.injector.as_ref().unwrap().counts();
        assert_eq!(counts.commands_to_dead, 1);
    }

    #[test]
    fn dropped_and_blacked_out_environments_are_counted_and_blackouts_are_empty() {
        let faults = faults::FaultSpec::parse("vision-dropout=0.3,blackout=0.5s@1s").unwrap();
        let mut injector: faults::Injector<Published> = faults::Injector::new(faults, 3);
        let mut game = Game::new(&config(), 10.0);
        let (mut sent, mut empty) = (0, 0);
        for step in 1..=180 {
            game.step();
            let published = Published {
                t: game.sim.time(),
                environment: game.environment(step * 16),
            };
            if let Some(p) = injector.perceive(published) {
                sent += 1;
                let frame = p.environment.frame.unwrap();
                if frame.ball.is_none() && frame.robots_blue.is_empty() {
                    empty += 1;
                }
            }
        }
        let counts = injector.counts();
        assert_eq!(sent + counts.frames_lost, 180);
        assert!((30..80).contains(&counts.frames_lost), "{counts:?}");
        assert!(counts.frames_blacked_out > 0 && empty as u64 <= counts.frames_blacked_out);
        assert!(empty > 10, "{empty} empty environments");
    }

    #[test]
    fn the_same_seed_plays_the_same_game() {
        let run = || {
            let mut game = Game::new(&config(), 10.0);
            blue_drives(&mut game, 30.0, 25.0);
            for _ in 0..200 {
                game.step();
            }
            game.environment(0).encode_to_vec()
        };
        assert_eq!(run(), run());
    }
}
