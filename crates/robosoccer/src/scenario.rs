//! Skill scenarios (paper section 4.1): a robot, a situation, an expected outcome, over
//! many seeded random trials in the simulator, so that a change of gains can be checked
//! in one command (`robosoccer scenario`).

use field::{FieldProfile, Pose, RobotFrame, RobotId, TeamColor, Vec2};
use rand::{RngExt, SeedableRng};
use serde::Serialize;
use sim::{SimConfig, Simulator};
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

/// Go-to-point: from a random pose to a random target 200-1200 mm away (a third of them
/// behind the robot), within 20 mm in 10 s. A target behind must be reached driving
/// backwards (heading independence), not by turning round first.
pub fn goto(trials: usize, seed: u64, gains: &ControlGains) -> ScenarioReport {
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
        let (mut reached, mut backwards_frames, mut frames, mut turned) = (None, 0, 0, 0.0f64);
        let frames_max = (10.0 * profile.camera_rate) as usize;
        for k in 0..frames_max {
            let state = sim.state();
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
            let command = go_to_point(&robot.pose, target, gains)
                .map(|c| within_limits(c, &profile.robot))
                .unwrap_or(field::RobotCommand::STOP);
            let _ = sim.command(me, command);
            sim.step_frame();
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
