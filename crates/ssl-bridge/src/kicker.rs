//! The SSL robot's kicker, driven by the paper's kick decision. The CMUnited-97 robots had
//! none: they knocked the ball by driving through it, aimed by the obstruction-free index
//! (paper section 4.1). SSL robots (and grSim's) carry one, so when the active robot
//! faces the point its decision aims at with the ball at its front, `play` asks the
//! simulator to kick: shots at full speed, passes at a speed the receiver can take.

use field::Vec2;
use team::Thought;
use tracking::WorldModel;

/// When and how hard to kick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KickerConfig {
    /// A shot's ball speed, m/s (the SSL rules allow 6.5).
    pub shot_speed: f64,
    /// A pass's ball speed, m/s.
    pub pass_speed: f64,
    /// The ball must be at most this far from the robot's centre, mm: the kicker is at the
    /// front (90 mm on an SSL robot) and the simulator kicks only a ball that touches it,
    /// so a generous reach costs nothing.
    pub reach: f64,
    /// The heading may differ from the direction of the aim by this much, rad ...
    pub aim_tolerance: f64,
    /// ... and by no more than misses the aim by this much where it gets there, mm
    /// (a far shot must be aimed finer: the goal's half width is 500 mm in Division B).
    pub aim_window: f64,
}

impl Default for KickerConfig {
    fn default() -> Self {
        KickerConfig {
            shot_speed: 5.0,
            pass_speed: 3.0,
            reach: 200.0,
            aim_tolerance: 0.2,
            aim_window: 150.0,
        }
    }
}

/// The kick speed (m/s) for robot `number` this frame, `None` for no kick.
pub fn kick_speed(
    model: &WorldModel,
    number: u8,
    thought: Option<&Thought>,
    config: &KickerConfig,
) -> Option<f64> {
    let thought = thought?;
    if thought.mode.as_deref() != Some("active") {
        return None;
    }
    let chosen = thought.kick.as_ref()?.chosen;
    let me = model.robot(number)?;
    let heading = me.heading?;
    let ball = model.ball?;
    let facing = Vec2::new(heading.cos(), heading.sin());
    let to_ball = ball.position - me.position;
    let ahead = to_ball.dot(&facing);
    if ahead <= 0.0 || to_ball.norm() > config.reach {
        return None;
    }
    let to_aim = chosen.aim - ball.position;
    if to_aim.norm() < 1.0 {
        return None;
    }
    let off = (to_aim.y.atan2(to_aim.x) - heading + std::f64::consts::PI)
        .rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI;
    let tolerance = config
        .aim_tolerance
        .min((config.aim_window / to_aim.norm()).atan());
    if off.abs() > tolerance {
        return None;
    }
    Some(match chosen.pass_to {
        None => config.shot_speed,
        Some(_) => config.pass_speed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::{BallState, FieldProfile, Pose, RobotFrame, RobotId, RobotState, TeamColor};
    use team::{KickOption, KickThought};

    fn model(heading: f64, ball: Vec2) -> WorldModel {
        let profile = FieldProfile::SslB.profile();
        let state = field::WorldState {
            t: 0.0,
            ball: BallState {
                position: ball,
                velocity: Vec2::zeros(),
            },
            robots: vec![RobotState {
                id: RobotId::new(TeamColor::Blue, 2),
                pose: Pose::new(1000.0, 0.0, heading),
                velocity: Vec2::zeros(),
                angular_velocity: 0.0,
                frame: RobotFrame::Base,
            }],
        };
        WorldModel::from_truth(&state, &profile, TeamColor::Blue, 1.0)
    }

    fn thought(mode: &str, pass_to: Option<u8>) -> Thought {
        let chosen = KickOption {
            pass_to,
            aim: Vec2::new(4500.0, 0.0),
            value: 1.0,
        };
        Thought {
            mode: Some(mode.into()),
            kick: Some(KickThought {
                chosen,
                options: vec![chosen],
            }),
            ..Thought::default()
        }
    }

    #[test]
    fn kicks_only_the_ball_at_its_front_towards_the_aim() {
        let config = KickerConfig::default();
        let front = Vec2::new(1100.0, 0.0);
        let shot = thought("active", None);
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&shot), &config),
            Some(config.shot_speed)
        );
        let pass = thought("active", Some(4));
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&pass), &config),
            Some(config.pass_speed)
        );
        // Facing away from the aim, the ball behind, too far, or not the active robot.
        assert_eq!(
            kick_speed(&model(1.0, front), 2, Some(&shot), &config),
            None
        );
        let behind = Vec2::new(900.0, 0.0);
        assert_eq!(
            kick_speed(&model(0.0, behind), 2, Some(&shot), &config),
            None
        );
        let far = Vec2::new(1500.0, 0.0);
        assert_eq!(kick_speed(&model(0.0, far), 2, Some(&shot), &config), None);
        let waiting = thought("auxiliary", None);
        assert_eq!(
            kick_speed(&model(0.0, front), 2, Some(&waiting), &config),
            None
        );
        assert_eq!(kick_speed(&model(0.0, front), 2, None, &config), None);
    }
}
