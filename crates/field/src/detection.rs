//! An unordered frame of detections: the arrow from vision to tracking.
//!
//! Vision (or the simulator's `detections` perception mode) reports what it saw, with no
//! identities: the paper's "unordered list of robots for each frame" (section 3.2).

use crate::ids::TeamColor;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallDetection {
    pub x: f64,
    pub y: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotDetection {
    pub team: TeamColor,
    pub x: f64,
    pub y: f64,
    /// Heading from the pink patch, where the robot carries one.
    pub orientation_rad: Option<f64>,
    /// The robot's number, where the vision system can read it (SSL vision's patterns);
    /// the paper's vision cannot, and our matches play without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u8>,
}

/// One camera frame's detections, in field millimetres.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct DetectionFrame {
    /// Capture time, seconds.
    pub t: f64,
    pub balls: Vec<BallDetection>,
    pub robots: Vec<RobotDetection>,
}

impl DetectionFrame {
    /// The same frame with no robot numbers: what a vision system that cannot read them
    /// (the paper's) reports.
    pub fn without_ids(mut self) -> DetectionFrame {
        for r in &mut self.robots {
            r.id = None;
        }
        self
    }
}
