//! A robot's motion filter: a constant-velocity Kalman filter on each axis, with white
//! acceleration noise standing for the robot's own acceleration and for pushes.
//!
//! The covariance is the same on both axes (same model, same noise, measured together),
//! so one 2x2 matrix serves both, and the association gate is a circle whose radius
//! follows the uncertainty: tight while a robot is seen every frame, wider the longer it
//! goes unseen.

use field::Vec2;
use nalgebra::Matrix2;

/// Noise figures of the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionNoise {
    /// Standard deviation of the unmodelled acceleration, mm/s^2.
    pub acceleration: f64,
    /// Standard deviation of one position measurement on one axis, mm.
    pub measurement: f64,
    /// Standard deviation of the velocity of a robot whose motion is not known yet
    /// (its top speed), mm/s.
    pub unknown_speed: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct RobotFilter {
    position: Vec2,
    velocity: Vec2,
    /// Covariance of (position, velocity) on one axis.
    covariance: Matrix2<f64>,
    t: f64,
}

impl RobotFilter {
    /// A robot known to be at `position` at time `t`, moving we know not how.
    pub fn at(position: Vec2, t: f64, noise: &MotionNoise) -> RobotFilter {
        RobotFilter {
            position,
            velocity: Vec2::zeros(),
            covariance: Matrix2::new(
                noise.measurement.powi(2),
                0.0,
                0.0,
                noise.unknown_speed.powi(2),
            ),
            t,
        }
    }

    /// A robot seen at `position` moving at about `velocity` (from a few sightings).
    pub fn moving(position: Vec2, velocity: Vec2, t: f64, noise: &MotionNoise) -> RobotFilter {
        RobotFilter {
            velocity,
            covariance: Matrix2::new(
                noise.measurement.powi(2),
                0.0,
                0.0,
                (noise.unknown_speed / 3.0).powi(2),
            ),
            ..RobotFilter::at(position, t, noise)
        }
    }

    /// Time of the last measurement.
    pub fn time(&self) -> f64 {
        self.t
    }

    pub fn velocity(&self) -> Vec2 {
        self.velocity
    }

    /// Where the robot is expected at `t`.
    pub fn predict(&self, t: f64) -> Vec2 {
        self.position + self.velocity * (t - self.t)
    }

    fn predicted_covariance(&self, t: f64, noise: &MotionNoise) -> Matrix2<f64> {
        let dt = (t - self.t).max(0.0);
        let f = Matrix2::new(1.0, dt, 0.0, 1.0);
        let q = noise.acceleration.powi(2);
        let process = Matrix2::new(
            dt.powi(4) / 4.0,
            dt.powi(3) / 2.0,
            dt.powi(3) / 2.0,
            dt.powi(2),
        ) * q;
        f * self.covariance * f.transpose() + process
    }

    /// Standard deviation, on one axis, of a measurement at `t` around the prediction.
    /// (Also: how far, in these units, a measurement lies from the prediction tells a
    /// likely one from a suspicious one.)
    pub fn innovation_sigma(&self, t: f64, noise: &MotionNoise) -> f64 {
        (self.predicted_covariance(t, noise)[(0, 0)] + noise.measurement.powi(2)).sqrt()
    }

    /// Takes the measurement `z` at `t`.
    pub fn update(&mut self, t: f64, z: Vec2, noise: &MotionNoise) {
        self.update_with(t, z, noise, true);
    }

    /// Takes the measurement `z` at `t` for the position only, leaving the velocity as
    /// predicted: for a measurement that may be a spurious detection, which would
    /// otherwise kick the velocity far off.
    pub fn update_position(&mut self, t: f64, z: Vec2, noise: &MotionNoise) {
        self.update_with(t, z, noise, false);
    }

    fn update_with(&mut self, t: f64, z: Vec2, noise: &MotionNoise, velocity: bool) {
        let p = self.predicted_covariance(t, noise);
        let predicted = self.predict(t);
        let s = p[(0, 0)] + noise.measurement.powi(2);
        let gain = (p[(0, 0)] / s, if velocity { p[(1, 0)] / s } else { 0.0 });
        let innovation = z - predicted;
        self.velocity += innovation * gain.1;
        self.position = predicted + innovation * gain.0;
        let h_p = Matrix2::new(p[(0, 0)], p[(0, 1)], 0.0, 0.0);
        let k_h_p = Matrix2::new(gain.0, 0.0, gain.1, 0.0) * h_p;
        self.covariance = p - k_h_p;
        // Keep it symmetric (a position-only update changes only the first row).
        self.covariance[(1, 0)] = self.covariance[(0, 1)];
        self.t = t;
        // A collision can kick the estimate; no robot outruns its motors.
        let speed = self.velocity.norm();
        let top = 1.2 * noise.unknown_speed;
        if speed > top {
            self.velocity *= top / speed;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NOISE: MotionNoise = MotionNoise {
        acceleration: 2000.0,
        measurement: 3.0,
        unknown_speed: 900.0,
    };

    #[test]
    fn learns_a_constant_velocity_and_tightens_its_gate() {
        let mut f = RobotFilter::at(Vec2::zeros(), 0.0, &NOISE);
        let v = Vec2::new(600.0, -300.0);
        for k in 1..=60 {
            let t = k as f64 / 30.0;
            f.update(t, v * t, &NOISE);
        }
        assert!((f.velocity() - v).norm() < 5.0, "{:?}", f.velocity());
        let next = 61.0 / 30.0;
        assert!((f.predict(next) - v * next).norm() < 0.5);
        let seen = f.innovation_sigma(next, &NOISE);
        let unseen = f.innovation_sigma(next + 0.2, &NOISE);
        assert!(seen < 6.0, "{seen}");
        assert!(unseen > 2.0 * seen, "{unseen} vs {seen}");
    }
}
