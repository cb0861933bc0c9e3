//! What the environments share: driving a robot to a point within its limits, the ball
//! as the skills want it, and rSoccer-style normalised observations.

use field::{Pose, Profile, RobotCommand, RobotFrame, RobotState, TeamColor, Vec2, WorldState};
use skills::{go_to_point, within_limits, BallAction, Bodies, ControlGains};
use tracking::{BallEstimate, WorldModel};

/// Observations are clipped to +-this, as rSoccer's are.
pub const NORM_BOUND: f32 = 1.2;

/// The ball as a team with perfect perception estimates it.
pub fn ball_estimate(state: &WorldState, profile: &Profile) -> BallEstimate {
    let empty = WorldState {
        t: state.t,
        ball: state.ball,
        robots: Vec::new(),
    };
    WorldModel::from_truth(&empty, profile, TeamColor::Blue, 1.0)
        .ball
        .unwrap_or(BallEstimate {
            position: state.ball.position,
            velocity: state.ball.velocity,
            lambda: 1.0,
            time_step: profile.frame_period(),
            covariance: [[0.0; 5]; 5],
        })
}

pub fn bodies(profile: &Profile, frame: RobotFrame) -> Bodies {
    Bodies {
        robot_half_length: frame.length() / 2.0,
        robot_radius: frame.bounding_radius(),
        ball_radius: profile.ball.radius(),
    }
}

/// Go-to-point within the wheels' limits, at most `speed` mm/s.
pub fn drive_to(pose: &Pose, target: Vec2, speed: f64, profile: &Profile) -> RobotCommand {
    let gains = ControlGains {
        alpha: speed.min(ControlGains::default().alpha),
        ..ControlGains::default()
    };
    within_limits(
        go_to_point(pose, target, &gains).unwrap_or(RobotCommand::STOP),
        &profile.robot,
    )
}

/// A ball-handling action as a command.
pub fn act(pose: &Pose, action: BallAction, profile: &Profile) -> RobotCommand {
    match action {
        BallAction::GoTo(p) | BallAction::Through(p) => drive_to(pose, p, f64::INFINITY, profile),
        BallAction::GoToAt(p, speed) => drive_to(pose, p, speed, profile),
    }
}

/// Wheel speeds from an action in [-1, 1] each (clipped), as a fraction of top speed.
pub fn wheels(left: f64, right: f64, profile: &Profile) -> RobotCommand {
    let top = profile.robot.top_speed;
    RobotCommand::Wheels {
        left: left.clamp(-1.0, 1.0) * top,
        right: right.clamp(-1.0, 1.0) * top,
    }
}

/// Normalises positions by the field's half sizes and speeds by the robot's top speeds,
/// seen from a team that attacks +x (`sign` -1 turns the field round).
pub struct Normaliser {
    half_length: f64,
    half_width: f64,
    top_speed: f64,
    top_omega: f64,
    ball_speed: f64,
    sign: f64,
}

impl Normaliser {
    pub fn new(profile: &Profile, sign: f64) -> Normaliser {
        Normaliser {
            half_length: profile.field.half_length(),
            half_width: profile.field.half_width(),
            top_speed: profile.robot.top_speed,
            top_omega: profile.robot.top_angular_speed(),
            // A knocked ball leaves at about twice the robot's speed.
            ball_speed: 2.0 * profile.robot.top_speed,
            sign,
        }
    }

    fn clip(v: f64) -> f32 {
        (v as f32).clamp(-NORM_BOUND, NORM_BOUND)
    }

    /// x, y, vx, vy of the ball: 4 numbers.
    pub fn ball(&self, state: &WorldState, out: &mut Vec<f32>) {
        let b = &state.ball;
        let s = self.sign;
        out.extend([
            Self::clip(s * b.position.x / self.half_length),
            Self::clip(s * b.position.y / self.half_width),
            Self::clip(s * b.velocity.x / self.ball_speed),
            Self::clip(s * b.velocity.y / self.ball_speed),
        ]);
    }

    /// x, y, sin and cos of the heading, vx, vy, angular velocity: 7 numbers.
    pub fn robot(&self, r: &RobotState, out: &mut Vec<f32>) {
        let s = self.sign;
        let heading = if s < 0.0 {
            field::normalize_angle(r.pose.heading + std::f64::consts::PI)
        } else {
            r.pose.heading
        };
        out.extend([
            Self::clip(s * r.pose.position.x / self.half_length),
            Self::clip(s * r.pose.position.y / self.half_width),
            heading.sin() as f32,
            heading.cos() as f32,
            Self::clip(s * r.velocity.x / self.top_speed),
            Self::clip(s * r.velocity.y / self.top_speed),
            Self::clip(r.angular_velocity / self.top_omega),
        ]);
    }

    /// A point given in [-1, 1] from this side's view, in field mm.
    pub fn point(&self, x: f64, y: f64) -> Vec2 {
        Vec2::new(
            self.sign * x.clamp(-1.0, 1.0) * self.half_length,
            self.sign * y.clamp(-1.0, 1.0) * self.half_width,
        )
    }
}
