//! The goal-side chaser: the ball chaser a VSS team writes first, and a harder opponent
//! than [`chaser`](crate::chaser) (beyond the paper). Every robot heads for a point
//! behind the ball on the line from the goal it attacks, then drives through the ball at
//! that goal; it steers proportionally (never stopping to turn), drives whichever end is
//! nearer, runs at 4/5 of the top speed, aims at the ball 0.1 s ahead, and backs off for
//! 0.4 s when it has been driven for 0.6 s without moving (jammed against a robot or a
//! wall). No goalkeeper, no obstacle avoidance.

use crate::{Brain, Team};
use field::{normalize_angle, Pose, Profile, RobotCommand, Vec2};
use skills::within_limits;
use tracking::WorldModel;

pub struct Goalside;

impl Team for Goalside {
    fn name(&self) -> &'static str {
        "goalside"
    }

    fn brain(&self, number: u8, profile: &Profile) -> Box<dyn Brain> {
        Box::new(GoalsideBrain {
            number,
            model: profile.robot,
            field: profile.field,
            speed: SPEED_SHARE * profile.robot.top_speed,
            jam: Jam::default(),
        })
    }
}

/// Share of the top speed it drives at (1.2 m/s on the VSS robot).
const SPEED_SHARE: f64 = 0.8;
/// Within this distance of the ball-goal line (mm) it is lined up.
const LINED_UP: f64 = 30.0;
/// How far behind the ball it lines up, and how far through the ball it aims, mm.
const BEHIND: f64 = 100.0;
/// Driven but not moved this far (mm) for `JAMMED_AFTER` seconds: jammed.
const STILL: f64 = 20.0;
const JAMMED_AFTER: f64 = 0.6;
const BACK_OFF: f64 = 0.4;

struct GoalsideBrain {
    number: u8,
    model: field::RobotModel,
    field: field::Field,
    speed: f64,
    jam: Jam,
}

/// Watching for being jammed, and backing off.
#[derive(Default)]
struct Jam {
    /// Driven and within `STILL` of this spot since this time.
    still: Option<(f64, Vec2)>,
    /// Backing off with this command until this time.
    backing: Option<(f64, RobotCommand)>,
}

impl Jam {
    /// The command to send at `t` from `position` for the command `wanted`.
    fn filter(&mut self, t: f64, position: Vec2, wanted: RobotCommand) -> RobotCommand {
        if let Some((until, back)) = self.backing {
            if t < until {
                return back;
            }
            self.backing = None;
        }
        let driven = match wanted {
            RobotCommand::Velocity { v, omega } if v.abs() > 150.0 => Some((v, omega)),
            _ => None,
        };
        match (driven, self.still) {
            (Some((v, omega)), Some((since, at))) if (position - at).norm() <= STILL => {
                if t - since > JAMMED_AFTER {
                    self.still = None;
                    let back = RobotCommand::Velocity {
                        v: -0.6 * v,
                        omega: -0.6 * omega,
                    };
                    self.backing = Some((t + BACK_OFF, back));
                    return back;
                }
            }
            _ => self.still = driven.map(|_| (t, position)),
        }
        wanted
    }
}

impl Brain for GoalsideBrain {
    fn decide(&mut self, world: &WorldModel) -> RobotCommand {
        let (Some(me), Some(ball)) = (world.robot(self.number), world.ball) else {
            return RobotCommand::STOP;
        };
        let Some(heading) = me.heading else {
            return RobotCommand::STOP;
        };
        let pose = Pose {
            position: me.position,
            heading,
        };
        let ball_ahead = ball.position + ball.velocity * 0.1;
        let (target, through) =
            goal_side_target(me.position, ball_ahead, world.opponent_goal(), &self.field);
        let wanted = steer(&pose, target, self.speed, through, self.model.wheel_base);
        let command = self.jam.filter(world.t, me.position, wanted);
        within_limits(command, &self.model)
    }

    fn sent(&mut self, command: RobotCommand) {
        // Held still by the caller: not driven, so not jammed.
        if command == RobotCommand::STOP {
            self.jam.still = None;
        }
    }
}

/// Where to drive, and whether to drive through it at full speed: through the ball when
/// lined up behind it, to the point behind it when behind but off the line, round it on
/// the side it is on when on the wrong side.
fn goal_side_target(me: Vec2, ball: Vec2, goal: Vec2, field: &field::Field) -> (Vec2, bool) {
    let to_goal = goal - ball;
    let u = if to_goal.norm() > 1e-6 {
        to_goal.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let normal = Vec2::new(-u.y, u.x);
    let rel = me - ball;
    let (along, lateral) = (rel.dot(&u), rel.dot(&normal));
    if along < -LINED_UP && lateral.abs() < LINED_UP {
        return (ball + u * BEHIND, true);
    }
    let point = if along < -LINED_UP {
        ball - u * BEHIND
    } else {
        let side = if lateral >= 0.0 { 1.0 } else { -1.0 };
        ball - u * 60.0 + normal * (120.0 * side)
    };
    let margin = 40.0;
    let point = Vec2::new(
        point
            .x
            .clamp(-field.half_length() + margin, field.half_length() - margin),
        point
            .y
            .clamp(-field.half_width() + margin, field.half_width() - margin),
    );
    (point, (point - me).norm() > 150.0)
}

/// A proportional steer towards `target` with whichever end is nearer: speed `top`
/// (or 4 per second of the distance, short of it), times the squared cosine of the
/// heading error; turn 8 per second of the error; both wheels kept within `top`.
fn steer(pose: &Pose, target: Vec2, top: f64, through: bool, wheel_base: f64) -> RobotCommand {
    let to = target - pose.position;
    let distance = to.norm();
    let mut error = normalize_angle(to.y.atan2(to.x) - pose.heading);
    let mut sign = 1.0;
    if error.abs() > std::f64::consts::FRAC_PI_2 {
        error = normalize_angle(error + std::f64::consts::PI);
        sign = -1.0;
    }
    let base = if through {
        top
    } else {
        top.min(4.0 * distance)
    };
    let v = sign * base * error.cos().max(0.0).powi(2);
    let omega = 8.0 * error;
    let fastest_wheel = v.abs() + omega.abs() * wheel_base / 2.0;
    let scale = if fastest_wheel > top {
        top / fastest_wheel
    } else {
        1.0
    };
    RobotCommand::Velocity {
        v: v * scale,
        omega: omega * scale,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn lined_up_behind_the_ball_it_drives_through_it_at_the_goal() {
        let f = FieldProfile::Vss3v3.profile().field;
        let goal = Vec2::new(750.0, 0.0);
        let (t, through) = goal_side_target(Vec2::new(-100.0, 0.0), Vec2::zeros(), goal, &f);
        assert!(through && t.x > 0.0 && t.y.abs() < 1e-9, "{t:?}");
    }

    #[test]
    fn on_the_wrong_side_it_goes_round_the_ball_on_its_own_side() {
        let f = FieldProfile::Vss3v3.profile().field;
        let goal = Vec2::new(750.0, 0.0);
        let (t, _) = goal_side_target(Vec2::new(80.0, 20.0), Vec2::zeros(), goal, &f);
        assert!(t.y > 100.0 && t.x < 0.0, "{t:?}");
        // Behind but off the line: to the point behind the ball.
        let (t, _) = goal_side_target(Vec2::new(-300.0, -200.0), Vec2::zeros(), goal, &f);
        assert!((t - Vec2::new(-100.0, 0.0)).norm() < 1e-9, "{t:?}");
    }

    #[test]
    fn it_steers_with_the_nearer_end_and_never_stops_to_turn() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let ahead = steer(&pose, Vec2::new(1000.0, 100.0), 1200.0, true, 75.0);
        let behind = steer(&pose, Vec2::new(-1000.0, 100.0), 1200.0, true, 75.0);
        match (ahead, behind) {
            (
                RobotCommand::Velocity { v: va, omega: wa },
                RobotCommand::Velocity { v: vb, omega: wb },
            ) => {
                assert!(va > 1000.0 && wa > 0.0, "{ahead:?}");
                assert!(vb < -1000.0 && wb < 0.0, "{behind:?}");
                assert!(va.abs() + wa.abs() * 37.5 <= 1200.0 + 1e-9);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn driven_without_moving_it_backs_off_then_drives_again() {
        let mut jam = Jam::default();
        let go = RobotCommand::Velocity {
            v: 1000.0,
            omega: 0.5,
        };
        let at = Vec2::new(10.0, 10.0);
        let mut t = 0.0;
        while t <= JAMMED_AFTER + 0.05 {
            let c = jam.filter(t, at, go);
            if t < JAMMED_AFTER {
                assert_eq!(c, go, "at {t}");
            }
            t += 1.0 / 60.0;
        }
        // Backing off now, for BACK_OFF seconds.
        assert!(matches!(jam.filter(t, at, go), RobotCommand::Velocity { v, .. } if v < 0.0));
        assert_eq!(jam.filter(t + BACK_OFF + 0.01, at, go), go);
        // A robot that moves is never jammed.
        let mut jam = Jam::default();
        for k in 0..120 {
            let moving = Vec2::new(30.0 * k as f64, 0.0);
            assert_eq!(jam.filter(k as f64 / 60.0, moving, go), go);
        }
    }
}
