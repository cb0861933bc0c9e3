//! The ball's extended Kalman filter, as the paper's section 3.3 gives it.
//!
//! The state has five variables: position `(x, y)`, velocity `(vx, vy)` and a friction
//! factor `lambda` that discounts the velocity every time step:
//!
//! ```text
//! x_{k+1} = x_k + vx_k dt      vx_{k+1} = vx_k lambda_k      lambda_{k+1} = lambda_k
//! y_{k+1} = y_k + vy_k dt      vy_{k+1} = vy_k lambda_k
//! ```
//!
//! The model is non-linear (velocity times friction), so the covariance is propagated
//! with the Jacobian
//!
//! ```text
//! F = | 1 0 dt 0  0  |
//!     | 0 1 0  dt 0  |
//!     | 0 0 l  0  vx |
//!     | 0 0 0  l  vy |
//!     | 0 0 0  0  1  |
//! ```
//!
//! Only the position is measured. The filter alternates the paper's two steps,
//! *propagate* (one per camera frame) and *update* (when the ball is seen).
//!
//! The n-step prediction is the paper's closed form, from summing the geometric series
//! of the discounted velocities: `x_{k+n} = x_k + vx_k dt alpha`, with
//! `alpha = (1 - lambda^n) / (1 - lambda)`, and `alpha = n` when `lambda = 1` (the paper
//! prints 1 for that case; the limit of the series is n).
//!
//! Sharp changes of course (wall bounces, robot hits) are not smoothed through: a
//! measurement whose innovation is an outlier for the innovation covariance is not fused
//! (the caller decides, from the next frames, whether the ball changed course, and then
//! re-initialises the velocity with [`BallFilter::restart`]).

use field::Vec2;
use nalgebra::{Matrix2, Matrix2x5, Matrix5, Matrix5x2, Vector2, Vector5};

/// Tuning of the ball filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallNoise {
    /// Standard deviation of a position measurement on one axis, mm.
    pub measurement: f64,
    /// Standard deviation of the velocity change per time step that the model does not
    /// explain, mm/s.
    pub velocity: f64,
    /// Standard deviation of the friction factor's drift per time step.
    pub friction: f64,
    /// Friction factor assumed for a new ball, and its standard deviation.
    pub initial_friction: f64,
    pub initial_friction_sigma: f64,
    /// For `after_hit_steps` steps after a change of course the ball slides rather than
    /// rolls, slowing much faster than the friction factor says: that deceleration is
    /// left to the process noise, this much velocity change per step, mm/s.
    pub after_hit_velocity: f64,
    pub after_hit_steps: u32,
}

impl Default for BallNoise {
    fn default() -> Self {
        BallNoise {
            measurement: 3.0,
            velocity: 3.0,
            friction: 0.003,
            initial_friction: 0.99,
            initial_friction_sigma: 0.01,
            after_hit_velocity: 20.0,
            after_hit_steps: 4,
        }
    }
}

/// The paper's prediction factor: how many time steps' worth of the current velocity
/// the ball covers in `n` steps.
pub fn alpha(lambda: f64, n: f64) -> f64 {
    if (1.0 - lambda).abs() < 1e-12 {
        n
    } else {
        (1.0 - lambda.powf(n)) / (1.0 - lambda)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct BallFilter {
    state: Vector5<f64>,
    covariance: Matrix5<f64>,
    /// The time step of the model (the camera's frame period), s.
    dt: f64,
    noise: BallNoise,
    /// Steps left in which the ball may still be sliding after a change of course.
    sliding_steps: u32,
}

impl BallFilter {
    /// A ball seen at `position`, moving at about `velocity` with per-axis standard
    /// deviation `velocity_sigma`, with friction factor `lambda`.
    pub fn new(
        position: Vec2,
        velocity: Vec2,
        velocity_sigma: f64,
        lambda: f64,
        dt: f64,
        noise: BallNoise,
    ) -> BallFilter {
        let m2 = noise.measurement.powi(2);
        let v2 = velocity_sigma.powi(2);
        BallFilter {
            state: Vector5::new(position.x, position.y, velocity.x, velocity.y, lambda),
            covariance: Matrix5::from_diagonal(&Vector5::new(
                m2,
                m2,
                v2,
                v2,
                noise.initial_friction_sigma.powi(2),
            )),
            dt,
            noise,
            sliding_steps: 0,
        }
    }

    pub fn position(&self) -> Vec2 {
        Vec2::new(self.state[0], self.state[1])
    }

    pub fn velocity(&self) -> Vec2 {
        Vec2::new(self.state[2], self.state[3])
    }

    /// The friction factor per time step.
    pub fn lambda(&self) -> f64 {
        self.state[4]
    }

    pub fn time_step(&self) -> f64 {
        self.dt
    }

    /// Covariance of (x, y, vx, vy, lambda).
    pub fn covariance(&self) -> &Matrix5<f64> {
        &self.covariance
    }

    /// The paper's propagate step: one time step of the model.
    pub fn propagate(&mut self) {
        let (vx, vy, lambda) = (self.state[2], self.state[3], self.state[4]);
        let dt = self.dt;
        let mut f = Matrix5::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        f[(2, 2)] = lambda;
        f[(3, 3)] = lambda;
        f[(2, 4)] = vx;
        f[(3, 4)] = vy;
        self.state = Vector5::new(
            self.state[0] + vx * dt,
            self.state[1] + vy * dt,
            vx * lambda,
            vy * lambda,
            lambda,
        );
        let v2 = if self.sliding_steps > 0 {
            self.sliding_steps -= 1;
            self.noise
                .velocity
                .max(self.noise.after_hit_velocity)
                .powi(2)
        } else {
            self.noise.velocity.powi(2)
        };
        let q = Matrix5::from_diagonal(&Vector5::new(
            v2 * dt * dt / 4.0,
            v2 * dt * dt / 4.0,
            v2,
            v2,
            self.noise.friction.powi(2),
        ));
        self.covariance = f * self.covariance * f.transpose() + q;
        // Friction only ever slows the ball; keep the factor physical.
        self.state[4] = self.state[4].clamp(0.8, 1.0);
    }

    /// Squared Mahalanobis distance of a measurement from the predicted position.
    pub fn innovation_distance2(&self, z: Vec2) -> f64 {
        let s = self.innovation_covariance();
        let y = Vector2::new(z.x - self.state[0], z.y - self.state[1]);
        match s.try_inverse() {
            Some(inv) => (y.transpose() * inv * y)[(0, 0)],
            None => f64::INFINITY,
        }
    }

    fn innovation_covariance(&self) -> Matrix2<f64> {
        self.covariance.fixed_view::<2, 2>(0, 0).into_owned()
            + Matrix2::identity() * self.noise.measurement.powi(2)
    }

    /// The paper's update step: fuses the measured position `z`.
    pub fn update(&mut self, z: Vec2) {
        let h = Matrix2x5::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let s = self.innovation_covariance();
        let Some(s_inv) = s.try_inverse() else {
            return;
        };
        let gain: Matrix5x2<f64> = self.covariance * h.transpose() * s_inv;
        let y = Vector2::new(z.x - self.state[0], z.y - self.state[1]);
        self.state += gain * y;
        self.covariance = (Matrix5::identity() - gain * h) * self.covariance;
        self.state[4] = self.state[4].clamp(0.8, 1.0);
    }

    /// After a change of course: position and velocity anew, the surface's friction
    /// kept (it belongs to the table, not to the course). A table slows a rolling ball
    /// by about the same amount per step whatever its speed, so the friction factor is
    /// carried over as that deceleration, `(1 - lambda) v`, and re-expressed for the new
    /// speed.
    pub fn restart(&mut self, position: Vec2, velocity: Vec2, velocity_sigma: f64) {
        let old_speed = self.velocity().norm();
        let new_speed = velocity.norm();
        let slowing = (1.0 - self.lambda()) * old_speed;
        let lambda = if new_speed > slowing && old_speed > 0.0 {
            (1.0 - slowing / new_speed).clamp(0.8, 1.0)
        } else {
            self.lambda()
        };
        let lambda_var = self.covariance[(4, 4)];
        *self = BallFilter::new(
            position,
            velocity,
            velocity_sigma,
            lambda,
            self.dt,
            self.noise,
        );
        self.covariance[(4, 4)] = lambda_var;
        self.sliding_steps = self.noise.after_hit_steps;
    }

    /// A bounce off a wall at `limit` on `axis` (0 for x, 1 for y) that the ball has
    /// crossed: position mirrored back, that velocity component reversed and scaled by
    /// the wall's `restitution`, with `sigma` (mm/s) of doubt added on it.
    pub fn reflect(&mut self, axis: usize, limit: f64, restitution: f64, sigma: f64) {
        self.state[axis] = 2.0 * limit - self.state[axis];
        self.state[2 + axis] *= -restitution;
        let mut j = Matrix5::identity();
        j[(axis, axis)] = -1.0;
        j[(2 + axis, 2 + axis)] = -restitution;
        self.covariance = j * self.covariance * j.transpose();
        self.covariance[(2 + axis, 2 + axis)] += sigma * sigma;
        self.sliding_steps = self.noise.after_hit_steps;
    }

    /// Where the ball will be `seconds` from now: the paper's closed form.
    pub fn predict(&self, seconds: f64) -> Vec2 {
        predict(
            self.position(),
            self.velocity(),
            self.lambda(),
            self.dt,
            seconds,
        )
    }
}

/// The paper's prediction from a position, a velocity (mm/s), a friction factor per time
/// step `dt` and a horizon in seconds.
pub fn predict(position: Vec2, velocity: Vec2, lambda: f64, dt: f64, seconds: f64) -> Vec2 {
    let n = (seconds / dt).max(0.0);
    position + velocity * dt * alpha(lambda, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_is_the_sum_of_the_discounted_steps() {
        let lambda: f64 = 0.97;
        let sum: f64 = (0..15).map(|i| lambda.powi(i)).sum();
        assert!((alpha(lambda, 15.0) - sum).abs() < 1e-12);
        assert_eq!(alpha(1.0, 15.0), 15.0);
    }

    #[test]
    fn the_filter_learns_velocity_and_friction_of_a_decaying_ball() {
        let dt = 1.0 / 30.0;
        let lambda = 0.98;
        let mut filter = BallFilter::new(
            Vec2::zeros(),
            Vec2::zeros(),
            1000.0,
            0.99,
            dt,
            BallNoise::default(),
        );
        let (mut p, mut v) = (Vec2::zeros(), Vec2::new(1200.0, -400.0));
        for _ in 0..40 {
            p += v * dt;
            v *= lambda;
            filter.propagate();
            filter.update(p);
        }
        assert!(
            (filter.velocity() - v).norm() < 10.0,
            "{:?} vs {v:?}",
            filter.velocity()
        );
        assert!(
            (filter.lambda() - lambda).abs() < 0.003,
            "{}",
            filter.lambda()
        );
        // The closed form agrees with stepping the model.
        let (mut q, mut w) = (p, v);
        for _ in 0..15 {
            q += w * dt;
            w *= lambda;
        }
        assert!((predict(p, v, lambda, dt, 0.5) - q).norm() < 1e-9);
        assert!((filter.predict(0.5) - q).norm() < 10.0);
    }

    #[test]
    fn an_outlier_stands_out_in_mahalanobis_distance() {
        let dt = 1.0 / 30.0;
        let mut filter = BallFilter::new(
            Vec2::zeros(),
            Vec2::new(500.0, 0.0),
            20.0,
            0.99,
            dt,
            BallNoise::default(),
        );
        filter.propagate();
        let expected = Vec2::new(500.0 * dt, 0.0);
        assert!(filter.innovation_distance2(expected) < 1.0);
        assert!(filter.innovation_distance2(expected + Vec2::new(0.0, 40.0)) > 25.0);
    }
}
