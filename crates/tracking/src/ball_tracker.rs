//! Keeping the ball: the friction EKF fed with the one detection that fits its
//! prediction, and a search that finds a new ball, or the ball on a new course after a
//! hit, among the spurious ones. Wall bounces are no surprise: the walls are known, so a
//! prediction that crosses one is reflected off it (beyond the paper, whose filter had to
//! recover from every bounce).

use crate::ball_filter::{BallFilter, BallNoise};
use crate::confirmation::{Candidate, Confirmation};
use field::{Boundary, Field, Profile, Vec2};
use serde::{Deserialize, Serialize};

/// Tuning of the ball tracker.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BallTrackerConfig {
    /// A detection is fused when its innovation is within this many standard deviations
    /// (Mahalanobis distance) of the prediction; farther ones are outliers.
    pub gate_sigmas: f64,
    /// Sightings this close to the prediction (mm) are watched for a new course.
    pub search_radius: f64,
    /// Consecutive frames on a consistent course that confirm a new ball or a new course.
    pub confirm_frames: u32,
    /// How far a confirming sighting may lie from the chain's course, mm; a chain's
    /// second sighting may lie as far as the ball's top speed allows.
    pub confirm_tolerance: f64,
    /// Fastest a ball is believed to move, mm/s.
    pub top_speed: f64,
    /// A course of the ball's nearest sightings over this many frames whose velocity
    /// differs from the filter's by more than `course_change_speed` (mm/s) is a change
    /// of course.
    pub course_confirm_frames: u32,
    pub course_change_speed: f64,
    /// Frames without a fused sighting after which the ball is lost.
    pub lost_frames: u32,
    /// EKF noise: measurement (mm), unexplained velocity change per step (mm/s), friction
    /// drift per step, and the friction factor assumed for a new ball.
    pub measurement_noise: f64,
    pub velocity_noise: f64,
    pub friction_noise: f64,
    pub initial_friction: f64,
    /// After a change of course: velocity noise per step (mm/s) and for how many steps.
    pub after_hit_velocity_noise: f64,
    pub after_hit_steps: u32,
}

impl Default for BallTrackerConfig {
    fn default() -> Self {
        let noise = BallNoise::default();
        BallTrackerConfig {
            gate_sigmas: 4.0,
            search_radius: 250.0,
            confirm_frames: 3,
            confirm_tolerance: 25.0,
            top_speed: 3000.0,
            course_confirm_frames: 3,
            course_change_speed: 250.0,
            lost_frames: 15,
            measurement_noise: noise.measurement,
            velocity_noise: noise.velocity,
            friction_noise: noise.friction,
            initial_friction: noise.initial_friction,
            after_hit_velocity_noise: noise.after_hit_velocity,
            after_hit_steps: noise.after_hit_steps,
        }
    }
}

impl BallTrackerConfig {
    fn noise(&self) -> BallNoise {
        BallNoise {
            measurement: self.measurement_noise,
            velocity: self.velocity_noise,
            friction: self.friction_noise,
            initial_friction: self.initial_friction,
            after_hit_velocity: self.after_hit_velocity_noise,
            after_hit_steps: self.after_hit_steps,
            ..BallNoise::default()
        }
    }
}

#[derive(Debug, Clone)]
pub struct BallTracker {
    config: BallTrackerConfig,
    /// The camera's frame period: the EKF's time step, s.
    dt: f64,
    /// The walls the ball bounces off, if the field has them, and how it bounces.
    field: Field,
    ball_radius: f64,
    wall_restitution: f64,
    filter: Option<BallFilter>,
    /// Time of the filter's state.
    t: f64,
    missed: u32,
    /// Frames in a row whose nearest sighting was not fused.
    outliers: u32,
    search: Confirmation,
}

impl BallTracker {
    pub fn new(config: BallTrackerConfig, profile: &Profile) -> BallTracker {
        BallTracker {
            config,
            dt: profile.frame_period(),
            field: profile.field,
            ball_radius: profile.ball.radius(),
            wall_restitution: profile.ball.wall_restitution,
            filter: None,
            t: 0.0,
            missed: 0,
            outliers: 0,
            search: Confirmation::default(),
        }
    }

    /// The ball as it is known now, if it is.
    pub fn filter(&self) -> Option<&BallFilter> {
        self.filter.as_ref()
    }

    /// Frames since the ball was last seen.
    pub fn missed(&self) -> u32 {
        self.missed
    }

    /// The ball is known to lie at rest at `position` (a referee placement), or is
    /// unknown.
    pub fn reset(&mut self, t: f64, position: Option<Vec2>) {
        let c = self.config;
        self.filter = position.map(|p| {
            BallFilter::new(
                p,
                Vec2::zeros(),
                30.0,
                c.initial_friction,
                self.dt,
                c.noise(),
            )
        });
        self.t = t;
        self.missed = 0;
        self.outliers = 0;
        self.search.clear();
    }

    /// Takes the ball detections of the frame at `t`.
    pub fn update(&mut self, t: f64, sightings: &[Vec2]) {
        let c = self.config;
        let Some(filter) = &mut self.filter else {
            // No ball: believe one only once it has been seen on a consistent course.
            if let Some(found) = self
                .search
                .feed(
                    sightings.iter().copied(),
                    t,
                    c.top_speed,
                    c.confirm_tolerance,
                    c.confirm_frames,
                )
                .first()
            {
                self.start(*found);
            }
            return;
        };
        // Propagate to the frame's time, one model step per frame period. Frames that
        // come faster than the profile's (grSim's 60 Hz, the ER-Force simulator's 66.7 Hz
        // against 30 Hz) wait for a whole step: a frame too soon for one leaves the time
        // not yet propagated to the next, or the filter would never move between its
        // updates.
        let steps = ((t - self.t) / self.dt).round().max(0.0) as u32;
        for _ in 0..steps {
            filter.propagate();
            bounce_off_walls(filter, &self.field, self.ball_radius, self.wall_restitution);
        }
        if steps > 0 {
            self.t = t;
        }
        let nearest = sightings
            .iter()
            .map(|&p| (p, filter.innovation_distance2(p)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let fused = match nearest {
            Some((p, d2)) if d2 <= c.gate_sigmas.powi(2) => {
                filter.update(p);
                true
            }
            _ => false,
        };
        // Watch the sighting nearest the prediction, fused or not, for a change of
        // course (a bounce, a hit): when a few frames of it run on a course the filter
        // does not follow, start again from that course rather than smooth through it.
        // Spurious detections rarely stand nearest the ball three frames running.
        // Not seen for a few frames: look for it anywhere, as if lost, since a referee
        // may have put it somewhere else (VSSReferee's free balls, SSL ball placement).
        let predicted = filter.position();
        let reach = c.search_radius + c.top_speed * self.dt * self.missed as f64;
        let unseen = self.missed >= c.course_confirm_frames;
        let anywhere = sightings.iter().copied().filter(|_| unseen);
        let near = nearest
            .map(|(p, _)| p)
            .filter(|p| !unseen && (p - predicted).norm() <= reach);
        let course = self
            .search
            .feed(
                anywhere.chain(near),
                t,
                c.top_speed,
                c.confirm_tolerance,
                c.course_confirm_frames,
            )
            .first()
            .copied();
        self.outliers = if fused { 0 } else { self.outliers + 1 };
        if let Some(found) = course {
            // Two outliers in a row at least: one stray detection never turns the ball.
            let new_course = (found.velocity - filter.velocity()).norm() > c.course_change_speed;
            if self.outliers >= 2 && (new_course || unseen) {
                let sigma = chain_velocity_sigma(&found, self.dt, c.measurement_noise);
                filter.restart(found.position, found.velocity, sigma);
                self.missed = 0;
                return;
            }
        }
        if fused {
            self.missed = 0;
        } else {
            self.missed += 1;
            if self.missed > c.lost_frames {
                self.filter = None;
            }
        }
    }

    fn start(&mut self, found: Candidate) {
        let c = self.config;
        let sigma = chain_velocity_sigma(&found, self.dt, c.measurement_noise);
        self.filter = Some(BallFilter::new(
            found.position,
            found.velocity,
            sigma,
            c.initial_friction,
            self.dt,
            c.noise(),
        ));
        self.t = found.t;
        self.missed = 0;
    }
}

/// Standard deviation of a chain's mean velocity: two noisy ends over its span.
fn chain_velocity_sigma(c: &Candidate, dt: f64, measurement: f64) -> f64 {
    let span = (c.t - c.first_t).max(dt);
    std::f64::consts::SQRT_2 * measurement / span
}

/// Reflects the filter's ball off any wall its propagated position has crossed.
fn bounce_off_walls(filter: &mut BallFilter, field: &Field, radius: f64, restitution: f64) {
    let Boundary::Walls { .. } = field.boundary else {
        return;
    };
    let p = filter.position();
    let v = filter.velocity();
    let (hx, hy) = (field.half_length() - radius, field.half_width() - radius);
    // Doubt about the bounce: the restitution is not exact, nor is the moment of impact.
    let sigma = |speed: f64| 0.15 * speed.abs() + 20.0;
    if p.y.abs() > hy {
        filter.reflect(1, hy * p.y.signum(), restitution, sigma(v.y));
    }
    // The end walls, but not the goal mouths.
    if p.x.abs() > hx && p.y.abs() > field.goal_width / 2.0 {
        filter.reflect(0, hx * p.x.signum(), restitution, sigma(v.x));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ball rolling at 1 m/s along x seen without noise at `rate` frames a second by a
    /// tracker of the SSL profile (30 Hz): the estimate after 2 s, and the true position.
    fn rolled_at(rate: f64) -> (Vec2, Vec2, Vec2) {
        let profile = field::FieldProfile::SslB.profile();
        let mut tracker = BallTracker::new(BallTrackerConfig::default(), &profile);
        let at = |t: f64| Vec2::new(-2000.0 + 1000.0 * t, 300.0);
        let frames = (2.0 * rate) as usize;
        for k in 0..=frames {
            let t = k as f64 / rate;
            tracker.update(t, &[at(t)]);
        }
        let filter = tracker.filter().map(|f| (f.position(), f.velocity()));
        let (position, velocity) = filter.unwrap_or((Vec2::zeros(), Vec2::zeros()));
        (position, velocity, at(frames as f64 / rate))
    }

    #[test]
    fn a_rolling_ball_is_followed_at_frame_rates_above_the_profiles() {
        for rate in [30.0, 60.0, 66.7] {
            let (position, velocity, truth) = rolled_at(rate);
            // About a model step (33 ms, 33 mm at 1 m/s) at most from the ball, and moving.
            assert!(
                (position - truth).norm() < 40.0,
                "{rate} Hz: {position:?} {truth:?}"
            );
            assert!(
                (velocity.x - 1000.0).abs() < 150.0,
                "{rate} Hz: {velocity:?}"
            );
        }
    }
}
