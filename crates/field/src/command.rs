//! What an agent asks of its robot: the arrow from the agents to the command server.

use serde::{Deserialize, Serialize};

/// A motion command for a robot. It is held by the robot until the next command arrives.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RobotCommand {
    /// Translational velocity along the heading (mm/s, negative drives backwards) and
    /// rotational velocity (rad/s, counter-clockwise).
    Velocity { v: f64, omega: f64 },
    /// Left and right wheel speeds, mm/s at the wheel rim.
    Wheels { left: f64, right: f64 },
    /// Velocity in the robot's own frame for an omnidirectional robot (an SSL robot's
    /// omni wheels): mm/s along the heading and to its left, rad/s counter-clockwise. A
    /// differential-drive robot cannot move sideways: it drops `left`.
    Local { forward: f64, left: f64, omega: f64 },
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
            RobotCommand::Local { forward, omega, .. } => {
                RobotCommand::Velocity { v: forward, omega }.wheel_speeds(wheel_base)
            }
        }
    }

    /// The velocity asked for in the robot's frame: (forward mm/s, left mm/s, omega
    /// rad/s); `left` is 0 but for [`RobotCommand::Local`].
    pub fn local_velocity(&self, wheel_base: f64) -> (f64, f64, f64) {
        match *self {
            RobotCommand::Velocity { v, omega } => (v, 0.0, omega),
            RobotCommand::Wheels { left, right } => {
                ((left + right) / 2.0, 0.0, (right - left) / wheel_base)
            }
            RobotCommand::Local {
                forward,
                left,
                omega,
            } => (forward, left, omega),
        }
    }

    /// The sideways speed asked for, mm/s (0 but for [`RobotCommand::Local`]).
    pub fn sideways(&self) -> f64 {
        match *self {
            RobotCommand::Local { left, .. } => left,
            _ => 0.0,
        }
    }

    /// True when every number in the command is finite.
    pub fn is_finite(&self) -> bool {
        match *self {
            RobotCommand::Velocity { v, omega } => v.is_finite() && omega.is_finite(),
            RobotCommand::Wheels { left, right } => left.is_finite() && right.is_finite(),
            RobotCommand::Local {
                forward,
                left,
                omega,
            } => forward.is_finite() && left.is_finite() && omega.is_finite(),
        }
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

    #[test]
    fn a_local_command_keeps_its_sideways_part_and_a_wheel_pair_has_none() {
        let local = RobotCommand::Local {
            forward: 300.0,
            left: -200.0,
            omega: 2.0,
        };
        assert_eq!(local.local_velocity(94.0), (300.0, -200.0, 2.0));
        assert_eq!(local.sideways(), -200.0);
        // A differential drive runs its forward and turning parts.
        assert_eq!(
            local.wheel_speeds(94.0),
            RobotCommand::Velocity {
                v: 300.0,
                omega: 2.0
            }
            .wheel_speeds(94.0)
        );
        let (f, l, w) = RobotCommand::Wheels {
            left: 206.0,
            right: 394.0,
        }
        .local_velocity(94.0);
        assert!((f - 300.0).abs() < 1e-9 && l == 0.0 && (w - 2.0).abs() < 1e-9);
        let bad = RobotCommand::Local {
            forward: 0.0,
            left: f64::NAN,
            omega: 0.0,
        };
        assert!(!bad.is_finite());
    }
}
