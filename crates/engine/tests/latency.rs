//! Latency in the loop (`--latency`): frames reach the world models after the vision
//! delay, commands reach the wheels after the command delay, a team that predicts decides
//! for the moment its commands will act, and the same seed still gives the same match.

use engine::{Match, MatchConfig, MatchError, Perception};
use field::{RobotCommand, RobotId, TeamColor};
use sim::Latency;
use team::{Ablations, Idea, TeamOptions};

fn latency(spec: &str) -> Latency {
    Latency::parse(spec).unwrap()
}

fn game(home: &str, away: &str, spec: &str, seconds: f64) -> MatchConfig {
    MatchConfig {
        home: home.into(),
        away: away.into(),
        seed: 4,
        duration: Some(seconds),
        latency: latency(spec),
        ..MatchConfig::default()
    }
}

/// Checks, frame by frame, how old the newest frame a team without prediction decides
/// on is (`seen_back`), and how far ahead a predicting team looks (`ahead`), seconds.
fn check_ages(spec: &str, seen_back: f64, ahead: f64) {
    let mut config = game("cmunited", "chaser", spec, 5.0);
    config.teams[0] = TeamOptions {
        without: Ablations::default().without(Idea::Prediction),
        ..TeamOptions::default()
    };
    let mut m = Match::new(config).unwrap();
    for _ in 0..60 {
        let now = m.time();
        m.step_frame();
        let [home, away] = m.world_models().unwrap();
        if now < seen_back - 1e-9 {
            // Nothing has arrived yet: the model is the kick-off's known positions.
            assert_eq!(home.t, 0.0, "{spec}");
            continue;
        }
        // Without prediction: the world as the newest frame showed it.
        assert!(
            (home.t - (now - seen_back)).abs() < 1e-6,
            "{spec} {now}: home at {}",
            home.t
        );
        // With it: predicted on to when this frame's commands reach the wheels.
        assert!(
            (away.t - (now + ahead)).abs() < 1e-6,
            "{spec} {now}: away at {}",
            away.t
        );
    }
}

#[test]
fn a_frame_reaches_the_model_after_the_vision_delay_and_a_predicting_team_looks_ahead() {
    let period = 1.0 / 30.0;
    check_ages("vision=100ms,command=50ms", 0.1, 0.05);
    // 50 ms is a frame and 16.7 ms: the team decides on the frame one period old, and its
    // commands leave 16.7 ms later, so it acts 50 ms + command after the exposure.
    check_ages("vision=50ms,command=20ms", period, 0.05 - period + 0.02);
    check_ages("paper", 2.0 * period, 0.017 + 0.004);
}

/// How far blue robot 0 has moved from where it stood, after each of `frames` frames
/// of driving it forward.
fn driven_forward(spec: &str, frames: usize) -> Vec<f64> {
    let mut m = Match::new(game("idle", "idle", spec, 10.0)).unwrap();
    let robot = RobotId::new(TeamColor::Blue, 0);
    let position = |m: &Match| {
        let state = m.simulator().state();
        state
            .robots
            .iter()
            .find(|r| r.id == robot)
            .map(|r| r.pose.position)
            .unwrap()
    };
    let start = position(&m);
    m.drive(Some((
        robot,
        RobotCommand::Velocity {
            v: 600.0,
            omega: 0.0,
        },
    )));
    (0..frames)
        .map(|_| {
            m.step_frame();
            (position(&m) - start).norm()
        })
        .collect()
}

#[test]
fn a_command_reaches_the_wheels_after_the_command_delay() {
    let instant = driven_forward("0", 12);
    assert!(instant[0] > 1.0, "moves in the first frame: {instant:?}");
    // 200 ms is six frames: the robot stands through them, then drives.
    let late = driven_forward("command=200ms", 12);
    assert!(late[..6].iter().all(|&d| d < 0.5), "{late:?}");
    assert!(late[8] > 5.0, "{late:?}");
    // Vision latency alone does not delay a command.
    let seen_late = driven_forward("vision=200ms", 12);
    assert!(seen_late[0] > 1.0, "{seen_late:?}");
}

#[test]
fn with_jitter_the_same_seed_still_plays_the_same_match() {
    let play = |spec: &str| {
        let report = Match::new(game("cmunited", "chaser", spec, 60.0))
            .unwrap()
            .run(|_| {});
        serde_json::to_value(&report.events).unwrap()
    };
    let paper = play("paper");
    assert_eq!(paper, play("paper"));
    assert_ne!(paper, play("0"), "latency changes what the teams do");
}

#[test]
fn truth_perception_refuses_latency() {
    let config = MatchConfig {
        perception: Perception::Truth,
        ..game("chaser", "chaser", "paper", 5.0)
    };
    assert!(matches!(
        Match::new(config),
        Err(MatchError::TruthLatency(_))
    ));
    let config = MatchConfig {
        perception: Perception::Truth,
        ..game("chaser", "chaser", "0", 5.0)
    };
    assert!(Match::new(config).is_ok());
}
