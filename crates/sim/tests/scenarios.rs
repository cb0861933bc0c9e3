//! Scenario tests of the simulator: one situation each, one expected outcome.

use field::{FieldProfile, Pose, Profile, RobotCommand, RobotFrame, RobotId, TeamColor, Vec2};
use sim::{MatchEventKind, Referee, SimConfig, Simulator};

fn profile() -> Profile {
    FieldProfile::Robocup97.profile()
}

/// The walled fields: robocup97 and the two VSS ones.
const WALLED: [FieldProfile; 3] = [
    FieldProfile::Robocup97,
    FieldProfile::Vss3v3,
    FieldProfile::Vss5v5,
];

/// A world with one blue robot (base frame) parked in a corner, out of the way.
fn one_robot_world() -> Simulator {
    one_robot_world_on(&profile())
}

/// A world on `p` with one blue field player parked near a corner, out of the way.
fn one_robot_world_on(p: &Profile) -> Simulator {
    let mut sim = Simulator::new(p, [&[p.frames.player][..], &[]], SimConfig::default(), 7);
    let f = p.field;
    let corner = Vec2::new(-(f.half_length() - 170.0), -(f.half_width() - 162.5));
    sim.place_robot(blue(0), Pose::new(corner.x, corner.y, 0.0))
        .unwrap();
    sim
}

fn blue(n: u8) -> RobotId {
    RobotId::new(TeamColor::Blue, n)
}

#[test]
fn a_ball_rolled_at_a_wall_bounces_with_the_configured_restitution() {
    // Without the table's friction, which would take its share of the speed in the
    // steps around the bounce (the more, the longer the step).
    let mut p = profile();
    p.ball.sliding_deceleration = 0.0;
    p.ball.rolling_deceleration = 0.0;
    for speed in [600.0, 1000.0, 1500.0] {
        let mut sim = one_robot_world_on(&p);
        sim.place_ball(Vec2::new(300.0, 500.0), Vec2::new(0.0, speed));
        let mut before = sim.state().ball.velocity;
        let mut after = None;
        for _ in 0..600 {
            sim.step();
            let v = sim.state().ball.velocity;
            if v.y < 0.0 {
                after = Some(v);
                break;
            }
            before = v;
        }
        let after = after.expect("the ball came back from the wall");
        let ratio = -after.y / before.y;
        assert!(
            (ratio - p.ball.wall_restitution).abs() < 0.02,
            "speed {speed}: restitution {ratio}, configured {}",
            p.ball.wall_restitution
        );
    }
}

#[test]
fn a_ball_left_alone_rolls_to_a_stop() {
    let p = profile();
    let mut sim = one_robot_world();
    let v0 = 800.0;
    sim.place_ball(Vec2::new(-800.0, 100.0), Vec2::new(v0, 0.0));
    for _ in 0..(240 * 8) {
        sim.step();
    }
    let ball = sim.state().ball;
    assert_eq!(ball.velocity, Vec2::zeros());
    // A rolling ball covers v0^2 / (2 a) with constant deceleration.
    let expected = v0 * v0 / (2.0 * p.ball.rolling_deceleration);
    let travelled = ball.position.x + 800.0;
    assert!(
        (travelled - expected).abs() < 0.02 * expected,
        "{travelled} vs {expected}"
    );
    for _ in 0..240 {
        sim.step();
    }
    assert_eq!(sim.state().ball.position, ball.position);
}

#[test]
fn a_robot_at_full_speed_reaches_but_never_exceeds_the_top_speed() {
    let p = profile();
    for seed in 0..10 {
        let mut sim = Simulator::new(
            &p,
            [&[RobotFrame::Base][..], &[]],
            SimConfig::default(),
            seed,
        );
        sim.place_robot(blue(0), Pose::new(-1200.0, 0.0, 0.0))
            .unwrap();
        sim.place_ball(Vec2::new(0.0, 700.0), Vec2::zeros());
        let mut top: f64 = 0.0;
        for _ in 0..(240 * 2) {
            sim.command(
                blue(0),
                RobotCommand::Velocity {
                    v: 5000.0,
                    omega: 0.0,
                },
            )
            .unwrap();
            sim.step();
            top = top.max(sim.state().robots[0].velocity.norm());
        }
        assert!(top > 0.98 * p.robot.top_speed, "seed {seed}: reached {top}");
        assert!(
            top <= p.robot.top_speed + 1e-6,
            "seed {seed}: exceeded with {top}"
        );
    }
}

#[test]
fn a_robot_cannot_leave_the_field_through_a_wall() {
    for name in WALLED {
        let p = name.profile();
        let f = p.field;
        let top = p.robot.top_speed;
        for k in 0..16 {
            let heading = k as f64 * std::f64::consts::TAU / 16.0;
            let mut sim = one_robot_world_on(&p);
            sim.place_robot(
                blue(0),
                Pose::new(0.2 * f.half_length(), 0.25 * f.half_width(), heading),
            )
            .unwrap();
            for _ in 0..(240 * 6) {
                sim.command(
                    blue(0),
                    RobotCommand::Wheels {
                        left: top,
                        right: 0.99 * top,
                    },
                )
                .unwrap();
                sim.step();
                let pos = sim.state().robots[0].pose.position;
                assert!(
                    pos.y.abs() < f.half_width(),
                    "{name} heading {heading}: {pos:?}"
                );
                assert!(
                    pos.x.abs() < f.half_length() + f.goal_depth,
                    "{name} heading {heading}: {pos:?}"
                );
            }
        }
    }
}

#[test]
fn a_ball_pushed_into_the_goal_counts_once_and_resets_to_kick_off() {
    for name in WALLED {
        a_ball_pushed_into_the_goal_counts_once_on(&name.profile());
    }
}

fn a_ball_pushed_into_the_goal_counts_once_on(p: &Profile) {
    let p = *p;
    let mut sim = one_robot_world_on(&p);
    let kickoff = |kicking: bool| p.default_kickoff_positions(1, kicking);
    let mut referee = Referee::new(
        &p,
        600.0,
        [[kickoff(false), kickoff(true)], [vec![], vec![]]],
    );
    referee.start(&mut sim);
    // The robot drives the ball from just in front of the +x goal into it.
    let ball_x = p.field.half_length() - 150.0;
    let behind = p.frames.player.length() / 2.0 + p.ball.radius() + 20.0;
    sim.place_ball(Vec2::new(ball_x, 0.0), Vec2::zeros());
    sim.place_robot(blue(0), Pose::new(ball_x - behind, 0.0, 0.0))
        .unwrap();
    let mut goals = Vec::new();
    let mut kickoffs = 0;
    for _ in 0..(p.camera_rate * 4.0) as usize {
        sim.command(
            blue(0),
            RobotCommand::Velocity {
                v: 400.0,
                omega: 0.0,
            },
        )
        .unwrap();
        sim.step_frame();
        for event in referee.update(&mut sim) {
            match event.kind {
                MatchEventKind::Goal { team, scorer, .. } => goals.push((team, scorer)),
                MatchEventKind::Kickoff { team } => {
                    kickoffs += 1;
                    assert_eq!(team, TeamColor::Yellow, "the conceding team kicks off");
                    let state = sim.state();
                    assert!(state.ball.position.norm() < 0.1);
                    let placed = state.robots[0].pose.position;
                    assert!(
                        (placed - kickoff(false)[0].position).norm() < 0.1,
                        "{placed:?}"
                    );
                }
                _ => {}
            }
        }
    }
    assert_eq!(goals, vec![(TeamColor::Blue, Some(0))]);
    assert_eq!(kickoffs, 1);
    assert_eq!(referee.score(TeamColor::Blue), 1);
}

#[test]
fn the_same_seed_and_commands_give_the_same_world_bit_for_bit() {
    let p = profile();
    let run = |seed| {
        let frames = [RobotFrame::Elongated, RobotFrame::Base];
        let mut sim = Simulator::new(&p, [&frames, &frames], SimConfig::default(), seed);
        for (i, id) in sim.robot_ids().collect::<Vec<_>>().into_iter().enumerate() {
            sim.place_robot(
                id,
                Pose::new(-600.0 + 300.0 * i as f64, 50.0 * i as f64, i as f64),
            )
            .unwrap();
        }
        sim.place_ball(Vec2::new(0.0, 0.0), Vec2::new(700.0, 300.0));
        for step in 0..2000 {
            for (i, id) in sim.robot_ids().collect::<Vec<_>>().into_iter().enumerate() {
                let v = 900.0 * ((step as f64 / 200.0) + i as f64).sin();
                sim.command(id, RobotCommand::Velocity { v, omega: 1.0 })
                    .unwrap();
            }
            sim.step();
        }
        sim.state()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4), "the seed reaches the wheels");
}

#[test]
fn non_finite_commands_are_refused() {
    let mut sim = one_robot_world();
    assert!(sim
        .command(
            blue(0),
            RobotCommand::Velocity {
                v: f64::NAN,
                omega: 0.0
            }
        )
        .is_err());
    assert!(sim
        .command(RobotId::new(TeamColor::Yellow, 3), RobotCommand::STOP)
        .is_err());
}

/// Two blue robots and a referee with default kick-off positions (not used: the test
/// places everything itself).
fn two_robot_match(p: &Profile) -> (Simulator, Referee) {
    let frames = [RobotFrame::Base, RobotFrame::Base];
    let mut sim = Simulator::new(p, [&frames[..], &[]], SimConfig::default(), 11);
    let kickoff = |kicking: bool| p.default_kickoff_positions(2, kicking);
    let mut referee = Referee::new(
        p,
        600.0,
        [[kickoff(false), kickoff(true)], [vec![], vec![]]],
    );
    referee.start(&mut sim);
    (sim, referee)
}

#[test]
fn a_touch_followed_by_a_teammates_touch_is_a_completed_pass() {
    let p = profile();
    let (mut sim, mut referee) = two_robot_match(&p);
    sim.place_robot(blue(0), Pose::new(-400.0, 0.0, 0.0))
        .unwrap();
    sim.place_robot(blue(1), Pose::new(400.0, 0.0, 0.0))
        .unwrap();
    sim.place_ball(Vec2::new(-300.0, 0.0), Vec2::zeros());
    let mut passes = Vec::new();
    for frame in 0..(30 * 4) {
        // Robot 0 knocks the ball towards robot 1, then backs off.
        let v = if frame < 10 { 900.0 } else { -200.0 };
        sim.command(blue(0), RobotCommand::Velocity { v, omega: 0.0 })
            .unwrap();
        sim.command(blue(1), RobotCommand::STOP).unwrap();
        sim.step_frame();
        for event in referee.update(&mut sim) {
            if let MatchEventKind::Pass {
                from,
                to,
                completed,
                distance_mm,
                ..
            } = event.kind
            {
                passes.push((from, to, completed, distance_mm));
            }
        }
    }
    assert_eq!(passes.len(), 1, "{passes:?}");
    let (from, to, completed, distance) = passes[0];
    assert_eq!((from, to, completed), (0, 1, true));
    assert!(distance > 500.0, "{distance}");
    assert_eq!(referee.stats(TeamColor::Blue).passes_completed, 1);
}

#[test]
fn a_ball_that_does_not_move_for_ten_seconds_is_placed_on_the_centre_line() {
    let p = profile();
    let (mut sim, mut referee) = two_robot_match(&p);
    sim.place_robot(blue(0), Pose::new(-1000.0, 300.0, 0.0))
        .unwrap();
    sim.place_robot(blue(1), Pose::new(0.0, 250.0, 0.0))
        .unwrap();
    sim.place_ball(Vec2::new(900.0, 250.0), Vec2::zeros());
    let mut stuck = Vec::new();
    for _ in 0..(30 * 12) {
        sim.step_frame();
        for event in referee.update(&mut sim) {
            if let MatchEventKind::StuckBall { x, y } = event.kind {
                stuck.push((event.t, x, y));
            }
        }
    }
    assert_eq!(stuck.len(), 1, "{stuck:?}");
    let (t, x, y) = stuck[0];
    assert!((t - p.rules.stuck_ball_time).abs() < 0.1, "{t}");
    assert_eq!(x, 0.0);
    // The nearest free point: robot 1 stands on the centre line where the ball was level.
    let robot = Vec2::new(0.0, 250.0);
    let clearance = RobotFrame::Base.bounding_radius() + p.ball.radius();
    assert!((Vec2::new(x, y) - robot).norm() > clearance, "({x}, {y})");
    assert!(
        (y - 250.0).abs() < clearance + 20.0,
        "nearest, not anywhere: {y}"
    );
    let ball = sim.state().ball.position;
    assert!((ball - Vec2::new(x, y)).norm() < 0.1);
}

#[test]
fn an_ssl_robot_kicks_the_ball_at_its_front_along_its_heading() {
    let p = FieldProfile::SslB.profile();
    let reach = p.frames.player.length() / 2.0 + p.ball.radius();
    let heading = 0.5_f64;
    let facing = Vec2::new(heading.cos(), heading.sin());
    let kicked = |ball: Vec2, speed: f64| {
        let mut sim = Simulator::new(&p, [&[p.frames.player][..], &[]], SimConfig::default(), 7);
        sim.place_robot(blue(0), Pose::new(0.0, 0.0, heading))
            .unwrap();
        sim.place_ball(ball, Vec2::zeros());
        let fired = sim.kick(blue(0), speed);
        sim.step();
        (fired, sim.state().ball.velocity)
    };
    // At the front: off at the kick's speed (less a step's sliding), along the heading;
    // never faster than the kicker's fastest.
    let (fired, v) = kicked(facing * (reach + 2.0), 4000.0);
    assert!(fired);
    assert!((v.norm() - 4000.0).abs() < 50.0, "{v:?}");
    assert!(v.normalize().dot(&facing) > 0.999, "{v:?}");
    let (_, v) = kicked(facing * (reach + 2.0), 20_000.0);
    assert!(
        v.norm() <= p.robot.kick_speed.unwrap_or(0.0) + 1e-6,
        "{v:?}"
    );
    // A speed of zero, below or not a number kicks nothing.
    for speed in [0.0, -100.0, f64::NAN] {
        let (fired, v) = kicked(facing * (reach + 2.0), speed);
        assert!(!fired && v.norm() < 1.0, "{speed}: {v:?}");
    }
    // Behind the robot, beside it, or out of reach: no kick.
    let side = Vec2::new(-facing.y, facing.x);
    for ball in [
        -facing * (reach + 2.0),
        side * (reach + 2.0),
        facing * (reach + 60.0),
    ] {
        let (fired, v) = kicked(ball, 4000.0);
        assert!(!fired && v.norm() < 1.0, "{ball:?}: {v:?}");
    }
}

#[test]
fn a_robot_without_a_kicker_cannot_kick() {
    let p = profile();
    assert!(p.robot.kick_speed.is_none());
    let mut sim = one_robot_world();
    let front = sim.state().robots[0].pose.position + Vec2::new(80.0, 0.0);
    sim.place_ball(front, Vec2::zeros());
    assert!(!sim.kick(blue(0), 3000.0));
}
