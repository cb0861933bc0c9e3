//! Tracking: from unordered detections to a world model with stable identities (paper
//! sections 3.2 and 3.3).
//!
//! # Layout
//!
//! - [`association`]: the paper's greedy minimum-distance data association.
//! - [`confirmation`]: believing a new ball or a robot found again only on a
//!   consistent course over consecutive frames.
//! - [`robot_filter`]: the constant-velocity Kalman filter of each robot.
//! - [`Tracker`] (`tracker`): one team's view of the field, frame by frame: robots kept by
//!   association, the ball by gating and confirmation.
//! - [`WorldModel`] (`world_model`): what the agents read, built by a tracker or, in
//!   `truth` perception, straight from the simulator's state.

pub mod association;
pub mod confirmation;
pub mod robot_filter;
mod tracker;
mod world_model;

pub use tracker::{Tracker, TrackerConfig};
pub use world_model::{BallEstimate, RobotEstimate, WorldModel};
