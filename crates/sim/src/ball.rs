//! The golf ball on the table: it slides after every hit, losing speed fast, until it
//! rolls, and then loses speed slowly at a constant rate. This is deliberately not the
//! tracker's multiplicative friction (paper section 3.3), so that the tracker's friction
//! estimate is tested against a model it does not share.

use field::profile::BallSpec;

/// A change of velocity larger than this between steps (mm/s) is a hit.
const HIT_THRESHOLD: f64 = 20.0;

#[derive(Debug, Clone)]
pub(crate) struct BallMotion {
    /// The velocity the ball was left with after the last step, mm/s.
    last_velocity: [f64; 2],
    /// While sliding, the speed at which the ball starts to roll, mm/s.
    rolls_below: f64,
}

impl BallMotion {
    pub fn new() -> Self {
        BallMotion {
            last_velocity: [0.0, 0.0],
            rolls_below: 0.0,
        }
    }

    /// Sets the ball moving (or still) without a hit: it rolls at once.
    pub fn place(&mut self, velocity: [f64; 2]) {
        self.last_velocity = velocity;
        self.rolls_below = f64::INFINITY;
    }

    /// Applies one step of friction to the velocity the physics left the ball with (mm/s)
    /// and returns the new velocity.
    pub fn step(&mut self, spec: &BallSpec, velocity: [f64; 2], dt: f64) -> [f64; 2] {
        let speed = velocity[0].hypot(velocity[1]);
        let change =
            (velocity[0] - self.last_velocity[0]).hypot(velocity[1] - self.last_velocity[1]);
        if change > HIT_THRESHOLD {
            self.rolls_below = spec.rolling_fraction * speed;
        }
        let deceleration = if speed > self.rolls_below {
            spec.sliding_deceleration
        } else {
            spec.rolling_deceleration
        };
        let new_speed = (speed - deceleration * dt).max(0.0);
        let out = if speed > 0.0 {
            [
                velocity[0] * new_speed / speed,
                velocity[1] * new_speed / speed,
            ]
        } else {
            [0.0, 0.0]
        };
        self.last_velocity = out;
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    #[test]
    fn a_hit_ball_slides_then_rolls_then_stops() {
        let spec = FieldProfile::Robocup97.profile().ball;
        let mut ball = BallMotion::new();
        let dt = 1.0 / 240.0;
        let mut v = ball.step(&spec, [1000.0, 0.0], dt);
        assert!((v[0] - (1000.0 - spec.sliding_deceleration * dt)).abs() < 1e-9);
        let mut t = dt;
        while v[0] > spec.rolling_fraction * 1000.0 {
            v = ball.step(&spec, v, dt);
            t += dt;
        }
        // Sliding lasts (1 - 5/7) * v0 / a_slide.
        let expected = (1.0 - spec.rolling_fraction) * 1000.0 / spec.sliding_deceleration;
        assert!((t - expected).abs() < 2.0 * dt, "{t} vs {expected}");
        let before = v[0];
        v = ball.step(&spec, v, dt);
        assert!((before - v[0] - spec.rolling_deceleration * dt).abs() < 1e-9);
        for _ in 0..10_000 {
            v = ball.step(&spec, v, dt);
        }
        assert_eq!(v, [0.0, 0.0]);
    }
}
