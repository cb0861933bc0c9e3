//! Ball handling (paper section 4.1, Figure 4): collecting the ball and intercepting it.
//!
//! - *Ball collection*: the robot goes to a point behind the ball on the line from the
//!   target through the ball (its current position, or where it will be a fixed time
//!   ahead when it moves), without touching the ball on the way, and then accelerates
//!   through it towards the target. Our robots have no kicker: they knock the ball.
//! - *Ball interception*: the robot considers the line from itself to the target, finds
//!   where the ball's predicted path crosses that line and times its run along the line
//!   to arrive there with the ball.
//! - The choice, as the paper makes it: interception when the ball will cross the
//!   robot's line at a usable point, collection otherwise.
//! - Beyond the paper, for passes: [`knock_speed`], how fast a robot without a kicker
//!   must be going when it meets a still ball for the ball to roll a given distance and
//!   arrive at a given speed; and [`meet`], the receiver's run to the first point of the
//!   ball's predicted path it can reach in time, lined up to turn the ball towards a
//!   target.

use crate::obstacle_avoidance::{intermediate_target, AvoidanceParams, Obstacle};
use field::{BallSpec, Field, Pose, Vec2};
use serde::{Deserialize, Serialize};
use tracking::BallEstimate;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallHandlingParams {
    /// How far behind the ball (edge to edge) the robot lines up, mm.
    pub behind_gap: f64,
    /// Lateral error within which the robot counts as lined up behind the ball, mm.
    pub aligned_within: f64,
    /// How far past the ball the robot aims when it drives through it, mm.
    pub follow_through: f64,
    /// A moving ball is collected where it will be this far ahead, s.
    pub lead_time: f64,
    /// Below this speed the ball counts as still, mm/s.
    pub still_speed: f64,
    /// Interception is used for crossings this far ahead at most, s.
    pub max_intercept_time: f64,
}

impl Default for BallHandlingParams {
    fn default() -> Self {
        BallHandlingParams {
            behind_gap: 40.0,
            aligned_within: 40.0,
            follow_through: 300.0,
            lead_time: 0.4,
            still_speed: 60.0,
            max_intercept_time: 2.0,
        }
    }
}

/// What ball handling asks the robot to do this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BallAction {
    /// Drive to this point (full speed where far).
    GoTo(Vec2),
    /// Drive to this point at no more than this speed (mm/s): timing an interception.
    GoToAt(Vec2, f64),
    /// Lined up behind the ball: drive through it to this point (at full speed, unless
    /// the caller sets the speed of the knock, [`knock_speed`]).
    Through(Vec2),
}

impl BallAction {
    pub fn point(&self) -> Vec2 {
        match *self {
            BallAction::GoTo(p) | BallAction::GoToAt(p, _) | BallAction::Through(p) => p,
        }
    }
}

/// The speed (mm/s) a robot of `robot_mass` kg without a kicker must have when it meets a
/// still ball for the ball to roll `distance` mm and arrive there at `arrival_speed`
/// mm/s: the knock sends the ball off at `(1 + e) M / (M + m)` of the robot's speed
/// (restitution `e`, robot mass `M`, ball mass `m`), the ball slides until it rolls at
/// `rolling_fraction` of that speed, then rolls, slowing at `rolling_deceleration`.
/// Not capped: the caller bounds it by the robot's top speed.
pub fn knock_speed(distance: f64, arrival_speed: f64, ball: &BallSpec, robot_mass: f64) -> f64 {
    let f = ball.rolling_fraction;
    let rolling = ball.rolling_deceleration;
    // Sliding from u to f u covers u^2 (1 - f^2) / (2 a_slide); rolling from f u to the
    // arrival speed covers the rest: both are in u^2, so u^2 comes out in closed form.
    let sliding_share = if ball.sliding_deceleration > 0.0 {
        rolling * (1.0 - f * f) / ball.sliding_deceleration
    } else {
        0.0
    };
    let u2 = (arrival_speed.max(0.0).powi(2) + 2.0 * rolling * distance.max(0.0))
        / (f * f + sliding_share).max(1e-9);
    let transfer = (1.0 + ball.robot_restitution) * robot_mass / (robot_mass + ball.mass);
    u2.sqrt() / transfer.max(1e-9)
}

/// The receiver's run: the first moment `t` (in steps of `step` seconds, up to
/// `params.max_intercept_time`) at which the robot, driving at `top_speed` and turning at
/// `turn_rate` rad/s, can stand behind the ball's predicted position on the line to
/// `target`; then it goes there, and through the ball towards `target` as the ball
/// arrives. `None` for a still ball, or one it cannot reach in time.
pub fn meet(
    me: &Pose,
    ball: &BallEstimate,
    target: Vec2,
    bodies: &Bodies,
    (top_speed, turn_rate): (f64, f64),
    params: &BallHandlingParams,
) -> Option<BallAction> {
    const STEP: f64 = 1.0 / 30.0;
    if ball.velocity.norm() <= params.still_speed || top_speed <= 0.0 {
        return None;
    }
    let contact = bodies.robot_half_length + bodies.ball_radius;
    let steps = (params.max_intercept_time / STEP).ceil() as usize;
    (0..=steps).find_map(|k| {
        let t = k as f64 * STEP;
        let at = ball.predict(t);
        let u = (target - at).try_normalize(1e-9)?;
        let stand = at - u * contact;
        let way = stand - me.position;
        let turn = if way.norm() > 1.0 {
            let bearing = way.y.atan2(way.x) - me.heading;
            bearing.sin().atan2(bearing.cos()).abs()
        } else {
            0.0
        };
        let needed = way.norm() / top_speed + turn / turn_rate.max(1e-9);
        (needed <= t).then(|| {
            if t < 0.1 || way.norm() < 0.5 * contact {
                BallAction::Through(at + u * 300.0)
            } else {
                BallAction::GoTo(stand)
            }
        })
    })
}

/// The sizes ball handling needs: the robot's half length and the ball's radius, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bodies {
    pub robot_half_length: f64,
    pub robot_radius: f64,
    pub ball_radius: f64,
}

/// Ball collection towards `target`.
pub fn collect(
    me: &Pose,
    ball: &BallEstimate,
    target: Vec2,
    bodies: &Bodies,
    field: &Field,
    params: &BallHandlingParams,
) -> BallAction {
    // The line from the target through the ball's current or (moving) predicted position.
    let aim_at = if ball.velocity.norm() > params.still_speed {
        ball.predict(params.lead_time)
    } else {
        ball.position
    };
    let to_target = target - aim_at;
    let u = if to_target.norm() > 1e-6 {
        to_target.normalize()
    } else {
        Vec2::new(1.0, 0.0)
    };
    let contact = bodies.robot_half_length + bodies.ball_radius;
    let rel = me.position - ball.position;
    let along = rel.dot(&u);
    let lateral = rel.x * u.y - rel.y * u.x;
    if along < -0.6 * contact
        && along > -(contact + params.behind_gap + 120.0)
        && lateral.abs() < params.aligned_within
    {
        // Lined up behind the ball: accelerate through it towards the target.
        return BallAction::Through(ball.position + u * params.follow_through);
    }
    let behind = aim_at - u * (contact + params.behind_gap);
    // On the way there, the ball is an obstacle not to be touched.
    let keep_clear = Obstacle {
        position: ball.position,
        radius: bodies.ball_radius + 10.0,
    };
    let avoid = AvoidanceParams {
        clearance: 25.0,
        ..AvoidanceParams::default()
    };
    BallAction::GoTo(intermediate_target(
        me.position,
        bodies.robot_half_length,
        behind,
        &[keep_clear],
        field,
        &avoid,
    ))
}

/// Ball interception towards `target`: `None` when the ball will not cross the robot's
/// line to the target at a usable point in time.
pub fn intercept(
    me: &Pose,
    ball: &BallEstimate,
    target: Vec2,
    bodies: &Bodies,
    top_speed: f64,
    params: &BallHandlingParams,
) -> Option<BallAction> {
    if ball.velocity.norm() <= params.still_speed {
        return None;
    }
    // The line from the robot to the target, extended a little behind the robot.
    let dir = (target - me.position).try_normalize(1e-9)?;
    let back = me.position - dir * 300.0;
    let (t, crossing) = ball.time_to_line(back, target)?;
    if t > params.max_intercept_time {
        return None;
    }
    // Meet the ball with the robot's front edge: stand short of the crossing by the
    // contact distance, and arrive as the ball does.
    let contact = bodies.robot_half_length + bodies.ball_radius;
    let meet = crossing - dir * contact;
    let distance = (meet - me.position).dot(&dir);
    if distance < -contact {
        // The crossing is behind the robot: no use.
        return None;
    }
    if t < 0.1 {
        // The ball is arriving: go through it towards the target.
        return Some(BallAction::GoTo(crossing + dir * 300.0));
    }
    let speed = (distance.abs() / t).min(top_speed);
    if distance.abs() > top_speed * t + 50.0 {
        // Too far to make it.
        return None;
    }
    Some(BallAction::GoToAt(meet, speed))
}

/// The paper's choice: interception when it is possible, collection otherwise.
pub fn handle_ball(
    me: &Pose,
    ball: &BallEstimate,
    target: Vec2,
    bodies: &Bodies,
    top_speed: f64,
    field: &Field,
    params: &BallHandlingParams,
) -> BallAction {
    intercept(me, ball, target, bodies, top_speed, params)
        .unwrap_or_else(|| collect(me, ball, target, bodies, field, params))
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn a_longer_or_faster_pass_needs_a_faster_knock() {
        let p = FieldProfile::Robocup97.profile();
        let knock = |d, v| knock_speed(d, v, &p.ball, p.robot.mass);
        assert_eq!(knock(0.0, 0.0), 0.0);
        assert!(knock(500.0, 0.0) < knock(1000.0, 0.0));
        assert!(knock(1000.0, 0.0) < knock(1000.0, 300.0));
        // With no friction at all, the ball leaves at the arrival speed: the knock is that
        // over the transfer of speed from robot to ball.
        let mut ice = p.ball;
        ice.rolling_deceleration = 0.0;
        ice.sliding_deceleration = 0.0;
        ice.rolling_fraction = 1.0;
        let transfer = (1.0 + ice.robot_restitution) * p.robot.mass / (p.robot.mass + ice.mass);
        let v = knock_speed(800.0, 300.0, &ice, p.robot.mass);
        assert!((v * transfer - 300.0).abs() < 1e-9, "{v}");
    }

    fn rolling_ball(position: Vec2, velocity: Vec2) -> BallEstimate {
        BallEstimate::known(position, velocity, 0.99, 1.0 / 30.0)
    }

    const BODIES: Bodies = Bodies {
        robot_half_length: 60.0,
        robot_radius: 85.0,
        ball_radius: 21.35,
    };

    #[test]
    fn the_receiver_runs_to_a_point_of_the_ball_path_behind_it_on_the_line_to_the_target() {
        // The ball rolls along y = 0 towards +x; the receiver stands 300 mm off the path.
        let ball = rolling_ball(Vec2::new(0.0, 0.0), Vec2::new(600.0, 0.0));
        let me = Pose::new(800.0, -300.0, std::f64::consts::FRAC_PI_2);
        let target = Vec2::new(1400.0, 0.0);
        let params = BallHandlingParams::default();
        let action = meet(&me, &ball, target, &BODIES, (900.0, 10.0), &params)
            .unwrap_or_else(|| panic!("a reachable ball"));
        let BallAction::GoTo(stand) = action else {
            panic!("{action:?}");
        };
        // On the path, ahead of the ball, and behind where the ball will be.
        assert!(
            stand.y.abs() < 1.0 && stand.x > 0.0 && stand.x < 1400.0,
            "{stand:?}"
        );
        // A still ball, or one out of reach, is no meeting.
        let still = rolling_ball(Vec2::zeros(), Vec2::zeros());
        assert_eq!(
            meet(&me, &still, target, &BODIES, (900.0, 10.0), &params),
            None
        );
        let far = Pose::new(-1000.0, -700.0, 0.0);
        let fast = rolling_ball(Vec2::zeros(), Vec2::new(1500.0, 0.0));
        let slow_robot = (100.0, 1.0);
        assert_eq!(
            meet(&far, &fast, target, &BODIES, slow_robot, &params),
            None
        );
    }
}
