//! The world model: the one type every agent reads, from its own team's point of view.

use crate::ball_filter;
use field::{geometry, Field, Profile, RobotId, TeamColor, Vec2, WorldState};
use serde::{Deserialize, Serialize};

/// The ball as a team knows it, with the paper's friction model for predictions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallEstimate {
    pub position: Vec2,
    /// mm/s.
    pub velocity: Vec2,
    /// Friction factor: the velocity is multiplied by it every `time_step` (paper 3.3).
    pub lambda: f64,
    /// s.
    pub time_step: f64,
    /// Covariance of (x, y, vx, vy, lambda); zeros where the state is known exactly.
    pub covariance: [[f64; 5]; 5],
}

impl BallEstimate {
    /// A ball known exactly (zero covariance): at `position` with `velocity` (mm/s),
    /// slowing by `lambda` every `time_step` seconds. For scenarios and tests.
    pub fn known(position: Vec2, velocity: Vec2, lambda: f64, time_step: f64) -> BallEstimate {
        BallEstimate {
            position,
            velocity,
            lambda,
            time_step,
            covariance: [[0.0; 5]; 5],
        }
    }

    /// Where the ball will be `seconds` from now: the paper's closed-form prediction.
    pub fn predict(&self, seconds: f64) -> Vec2 {
        ball_filter::predict(
            self.position,
            self.velocity,
            self.lambda,
            self.time_step,
            seconds,
        )
    }

    /// Its velocity `seconds` from now.
    pub fn predict_velocity(&self, seconds: f64) -> Vec2 {
        self.velocity * self.lambda.powf((seconds / self.time_step).max(0.0))
    }

    /// Where it comes to rest (far away, for a ball the model says never slows).
    pub fn stopping_point(&self) -> Vec2 {
        if self.lambda < 1.0 {
            self.position + self.velocity * self.time_step / (1.0 - self.lambda)
        } else {
            self.position + self.velocity * 1e6
        }
    }

    /// Seconds until the ball has rolled `distance` mm along its path, or `None` if it
    /// stops first (or is still).
    pub fn time_to_travel(&self, distance: f64) -> Option<f64> {
        let speed = self.velocity.norm();
        if distance <= 0.0 {
            return Some(0.0);
        }
        if speed < 1e-9 {
            return None;
        }
        let step = speed * self.time_step;
        if self.lambda >= 1.0 {
            return Some(distance / speed);
        }
        // alpha(n) = (1 - lambda^n) / (1 - lambda) = distance / step, solved for n.
        let remaining = 1.0 - distance * (1.0 - self.lambda) / step;
        if remaining <= 0.0 {
            return None;
        }
        Some(remaining.ln() / self.lambda.ln() * self.time_step)
    }

    /// Seconds until the ball passes within `tolerance` mm of `point`, if it does.
    pub fn time_to_point(&self, point: Vec2, tolerance: f64) -> Option<f64> {
        let speed = self.velocity.norm();
        if speed < 1e-9 {
            return ((point - self.position).norm() <= tolerance).then_some(0.0);
        }
        let direction = self.velocity / speed;
        let rel = point - self.position;
        let along = rel.dot(&direction);
        let across = (rel - direction * along).norm();
        if across > tolerance || along < -tolerance {
            return None;
        }
        self.time_to_travel(along.max(0.0))
    }

    /// Seconds until the ball crosses the segment `a`-`b`, and where, if it does before
    /// it stops.
    pub fn time_to_line(&self, a: Vec2, b: Vec2) -> Option<(f64, Vec2)> {
        let speed = self.velocity.norm();
        if speed < 1e-9 {
            return None;
        }
        let d = self.velocity / speed;
        let e = b - a;
        let denom = d.x * e.y - d.y * e.x;
        if denom.abs() < 1e-12 {
            return None;
        }
        let w = a - self.position;
        let along = (w.x * e.y - w.y * e.x) / denom;
        let fraction = (w.x * d.y - w.y * d.x) / denom;
        if along < 0.0 || !(0.0..=1.0).contains(&fraction) {
            return None;
        }
        let t = self.time_to_travel(along)?;
        Some((t, self.position + d * along))
    }

    /// Distance of `point` from the ball's predicted path over the next `seconds`.
    pub fn distance_to_path(&self, point: Vec2, seconds: f64) -> f64 {
        geometry::distance_to_segment(point, self.position, self.predict(seconds))
    }
}

/// Speed above which a robot's direction of motion stands for its heading, mm/s.
const MOVING: f64 = 150.0;

/// The heading of a robot without a patch, from its velocity, while it moves.
pub fn heading_from_motion(velocity: Vec2) -> Option<f64> {
    (velocity.norm() > MOVING).then(|| velocity.y.atan2(velocity.x))
}

/// The friction factor that makes the paper's model match a constant deceleration
/// `deceleration` (mm/s^2) at `speed` over one `time_step`.
pub fn lambda_for_deceleration(speed: f64, deceleration: f64, time_step: f64) -> f64 {
    if speed <= 0.0 {
        1.0
    } else {
        (1.0 - deceleration * time_step / speed).clamp(0.0, 1.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotEstimate {
    pub id: RobotId,
    pub position: Vec2,
    /// From the patch for robots that carry one (ours); for opponents, the direction of
    /// motion while they move (a differential-drive robot moves along its heading, or
    /// against it), `None` while they stand.
    pub heading: Option<f64>,
    /// mm/s.
    pub velocity: Vec2,
    /// 1 when seen in this frame, falling while the robot goes unseen.
    pub confidence: f64,
}

/// What the referee says of the match, seen from one team: the score and the time left.
/// Perception cannot see it; the match (or an SSL referee feed) fills it in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Situation {
    pub our_goals: u32,
    pub their_goals: u32,
    /// Seconds of play left in the match; `None` when nobody says.
    pub time_left: Option<f64>,
}

impl Situation {
    /// Our goals minus theirs.
    pub fn goal_difference(&self) -> i32 {
        self.our_goals as i32 - self.their_goals as i32
    }
}

/// A restart called by a referee that leaves the robots to place themselves (an SSL
/// game controller, VSSReferee); the embedded referee places them itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Restart {
    /// Line up for a kick-off in the own half; `ours` when we kick off.
    Kickoff { ours: bool },
}

/// One team's estimate of the field at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorldModel {
    pub t: f64,
    pub field: Field,
    pub team: TeamColor,
    /// +1 when the team attacks the goal at +x, -1 otherwise.
    pub attack_sign: f64,
    pub ball: Option<BallEstimate>,
    /// Our robots, in number order.
    pub ours: Vec<RobotEstimate>,
    pub opponents: Vec<RobotEstimate>,
    /// Score and time left; zero until the match fills it in.
    #[serde(default)]
    pub situation: Situation,
    /// The restart the referee has called and not yet started; `None` in play.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restart: Option<Restart>,
}

impl WorldModel {
    /// The model a team would build from perfect perception: the exact state, with the
    /// opponents' headings withheld as a vision system without their patches would, and
    /// the ball's friction factor from the profile's rolling deceleration.
    pub fn from_truth(
        state: &WorldState,
        profile: &Profile,
        team: TeamColor,
        attack_sign: f64,
    ) -> WorldModel {
        let time_step = profile.frame_period();
        let speed = state.ball.velocity.norm();
        let estimate = |r: &field::RobotState| RobotEstimate {
            id: r.id,
            position: r.pose.position,
            heading: if r.id.team == team {
                Some(r.pose.heading)
            } else {
                heading_from_motion(r.velocity)
            },
            velocity: r.velocity,
            confidence: 1.0,
        };
        WorldModel {
            t: state.t,
            field: profile.field,
            team,
            attack_sign,
            ball: Some(BallEstimate {
                position: state.ball.position,
                velocity: state.ball.velocity,
                lambda: lambda_for_deceleration(
                    speed,
                    profile.ball.rolling_deceleration,
                    time_step,
                ),
                time_step,
                covariance: [[0.0; 5]; 5],
            }),
            ours: state
                .robots
                .iter()
                .filter(|r| r.id.team == team)
                .map(estimate)
                .collect(),
            opponents: state
                .robots
                .iter()
                .filter(|r| r.id.team != team)
                .map(estimate)
                .collect(),
            situation: Situation::default(),
            restart: None,
        }
    }

    /// Our robot number `number`.
    pub fn robot(&self, number: u8) -> Option<&RobotEstimate> {
        self.ours.iter().find(|r| r.id.number == number)
    }

    /// Centre of the goal we attack.
    pub fn opponent_goal(&self) -> Vec2 {
        self.field.goal_center(self.attack_sign)
    }

    /// Centre of the goal we defend.
    pub fn own_goal(&self) -> Vec2 {
        self.field.goal_center(-self.attack_sign)
    }

    /// Every robot on the field but `except`.
    pub fn others(&self, except: RobotId) -> impl Iterator<Item = &RobotEstimate> {
        self.ours
            .iter()
            .chain(self.opponents.iter())
            .filter(move |r| r.id != except)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rolling_ball() -> BallEstimate {
        BallEstimate {
            position: Vec2::new(0.0, 0.0),
            velocity: Vec2::new(600.0, 0.0),
            lambda: 0.98,
            time_step: 1.0 / 30.0,
            covariance: [[0.0; 5]; 5],
        }
    }

    #[test]
    fn time_to_travel_inverts_the_prediction() {
        let ball = rolling_ball();
        for seconds in [0.1, 0.5, 1.0, 2.0] {
            let distance = ball.predict(seconds).x;
            let t = ball
                .time_to_travel(distance)
                .expect("reached before it stops");
            assert!((t - seconds).abs() < 1e-9, "{t} vs {seconds}");
        }
        // It stops short of its stopping point's distance and never beyond.
        let stop = ball.stopping_point().x;
        assert!(ball.predict(100.0).x <= stop && ball.predict(100.0).x > stop - 1e-3);
        assert_eq!(ball.time_to_travel(stop + 1.0), None);
    }

    #[test]
    fn time_to_line_and_to_point_follow_the_path() {
        let ball = rolling_ball();
        let (t, at) = ball
            .time_to_line(Vec2::new(300.0, -100.0), Vec2::new(300.0, 100.0))
            .expect("the ball crosses x = 300");
        assert!((at - Vec2::new(300.0, 0.0)).norm() < 1e-9);
        assert!((ball.predict(t).x - 300.0).abs() < 1e-6);
        // Behind the ball, beside its path or past where it stops: never.
        assert!(ball
            .time_to_line(Vec2::new(-300.0, -100.0), Vec2::new(-300.0, 100.0))
            .is_none());
        assert!(ball
            .time_to_line(Vec2::new(300.0, 50.0), Vec2::new(300.0, 100.0))
            .is_none());
        assert!(ball.time_to_point(Vec2::new(300.0, 15.0), 20.0).is_some());
        assert!(ball.time_to_point(Vec2::new(300.0, 40.0), 20.0).is_none());
        assert!(ball.time_to_point(Vec2::new(5000.0, 0.0), 20.0).is_none());
    }

    #[test]
    fn lambda_for_deceleration_matches_one_step() {
        let dt = 1.0 / 30.0;
        let lambda = lambda_for_deceleration(700.0, 350.0, dt);
        assert!((700.0 * lambda - (700.0 - 350.0 * dt)).abs() < 1e-9);
        assert_eq!(lambda_for_deceleration(0.0, 350.0, dt), 1.0);
    }
}
