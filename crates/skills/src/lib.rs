//! Single-agent skills (paper section 4.1).
//!
//! # Layout
//!
//! - [`reactive_control`]: the reactive non-holonomic control law and go-to-point.
//! - [`ball_handling`]: ball collection and ball interception, and the choice between them;
//!   the speed of a pass's knock and the receiver's run to meet the ball.
//! - [`omni`]: go-to-point for an omnidirectional (SSL) robot, turning while it drives.
//! - [`obstacle_avoidance`]: intermediate targets round the first obstacle in the way.
//! - [`unstick`]: backing away from the closest obstacle when commanded but not moving.

pub mod ball_handling;
pub mod obstacle_avoidance;
pub mod omni;
pub mod reactive_control;
pub mod unstick;

pub use ball_handling::{
    collect, handle_ball, intercept, knock_speed, meet, BallAction, BallHandlingParams, Bodies,
};
pub use obstacle_avoidance::{intermediate_target, AvoidanceParams, Avoider, Obstacle};
pub use omni::omni_go_to;
pub use reactive_control::{
    go_to_point, go_to_pose, within_limits, ControlGains, ControlParams, SkillError,
};
pub use unstick::{Escape, Motion, UnstickParams, Unsticker};
