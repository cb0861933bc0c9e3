//! Whole-pipeline figures: simulated seconds per wall second for a whole match, and how
//! each association method keeps identities as detections get missed.

use engine::{Match, MatchConfig, MatchError, Perception};
use serde::Serialize;
use std::time::Instant;
use tracking::Association;

#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    pub perception: String,
    pub home: String,
    pub away: String,
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    /// Simulated seconds per wall second.
    pub speed: f64,
    /// Wall seconds a 600 s match takes at this speed.
    pub wall_s_per_600s_match: f64,
}

/// Plays `base` once per perception mode and measures it.
pub fn run(base: &MatchConfig, modes: &[Perception]) -> Result<Vec<BenchResult>, MatchError> {
    let mut results = Vec::new();
    for &perception in modes {
        let config = MatchConfig {
            perception,
            realtime: false,
            ..base.clone()
        };
        let game = Match::new(config.clone())?;
        let started = Instant::now();
        let report = game.run(|_| {});
        let wall = started.elapsed().as_secs_f64();
        let speed = report.sim_time_s / wall.max(1e-9);
        results.push(BenchResult {
            perception: perception.name().to_string(),
            home: config.home,
            away: config.away,
            sim_time_s: report.sim_time_s,
            wall_time_s: wall,
            speed,
            wall_s_per_600s_match: 600.0 / speed,
        });
    }
    Ok(results)
}

/// Identity swaps of one association method at one miss rate, over a whole match.
#[derive(Debug, Clone, Serialize)]
pub struct AssociationResult {
    pub association: String,
    pub miss_rate: f64,
    /// Swaps seen by the home team's tracker (which follows all the robots).
    pub swaps: u32,
    /// Share of robot-frames with an estimate more than 100 mm from its robot.
    pub wrong_robot_share: f64,
}

/// Plays `base` in `detections` mode once per method and miss rate and audits the
/// home team's tracker against the truth.
pub fn association(
    base: &MatchConfig,
    methods: &[Association],
    miss_rates: &[f64],
) -> Result<Vec<AssociationResult>, MatchError> {
    let mut results = Vec::new();
    for &miss_rate in miss_rates {
        for &association in methods {
            let config = MatchConfig {
                perception: Perception::Detections,
                association,
                realtime: false,
                noise: sim::DetectionNoise {
                    miss_rate,
                    ..base.noise
                },
                ..base.clone()
            };
            let game = Match::new(config)?;
            let report = game.run(|_| {});
            let audit = report.tracking.map(|t| t.home).unwrap_or_default();
            results.push(AssociationResult {
                association: association.name().to_string(),
                miss_rate,
                swaps: audit.swaps,
                wrong_robot_share: audit.wrong_robot_frames as f64
                    / audit.robot_frames.max(1) as f64,
            });
        }
    }
    Ok(results)
}

/// The cost of vision on one 640x480 frame with 11 objects and ~100 specks.
#[derive(Debug, Clone, Serialize)]
pub struct VisionBench {
    pub frames: usize,
    /// Mean time of the whole pipeline (classify, segment, assemble), ms per frame.
    pub vision_ms: f64,
    /// Mean time to read every byte of a frame once, the floor, ms per frame.
    pub read_once_ms: f64,
    /// Mean time to render a frame over the last one (as a match does), ms.
    pub render_ms: f64,
    /// Of that, what a frame costs with nothing on the field: the sensor noise's pass over
    /// the image and the specks, ms; the rest is painting the robots and the ball.
    pub render_empty_ms: f64,
}

/// Renders `frames` random scenes and times vision over them `rounds` times.
pub fn vision(frames: usize, rounds: usize, seed: u64) -> VisionBench {
    use rand::SeedableRng;
    let profile = field::FieldProfile::Robocup97.profile();
    let config = vision::VisionConfig::default();
    let mut renderer =
        sim::Renderer::new(&profile, config.camera, sim::CameraNoise::default(), seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let scenes: Vec<field::WorldState> = (0..frames)
        .map(|k| sim::scenes::random_scene(&profile, &mut rng, k as f64 / 30.0))
        .collect();
    // Only the rendering is timed: each frame is drawn over the last one, as in a
    // match, and its copy for the vision rounds is made outside the clock.
    let mut images = Vec::with_capacity(frames);
    let mut render_s = 0.0;
    for scene in &scenes {
        let started = Instant::now();
        let (frame, _, _) = renderer.render_frame(scene);
        render_s += started.elapsed().as_secs_f64();
        images.push(frame.clone());
    }
    let render_ms = render_s * 1000.0 / frames as f64;
    // The same frames with no robot and the ball far outside the image.
    let empty = field::WorldState {
        t: 0.0,
        ball: field::BallState {
            position: field::Vec2::new(1e6, 1e6),
            velocity: field::Vec2::zeros(),
        },
        robots: Vec::new(),
    };
    let started = Instant::now();
    for _ in 0..frames {
        std::hint::black_box(renderer.render_frame(&empty).0.rgb.len());
    }
    let render_empty_ms = started.elapsed().as_secs_f64() * 1000.0 / frames as f64;
    let mut pipeline = vision::Vision::new(config);
    let mut found = 0usize;
    let started = Instant::now();
    for _ in 0..rounds {
        for image in &images {
            found += pipeline.process(image).map(|s| s.robots.len()).unwrap_or(0);
        }
    }
    let vision_ms = started.elapsed().as_secs_f64() * 1000.0 / (frames * rounds) as f64;
    let started = Instant::now();
    let mut sum = 0u64;
    for _ in 0..rounds {
        for image in &images {
            // Eight bytes at a time: the fastest honest way to touch every byte.
            let words = image.rgb.chunks_exact(8).fold(0u64, |acc, w| {
                acc.wrapping_add(u64::from_le_bytes([
                    w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7],
                ]))
            });
            sum = sum.wrapping_add(words);
        }
    }
    let read_once_ms = started.elapsed().as_secs_f64() * 1000.0 / (frames * rounds) as f64;
    // Keep the work from being optimised away.
    std::hint::black_box((found, sum));
    VisionBench {
        frames,
        vision_ms,
        read_once_ms,
        render_ms,
        render_empty_ms,
    }
}

/// The cost of one robot's control decision: obstacle avoidance among 9 other robots,
/// the reactive control law and the wheel limits.
#[derive(Debug, Clone, Serialize)]
pub struct SkillBench {
    pub decisions: usize,
    /// Mean time per decision, microseconds.
    pub decision_us: f64,
}

pub fn skills(decisions: usize, seed: u64) -> SkillBench {
    use rand::{RngExt, SeedableRng};
    let profile = field::FieldProfile::Robocup97.profile();
    let f = profile.field;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut spot = || {
        field::Vec2::new(
            (rng.random::<f64>() - 0.5) * 2400.0,
            (rng.random::<f64>() - 0.5) * 1300.0,
        )
    };
    // A few hundred situations, cycled through, so the inputs are not constant.
    let situations: Vec<(field::Pose, field::Vec2, Vec<skills::Obstacle>)> = (0..256)
        .map(|k| {
            let me = spot();
            let obstacles = (0..9)
                .map(|_| skills::Obstacle {
                    position: spot(),
                    radius: field::RobotFrame::Base.bounding_radius(),
                })
                .collect();
            (
                field::Pose::new(me.x, me.y, k as f64 * 0.1),
                spot(),
                obstacles,
            )
        })
        .collect();
    let gains = skills::ControlGains::default();
    let params = skills::AvoidanceParams::default();
    let radius = field::RobotFrame::Base.bounding_radius();
    let started = Instant::now();
    let mut sink = 0.0;
    for k in 0..decisions {
        let (pose, target, obstacles) = &situations[k % situations.len()];
        let aim =
            skills::intermediate_target(pose.position, radius, *target, obstacles, &f, &params);
        let command = skills::go_to_point(pose, aim, &gains)
            .map(|c| skills::within_limits(c, &profile.robot))
            .unwrap_or(field::RobotCommand::STOP);
        sink += command.wheel_speeds(profile.robot.wheel_base).0;
    }
    let decision_us = started.elapsed().as_secs_f64() * 1e6 / decisions.max(1) as f64;
    std::hint::black_box(sink);
    SkillBench {
        decisions,
        decision_us,
    }
}

/// The cost of the whole team's decision for one frame.
#[derive(Debug, Clone, Serialize)]
pub struct TeamBench {
    pub team: String,
    pub frames: usize,
    /// Microseconds for all five brains of one frame (roles, modes, pass and shot
    /// evaluation, skills, avoidance).
    pub frame_us: f64,
}

/// Times `team`'s five brains deciding `frames` frames of random scenes (seeded), the
/// scenes seen through exact world models with a moving ball.
pub fn team(name: &str, frames: usize, seed: u64) -> Result<TeamBench, team::UnknownTeam> {
    use rand::{RngExt, SeedableRng};
    let profile = field::FieldProfile::Robocup97.profile();
    let built = team::team_by_name(name, &team::TeamOptions::default())?;
    let mut brains: Vec<Box<dyn team::Brain>> = (0..profile.robots_per_team)
        .map(|n| built.brain(n as u8, &profile))
        .collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let models: Vec<tracking::WorldModel> = (0..256)
        .map(|_| {
            let mut state = sim::scenes::random_scene(&profile, &mut rng, 0.0);
            state.ball.velocity = field::Vec2::new(
                (rng.random::<f64>() - 0.5) * 1600.0,
                (rng.random::<f64>() - 0.5) * 1600.0,
            );
            tracking::WorldModel::from_truth(&state, &profile, field::TeamColor::Blue, 1.0)
        })
        .collect();
    let period = profile.frame_period();
    let started = Instant::now();
    let mut sink = 0.0;
    for k in 0..frames {
        let mut model = models[k % models.len()].clone();
        model.t = k as f64 * period;
        for brain in &mut brains {
            sink += brain
                .decide(&model)
                .wheel_speeds(profile.robot.wheel_base)
                .0;
        }
    }
    let frame_us = started.elapsed().as_secs_f64() * 1e6 / frames.max(1) as f64;
    std::hint::black_box(sink);
    Ok(TeamBench {
        team: name.to_string(),
        frames,
        frame_us,
    })
}

/// The command server's throughput and the radio's capacity.
#[derive(Debug, Clone, Serialize)]
pub struct ServerBench {
    pub commands: usize,
    /// Authenticated agent commands received and admitted per second on loopback.
    pub commands_per_s: f64,
    /// Commands per second per robot the 40 kbit/s link carries for five robots.
    pub radio_rate_addressed: f64,
    pub radio_rate_broadcast: f64,
    /// Whether 30 commands a second per robot (one per camera frame) fit.
    pub thirty_per_robot_fit: bool,
}

/// Sends `commands` signed commands from a client thread to a server socket on loopback
/// and admits them (decode, tag, registration, replay and staleness checks, clamping).
pub fn server(commands: usize) -> std::io::Result<ServerBench> {
    use command::{Admission, AgentCommand, LinkConfig, TeamKey};
    use std::net::UdpSocket;
    let profile = field::FieldProfile::Robocup97.profile();
    let key = TeamKey::new(b"bench key".to_vec());
    let mut admission = Admission::new(profile.robot, u64::MAX);
    admission.register(field::TeamColor::Blue, key.clone(), &[0, 1, 2, 3, 4]);
    let server = UdpSocket::bind("127.0.0.1:0")?;
    server.set_read_timeout(Some(std::time::Duration::from_millis(200)))?;
    let addr = server.local_addr()?;
    let datagrams: Vec<[u8; command::protocol::COMMAND_LEN]> = (0..commands)
        .map(|i| {
            AgentCommand {
                robot: field::RobotId::new(field::TeamColor::Blue, (i % 5) as u8),
                seq: i as u64 + 1,
                frame: i as u64,
                command: field::RobotCommand::Wheels {
                    left: 300.0,
                    right: 310.0,
                },
            }
            .encode(&key)
        })
        .collect();
    let started = Instant::now();
    let client = std::thread::spawn(move || -> std::io::Result<()> {
        let socket = UdpSocket::bind("127.0.0.1:0")?;
        for (i, d) in datagrams.iter().enumerate() {
            socket.send_to(d, addr)?;
            // Keep the kernel's receive buffer from overflowing.
            if i % 64 == 63 {
                std::thread::yield_now();
            }
        }
        Ok(())
    });
    let mut buf = [0u8; 2048];
    let mut admitted = 0usize;
    let mut frame = 0u64;
    let mut last = started;
    while let Ok(n) = server.recv(&mut buf) {
        frame += 1;
        if admission
            .admit(&buf[..n], frame + commands as u64)
            .is_some()
        {
            admitted += 1;
            last = Instant::now();
        }
        if admitted == commands {
            break;
        }
    }
    // Datagrams the kernel dropped under the burst end the run by a timeout, not counted.
    let elapsed = (last - started).as_secs_f64();
    let _ = client.join();
    let link = LinkConfig::default();
    let addressed = link.command_rate(5, false);
    Ok(ServerBench {
        commands: admitted,
        commands_per_s: admitted as f64 / elapsed.max(1e-9),
        radio_rate_addressed: addressed,
        radio_rate_broadcast: link.command_rate(5, true),
        thirty_per_robot_fit: addressed >= 30.0,
    })
}
