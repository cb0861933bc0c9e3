//! Conversions at the VSS boundary: FIRASim's frames as our detection frames (the paper's
//! vision output, Section 3, with robot numbers as FIRASim reports them), our world state
//! as FIRASim's frames, field profiles as its `Field` message and back, and wheel speeds
//! between our rim speeds (mm/s) and FIRASim's angular speeds (rad/s).

use crate::proto::fira_message::Frame;
use crate::{Ball, Field, Robot};
use field::{DetectionFrame, FieldProfile, RobotState, TeamColor, WorldState};

/// The penalty mark's distance from the goal line, mm (FIRASim sends 0.375 m).
pub const PENALTY_POINT: f64 = 375.0;

/// FIRASim's wheel radius, mm (its robots' 20 mm wheels), for profiles that do not say.
pub const WHEEL_RADIUS: f64 = 20.0;

/// The field of `profile` as FIRASim's `Field` (metres).
pub fn field_message(profile: &field::Profile) -> Field {
    let f = profile.field;
    Field {
        width: f.width / 1000.0,
        length: f.length / 1000.0,
        goal_width: f.goal_width / 1000.0,
        goal_depth: f.goal_depth / 1000.0,
        center_radius: f.center_circle_radius / 1000.0,
        penalty_width: f.goal_area_width / 1000.0,
        penalty_depth: f.goal_area_depth / 1000.0,
        penalty_point: PENALTY_POINT / 1000.0,
    }
}

/// The profile whose field is `field` (length, width and goal width within 5 mm).
pub fn profile_of(field: &Field) -> Option<FieldProfile> {
    let near = |a: f64, b_m: f64| (a - b_m * 1000.0).abs() <= 5.0;
    FieldProfile::ALL.into_iter().find(|p| {
        let f = p.profile().field;
        near(f.length, field.length)
            && near(f.width, field.width)
            && near(f.goal_width, field.goal_width)
    })
}

/// A FIRASim frame as our detection frame at `t` seconds (mm; robots with their numbers).
/// Values that are not finite are left out: a bad frame never reaches the tracker.
pub fn detection_frame(frame: &Frame, t: f64) -> DetectionFrame {
    let mut out = DetectionFrame {
        t,
        ..DetectionFrame::default()
    };
    if let Some(b) = frame.ball.filter(|b| b.x.is_finite() && b.y.is_finite()) {
        out.balls.push(field::BallDetection {
            x: b.x * 1000.0,
            y: b.y * 1000.0,
        });
    }
    for (team, robots) in [
        (TeamColor::Blue, &frame.robots_blue),
        (TeamColor::Yellow, &frame.robots_yellow),
    ] {
        for r in robots {
            if !(r.x.is_finite() && r.y.is_finite()) || r.robot_id > 255 {
                continue;
            }
            out.robots.push(field::RobotDetection {
                team,
                x: r.x * 1000.0,
                y: r.y * 1000.0,
                orientation_rad: r.orientation.is_finite().then_some(r.orientation),
                id: Some(r.robot_id as u8),
            });
        }
    }
    out
}

fn robot_message(r: &RobotState) -> Robot {
    Robot {
        robot_id: r.id.number as u32,
        x: r.pose.position.x / 1000.0,
        y: r.pose.position.y / 1000.0,
        orientation: r.pose.heading,
        vx: r.velocity.x / 1000.0,
        vy: r.velocity.y / 1000.0,
        vorientation: r.angular_velocity,
    }
}

/// Our world state as FIRASim's frame (metres, radians; the ball on the floor).
pub fn frame_message(state: &WorldState, ball_radius: f64) -> Frame {
    let team = |color: TeamColor| -> Vec<Robot> {
        state
            .robots
            .iter()
            .filter(|r| r.id.team == color)
            .map(robot_message)
            .collect()
    };
    Frame {
        ball: Some(Ball {
            x: state.ball.position.x / 1000.0,
            y: state.ball.position.y / 1000.0,
            z: ball_radius / 1000.0,
            vx: state.ball.velocity.x / 1000.0,
            vy: state.ball.velocity.y / 1000.0,
            vz: 0.0,
        }),
        robots_yellow: team(TeamColor::Yellow),
        robots_blue: team(TeamColor::Blue),
    }
}

/// FIRASim's wheel speed (rad/s) as a rim speed (mm/s).
pub fn rim_speed(rad_per_s: f64, wheel_radius: f64) -> f64 {
    rad_per_s * wheel_radius
}

/// A rim speed (mm/s) as FIRASim's wheel speed (rad/s).
pub fn wheel_speed(mm_per_s: f64, wheel_radius: f64) -> f64 {
    mm_per_s / wheel_radius
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_profile_is_found_from_its_own_field_message() {
        for p in FieldProfile::ALL {
            assert_eq!(profile_of(&field_message(&p.profile())), Some(p));
        }
        let nowhere = Field {
            length: 3.3,
            width: 0.1,
            ..Field::default()
        };
        assert_eq!(profile_of(&nowhere), None);
    }

    #[test]
    fn a_frame_becomes_detections_in_mm_with_numbers_and_bad_values_are_dropped() {
        let frame = Frame {
            ball: Some(Ball {
                x: 0.1,
                y: -0.2,
                ..Ball::default()
            }),
            robots_yellow: vec![Robot {
                robot_id: 2,
                x: 0.5,
                orientation: 1.0,
                ..Robot::default()
            }],
            robots_blue: vec![Robot {
                robot_id: 1,
                x: f64::NAN,
                ..Robot::default()
            }],
        };
        let d = detection_frame(&frame, 1.5);
        assert_eq!(d.balls.len(), 1);
        assert!((d.balls[0].y + 200.0).abs() < 1e-9);
        assert_eq!(d.robots.len(), 1);
        assert_eq!(
            (d.robots[0].team, d.robots[0].id),
            (TeamColor::Yellow, Some(2))
        );
        assert!((d.robots[0].x - 500.0).abs() < 1e-9);
    }

    #[test]
    fn wheel_speeds_round_trip() {
        assert!((rim_speed(wheel_speed(300.0, 20.0), 20.0) - 300.0).abs() < 1e-12);
        assert_eq!(rim_speed(10.0, 20.0), 200.0);
    }
}
