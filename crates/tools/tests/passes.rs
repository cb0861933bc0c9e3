//! Passes that arrive, in the simulator: a robot without a kicker that meets a still ball
//! at `skills::knock_speed` sends it the distance asked, at the speed asked.

use field::{FieldProfile, Pose, RobotCommand, RobotId, TeamColor, Vec2};
use sim::{SimConfig, Simulator};

/// Drives a robot from 600 mm behind a still ball at `speed` (mm/s) through it, stops it
/// 0.3 s after the contact, and returns the ball's path as (distance rolled, speed) a
/// frame, until it stops or 6 s have passed.
fn knock(speed: f64) -> Vec<(f64, f64)> {
    let p = FieldProfile::Robocup97.profile();
    let mut sim = Simulator::new(&p, [&[p.frames.player][..], &[]], SimConfig::default(), 7);
    let id = RobotId::new(TeamColor::Blue, 0);
    let start = Vec2::new(-800.0, 0.0);
    sim.place_robot(id, Pose::new(start.x - 600.0, 0.0, 0.0))
        .expect("a robot on the field");
    sim.place_ball(start, Vec2::zeros());
    let mut contact = None;
    let mut path = Vec::new();
    for _ in 0..(30 * 6) {
        let now = sim.time();
        let v = match contact {
            Some(t) if now - t > 0.3 => 0.0,
            _ => speed,
        };
        sim.command(id, RobotCommand::Velocity { v, omega: 0.0 })
            .expect("a finite command");
        sim.step_frame();
        let ball = sim.state().ball;
        if contact.is_none() && ball.velocity.norm() > 10.0 {
            contact = Some(now);
        }
        if contact.is_some() {
            path.push(((ball.position - start).norm(), ball.velocity.norm()));
        }
    }
    path
}

#[test]
fn a_knock_at_the_knock_speed_rolls_the_ball_the_distance_asked() {
    let p = FieldProfile::Robocup97.profile();
    for distance in [400.0, 700.0, 1000.0, 1300.0] {
        let speed = skills::knock_speed(distance, 0.0, &p.ball, p.robot.mass);
        assert!(speed < p.robot.top_speed, "{distance} mm asks {speed} mm/s");
        let rolled = knock(speed).last().map_or(0.0, |&(d, _)| d);
        eprintln!("{distance} mm: knock at {speed:.0} mm/s, rolled {rolled:.0} mm");
        assert!(
            (rolled - distance).abs() < 0.15 * distance,
            "asked {distance} mm, rolled {rolled:.0} mm"
        );
    }
}

#[test]
fn a_knock_for_an_arrival_speed_reaches_the_receiver_at_about_that_speed() {
    let p = FieldProfile::Robocup97.profile();
    let distance = 700.0;
    for arrival in [250.0, 400.0, 550.0] {
        let speed = skills::knock_speed(distance, arrival, &p.ball, p.robot.mass);
        let path = knock(speed);
        let at = path
            .iter()
            .find(|&&(d, _)| d >= distance)
            .map(|&(_, v)| v)
            .unwrap_or(0.0);
        eprintln!("arrival {arrival} mm/s: knock at {speed:.0} mm/s, arrived at {at:.0} mm/s");
        assert!(
            (at - arrival).abs() < 120.0,
            "asked {arrival}, arrived at {at:.0}"
        );
    }
}
