//! The chaser team: every robot drives at the ball and pushes it towards the opponent
//! goal, with no goalkeeper and no obstacle avoidance; an omnidirectional (SSL) robot
//! drives straight at its point facing the goal, as SSL simulators' example chasers do. This is the "chaos" the paper's
//! section 4.2 says would result without a team structure, and the baseline the
//! CMUnited-97 team is measured against.

use crate::{Brain, Team};
use field::{Profile, RobotCommand, Vec2};
use skills::{go_to_point, omni_go_to, within_limits, ControlGains};
use tracking::WorldModel;

pub struct Chaser;

struct ChaserBrain {
    number: u8,
    gains: ControlGains,
    model: field::RobotModel,
    /// From a robot's centre to the ball's when they touch front on, mm.
    reach: f64,
}

impl Team for Chaser {
    fn name(&self) -> &'static str {
        "chaser"
    }

    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain> {
        Box::new(ChaserBrain {
            number,
            gains: ControlGains::for_robot(&profile.robot),
            model: profile.robot,
            reach: profile.frames.player.length() / 2.0 + profile.ball.radius(),
        })
    }
}

impl Brain for ChaserBrain {
    fn decide(&mut self, world: &WorldModel) -> RobotCommand {
        let (Some(me), Some(ball)) = (world.robot(self.number), world.ball) else {
            return RobotCommand::STOP;
        };
        let Some(heading) = me.heading else {
            return RobotCommand::STOP;
        };
        let pose = field::Pose {
            position: me.position,
            heading,
        };
        let target = push_target(
            me.position,
            ball.position,
            world.opponent_goal(),
            self.reach,
        );
        // The target comes from a finite world model; if not, stand still.
        let command = if self.model.omni {
            let to_goal = world.opponent_goal() - ball.position;
            omni_go_to(&pose, target, to_goal.y.atan2(to_goal.x), &self.gains)
        } else {
            go_to_point(&pose, target, &self.gains)
        };
        command
            .map(|c| within_limits(c, &self.model))
            .unwrap_or(RobotCommand::STOP)
    }

    /// With a kicker, a chaser kicks whenever the ball is at its front, wherever it faces
    /// (as the ball chasers of SSL simulators' examples do).
    fn kick(&mut self, world: &WorldModel) -> Option<f64> {
        let top = self.model.kick_speed?;
        let (me, ball) = (world.robot(self.number)?, world.ball?);
        let heading = me.heading?;
        let to_ball = ball.position - me.position;
        let off = field::normalize_angle(to_ball.y.atan2(to_ball.x) - heading);
        (to_ball.norm() <= self.reach + 40.0 && off.abs() < 0.3).then_some(CHASER_KICK.min(top))
    }
}

/// A chaser's kick, mm/s.
const CHASER_KICK: f64 = 4000.0;

/// Where to drive to push the ball at `ball` towards `goal`: through the ball when
/// behind it, to a point behind it otherwise, around it when it is in the way.
fn push_target(me: Vec2, ball: Vec2, goal: Vec2, reach: f64) -> Vec2 {
    let to_goal = goal - ball;
    let u = if to_goal.norm() > 1e-6 {
        to_goal.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let rel = me - ball;
    let along = rel.dot(&u);
    let lateral = rel.x * u.y - rel.y * u.x;
    if along < -0.5 * reach && lateral.abs() < 0.4 * reach {
        // Behind the ball and lined up: drive through it.
        return ball + u * 300.0;
    }
    let behind = ball - u * (reach + 50.0);
    if along > -reach && lateral.abs() < reach + 30.0 {
        // On the wrong side with the ball in the way: go round it on our side.
        let side = Vec2::new(-u.y, u.x) * if lateral >= 0.0 { -1.0 } else { 1.0 };
        return ball + side * (reach + 60.0) - u * reach;
    }
    behind
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lined_up_behind_the_ball_it_drives_through_it() {
        let goal = Vec2::new(1370.0, 0.0);
        let target = push_target(Vec2::new(-100.0, 0.0), Vec2::zeros(), goal, 81.0);
        assert!(target.x > 0.0 && target.y.abs() < 1e-9);
    }

    #[test]
    fn in_front_of_the_ball_it_goes_round_it() {
        let goal = Vec2::new(1370.0, 0.0);
        let target = push_target(Vec2::new(80.0, 5.0), Vec2::zeros(), goal, 81.0);
        // Goes to the side it is already on, not through the ball.
        assert!(target.y > 60.0, "{target:?}");
    }

    #[test]
    fn with_a_kicker_it_kicks_the_ball_at_its_front_and_without_one_never() {
        use field::{BallState, FieldProfile, Pose, RobotId, RobotState, TeamColor, WorldState};
        for (name, kicks) in [(FieldProfile::SslB, true), (FieldProfile::Robocup97, false)] {
            let profile = name.profile();
            let reach = profile.frames.player.length() / 2.0 + profile.ball.radius();
            let world = |ball: Vec2| {
                let state = WorldState {
                    t: 0.0,
                    ball: BallState {
                        position: ball,
                        velocity: Vec2::zeros(),
                    },
                    robots: vec![RobotState {
                        id: RobotId::new(TeamColor::Blue, 0),
                        pose: Pose::new(0.0, 0.0, 0.0),
                        velocity: Vec2::zeros(),
                        angular_velocity: 0.0,
                        frame: profile.frames.player,
                    }],
                };
                WorldModel::from_truth(&state, &profile, TeamColor::Blue, 1.0)
            };
            let mut brain = Chaser.brain(0, &profile);
            let front = world(Vec2::new(reach + 5.0, 0.0));
            assert_eq!(brain.kick(&front).is_some(), kicks, "{name}");
            // Beside it: it turns to the ball first.
            assert_eq!(brain.kick(&world(Vec2::new(0.0, reach + 5.0))), None);
        }
    }
}
