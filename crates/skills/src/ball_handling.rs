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

use crate::obstacle_avoidance::{intermediate_target, AvoidanceParams, Obstacle};
use field::{Field, Pose, Vec2};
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
}

impl BallAction {
    pub fn point(&self) -> Vec2 {
        match *self {
            BallAction::GoTo(p) | BallAction::GoToAt(p, _) => p,
        }
    }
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
        return BallAction::GoTo(ball.position + u * params.follow_through);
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
