//! Random scenes: robots and a ball placed apart from each other on the field, for
//! rendering test frames and for scenario tests.

use field::{BallState, Pose, Profile, RobotId, RobotState, TeamColor, Vec2, WorldState};
use rand::{Rng, RngExt};

/// Every robot of both teams (robot 0 of each on the goalkeeper's elongated frame) and
/// the ball, at random, at least 200 mm between robots and 140 mm from ball to robot.
pub fn random_scene<R: Rng>(profile: &Profile, rng: &mut R, t: f64) -> WorldState {
    let f = profile.field;
    let mut placed: Vec<Vec2> = Vec::new();
    let mut spot = |rng: &mut R, clearance: f64| {
        for _ in 0..10_000 {
            let p = Vec2::new(
                (rng.random::<f64>() - 0.5) * (f.length - 300.0),
                (rng.random::<f64>() - 0.5) * (f.width - 300.0),
            );
            if placed.iter().all(|q| (p - q).norm() > clearance) {
                placed.push(p);
                return p;
            }
        }
        Vec2::zeros()
    };
    let mut robots = Vec::new();
    for team in TeamColor::BOTH {
        for number in 0..profile.robots_per_team {
            let p = spot(rng, 200.0);
            robots.push(RobotState {
                id: RobotId::new(team, number as u8),
                pose: Pose::new(
                    p.x,
                    p.y,
                    (rng.random::<f64>() - 0.5) * std::f64::consts::TAU,
                ),
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                frame: if number == 0 {
                    profile.frames.goalkeeper
                } else {
                    profile.frames.player
                },
            });
        }
    }
    let ball = spot(rng, 140.0);
    WorldState {
        t,
        ball: BallState {
            position: ball,
            velocity: Vec2::zeros(),
        },
        robots,
    }
}
