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
}

impl Default for GoalkeeperParams {
    fn default() -> Self {
        GoalkeeperParams {
            line_offset: 70.0,
            beyond_post: 40.0,
            shot_horizon: 2.0,
        }
    }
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
    // Otherwise level with the ball.
    Vec2::new(stand_x, ball.position.y.clamp(-reach, reach))
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn ball(position: Vec2, velocity: Vec2) -> BallEstimate {
        BallEstimate {
            position,
            velocity,
            lambda: 0.99,
            time_step: 1.0 / 30.0,
            covariance: [[0.0; 5]; 5],
        }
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
}
