//! The differential-drive robot: two wheels on one axis, each with a speed controller
//! whose acceleration is bounded, pushing the body with no more force than the tyres'
//! traction allows. Lateral slip is resisted by the same tyre friction, which is what
//! makes the robot non-holonomic. An omnidirectional robot ([`RobotModel::omni`], the SSL
//! robot) drives the same way plus a sideways speed controller with the same bound.

use field::{RobotCommand, RobotModel};

/// Standard gravity, m/s^2.
const GRAVITY: f64 = 9.81;

/// The drive state of one robot between physics steps.
#[derive(Debug, Clone)]
pub(crate) struct Drive {
    /// The command being executed, and when it arrived (simulation seconds).
    command: RobotCommand,
    command_time: f64,
    /// Current wheel speed set points (left, right), mm/s.
    wheels: (f64, f64),
    /// Current sideways speed set point, mm/s (0 for a differential drive).
    sideways: f64,
    /// Fixed calibration error of each wheel (multiplier close to 1), seeded.
    gains: (f64, f64),
}

/// Velocity changes to apply to the body in one step, in the body frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DriveImpulse {
    /// Along the heading and across it, N s.
    pub forward: f64,
    pub lateral: f64,
    /// N m s.
    pub angular: f64,
}

impl Drive {
    pub fn new(gains: (f64, f64)) -> Self {
        Drive {
            command: RobotCommand::STOP,
            command_time: f64::NEG_INFINITY,
            wheels: (0.0, 0.0),
            sideways: 0.0,
            gains,
        }
    }

    pub fn set_command(&mut self, command: RobotCommand, now: f64) {
        self.command = command;
        self.command_time = now;
    }

    /// Stops the wheels at once (used when the referee places a robot).
    pub fn reset(&mut self) {
        self.wheels = (0.0, 0.0);
        self.sideways = 0.0;
        self.command = RobotCommand::STOP;
    }

    /// The wheel speeds the controllers aim at now: the held command, clamped to the top
    /// speed, or zero if the command is older than the timeout.
    fn targets(&self, model: &RobotModel, now: f64) -> (f64, f64, f64) {
        if now - self.command_time > model.command_timeout {
            return (0.0, 0.0, 0.0);
        }
        let (l, r) = self.command.wheel_speeds(model.wheel_base);
        let top = model.top_speed;
        let sideways = if model.omni {
            self.command.sideways().clamp(-top, top)
        } else {
            0.0
        };
        (l.clamp(-top, top), r.clamp(-top, top), sideways)
    }

    /// Advances the wheel controllers by `dt` and returns the impulses (SI units) that
    /// bring the body towards the wheels' motion, given its current velocity in the body
    /// frame (`forward`, `lateral` in m/s, `omega` in rad/s), its mass (kg) and its
    /// moment of inertia (kg m^2).
    pub fn step(
        &mut self,
        model: &RobotModel,
        now: f64,
        dt: f64,
        body: (f64, f64, f64),
        mass: f64,
        inertia: f64,
    ) -> DriveImpulse {
        let (tl, tr, ts) = self.targets(model, now);
        self.wheels = (
            model.ramp_wheel(self.wheels.0, tl, dt),
            model.ramp_wheel(self.wheels.1, tr, dt),
        );
        self.sideways = model.ramp_wheel(self.sideways, ts, dt);
        // The calibration error never lets a wheel beat the motors' top speed.
        let top = model.top_speed;
        let left = (self.wheels.0 * self.gains.0).clamp(-top, top) / 1000.0;
        let right = (self.wheels.1 * self.gains.1).clamp(-top, top) / 1000.0;
        let v_des = (left + right) / 2.0;
        let omega_des = (right - left) / (model.wheel_base / 1000.0);
        let (forward, lateral, omega) = body;
        // The tyres push with at most traction * weight, shared between the two axes.
        let max_impulse = model.traction * mass * GRAVITY * dt;
        let mut jf = mass * (v_des - forward);
        let mut jl = if model.omni {
            mass * (self.sideways / 1000.0 - lateral)
        } else {
            -mass * lateral
        };
        let norm = (jf * jf + jl * jl).sqrt();
        if norm > max_impulse {
            jf *= max_impulse / norm;
            jl *= max_impulse / norm;
        }
        // Turning: the two wheels push in opposite directions, each half the traction,
        // at half the wheel base from the centre.
        let max_angular = max_impulse * model.wheel_base / 2000.0;
        let ja = (inertia * (omega_des - omega)).clamp(-max_angular, max_angular);
        DriveImpulse {
            forward: jf,
            lateral: jl,
            angular: ja,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn wheels_ramp_at_the_bounded_acceleration_and_stop_after_timeout() {
        let model = FieldProfile::Robocup97.profile().robot;
        let mut drive = Drive::new((1.0, 1.0));
        drive.set_command(
            RobotCommand::Velocity {
                v: 5000.0,
                omega: 0.0,
            },
            0.0,
        );
        let dt = 1.0 / 240.0;
        drive.step(&model, 0.0, dt, (0.0, 0.0, 0.0), 0.68, 0.001);
        assert!((drive.wheels.0 - model.wheel_acceleration * dt).abs() < 1e-9);
        for i in 0..240 {
            let now = i as f64 * dt;
            drive.set_command(
                RobotCommand::Velocity {
                    v: 5000.0,
                    omega: 0.0,
                },
                now,
            );
            drive.step(&model, now, dt, (0.0, 0.0, 0.0), 0.68, 0.001);
        }
        assert_eq!(drive.wheels, (model.top_speed, model.top_speed));
        // No new command for longer than the timeout: the set points fall back to zero.
        for i in 0..240 {
            drive.step(
                &model,
                1.0 + i as f64 * dt,
                dt,
                (0.0, 0.0, 0.0),
                0.68,
                0.001,
            );
        }
        assert_eq!(drive.wheels, (0.0, 0.0));
    }

    #[test]
    fn an_omni_robot_drives_sideways_and_a_differential_drive_does_not() {
        let command = RobotCommand::Local {
            forward: 0.0,
            left: 1000.0,
            omega: 0.0,
        };
        let dt = 1.0 / 240.0;
        let mut omni = FieldProfile::SslB.profile().robot;
        assert!(omni.omni);
        let mut drive = Drive::new((1.0, 1.0));
        drive.set_command(command, 0.0);
        let push = drive.step(&omni, 0.0, dt, (0.0, 0.0, 0.0), 2.5, 0.01);
        assert!(push.lateral > 0.0 && push.forward == 0.0, "{push:?}");
        assert!((drive.sideways - omni.wheel_acceleration * dt).abs() < 1e-9);
        omni.omni = false;
        let mut drive = Drive::new((1.0, 1.0));
        drive.set_command(command, 0.0);
        let push = drive.step(&omni, 0.0, dt, (0.0, 0.0, 0.0), 2.5, 0.01);
        assert_eq!((push.forward, push.lateral), (0.0, 0.0));
    }
}
