//! A snapshot of the world: where the ball and the robots are and how they move.

use crate::geometry::{Pose, Vec2};
use crate::ids::RobotId;
use crate::profile::RobotFrame;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallState {
    pub position: Vec2,
    pub velocity: Vec2,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotState {
    pub id: RobotId,
    pub pose: Pose,
    pub velocity: Vec2,
    pub angular_velocity: f64,
    pub frame: RobotFrame,
}

/// The state of everything on the field at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldState {
    /// Simulation time, seconds.
    pub t: f64,
    pub ball: BallState,
    /// Blue robots first, then yellow, each in number order.
    pub robots: Vec<RobotState>,
}

impl WorldState {
    pub fn robot(&self, id: RobotId) -> Option<&RobotState> {
        self.robots.iter().find(|r| r.id == id)
    }
}
