//! What an agent asks of its robot: the arrow from the agents to the command server.

use serde::{Deserialize, Serialize};

/// A motion command for a differential-drive robot. It is held by the robot until the
/// next command arrives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RobotCommand {
    /// Translational velocity along the heading (mm/s, negative drives backwards) and
    /// rotational velocity (rad/s, counter-clockwise).
    Velocity { v: f64, omega: f64 },
    /// Left and right wheel speeds, mm/s at the wheel rim.
    Wheels { left: f64, right: f64 },
}

impl RobotCommand {
    pub const STOP: RobotCommand = RobotCommand::Wheels {
        left: 0.0,
        right: 0.0,
    };

    /// The wheel speeds (left, right) for a robot whose wheels are `wheel_base` mm apart:
    /// the paper's "simple, invertible linear transform" from (v, omega).
    pub fn wheel_speeds(&self, wheel_base: f64) -> (f64, f64) {
        match *self {
            RobotCommand::Velocity { v, omega } => {
                let half = omega * wheel_base / 2.0;
                (v - half, v + half)
            }
            RobotCommand::Wheels { left, right } => (left, right),
        }
    }

    /// True when every number in the command is finite.
    pub fn is_finite(&self) -> bool {
        let (a, b) = match *self {
            RobotCommand::Velocity { v, omega } => (v, omega),
            RobotCommand::Wheels { left, right } => (left, right),
        };
        a.is_finite() && b.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_maps_to_wheels_and_back() {
        let (l, r) = RobotCommand::Velocity {
            v: 300.0,
            omega: 2.0,
        }
        .wheel_speeds(94.0);
        assert!((l - 206.0).abs() < 1e-9 && (r - 394.0).abs() < 1e-9);
        assert!(((l + r) / 2.0 - 300.0).abs() < 1e-9);
        assert!(((r - l) / 94.0 - 2.0).abs() < 1e-9);
    }
}
