//! Unsticking (paper section 4.1): "when unable to move, our robots identify the source
//! of the problem as the closest obstacle and unstick themselves by moving away. Once
//! free, normal control resumes." A robot commanded to move that has not moved for a
//! moment is stuck. It then drives straight away from the closest obstacle (a robot or a
//! wall) for a short while, forwards or backwards along its own axis: a square robot
//! pressed against others may be unable to turn (its corners hold it), and going to a
//! point would start with a turn. Stuck again soon after an escape, it tries the other
//! way.

use crate::obstacle_avoidance::Obstacle;
use field::{Field, Pose, RobotCommand, Vec2};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UnstickParams {
    /// A robot commanded faster than this (mm/s) ...
    pub commanded_speed: f64,
    /// ... that moves slower than this (mm/s) ...
    pub moving_speed: f64,
    /// ... or stays within this distance (mm) of where it was (it may jitter against
    /// what holds it) ...
    pub still_distance: f64,
    /// ... for this long (s) is stuck.
    pub stuck_after: f64,
    /// It then drives away for this long (s) ...
    pub escape_time: f64,
    /// ... at this speed (mm/s), straight.
    pub escape_speed: f64,
}

impl Default for UnstickParams {
    fn default() -> Self {
        UnstickParams {
            commanded_speed: 200.0,
            moving_speed: 40.0,
            still_distance: 20.0,
            stuck_after: 0.3,
            escape_time: 0.6,
            escape_speed: 400.0,
        }
    }
}

/// What the robot was told and what it did, in the last frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// The translational speed it was commanded, mm/s.
    pub commanded_speed: f64,
    /// Its measured speed, mm/s.
    pub speed: f64,
    pub position: Vec2,
    /// Its measured heading, rad.
    pub heading: f64,
}

/// A way out of a jam: which way along its own axis the robot drives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Escape {
    /// +1 forwards, -1 backwards.
    pub direction: f64,
}

impl Escape {
    /// Straight along the robot's axis: no turn, since a turn may be what is stuck.
    pub fn command(&self, params: &UnstickParams) -> RobotCommand {
        RobotCommand::Velocity {
            v: self.direction * params.escape_speed,
            omega: 0.0,
        }
    }
}

impl Motion {
    /// A robot at `pose` moving at `velocity` (mm/s) after `command` (its wheels
    /// `wheel_base` mm apart).
    pub fn new(command: RobotCommand, wheel_base: f64, velocity: Vec2, pose: &Pose) -> Motion {
        let (l, r) = command.wheel_speeds(wheel_base);
        let (forward, left) = ((l + r) / 2.0, command.sideways());
        Motion {
            // An omni robot's speed is asked for in any direction.
            commanded_speed: if left == 0.0 {
                forward
            } else {
                forward.hypot(left)
            },
            speed: velocity.norm(),
            position: pose.position,
            heading: pose.heading,
        }
    }
}

/// One robot's unsticking state: frozen into plain values, so it can be replayed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Unsticker {
    /// Since when, and from where, the robot has been commanded but not moving.
    still_since: Option<(f64, Vec2)>,
    /// Until when, and how, it is escaping.
    escape: Option<(f64, Escape)>,
    /// The last escape's direction: when it did not free the robot, or the way out lies
    /// square to it, the next escape tries the other way.
    last_direction: f64,
    /// When the last escape ended.
    escaped_at: Option<f64>,
}

/// Stuck again within this time of an escape's end (s): the escape's way was blocked.
const ESCAPE_AGAIN_S: f64 = 1.0;

impl Unsticker {
    /// Given the time, the robot's motion, the obstacles and the field: the escape while
    /// the robot is unsticking, or `None` for normal control.
    pub fn update(
        &mut self,
        t: f64,
        motion: Motion,
        obstacles: &[Obstacle],
        field: &Field,
        params: &UnstickParams,
    ) -> Option<Escape> {
        let Motion {
            commanded_speed,
            speed,
            position: me,
            heading,
        } = motion;
        if let Some((until, escape)) = self.escape {
            if t < until {
                return Some(escape);
            }
            self.escape = None;
            self.escaped_at = Some(until);
            self.still_since = None;
        }
        let commanded = commanded_speed.abs() > params.commanded_speed;
        let (since, from) = *self.still_since.get_or_insert((t, me));
        let moved = (me - from).norm() >= params.still_distance;
        if commanded && (speed < params.moving_speed || !moved) {
            if moved {
                // Slow, but getting somewhere: start counting again from here.
                self.still_since = Some((t, me));
            } else if t - since >= params.stuck_after {
                let away = away_from_closest(me, obstacles, field);
                let along = away.dot(&Vec2::new(heading.cos(), heading.sin()));
                // Stuck again soon after an escape: that way was blocked too, try the
                // other. Otherwise away from the closest obstacle, or the other way from
                // last time when that lies square to the robot.
                let again = self.escaped_at.is_some_and(|e| t - e < ESCAPE_AGAIN_S);
                let direction = if !again && along.abs() > 0.3 {
                    along.signum()
                } else if self.last_direction < 0.0 {
                    1.0
                } else {
                    -1.0
                };
                self.last_direction = direction;
                let escape = Escape { direction };
                self.escape = Some((t + params.escape_time, escape));
                return Some(escape);
            }
        } else {
            self.still_since = Some((t, me));
        }
        None
    }

    pub fn is_escaping(&self) -> bool {
        self.escape.is_some()
    }
}

/// The unit direction away from the closest obstacle or wall.
fn away_from_closest(me: Vec2, obstacles: &[Obstacle], field: &Field) -> Vec2 {
    let mut best: Option<(f64, Vec2)> = None;
    let mut consider = |gap: f64, away: Vec2| {
        if best.is_none_or(|(g, _)| gap < g) {
            best = Some((gap, away));
        }
    };
    for o in obstacles {
        let rel = me - o.position;
        let d = rel.norm();
        if d > 1e-6 {
            consider(d - o.radius, rel / d);
        }
    }
    let (hl, hw) = (field.half_length(), field.half_width());
    consider(hw - me.y, Vec2::new(0.0, -1.0));
    consider(me.y + hw, Vec2::new(0.0, 1.0));
    consider(hl - me.x, Vec2::new(-1.0, 0.0));
    consider(me.x + hl, Vec2::new(1.0, 0.0));
    best.map(|(_, a)| a).unwrap_or(Vec2::new(1.0, 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn motion(commanded_speed: f64, speed: f64, position: Vec2) -> Motion {
        Motion {
            commanded_speed,
            speed,
            position,
            heading: std::f64::consts::FRAC_PI_2,
        }
    }

    #[test]
    fn commanded_but_still_for_a_moment_means_backing_away_from_the_wall() {
        let f = FieldProfile::Robocup97.profile().field;
        let p = UnstickParams::default();
        let mut u = Unsticker::default();
        // Facing the wall it is pressed against.
        let me = Vec2::new(0.0, f.half_width() - 62.0);
        let pushing = motion(600.0, 0.0, me);
        assert_eq!(u.update(0.0, pushing, &[], &f, &p), None);
        assert_eq!(u.update(0.2, pushing, &[], &f, &p), None);
        let escape = u.update(0.35, pushing, &[], &f, &p).expect("stuck");
        // Backwards, straight: away from the wall it faces.
        assert_eq!(escape.direction, -1.0);
        assert_eq!(
            escape.command(&p),
            RobotCommand::Velocity {
                v: -p.escape_speed,
                omega: 0.0
            }
        );
        // Escapes for a while, then normal control again.
        assert_eq!(
            u.update(0.5, motion(0.0, 300.0, me), &[], &f, &p),
            Some(escape)
        );
        assert_eq!(u.update(1.0, motion(0.0, 300.0, me), &[], &f, &p), None);
        // Moving normally is never stuck.
        for k in 0..10 {
            let t = 2.0 + 0.1 * k as f64;
            let moving = motion(600.0, 500.0, me + Vec2::new(50.0 * k as f64, -100.0));
            assert_eq!(u.update(t, moving, &[], &f, &p), None, "{t}");
        }
    }

    #[test]
    fn stuck_again_soon_after_an_escape_it_tries_the_other_way() {
        let f = FieldProfile::Vss3v3.profile().field;
        let p = UnstickParams::default();
        // Wedged between a robot ahead (+y, the way it faces) and one behind, pushing.
        let me = Vec2::new(100.0, 0.0);
        let others = [
            Obstacle {
                position: Vec2::new(100.0, 76.0),
                radius: 53.0,
            },
            Obstacle {
                position: Vec2::new(100.0, -80.0),
                radius: 53.0,
            },
        ];
        let wedged = motion(600.0, 0.0, me);
        let mut u = Unsticker::default();
        assert_eq!(u.update(0.0, wedged, &others, &f, &p), None);
        let stuck = p.stuck_after + 0.05;
        let first = u.update(stuck, wedged, &others, &f, &p).expect("stuck");
        // Backwards, away from the one ahead, the closer.
        assert_eq!(first.direction, -1.0);
        // It got nowhere: stuck again soon after, it drives forwards.
        let done = stuck + p.escape_time + 0.05;
        assert_eq!(u.update(done, wedged, &others, &f, &p), None);
        let second = u
            .update(done + stuck, wedged, &others, &f, &p)
            .expect("stuck again");
        assert_eq!(second.direction, 1.0);
        assert_eq!(
            second.command(&p),
            RobotCommand::Velocity {
                v: p.escape_speed,
                omega: 0.0
            }
        );
        // Free of the jam and stuck elsewhere, long after: away from the closest again
        // (the robot behind it: forwards), not the other way from last time.
        let elsewhere = motion(600.0, 0.0, Vec2::new(400.0, 0.0));
        let behind = Obstacle {
            position: Vec2::new(400.0, -76.0),
            radius: 53.0,
        };
        let later = done + stuck + p.escape_time + ESCAPE_AGAIN_S + 0.5;
        assert_eq!(u.update(later, elsewhere, &[behind], &f, &p), None);
        let third = u
            .update(later + stuck, elsewhere, &[behind], &f, &p)
            .expect("stuck elsewhere");
        assert_eq!(third.direction, 1.0);
    }
}
