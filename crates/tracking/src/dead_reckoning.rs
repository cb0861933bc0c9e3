//! Our own robots carried on through the commands already sent: what a team knows of its
//! robots that its camera cannot have shown yet. With latency in the loop, the commands
//! sent since the newest frame's exposure will still act before the next command does;
//! a prediction at the robots' last velocities misses every turn and stop they make, one
//! through the commands (a Smith predictor) follows them.

use crate::{Tracker, WorldModel};
use field::{normalize_angle, Pose, RobotCommand, RobotId, RobotModel, Vec2};

/// A command on its way to a robot, and when it reaches (or reached) the wheels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SentCommand {
    pub acts_at: f64,
    pub command: RobotCommand,
}

/// A robot's motion at one moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    pub pose: Pose,
    /// mm/s, world frame.
    pub velocity: Vec2,
    /// rad/s.
    pub angular_velocity: f64,
}

/// The tracker's world model predicted on to `acts_at`, when a command decided now will
/// act: the ball and the opponents as [`Tracker::predicted`] has them, the team's own
/// robots carried on from their estimates through the commands `sent` to them (the
/// team's, oldest first). A robot with no command on record is left as predicted.
pub fn predicted_with_commands(
    tracker: &Tracker,
    acts_at: f64,
    attack_sign: f64,
    sent: &[(RobotId, SentCommand)],
    model: &RobotModel,
) -> WorldModel {
    let mut ahead = tracker.predicted(acts_at, attack_sign);
    let seen = tracker.current(attack_sign);
    for (estimate, was) in ahead.ours.iter_mut().zip(&seen.ours) {
        let Some(heading) = was.heading.filter(|_| was.id == estimate.id) else {
            continue;
        };
        let commands = sent_to(sent, estimate.id);
        if commands.is_empty() {
            continue;
        }
        let motion = Motion {
            pose: Pose {
                position: was.position,
                heading,
            },
            velocity: was.velocity,
            angular_velocity: tracker.turn_rate(was.id),
        };
        let carried = carry_on(motion, tracker.time(), acts_at, &commands, model);
        estimate.position = carried.pose.position;
        estimate.heading = Some(carried.pose.heading);
        estimate.velocity = carried.velocity;
    }
    ahead
}

/// How long a bridge (`play`) remembers a sent command after the frame time, s: longer
/// than any loop's delay a team predicts over there.
pub const SENT_MEMORY_S: f64 = 1.0;

/// The commands of `sent` (a team's, oldest first) that went to `robot`, oldest first.
pub fn sent_to(sent: &[(RobotId, SentCommand)], robot: RobotId) -> Vec<SentCommand> {
    sent.iter()
        .filter(|(id, _)| *id == robot)
        .map(|(_, s)| *s)
        .collect()
}

/// Longest step of the integration, s.
const STEP: f64 = 1.0 / 240.0;

/// `motion` at time `from` carried on to `to` by the robot's own drive: each wheel moves
/// towards the speed of the command acting (the newest of `sent` that has reached the
/// wheels; before any, the wheels hold their speeds) at no more than the model's wheel
/// acceleration, and the body follows its wheels (an omni robot's sideways speed too).
/// `sent` is oldest first.
pub fn carry_on(
    motion: Motion,
    from: f64,
    to: f64,
    sent: &[SentCommand],
    model: &RobotModel,
) -> Motion {
    let half_base = model.wheel_base / 2.0;
    let mut heading = motion.pose.heading;
    let mut position = motion.pose.position;
    let forward = motion
        .velocity
        .dot(&Vec2::new(heading.cos(), heading.sin()));
    // An omni robot also carries a sideways speed (to its left), with the same bound.
    let mut sideways = if model.omni {
        motion
            .velocity
            .dot(&Vec2::new(-heading.sin(), heading.cos()))
    } else {
        0.0
    };
    let mut wheels = (
        forward - motion.angular_velocity * half_base,
        forward + motion.angular_velocity * half_base,
    );
    let span = (to - from).max(0.0);
    let steps = (span / STEP).ceil() as usize;
    let dt = if steps > 0 { span / steps as f64 } else { 0.0 };
    let top = model.top_speed;
    for k in 0..steps {
        let t = from + k as f64 * dt;
        let acting = sent.iter().rev().find(|s| s.acts_at <= t + 1e-9);
        if let Some(s) = acting {
            let (l, r) = s.command.wheel_speeds(model.wheel_base);
            let toward = |w: f64, target: f64| model.ramp_wheel(w, target.clamp(-top, top), dt);
            wheels = (toward(wheels.0, l), toward(wheels.1, r));
            if model.omni {
                sideways = toward(sideways, s.command.sideways());
            }
        }
        let v = (wheels.0 + wheels.1) / 2.0;
        let omega = (wheels.1 - wheels.0) / model.wheel_base;
        let mid = heading + omega * dt / 2.0;
        position += Vec2::new(mid.cos(), mid.sin()) * (v * dt);
        if sideways != 0.0 {
            position += Vec2::new(-mid.sin(), mid.cos()) * (sideways * dt);
        }
        heading += omega * dt;
    }
    let v = (wheels.0 + wheels.1) / 2.0;
    let heading = normalize_angle(heading);
    let mut velocity = Vec2::new(heading.cos(), heading.sin()) * v;
    if sideways != 0.0 {
        velocity += Vec2::new(-heading.sin(), heading.cos()) * sideways;
    }
    Motion {
        pose: Pose::new(position.x, position.y, heading),
        velocity,
        angular_velocity: (wheels.1 - wheels.0) / model.wheel_base,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn still() -> Motion {
        Motion {
            pose: Pose::new(0.0, 0.0, 0.0),
            velocity: Vec2::zeros(),
            angular_velocity: 0.0,
        }
    }

    #[test]
    fn without_commands_the_robot_keeps_its_speed() {
        let model = FieldProfile::Robocup97.profile().robot;
        let moving = Motion {
            velocity: Vec2::new(200.0, 0.0),
            ..still()
        };
        let m = carry_on(moving, 1.0, 1.5, &[], &model);
        assert!((m.pose.position.x - 100.0).abs() < 1e-6);
        assert!((m.velocity.x - 200.0).abs() < 1e-9);
    }

    #[test]
    fn a_command_acts_only_from_when_it_reaches_the_wheels() {
        let model = FieldProfile::Robocup97.profile().robot;
        let go = RobotCommand::Velocity {
            v: model.cruise_speed,
            omega: 0.0,
        };
        let sent = [SentCommand {
            acts_at: 0.1,
            command: go,
        }];
        // Before the command acts the robot stands.
        let early = carry_on(still(), 0.0, 0.1, &sent, &model);
        assert!(early.pose.position.norm() < 1e-9);
        // After it, the wheels speed up at no more than their acceleration.
        let later = carry_on(still(), 0.0, 0.2, &sent, &model);
        let bound = model.wheel_acceleration * 0.1;
        assert!(later.velocity.x > 0.0 && later.velocity.x <= bound + 1e-6);
        assert!(later.pose.position.x > 0.0);
        // No farther than at the end speed all along.
        assert!(later.pose.position.x < bound * 0.1);
    }

    #[test]
    fn own_robots_are_carried_on_through_the_commands_sent_to_them() {
        use crate::TrackerConfig;
        use field::TeamColor;
        let profile = FieldProfile::Robocup97.profile();
        let me = RobotId::new(TeamColor::Blue, 1);
        let config = TrackerConfig::for_profile(&profile);
        let mut tracker = Tracker::new(TeamColor::Blue, &profile, config);
        tracker.reset(
            0.0,
            &[(me, Pose::new(-500.0, 0.0, 0.0))],
            Some(Vec2::zeros()),
        );
        let go = SentCommand {
            acts_at: 0.0,
            command: RobotCommand::Velocity {
                v: 600.0,
                omega: 0.0,
            },
        };
        let x_at = |sent: &[(RobotId, SentCommand)]| {
            predicted_with_commands(&tracker, 0.3, 1.0, sent, &profile.robot)
                .robot(1)
                .map(|r| r.position.x)
        };
        // Standing, with nothing sent, it stays; sent forward, it is ahead along its
        // heading by what the wheels can have done in 0.3 s.
        let still = x_at(&[]).unwrap_or(f64::NAN);
        let moved = x_at(&[(me, go)]).unwrap_or(f64::NAN);
        assert!((still + 500.0).abs() < 1.0, "{still}");
        assert!(
            moved > still + 50.0 && moved < still + 600.0 * 0.3 + 1.0,
            "{moved}"
        );
        // Commands to another robot do not move this one.
        let other = RobotId::new(TeamColor::Blue, 2);
        assert_eq!(x_at(&[(other, go)]), x_at(&[]));
    }

    #[test]
    fn an_omni_robot_is_carried_sideways_and_a_differential_drive_is_not() {
        let mut model = FieldProfile::SslB.profile().robot;
        let sent = [SentCommand {
            acts_at: 0.0,
            command: RobotCommand::Local {
                forward: 0.0,
                left: 1000.0,
                omega: 0.0,
            },
        }];
        let m = carry_on(still(), 0.0, 0.5, &sent, &model);
        // Heading 0: to its left is +y, reached at no more than the acceleration.
        let bound = model.wheel_acceleration * 0.5;
        assert!(m.velocity.y > 0.0 && m.velocity.y <= bound.min(1000.0) + 1e-6);
        assert!(m.pose.position.y > 0.0 && m.pose.position.x.abs() < 1e-9);
        model.omni = false;
        let m = carry_on(still(), 0.0, 0.5, &sent, &model);
        assert!(m.pose.position.norm() < 1e-9);
    }

    #[test]
    fn a_turn_command_turns_counter_clockwise() {
        let model = FieldProfile::Robocup97.profile().robot;
        let sent = [SentCommand {
            acts_at: 0.0,
            command: RobotCommand::Velocity { v: 0.0, omega: 2.0 },
        }];
        let m = carry_on(still(), 0.0, 1.0, &sent, &model);
        assert!(m.pose.heading > 0.5, "heading {}", m.pose.heading);
        assert!(m.angular_velocity > 0.0);
    }
}
