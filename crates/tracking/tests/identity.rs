//! Scenario: robots circling through noisy, spurious-laden detections keep their ids.

use field::{
    BallState, FieldProfile, Pose, RobotFrame, RobotId, RobotState, TeamColor, Vec2, WorldState,
};
use rand::SeedableRng;
use sim::{perception, DetectionNoise};
use tracking::{Tracker, TrackerConfig};

/// Ten robots on circles of their own, at 600 mm/s, at time `t`.
fn truth(t: f64) -> WorldState {
    let robots = (0..10)
        .map(|i| {
            let team = if i < 5 {
                TeamColor::Blue
            } else {
                TeamColor::Yellow
            };
            let centre = Vec2::new(
                -1000.0 + 450.0 * (i % 5) as f64,
                if i < 5 { -350.0 } else { 350.0 },
            );
            let radius = 180.0;
            let omega = 600.0 / radius * if i % 2 == 0 { 1.0 } else { -1.0 };
            let phase = omega * t + i as f64;
            let position = centre + Vec2::new(phase.cos(), phase.sin()) * radius;
            RobotState {
                id: RobotId::new(team, (i % 5) as u8),
                pose: Pose::new(
                    position.x,
                    position.y,
                    phase + omega.signum() * std::f64::consts::FRAC_PI_2,
                ),
                velocity: Vec2::new(-phase.sin(), phase.cos()) * radius * omega,
                angular_velocity: omega,
                frame: RobotFrame::Base,
            }
        })
        .collect();
    WorldState {
        t,
        ball: BallState {
            position: Vec2::new(0.0, 0.0),
            velocity: Vec2::zeros(),
        },
        robots,
    }
}

#[test]
fn identities_survive_misses_and_spurious_detections() {
    let profile = FieldProfile::Robocup97.profile();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
    let noise = DetectionNoise::default();
    let mut tracker = Tracker::new(
        TeamColor::Blue,
        &profile,
        TrackerConfig::for_profile(&profile),
    );
    let start = truth(0.0);
    let poses: Vec<(RobotId, Pose)> = start.robots.iter().map(|r| (r.id, r.pose)).collect();
    tracker.reset(0.0, &poses, Some(start.ball.position));
    let (mut close, mut total, mut last_errors) = (0usize, 0usize, Vec::new());
    let (mut ball_close, mut ball_worst) = (0, 0.0f64);
    let frames = 30 * 60;
    for frame in 1..frames {
        let state = truth(frame as f64 / 30.0);
        let detections = perception::detect(&state, &profile.field, &noise, &mut rng);
        let model = tracker.update(&detections, 1.0);
        last_errors.clear();
        for estimate in model.ours.iter().chain(&model.opponents) {
            let real = state.robot(estimate.id).unwrap();
            let error = (estimate.position - real.pose.position).norm();
            close += usize::from(error < 30.0);
            total += 1;
            last_errors.push(error);
        }
        // Our robots carry patches; the opponents' headings are withheld.
        assert!(model.ours.iter().all(|r| r.heading.is_some()));
        assert!(model.opponents.iter().all(|r| r.heading.is_none()));
        let ball = model.ball.expect("a still ball is never lost");
        ball_worst = ball_worst.max(ball.position.norm());
        ball_close += usize::from(ball.position.norm() < 15.0);
    }
    // A spurious ball inside the gate can win a frame in which the real one was missed,
    // but never carries the track away.
    assert!(
        ball_close as f64 > 0.98 * frames as f64,
        "{ball_close} of {frames}"
    );
    assert!(ball_worst < 100.0, "{ball_worst}");
    // Momentary excursions happen (a spurious detection wins a frame in which the real
    // robot was missed); a swap or a lost robot would stay hundreds of mm off.
    eprintln!("robot-frames within 30 mm: {close} of {total}; final errors {last_errors:?}");
    assert!(close as f64 > 0.99 * total as f64, "{close} of {total}");
    assert!(last_errors.iter().all(|&e| e < 30.0), "{last_errors:?}");
}
