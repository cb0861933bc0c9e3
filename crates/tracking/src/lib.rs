//! Tracking: from unordered detections to a world model with stable identities (paper
//! sections 3.2 and 3.3).
//!
//! # Layout
//!
//! - [`association`]: the paper's greedy minimum-distance data association, and the
//!   optimal (Hungarian) one.
//! - [`audit`]: identity swaps and lost robots, against the simulator's truth.
//! - [`ball_filter`]: the paper's five-variable friction EKF of the ball and its
//!   closed-form prediction.
//! - [`ball_tracker`]: the EKF fed with the detection that fits, and the search for a
//!   new ball or a new course.
//! - [`confirmation`]: believing a new ball or a robot found again only on a
//!   consistent course over consecutive frames.
//! - [`robot_filter`]: the constant-velocity Kalman filter of each robot.
//! - [`Tracker`] (`tracker`): one team's view of the field, frame by frame: robots kept by
//!   association, the ball by gating and confirmation.
//! - [`dead_reckoning`]: our own robots carried on through the commands already sent,
//!   for a loop with latency.
//! - [`observer`]: what a team's own world model says of its play (robots held, travel,
//!   goals seen), for the bridges to simulators that give no truth.
//! - [`recorded`]: a recorded stream of detection frames tracked offline, with the start
//!   positions (which the paper assumes known) found from the first frames.
//! - [`WorldModel`] (`world_model`): what the agents read, built by a tracker or, in
//!   `truth` perception, straight from the simulator's state.

pub mod association;
pub mod audit;
pub mod ball_filter;
pub mod ball_tracker;
pub mod confirmation;
pub mod dead_reckoning;
pub mod observer;
pub mod recorded;
pub mod robot_filter;
mod tracker;
mod world_model;

pub use audit::IdentityAudit;
pub use ball_tracker::BallTrackerConfig;
pub use observer::{PlayObserver, PlayStats};
pub use tracker::{Association, Tracker, TrackerConfig};
pub use world_model::{
    lambda_for_deceleration, BallEstimate, Restart, RobotEstimate, Situation, WorldModel,
};
