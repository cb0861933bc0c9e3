//! The goalkeeper's positioning (paper section 4.2, Figure 8): it stays parallel and close
//! to its goal line, level with the ball's lateral coordinate; when the ball's predicted
//! velocity and direction say it will reach the goal, it moves ahead of time to where the
//! ball will cross the line.

use field::{Field, Vec2};
use serde::{Deserialize, Serialize};
use tracking::BallEstimate;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GoalkeeperParams {
    /// How far in front of the goal line the keeper stands, mm.
    pub line_offset: f64,
    /// How far beyond each post the keeper may go, mm.
    pub beyond_post: f64,
    /// A ball predicted to cross the goal line within this long is a shot, s.
    pub shot_horizon: f64,
    /// Otherwise, 0 stands level with the ball (the paper), 1 on the line from the ball to
    /// the goal's centre (covering the angle of a far shot), and between, in between.
    pub angle_cover: f64,
    /// A keeper with a kicker goes out and clears a ball that is within this distance of
    /// its goal's centre and slower than `clear_below_speed`, rather than wait for it to
    /// be pushed in with the keeper, mm (0: never, as the paper's keeper had no kicker).
    pub clear_radius: f64,
    /// ... mm/s.
    pub clear_below_speed: f64,
}

impl Default for GoalkeeperParams {
    fn default() -> Self {
        GoalkeeperParams {
            line_offset: 70.0,
            beyond_post: 40.0,
            shot_horizon: 2.0,
            angle_cover: 0.0,
            clear_radius: 0.0,
            clear_below_speed: 1000.0,
        }
    }
}

/// True when the keeper of the goal at `own_sign` should go out and clear `ball`.
pub fn keeper_clears(
    ball: &BallEstimate,
    field: &Field,
    own_sign: f64,
    params: &GoalkeeperParams,
) -> bool {
    let goal = Vec2::new(own_sign * field.half_length(), 0.0);
    params.clear_radius > 0.0
        && (ball.position - goal).norm() < params.clear_radius
        && ball.velocity.norm() < params.clear_below_speed
}

/// Where the keeper of the goal at the end `own_sign` (+1 or -1 of x) should stand.
pub fn goalkeeper_target(
    ball: &BallEstimate,
    field: &Field,
    own_sign: f64,
    params: &GoalkeeperParams,
) -> Vec2 {
    let line_x = own_sign * field.half_length();
    let stand_x = line_x - own_sign * params.line_offset;
    let reach = field.goal_width / 2.0 + params.beyond_post;
    // A shot: the predicted path crosses the goal mouth soon; be there first.
    let mouth = (
        Vec2::new(line_x, -field.goal_width / 2.0),
        Vec2::new(line_x, field.goal_width / 2.0),
    );
    let heading_in = ball.velocity.x * own_sign > 0.0;
    if heading_in {
        if let Some((t, crossing)) = ball.time_to_line(mouth.0, mouth.1) {
            if t <= params.shot_horizon {
                // Where the path passes the keeper's own line, not the goal line.
                let at_stand = ball
                    .time_to_line(
                        Vec2::new(stand_x, -reach * 2.0),
                        Vec2::new(stand_x, reach * 2.0),
                    )
                    .map(|(_, p)| p.y)
                    .unwrap_or(crossing.y);
                return Vec2::new(stand_x, at_stand.clamp(-reach, reach));
            }
        }
    }
    // Otherwise level with the ball, or towards the line from the ball to the goal centre.
    let depth = ball.position.x - line_x;
    let on_line = if depth * own_sign < -1.0 {
        ball.position.y * (stand_x - line_x) / depth
    } else {
        ball.position.y
    };
    let y = ball.position.y + params.angle_cover * (on_line - ball.position.y);
    Vec2::new(stand_x, y.clamp(-reach, reach))
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn ball(position: Vec2, velocity: Vec2) -> BallEstimate {
        BallEstimate::known(position, velocity, 0.99, 1.0 / 30.0)
    }

    #[test]
    fn it_stays_level_with_the_ball_close_to_its_line() {
        let f = FieldProfile::Robocup97.profile().field;
        let p = GoalkeeperParams::default();
        let t = goalkeeper_target(&ball(Vec2::new(0.0, 120.0), Vec2::zeros()), &f, -1.0, &p);
        assert_eq!(t, Vec2::new(-f.half_length() + p.line_offset, 120.0));
        // Never beyond the posts (and a little).
        let t = goalkeeper_target(&ball(Vec2::new(0.0, 700.0), Vec2::zeros()), &f, -1.0, &p);
        assert_eq!(t.y, f.goal_width / 2.0 + p.beyond_post);
    }

    #[test]
    fn it_goes_ahead_of_time_to_where_a_shot_will_cross() {
        let f = FieldProfile::Robocup97.profile().field;
        let p = GoalkeeperParams::default();
        // A ball at (-400, 300) driven towards the far post at (-1370, -150).
        let from = Vec2::new(-400.0, 300.0);
        let towards = Vec2::new(-f.half_length(), -150.0);
        let v = (towards - from).normalize() * 1500.0;
        let t = goalkeeper_target(&ball(from, v), &f, -1.0, &p);
        // Not level with the ball (300) but where the path reaches the keeper's line.
        assert!(t.y < -100.0 && t.y > -160.0, "{t:?}");
        // A ball going away is no shot: level with it again (as far as the post allows).
        let t = goalkeeper_target(&ball(from, -v), &f, -1.0, &p);
        assert_eq!(t.y, f.goal_width / 2.0 + p.beyond_post);
    }

    #[test]
    fn covering_the_angle_it_stands_on_the_line_from_the_ball_to_the_goal_centre() {
        let f = FieldProfile::SslB.profile().field;
        let p = GoalkeeperParams {
            angle_cover: 1.0,
            ..GoalkeeperParams::default()
        };
        // A ball far out on the wing: nearly in the middle of the goal, not at the post.
        let far = ball(Vec2::new(0.0, -2800.0), Vec2::zeros());
        let t = goalkeeper_target(&far, &f, -1.0, &p);
        let expected = -2800.0 * p.line_offset / f.half_length();
        assert!((t.y - expected).abs() < 1e-6, "{t:?}");
        // Level with it (the paper) it would stand at the post.
        let level = goalkeeper_target(&far, &f, -1.0, &GoalkeeperParams::default());
        assert_eq!(level.y, -(f.goal_width / 2.0 + p.beyond_post));
        // Halfway between, for a ball in front of the goal.
        let half = GoalkeeperParams {
            angle_cover: 0.5,
            ..p
        };
        let near = ball(Vec2::new(0.0, -400.0), Vec2::zeros());
        let on_line = -400.0 * p.line_offset / f.half_length();
        let t = goalkeeper_target(&near, &f, -1.0, &half);
        assert!((t.y - (on_line - 400.0) / 2.0).abs() < 1e-6, "{t:?}");
    }

    #[test]
    fn with_a_clear_radius_it_goes_out_only_for_a_slow_ball_near_its_goal() {
        let f = FieldProfile::SslB.profile().field;
        let p = GoalkeeperParams {
            clear_radius: 800.0,
            ..GoalkeeperParams::default()
        };
        let near = ball(Vec2::new(-4000.0, 200.0), Vec2::new(300.0, 0.0));
        assert!(keeper_clears(&near, &f, -1.0, &p));
        // Off by default; not for a fast ball, one farther out, or at the other end.
        assert!(!keeper_clears(
            &near,
            &f,
            -1.0,
            &GoalkeeperParams::default()
        ));
        let fast = ball(near.position, Vec2::new(-2000.0, 0.0));
        assert!(!keeper_clears(&fast, &f, -1.0, &p));
        let far = ball(Vec2::new(-3500.0, 200.0), Vec2::zeros());
        assert!(!keeper_clears(&far, &f, -1.0, &p));
        assert!(!keeper_clears(&near, &f, 1.0, &p));
    }
}
