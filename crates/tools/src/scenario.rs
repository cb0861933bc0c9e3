//! Skill scenarios (paper section 4.1): a robot, a situation, an expected outcome, over
//! many seeded random trials in the simulator, so that a change of gains can be checked
//! in one command (`robosoccer scenario`). With a [`Latency`] the skill decides on a
//! state seen that long ago, carried on to when its command acts (`crate::senses`).

use crate::senses::Senses;
use field::{FieldProfile, Pose, RobotFrame, RobotId, TeamColor, Vec2};
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use sim::{Latency, SimConfig, Simulator};
use skills::{go_to_point, within_limits, ControlGains};

/// The outcome of a scenario's trials.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioReport {
    pub scenario: String,
    pub trials: usize,
    pub successes: usize,
    pub success_rate: f64,
    /// Mean time to success, over the successful trials, s.
    pub mean_time_s: f64,
    /// Figures of this scenario.
    #[serde(flatten)]
    pub figures: serde_json::Map<String, serde_json::Value>,
}

/// What one trial looked like, for figures: the robot's, the ball's and the other robots'
/// paths, the target, and the points the robot aimed at.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Trace {
    pub robot: Vec<Vec2>,
    pub ball: Vec<Vec2>,
    pub others: Vec<Vec<Vec2>>,
    pub target: Option<Vec2>,
    pub aims: Vec<Vec2>,
}

impl Trace {
    fn record(&mut self, state: &field::WorldState) {
        self.robot.push(state.robots[0].pose.position);
        self.ball.push(state.ball.position);
        for (k, r) in state.robots[1..].iter().enumerate() {
            if self.others.len() <= k {
                self.others.push(Vec::new());
            }
            self.others[k].push(r.pose.position);
        }
    }
}

/// The scenarios `trace` can draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Traced {
    Control,
    Collect,
    Intercept,
    Avoid,
}

/// One trial of a scenario, recorded.
pub fn trace(kind: Traced, seed: u64) -> Trace {
    let mut trace = Trace::default();
    match kind {
        Traced::Control => {
            goto_run(
                1,
                seed,
                &ControlGains::default(),
                Latency::NONE,
                Some(&mut trace),
            );
        }
        Traced::Collect => {
            collect_run(
                1,
                seed,
                false,
                &ControlGains::default(),
                Latency::NONE,
                Some(&mut trace),
            );
        }
        Traced::Intercept => {
            intercept_run(
                1,
                seed,
                &ControlGains::default(),
                Latency::NONE,
                Some(&mut trace),
            );
        }
        Traced::Avoid => {
            avoid_run(
                1,
                seed,
                false,
                &ControlGains::default(),
                Latency::NONE,
                Some(&mut trace),
            );
        }
    }
    trace
}

/// Go-to-point: from a random pose to a random target 200-1200 mm away (a third of them
/// behind the robot), within 20 mm in 10 s. A target behind must be reached driving
/// backwards (heading independence), not by turning round first.
pub fn goto(trials: usize, seed: u64, gains: &ControlGains, latency: Latency) -> ScenarioReport {
    goto_run(trials, seed, gains, latency, None)
}

fn goto_run(
    trials: usize,
    seed: u64,
    gains: &ControlGains,
    latency: Latency,
    mut trace: Option<&mut Trace>,
) -> ScenarioReport {
    let profile = FieldProfile::Robocup97.profile();
    let me = RobotId::new(TeamColor::Blue, 0);
    let f = profile.field;
    let (mut successes, mut total_time) = (0, 0.0);
    let (mut behind, mut behind_backwards, mut max_turn_behind) = (0, 0, 0.0f64);
    for trial in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
            seed.wrapping_mul(7919).wrapping_add(trial as u64),
        );
        let mut sim = Simulator::new(
            &profile,
            [&[RobotFrame::Base], &[]],
            SimConfig::default(),
            rng.random(),
        );
        let margin = 150.0;
        let inside = |r: &mut rand_chacha::ChaCha8Rng| {
            Vec2::new(
                (r.random::<f64>() - 0.5) * (f.length - 2.0 * margin),
                (r.random::<f64>() - 0.5) * (f.width - 2.0 * margin),
            )
        };
        let (start, target) = loop {
            let s = inside(&mut rng);
            let t = inside(&mut rng);
            let d = (t - s).norm();
            if (200.0..=1200.0).contains(&d) {
                break (s, t);
            }
        };
        let bearing = (target - start).y.atan2((target - start).x);
        // A third of the targets straight-ish behind the robot.
        let heading = if trial % 3 == 0 {
            bearing + std::f64::consts::PI + (rng.random::<f64>() - 0.5) * 0.8
        } else {
            (rng.random::<f64>() - 0.5) * std::f64::consts::TAU
        };
        let is_behind = trial % 3 == 0;
        // The ball out of the way, in a corner.
        sim.place_ball(
            Vec2::new(f.half_length() - 60.0, f.half_width() - 60.0),
            Vec2::zeros(),
        );
        let _ = sim.place_robot(me, Pose::new(start.x, start.y, heading));
        let heading0 = field::normalize_angle(heading);
        let mut senses = Senses::new(latency, &profile, seed.wrapping_add(trial as u64));
        let (mut reached, mut backwards_frames, mut frames, mut turned) = (None, 0, 0, 0.0f64);
        let frames_max = (10.0 * profile.camera_rate) as usize;
        for k in 0..frames_max {
            let state = sim.state();
            if let Some(t) = trace.as_deref_mut() {
                t.record(&state);
                t.target = Some(target);
            }
            let robot = state.robots[0];
            if (robot.pose.position - target).norm() <= 20.0 {
                reached = Some(k as f64 / profile.camera_rate);
                break;
            }
            let forward = robot
                .velocity
                .dot(&field::geometry::unit(robot.pose.heading));
            frames += 1;
            backwards_frames += usize::from(forward < -1.0);
            turned = turned.max(field::normalize_angle(robot.pose.heading - heading0).abs());
            let seen = senses.see(&sim).robots[0];
            let command = go_to_point(&seen.pose, target, gains)
                .map(|c| within_limits(c, &profile.robot))
                .unwrap_or(field::RobotCommand::STOP);
            senses.command(&mut sim, me, command);
            senses.step_frame(&mut sim);
        }
        if let Some(t) = reached {
            successes += 1;
            total_time += t;
        }
        if is_behind {
            behind += 1;
            let mostly_backwards = frames > 0 && backwards_frames * 2 > frames;
            if reached.is_some() && mostly_backwards && turned < std::f64::consts::FRAC_PI_2 {
                behind_backwards += 1;
            }
            max_turn_behind = max_turn_behind.max(turned);
        }
    }
    let mut figures = serde_json::Map::new();
    figures.insert("targets_behind".into(), behind.into());
    figures.insert("reached_backwards".into(), behind_backwards.into());
    figures.insert("max_turn_behind_rad".into(), max_turn_behind.into());
    ScenarioReport {
        scenario: "goto".into(),
        trials,
        successes,
        success_rate: successes as f64 / trials.max(1) as f64,
        mean_time_s: if successes > 0 {
            total_time / successes as f64
        } else {
            0.0
        },
        figures,
    }
}

/// A fresh simulator with `ours` blue robots and `theirs` yellow ones (base frames), all
/// parked out of the way, and the ball in a corner.
fn world(ours: usize, theirs: usize, seed: u64) -> Simulator {
    let profile = FieldProfile::Robocup97.profile();
    let f = profile.field;
    let (a, b) = (vec![RobotFrame::Base; ours], vec![RobotFrame::Base; theirs]);
    let mut sim = Simulator::new(&profile, [&a, &b], SimConfig::default(), seed);
    sim.place_ball(
        Vec2::new(f.half_length() - 60.0, f.half_width() - 60.0),
        Vec2::zeros(),
    );
    sim
}

fn report(
    name: &str,
    trials: usize,
    successes: usize,
    total_time: f64,
    figures: serde_json::Map<String, serde_json::Value>,
) -> ScenarioReport {
    ScenarioReport {
        scenario: name.into(),
        trials,
        successes,
        success_rate: successes as f64 / trials.max(1) as f64,
        mean_time_s: if successes > 0 {
            total_time / successes as f64
        } else {
            0.0
        },
        figures,
    }
}

/// Obstacle avoidance: 1 to 4 robots stand (or, with `moving`, wander) between a random
/// start and a target 900-1500 mm away; the robot must reach the target (within 20 mm,
/// in 10 s) touching none of them.
pub fn avoid(
    trials: usize,
    seed: u64,
    moving: bool,
    gains: &ControlGains,
    latency: Latency,
) -> ScenarioReport {
    avoid_run(trials, seed, moving, gains, latency, None)
}

fn avoid_run(
    trials: usize,
    seed: u64,
    moving: bool,
    gains: &ControlGains,
    latency: Latency,
    mut trace: Option<&mut Trace>,
) -> ScenarioReport {
    let profile = FieldProfile::Robocup97.profile();
    let f = profile.field;
    let gains = *gains;
    let params = skills::AvoidanceParams::default();
    let me = RobotId::new(TeamColor::Blue, 0);
    let my_radius = RobotFrame::Base.bounding_radius();
    let (mut successes, mut total_time, mut contact_trials) = (0, 0.0, 0);
    for trial in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
            seed.wrapping_mul(104_729).wrapping_add(trial as u64),
        );
        let n = 1 + trial % 4;
        let mut sim = world(1, n, rng.random());
        let (start, target) = loop {
            let s = Vec2::new(
                (rng.random::<f64>() - 0.5) * 2000.0,
                (rng.random::<f64>() - 0.5) * 1000.0,
            );
            let t = Vec2::new(
                (rng.random::<f64>() - 0.5) * 2000.0,
                (rng.random::<f64>() - 0.5) * 1000.0,
            );
            if (900.0..=1500.0).contains(&(t - s).norm()) {
                break (s, t);
            }
        };
        let dir = (target - start).normalize();
        let left = Vec2::new(-dir.y, dir.x);
        let _ = sim.place_robot(
            me,
            Pose::new(
                start.x,
                start.y,
                (rng.random::<f64>() - 0.5) * std::f64::consts::TAU,
            ),
        );
        let length = (target - start).norm();
        let mut headings = Vec::new();
        for k in 0..n {
            // Spread along the way, near the line.
            let along = length * (0.25 + 0.5 * (k as f64 + rng.random::<f64>()) / n as f64);
            let across = (rng.random::<f64>() - 0.5) * 120.0;
            let p = start + dir * along + left * across;
            let h = rng.random::<f64>() * std::f64::consts::TAU;
            headings.push(h);
            let _ = sim.place_robot(
                RobotId::new(TeamColor::Yellow, k as u8),
                Pose::new(p.x, p.y, h),
            );
        }
        let (mut reached, mut touched) = (None, false);
        let mut avoider = skills::Avoider::default();
        let mut senses = Senses::new(latency, &profile, seed.wrapping_add(trial as u64));
        for frame in 0..(10.0 * profile.camera_rate) as usize {
            let state = sim.state();
            if let Some(t) = trace.as_deref_mut() {
                t.record(&state);
                t.target = Some(target);
            }
            if (state.robots[0].pose.position - target).norm() <= 20.0 {
                reached = Some(frame as f64 / profile.camera_rate);
                break;
            }
            let seen = senses.see(&sim);
            let robot = seen.robots[0];
            let obstacles: Vec<skills::Obstacle> = seen.robots[1..]
                .iter()
                .map(|r| skills::Obstacle {
                    position: r.pose.position,
                    radius: r.frame.bounding_radius(),
                })
                .collect();
            let aim = avoider.intermediate_target(
                robot.pose.position,
                my_radius,
                target,
                &obstacles,
                &f,
                &params,
            );
            if let Some(t) = trace.as_deref_mut() {
                t.aims.push(aim);
            }
            let command = go_to_point(&robot.pose, aim, &gains)
                .map(|c| within_limits(c, &profile.robot))
                .unwrap_or(field::RobotCommand::STOP);
            senses.command(&mut sim, me, command);
            if moving {
                for (k, h) in headings.iter().enumerate() {
                    // Slow, seeded wandering: forward and turning a little.
                    let omega = ((frame as f64) / 20.0 + h).sin() * 1.5;
                    let _ = sim.command(
                        RobotId::new(TeamColor::Yellow, k as u8),
                        field::RobotCommand::Velocity { v: 250.0, omega },
                    );
                }
            }
            senses.step_frame(&mut sim);
            touched |= sim.robot_contacts(me) > 0;
        }
        contact_trials += usize::from(touched);
        if let (Some(t), false) = (reached, touched) {
            successes += 1;
            total_time += t;
        }
    }
    let mut figures = serde_json::Map::new();
    figures.insert("moving_obstacles".into(), moving.into());
    figures.insert("trials_with_contact".into(), contact_trials.into());
    figures.insert(
        "contact_rate".into(),
        (contact_trials as f64 / trials.max(1) as f64).into(),
    );
    report(
        if moving { "avoid-moving" } else { "avoid" },
        trials,
        successes,
        total_time,
        figures,
    )
}

/// Unsticking: a robot driven by its own command into a wall (half the trials) or into
/// another robot (the other half) must free itself, backing 50 mm or more away from what
/// it pushed against, within 2 s.
pub fn unstick(trials: usize, seed: u64, gains: &ControlGains, latency: Latency) -> ScenarioReport {
    let profile = FieldProfile::Robocup97.profile();
    let f = profile.field;
    let gains = *gains;
    let params = skills::UnstickParams::default();
    let me = RobotId::new(TeamColor::Blue, 0);
    let (mut successes, mut total_time) = (0, 0.0);
    for trial in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
            seed.wrapping_mul(15_485_863).wrapping_add(trial as u64),
        );
        let mut sim = world(1, 1, rng.random());
        let against_wall = trial % 2 == 0;
        let x = (rng.random::<f64>() - 0.5) * 1800.0;
        let tilt = (rng.random::<f64>() - 0.5) * 0.6;
        let (start, heading, obstacle, push_to) = if against_wall {
            // The other robot far away; ours facing the side wall, touching it.
            let _ = sim.place_robot(
                RobotId::new(TeamColor::Yellow, 0),
                Pose::new(-1200.0, -600.0, 0.0),
            );
            let y = f.half_width() - 62.0;
            let p = Vec2::new(x, y);
            (
                p,
                std::f64::consts::FRAC_PI_2 + tilt,
                Vec2::new(x, f.half_width()),
                Vec2::new(x, f.half_width() + 400.0),
            )
        } else {
            // Pushing another robot that stands against the side wall.
            let other = Vec2::new(x, f.half_width() - 62.0);
            let _ = sim.place_robot(
                RobotId::new(TeamColor::Yellow, 0),
                Pose::new(other.x, other.y, 0.0),
            );
            let p = Vec2::new(x, other.y - 124.0);
            (
                p,
                std::f64::consts::FRAC_PI_2 + tilt,
                other,
                Vec2::new(x, f.half_width() + 400.0),
            )
        };
        let _ = sim.place_robot(me, Pose::new(start.x, start.y, heading));
        // The wall and the pinned robot both lie across the line y = const.
        let gap = |p: Vec2| obstacle.y - p.y;
        let start_gap = gap(start);
        let mut unsticker = skills::Unsticker::default();
        let mut senses = Senses::new(latency, &profile, seed.wrapping_add(trial as u64));
        let mut freed = None;
        for frame in 0..(2.0 * profile.camera_rate) as usize {
            let t = frame as f64 / profile.camera_rate;
            if gap(sim.state().robots[0].pose.position) >= start_gap + 50.0 {
                freed = Some(t);
                break;
            }
            let seen = senses.see(&sim);
            let robot = seen.robots[0];
            let obstacles: Vec<skills::Obstacle> = seen.robots[1..]
                .iter()
                .map(|r| skills::Obstacle {
                    position: r.pose.position,
                    radius: r.frame.bounding_radius(),
                })
                .collect();
            // The robot's own command pushes it into the obstacle ...
            let wanted =
                go_to_point(&robot.pose, push_to, &gains).unwrap_or(field::RobotCommand::STOP);
            // ... until unsticking takes over.
            let motion = skills::Motion::new(
                wanted,
                profile.robot.wheel_base,
                robot.velocity,
                &robot.pose,
            );
            let command = match unsticker.update(t, motion, &obstacles, &f, &params) {
                Some(escape) => escape.command(&params),
                None => wanted,
            };
            senses.command(&mut sim, me, within_limits(command, &profile.robot));
            senses.step_frame(&mut sim);
        }
        if let Some(t) = freed {
            successes += 1;
            total_time += t;
        }
    }
    report(
        "unstick",
        trials,
        successes,
        total_time,
        serde_json::Map::new(),
    )
}

/// The ball as the skills see it in these scenarios: exact, with the profile's rolling
/// friction for predictions.
fn ball_estimate(state: &field::WorldState, profile: &field::Profile) -> tracking::BallEstimate {
    let dt = profile.frame_period();
    tracking::BallEstimate {
        position: state.ball.position,
        velocity: state.ball.velocity,
        lambda: tracking::lambda_for_deceleration(
            state.ball.velocity.norm(),
            profile.ball.rolling_deceleration,
            dt,
        ),
        time_step: dt,
        covariance: [[0.0; 5]; 5],
    }
}

/// The command for a ball-handling action.
fn act(
    pose: &Pose,
    action: skills::BallAction,
    gains: &ControlGains,
    model: &field::RobotModel,
) -> field::RobotCommand {
    let gains = match action {
        skills::BallAction::GoTo(_) | skills::BallAction::Through(_) => *gains,
        skills::BallAction::GoToAt(_, speed) => ControlGains {
            alpha: gains.alpha.min(speed.max(50.0)),
            ..*gains
        },
    };
    go_to_point(pose, action.point(), &gains)
        .map(|c| within_limits(c, model))
        .unwrap_or(field::RobotCommand::STOP)
}

/// Where to drive the ball into the +x goal: inside it, level with the ball as far as the
/// posts let a robot's width through, so that the last push goes straight in.
fn shot_target(state: &field::WorldState, profile: &field::Profile) -> Vec2 {
    let f = profile.field;
    let room = (f.goal_width / 2.0 - RobotFrame::Base.width() / 2.0 - 20.0).max(0.0);
    Vec2::new(
        f.half_length() + f.goal_depth / 2.0,
        state.ball.position.y.clamp(-room, room),
    )
}

/// `command`, unless the robot is stuck: then the unsticking escape (paper 4.1: the
/// skills run with unsticking underneath).
fn unstuck(
    command: field::RobotCommand,
    unsticker: &mut skills::Unsticker,
    t: f64,
    robot: &field::RobotState,
    profile: &field::Profile,
) -> field::RobotCommand {
    let motion = skills::Motion::new(
        command,
        profile.robot.wheel_base,
        robot.velocity,
        &robot.pose,
    );
    let params = skills::UnstickParams::default();
    match unsticker.update(t, motion, &[], &profile.field, &params) {
        Some(escape) => within_limits(escape.command(&params), &profile.robot),
        None => command,
    }
}

/// The sizes ball handling needs, for a robot on the base frame.
fn base_bodies(profile: &field::Profile) -> skills::Bodies {
    skills::Bodies {
        robot_half_length: RobotFrame::Base.length() / 2.0,
        robot_radius: RobotFrame::Base.bounding_radius(),
        ball_radius: profile.ball.radius(),
    }
}

/// Plays blue robot 0 for up to `seconds`, asking `decide` what to do with the ball each
/// frame (given the state and the shot's target), with unsticking underneath; returns when
/// the ball went into the +x goal, if it did.
fn play_for_goal(
    sim: &mut Simulator,
    seconds: f64,
    gains: &ControlGains,
    senses: &mut Senses,
    mut trace: Option<&mut Trace>,
    mut decide: impl FnMut(&field::WorldState, Vec2) -> skills::BallAction,
) -> Option<f64> {
    let profile = *sim.profile();
    let me = RobotId::new(TeamColor::Blue, 0);
    let mut unsticker = skills::Unsticker::default();
    for frame in 0..(seconds * profile.camera_rate) as usize {
        let t = frame as f64 / profile.camera_rate;
        let state = sim.state();
        if let Some(trace) = trace.as_deref_mut() {
            trace.record(&state);
            trace.target = Some(shot_target(&state, &profile));
        }
        if in_goal(&state, &profile) {
            return Some(t);
        }
        let seen = senses.see(sim);
        let target = shot_target(&seen, &profile);
        let robot = seen.robots[0];
        let command = act(&robot.pose, decide(&seen, target), gains, &profile.robot);
        let command = unstuck(command, &mut unsticker, t, &robot, &profile);
        senses.command(sim, me, command);
        senses.step_frame(sim);
    }
    None
}

fn in_goal(state: &field::WorldState, profile: &field::Profile) -> bool {
    let f = profile.field;
    let b = state.ball.position;
    b.x > f.half_length() + profile.ball.radius() && b.y.abs() < f.goal_width / 2.0
}

/// Ball collection: a ball (still, or with `moving` rolling slowly at 150-300 mm/s)
/// somewhere in the attacking half, the robot elsewhere in it; the ball must go into the
/// empty goal at +x within 15 s.
pub fn collect(
    trials: usize,
    seed: u64,
    moving: bool,
    gains: &ControlGains,
    latency: Latency,
) -> ScenarioReport {
    collect_run(trials, seed, moving, gains, latency, None)
}

fn collect_run(
    trials: usize,
    seed: u64,
    moving: bool,
    gains: &ControlGains,
    latency: Latency,
    mut trace: Option<&mut Trace>,
) -> ScenarioReport {
    let profile = FieldProfile::Robocup97.profile();
    let f = profile.field;
    let gains = *gains;
    let params = skills::BallHandlingParams::default();
    let bodies = base_bodies(&profile);
    let me = RobotId::new(TeamColor::Blue, 0);
    let (mut successes, mut total_time) = (0, 0.0);
    for trial in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
            seed.wrapping_mul(32_452_843).wrapping_add(trial as u64),
        );
        let mut sim = world(1, 0, rng.random());
        let spot = |r: &mut rand_chacha::ChaCha8Rng| {
            Vec2::new(
                150.0 + r.random::<f64>() * (f.half_length() - 400.0),
                (r.random::<f64>() - 0.5) * (f.width - 300.0),
            )
        };
        let ball = spot(&mut rng);
        let robot = loop {
            let p = spot(&mut rng);
            if (p - ball).norm() > 250.0 {
                break p;
            }
        };
        let velocity = if moving {
            let a = rng.random::<f64>() * std::f64::consts::TAU;
            Vec2::new(a.cos(), a.sin()) * (150.0 + 150.0 * rng.random::<f64>())
        } else {
            Vec2::zeros()
        };
        sim.place_ball(ball, velocity);
        let _ = sim.place_robot(
            me,
            Pose::new(
                robot.x,
                robot.y,
                (rng.random::<f64>() - 0.5) * std::f64::consts::TAU,
            ),
        );
        let mut senses = Senses::new(latency, &profile, seed.wrapping_add(trial as u64));
        let scored = play_for_goal(
            &mut sim,
            15.0,
            &gains,
            &mut senses,
            trace.as_deref_mut(),
            |state, target| {
                let pose = state.robots[0].pose;
                skills::collect(
                    &pose,
                    &ball_estimate(state, &profile),
                    target,
                    &bodies,
                    &f,
                    &params,
                )
            },
        );
        if let Some(t) = scored {
            successes += 1;
            total_time += t;
        }
    }
    let mut figures = serde_json::Map::new();
    figures.insert("moving_ball".into(), moving.into());
    report(
        if moving { "collect-moving" } else { "collect" },
        trials,
        successes,
        total_time,
        figures,
    )
}

/// Ball interception: the robot stands before the +x goal, the ball is rolled at 500-900
/// mm/s across the robot's line to the goal; it must be met and redirected into the
/// goal within 6 s.
pub fn intercept(
    trials: usize,
    seed: u64,
    gains: &ControlGains,
    latency: Latency,
) -> ScenarioReport {
    intercept_run(trials, seed, gains, latency, None)
}

fn intercept_run(
    trials: usize,
    seed: u64,
    gains: &ControlGains,
    latency: Latency,
    mut trace: Option<&mut Trace>,
) -> ScenarioReport {
    let profile = FieldProfile::Robocup97.profile();
    let f = profile.field;
    let gains = *gains;
    let params = skills::BallHandlingParams::default();
    let bodies = base_bodies(&profile);
    let me = RobotId::new(TeamColor::Blue, 0);
    let goal = f.goal_center(1.0);
    let (mut successes, mut total_time, mut intercepted) = (0, 0.0, 0);
    for trial in 0..trials {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
            seed.wrapping_mul(49_979_687).wrapping_add(trial as u64),
        );
        let mut sim = world(1, 0, rng.random());
        // The robot 500-900 mm in front of the goal, a little to one side.
        let robot = Vec2::new(
            f.half_length() - 500.0 - 400.0 * rng.random::<f64>(),
            (rng.random::<f64>() - 0.5) * 400.0,
        );
        let line = (goal - robot).normalize();
        // Where the ball will cross the robot's line: part way to the goal.
        let crossing = robot + line * ((goal - robot).norm() * (0.25 + 0.35 * rng.random::<f64>()));
        // Rolled from one side, roughly across the line.
        let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let across = Vec2::new(-line.y, line.x) * side;
        let angle = (rng.random::<f64>() - 0.5) * 0.8;
        let dir = field::geometry::unit(across.y.atan2(across.x) + std::f64::consts::PI + angle);
        let speed = 500.0 + 400.0 * rng.random::<f64>();
        let start = crossing - dir * (speed * 0.9);
        let start = Vec2::new(
            start
                .x
                .clamp(-f.half_length() + 60.0, f.half_length() - 60.0),
            start.y.clamp(-f.half_width() + 60.0, f.half_width() - 60.0),
        );
        sim.place_ball(start, (crossing - start).normalize() * speed);
        let _ = sim.place_robot(me, Pose::new(robot.x, robot.y, line.y.atan2(line.x)));
        let mut used_intercept = false;
        let mut senses = Senses::new(latency, &profile, seed.wrapping_add(trial as u64));
        let scored = play_for_goal(
            &mut sim,
            6.0,
            &gains,
            &mut senses,
            trace.as_deref_mut(),
            |state, target| {
                let pose = state.robots[0].pose;
                let ball = ball_estimate(state, &profile);
                let action = skills::handle_ball(
                    &pose,
                    &ball,
                    target,
                    &bodies,
                    profile.robot.top_speed,
                    &f,
                    &params,
                );
                used_intercept |= matches!(action, skills::BallAction::GoToAt(..));
                action
            },
        );
        intercepted += usize::from(used_intercept);
        if let Some(t) = scored {
            successes += 1;
            total_time += t;
        }
    }
    let mut figures = serde_json::Map::new();
    figures.insert("trials_intercepting".into(), intercepted.into());
    report("intercept", trials, successes, total_time, figures)
}
