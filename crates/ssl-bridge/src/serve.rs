//! Our simulator as an SSL simulator for other teams' software (`robosoccer sim --serve`):
//! it publishes `SSL_WrapperPacket` detections (truth with the detection noise) and the
//! embedded referee's `Referee` messages, and takes `RobotControl` on the blue and yellow
//! control ports (answering `RobotControlResponse`), at real time or faster.

use crate::log::referee_message;
use field::{FieldProfile, RobotCommand, RobotFrame, RobotId, TeamColor};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use sim::{perception, DetectionNoise, Referee, SimConfig, Simulator};
use ssl::convert::{detection, geometry};
use ssl::prost::Message;
use ssl::proto;
use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

#[derive(Debug, Clone)]
pub struct ServeConfig {
    pub field: FieldProfile,
    pub seed: u64,
    /// Where the detections go (a multicast group, or unicast addresses).
    pub vision_to: Vec<SocketAddr>,
    pub referee_to: Vec<SocketAddr>,
    /// Where robot control is received: blue, yellow.
    pub control: [SocketAddr; 2],
    /// Where `SimulatorCommand` (teleports, speed) is received.
    pub simulator_control: SocketAddr,
    /// Where grSim packets (commands and replacements) are received.
    pub grsim: SocketAddr,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// Seconds to play; the profile's match when `None`.
    pub duration: Option<f64>,
    pub noise: DetectionNoise,
    /// The network interface for multicast (any when `None`).
    pub interface: Option<std::net::Ipv4Addr>,
    /// Wait each frame (up to 200 ms) for the commands of every team heard from so far.
    pub lockstep: bool,
    /// Detections from the simulated camera and colour vision instead of truth + noise
    /// (robocup97 only).
    pub camera: bool,
    /// Faults struck on the published vision and on blue's commands (`--faults`; no
    /// `brain-crash`: the brains are not ours).
    pub faults: faults::FaultSpec,
}

/// What `sim --serve` did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ServeReport {
    pub frames: u64,
    pub vision_packets: u64,
    /// Robot commands applied, blue and yellow.
    pub commands: [u64; 2],
    /// Kicks that sent the ball (a command asking for a kick, with the ball at the
    /// robot's kicker), blue and yellow. Chip kicks are kicked flat: our ball stays on the
    /// ground.
    pub kicks: [u64; 2],
    /// Datagrams on the control ports that were not RobotControl.
    pub bad_datagrams: u64,
    /// Teleports done through SimulatorCommand or grSim replacements.
    pub teleports: u64,
    pub score: [u32; 2],
    /// How far each team's robots travelled, metres.
    pub distance_m: [f64; 2],
    /// What `--faults` injected.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub faults: Option<faults::FaultCounts>,
}

/// The SSL command for a robot of ours: local velocity (forward, left, angular; the
/// simulator drops the sideways part for a differential drive), global velocity turned
/// into the robot's frame; wheel velocities are refused.
fn to_command(c: &proto::RobotCommand, heading: f64) -> Option<RobotCommand> {
    use proto::robot_move_command::Command;
    match c.move_command.as_ref()?.command.as_ref()? {
        Command::LocalVelocity(v) => Some(local(v.forward, v.left, v.angular)),
        Command::GlobalVelocity(v) => {
            let (x, y) = (v.x as f64, v.y as f64);
            let forward = x * heading.cos() + y * heading.sin();
            let left = -x * heading.sin() + y * heading.cos();
            Some(local(forward as f32, left as f32, v.angular))
        }
        Command::WheelVelocity(_) => None,
    }
}

/// A local velocity in the protocols' units (m/s, rad/s) as our command.
fn local(forward: f32, left: f32, angular: f32) -> RobotCommand {
    RobotCommand::Local {
        forward: forward as f64 * 1000.0,
        left: left as f64 * 1000.0,
        omega: angular as f64,
    }
}

/// Serves until the match (or `duration`) is over.
pub fn serve(config: &ServeConfig) -> std::io::Result<ServeReport> {
    config
        .faults
        .for_served_simulator()
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidInput, e))?;
    let profile = config.field.profile();
    let n = profile.robots_per_team;
    let frames = vec![RobotFrame::Base; n];
    let mut sim = Simulator::new(
        &profile,
        [&frames, &frames],
        SimConfig::default(),
        config.seed,
    );
    let duration = config.duration.unwrap_or(profile.rules.match_duration());
    let kickoff = [false, true].map(|k| profile.default_kickoff_positions(n, k));
    let mut referee = Referee::new(&profile, duration, [kickoff.clone(), kickoff]);
    referee.start(&mut sim);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed ^ 0x55_1a_5e_7e);
    let vision = ssl::net::sender(
        config
            .vision_to
            .first()
            .copied()
            .unwrap_or(SocketAddr::from(([127, 0, 0, 1], 10020))),
        config.interface,
        1,
    )?;
    let control = [
        ssl::net::receiver(config.control[0], config.interface)?,
        ssl::net::receiver(config.control[1], config.interface)?,
    ];
    let simulator_control = ssl::net::receiver(config.simulator_control, config.interface)?;
    let grsim = ssl::net::receiver(config.grsim, config.interface)?;
    let mut camera = if config.camera {
        if config.field != FieldProfile::Robocup97 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "camera vision sees the robocup97 field only",
            ));
        }
        let vision_config = vision::VisionConfig::default();
        Some((
            sim::Renderer::new(
                &profile,
                vision_config.camera,
                sim::CameraNoise::default(),
                config.seed ^ 0x00ca_3e7a,
            ),
            vision::Vision::new(vision_config),
        ))
    } else {
        None
    };
    // Teams heard from (lock-step waits for them).
    let mut heard = [false, false];
    let mut report = ServeReport::default();
    let mut speed = config.speed.max(1e-3);
    let mut paced_from = (Instant::now(), 0u64);
    let period = profile.frame_period();
    let mut buf = vec![0u8; 65_536];
    let mut last_positions: Vec<(RobotId, field::Vec2)> = Vec::new();
    let mut injector = (!config.faults.is_empty())
        .then(|| faults::Injector::new(config.faults.clone(), config.seed));
    // Whether a command to robot `id` gets through the faults (blue's radio only).
    let radio = |injector: &mut Option<faults::Injector>, t: f64, id: RobotId| match injector {
        Some(injector) if id.team == TeamColor::Blue => injector.reaches(t, id.number),
        _ => true,
    };
    let mut resets_seen = referee.resets();
    while !referee.is_finished(sim.time()) {
        let state = sim.state();
        // The simulator's own control: teleports and the speed.
        while let Some((len, from)) =
            ssl::net::receive(&simulator_control, &mut buf, Duration::ZERO)?
        {
            let Ok(command) = proto::SimulatorCommand::decode(&buf[..len]) else {
                report.bad_datagrams += 1;
                continue;
            };
            let mut errors = Vec::new();
            if let Some(control) = command.control {
                if let Some(ball) = control.teleport_ball {
                    let now = sim.state().ball;
                    let p = field::Vec2::new(
                        ball.x.map_or(now.position.x, |x| x as f64 * 1000.0),
                        ball.y.map_or(now.position.y, |y| y as f64 * 1000.0),
                    );
                    let v = field::Vec2::new(
                        ball.vx.unwrap_or(0.0) as f64 * 1000.0,
                        ball.vy.unwrap_or(0.0) as f64 * 1000.0,
                    );
                    sim.place_ball(p, v);
                    report.teleports += 1;
                }
                for robot in control.teleport_robot {
                    let team = match robot.id.team() {
                        proto::Team::Blue => TeamColor::Blue,
                        _ => TeamColor::Yellow,
                    };
                    let id = RobotId::new(team, robot.id.id.unwrap_or(0).min(255) as u8);
                    let now = sim
                        .state()
                        .robots
                        .iter()
                        .find(|r| r.id == id)
                        .map(|r| r.pose);
                    let Some(now) = now else {
                        errors.push(proto::SimulatorError {
                            code: Some("UNKNOWN_ROBOT".into()),
                            message: Some(format!("no robot {} {}", team.name(), id.number)),
                        });
                        continue;
                    };
                    let pose = field::Pose::new(
                        robot.x.map_or(now.position.x, |x| x as f64 * 1000.0),
                        robot.y.map_or(now.position.y, |y| y as f64 * 1000.0),
                        robot.orientation.map_or(now.heading, |o| o as f64),
                    );
                    if sim.place_robot(id, pose).is_ok() {
                        report.teleports += 1;
                    }
                }
                if let Some(s) = control
                    .simulation_speed
                    .filter(|s| s.is_finite() && *s > 0.0)
                {
                    speed = s as f64;
                    paced_from = (Instant::now(), report.frames);
                }
            }
            if command.config.is_some() {
                errors.push(proto::SimulatorError {
                    code: Some("UNSUPPORTED".into()),
                    message: Some("simulator configuration is not supported".into()),
                });
            }
            let response = proto::SimulatorResponse { errors };
            let _ = simulator_control.send_to(&response.encode_to_vec(), from);
        }
        // grSim's own packets: commands (forward, sideways and angular velocity) and
        // replacements.
        while let Some((len, _)) = ssl::net::receive(&grsim, &mut buf, Duration::ZERO)? {
            let Ok(packet) = proto::GrSimPacket::decode(&buf[..len]) else {
                report.bad_datagrams += 1;
                continue;
            };
            if let Some(commands) = packet.commands {
                let team = if commands.isteamyellow {
                    TeamColor::Yellow
                } else {
                    TeamColor::Blue
                };
                for c in &commands.robot_commands {
                    let id = RobotId::new(team, c.id.min(255) as u8);
                    let command = local(c.veltangent, c.velnormal, c.velangular);
                    if !radio(&mut injector, state.t, id) {
                        continue;
                    }
                    if sim.command(id, command).is_ok() {
                        report.commands[team.index()] += 1;
                    }
                    if sim.kick(id, c.kickspeedx as f64 * 1000.0) {
                        report.kicks[team.index()] += 1;
                    }
                }
            }
            if let Some(replacement) = packet.replacement {
                if let Some(ball) = replacement.ball {
                    let now = sim.state().ball.position;
                    sim.place_ball(
                        field::Vec2::new(
                            ball.x.map_or(now.x, |x| x * 1000.0),
                            ball.y.map_or(now.y, |y| y * 1000.0),
                        ),
                        field::Vec2::new(
                            ball.vx.unwrap_or(0.0) * 1000.0,
                            ball.vy.unwrap_or(0.0) * 1000.0,
                        ),
                    );
                    report.teleports += 1;
                }
                for r in replacement.robots {
                    let team = if r.yellowteam {
                        TeamColor::Yellow
                    } else {
                        TeamColor::Blue
                    };
                    let id = RobotId::new(team, r.id.min(255) as u8);
                    let pose = field::Pose::new(r.x * 1000.0, r.y * 1000.0, r.dir.to_radians());
                    if sim.place_robot(id, pose).is_ok() {
                        report.teleports += 1;
                    }
                }
            }
        }
        // Commands that came in since the last frame (in lock-step, waited for).
        for (i, socket) in control.iter().enumerate() {
            let team = TeamColor::BOTH[i];
            let mut got = false;
            loop {
                let wait = if config.lockstep && heard[i] && !got && report.frames > 0 {
                    Duration::from_millis(200)
                } else {
                    Duration::ZERO
                };
                let Some((len, from)) = ssl::net::receive(socket, &mut buf, wait)? else {
                    break;
                };
                got = true;
                heard[i] = true;
                let Ok(message) = proto::RobotControl::decode(&buf[..len]) else {
                    report.bad_datagrams += 1;
                    continue;
                };
                let mut errors = Vec::new();
                for c in &message.robot_commands {
                    let id = RobotId::new(team, c.id.min(255) as u8);
                    if !radio(&mut injector, state.t, id) {
                        continue;
                    }
                    let heading = state
                        .robots
                        .iter()
                        .find(|r| r.id == id)
                        .map(|r| r.pose.heading);
                    match (heading, heading.and_then(|h| to_command(c, h))) {
                        (Some(_), Some(command)) if sim.command(id, command).is_ok() => {
                            report.commands[i] += 1;
                            let kick = c.kick_speed.unwrap_or(0.0) as f64 * 1000.0;
                            if sim.kick(id, kick) {
                                report.kicks[i] += 1;
                            }
                        }
                        _ => errors.push(proto::SimulatorError {
                            code: Some("UNSUPPORTED".into()),
                            message: Some(format!("robot {}: no such robot or command", c.id)),
                        }),
                    }
                }
                let response = proto::RobotControlResponse {
                    errors,
                    feedback: Vec::new(),
                };
                let _ = socket.send_to(&response.encode_to_vec(), from);
            }
        }
        sim.step_frame();
        referee.update(&mut sim);
        let state = sim.state();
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
        // What the cameras see, as ssl-vision sends it.
        let frame = match &mut camera {
            Some((renderer, vision)) => {
                let (image, _, _) = renderer.render_frame(&state);
                let mut frame = vision
                    .process(image)
                    .map(|seen| seen.detection_frame(state.t))
                    .unwrap_or_default();
                read_robot_numbers(&mut frame, &state);
                frame
            }
            None => perception::detect(&state, &profile.field, &config.noise, &mut rng),
        };
        if referee.resets() != resets_seen {
            resets_seen = referee.resets();
            if let Some(injector) = &mut injector {
                injector.restart();
            }
        }
        // A frame lost or still on its way sends nothing this frame.
        let frame = match &mut injector {
            None => Some(frame),
            Some(injector) => injector.perceive(frame),
        };
        let Some(frame) = frame else {
            report.frames += 1;
            pace(report.frames, paced_from, period, speed);
            continue;
        };
        let packet = proto::SslWrapperPacket {
            detection: Some(detection(&frame, report.frames as u32)),
            geometry: report.frames.is_multiple_of(30).then(|| geometry(&profile)),
            source: Some(proto::SslSource::Other as i32),
        };
        let bytes = packet.encode_to_vec();
        for to in &config.vision_to {
            let _ = vision.send_to(&bytes, to);
        }
        report.vision_packets += 1;
        if report.frames.is_multiple_of(3) {
            let message = referee_message(&referee, state.t, ["blue", "yellow"], 0);
            let bytes = message.encode_to_vec();
            for to in &config.referee_to {
                let _ = vision.send_to(&bytes, to);
            }
        }
        report.frames += 1;
        pace(report.frames, paced_from, period, speed);
    }
    report.faults = injector.map(|i| i.counts());
    report.score = [
        referee.score(TeamColor::Blue),
        referee.score(TeamColor::Yellow),
    ];
    let _: &UdpSocket = &control[0];
    Ok(report)
}

/// Sleeps until frame `frames` is due on the wall clock at the chosen speed.
fn pace(frames: u64, paced_from: (Instant, u64), period: f64, speed: f64) {
    let due = (frames - paced_from.1) as f64 * period / speed;
    let ahead = due - paced_from.0.elapsed().as_secs_f64();
    if ahead > 0.0 {
        std::thread::sleep(Duration::from_secs_f64(ahead));
    }
}

/// SSL vision reads each robot's number off its pattern; our colour vision (the paper's)
/// cannot, so the simulator lends it the number of the robot of that team within 60 mm of
/// each detection, as an SSL vision system would report it.
fn read_robot_numbers(frame: &mut field::DetectionFrame, state: &field::WorldState) {
    for d in &mut frame.robots {
        let at = field::Vec2::new(d.x, d.y);
        d.id = state
            .robots
            .iter()
            .filter(|r| r.id.team == d.team)
            .map(|r| (r.id.number, (r.pose.position - at).norm()))
            .filter(|(_, distance)| *distance < 60.0)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(number, _)| number);
    }
}
