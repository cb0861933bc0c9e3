//! Unsticking (paper section 4.1): "when unable to move, our robots identify the source
//! of the problem as the closest obstacle and unstick themselves by moving away. Once
//! free, normal control resumes." A robot commanded to move that has not moved for a
//! moment is stuck; it then drives away from the closest obstacle (a robot or a wall)
//! for a short while.

use crate::obstacle_avoidance::Obstacle;
use field::{Field, Vec2};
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
    /// It then backs away for this long (s) ...
    pub escape_time: f64,
    /// ... towards a point this far from the obstacle's direction (mm).
    pub escape_distance: f64,
}

impl Default for UnstickParams {
    fn default() -> Self {
        UnstickParams {
            commanded_speed: 200.0,
            moving_speed: 40.0,
            still_distance: 20.0,
            stuck_after: 0.3,
            escape_time: 0.6,
            escape_distance: 200.0,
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
}

/// One robot's unsticking state: frozen into plain values, so it can be replayed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Unsticker {
    /// Since when, and from where, the robot has been commanded but not moving.
    still_since: Option<(f64, Vec2)>,
    /// Until when, and towards where, it is escaping.
    escape: Option<(f64, Vec2)>,
}

impl Unsticker {
    /// Given the time, the robot's motion, the obstacles and the field: the point to
    /// escape to while the robot is unsticking, or `None` for normal control.
    pub fn update(
        &mut self,
        t: f64,
        motion: Motion,
        obstacles: &[Obstacle],
        field: &Field,
        params: &UnstickParams,
    ) -> Option<Vec2> {
        let Motion {
            commanded_speed,
            speed,
            position: me,
        } = motion;
        if let Some((until, towards)) = self.escape {
            if t < until {
                return Some(towards);
            }
            self.escape = None;
            self.still_since = None;
        }
        let commanded = commanded_speed.abs() > params.commanded_speed;
        let (since, from) = *self.still_since.get_or_insert((t, me));
        let still = speed < params.moving_speed || (me - from).norm() < params.still_distance;
        if commanded && still {
            if (me - from).norm() >= params.still_distance {
                // Slow, but getting somewhere: start counting again from here.
                self.still_since = Some((t, me));
            } else if t - since >= params.stuck_after {
                let away = away_from_closest(me, obstacles, field);
                let towards = me + away * params.escape_distance;
                self.escape = Some((t + params.escape_time, towards));
                return Some(towards);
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

    #[test]
    fn commanded_but_still_for_a_moment_means_backing_away_from_the_wall() {
        let f = FieldProfile::Robocup97.profile().field;
        let p = UnstickParams::default();
        let mut u = Unsticker::default();
        let me = Vec2::new(0.0, f.half_width() - 62.0);
        assert_eq!(
            u.update(
                0.0,
                Motion {
                    commanded_speed: 600.0,
                    speed: 0.0,
                    position: me
                },
                &[],
                &f,
                &p
            ),
            None
        );
        assert_eq!(
            u.update(
                0.2,
                Motion {
                    commanded_speed: 600.0,
                    speed: 0.0,
                    position: me
                },
                &[],
                &f,
                &p
            ),
            None
        );
        let escape = u
            .update(
                0.35,
                Motion {
                    commanded_speed: 600.0,
                    speed: 0.0,
                    position: me,
                },
                &[],
                &f,
                &p,
            )
            .expect("stuck");
        assert!(escape.y < me.y - 100.0, "away from the wall: {escape:?}");
        // Escapes for a while, then normal control again.
        assert_eq!(
            u.update(
                0.5,
                Motion {
                    commanded_speed: 0.0,
                    speed: 300.0,
                    position: me
                },
                &[],
                &f,
                &p
            ),
            Some(escape)
        );
        assert_eq!(
            u.update(
                1.0,
                Motion {
                    commanded_speed: 0.0,
                    speed: 300.0,
                    position: me
                },
                &[],
                &f,
                &p
            ),
            None
        );
        // Moving normally is never stuck.
        for k in 0..10 {
            let t = 2.0 + 0.1 * k as f64;
            let moving = Motion {
                commanded_speed: 600.0,
                speed: 500.0,
                position: me + Vec2::new(50.0 * k as f64, -100.0),
            };
            assert_eq!(u.update(t, moving, &[], &f, &p), None, "{t}");
        }
    }
}
