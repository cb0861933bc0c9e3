//! Go-to-point for an omnidirectional robot (not in the paper, whose robots were
//! differential drives): an SSL robot's omni wheels move it straight at its target
//! while it turns to the heading it wants there, so it never drives an arc or stops to
//! turn, and can face the ball or its aim all the way in.
//!
//! Its speed follows the reactive controller's slow-down ([`ControlGains`]: `alpha`, the
//! slow radius and the arrival tolerance), in proportion to the distance left or, with
//! `braking`, as its square root (a constant deceleration to a stop at the target), and
//! its turn is the go-to-pose turn (`beta` times the heading error, at most `beta_0`).

use crate::reactive_control::{ControlGains, SkillError};
use field::{normalize_angle, Pose, RobotCommand, Vec2};

/// Heading error within which an omni robot that has arrived stops turning, rad.
pub const FACING_TOLERANCE: f64 = 0.05;

/// Drives from `pose` straight to `target` while turning to `heading`: a
/// [`RobotCommand::Local`], or STOP once it is there and facing `heading`. A target or
/// heading that is not finite is refused.
pub fn omni_go_to(
    pose: &Pose,
    target: Vec2,
    heading: f64,
    gains: &ControlGains,
) -> Result<RobotCommand, SkillError> {
    if !(target.x.is_finite() && target.y.is_finite() && heading.is_finite()) {
        return Err(SkillError::NotFinite);
    }
    let to_target = target - pose.position;
    let distance = to_target.norm();
    let error = normalize_angle(heading - pose.heading);
    let arrived = !distance.is_finite() || distance <= gains.arrival_tolerance;
    if arrived && error.abs() <= FACING_TOLERANCE {
        return Ok(RobotCommand::STOP);
    }
    let omega = (gains.beta * error).clamp(-gains.beta0, gains.beta0);
    if arrived {
        return Ok(RobotCommand::Local {
            forward: 0.0,
            left: 0.0,
            omega,
        });
    }
    // The go-to-point slow-down, never below the crawl that still arrives.
    let ratio = (distance / gains.slow_radius).clamp(0.0, 1.0);
    let ratio = if gains.braking { ratio.sqrt() } else { ratio };
    let speed = gains.alpha * ratio.max(0.15);
    let v = to_target * (speed / distance);
    let (s, c) = pose.heading.sin_cos();
    Ok(RobotCommand::Local {
        forward: v.x * c + v.y * s,
        left: -v.x * s + v.y * c,
        omega,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> ControlGains {
        ControlGains {
            alpha: 2000.0,
            slow_radius: 800.0,
            ..ControlGains::default()
        }
    }

    fn parts(c: RobotCommand) -> (f64, f64, f64) {
        c.local_velocity(160.0)
    }

    #[test]
    fn braking_covers_the_last_stretch_faster_and_still_stops_at_the_target() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let braking = ControlGains {
            braking: true,
            ..gains()
        };
        let speed = |d: f64, g: &ControlGains| {
            let c = omni_go_to(&pose, Vec2::new(d, 0.0), 0.0, g).unwrap();
            parts(c).0
        };
        // 200 mm short of the target, a quarter of the slow radius: half the base speed
        // (the square root), where the proportional slow-down gives a quarter.
        assert!((speed(200.0, &braking) - 1000.0).abs() < 1e-6);
        assert!((speed(200.0, &gains()) - 500.0).abs() < 1e-6);
        // Beyond the slow radius both drive at the base speed; at the target both stop.
        assert!((speed(1600.0, &braking) - 2000.0).abs() < 1e-6);
        let at = omni_go_to(&pose, Vec2::new(5.0, 0.0), 0.0, &braking).unwrap();
        assert_eq!(at, RobotCommand::STOP);
    }

    #[test]
    fn a_target_to_the_left_is_reached_sideways_without_turning() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let c = omni_go_to(&pose, Vec2::new(0.0, 2000.0), 0.0, &gains()).unwrap();
        let (f, l, w) = parts(c);
        assert!(
            f.abs() < 1e-9 && (l - 2000.0).abs() < 1e-9 && w == 0.0,
            "{c:?}"
        );
    }

    #[test]
    fn the_velocity_points_at_the_target_whatever_the_heading() {
        let target = Vec2::new(1000.0, -1000.0);
        for heading in [0.0, 1.0, -2.5, 3.1] {
            let pose = Pose::new(0.0, 0.0, heading);
            let (f, l, _) = parts(omni_go_to(&pose, target, 0.0, &gains()).unwrap());
            // Back into the field frame.
            let (s, c) = heading.sin_cos();
            let world = Vec2::new(f * c - l * s, f * s + l * c);
            assert!((world.normalize() - target.normalize()).norm() < 1e-9);
            assert!((world.norm() - 2000.0).abs() < 1e-6, "{world:?}");
        }
    }

    #[test]
    fn it_turns_towards_its_heading_while_driving_and_slows_near_the_target() {
        let pose = Pose::new(0.0, 0.0, 0.0);
        let g = gains();
        let (_, _, w) = parts(omni_go_to(&pose, Vec2::new(3000.0, 0.0), 1.0, &g).unwrap());
        assert_eq!(w, g.beta0.min(g.beta * 1.0));
        let (_, _, w) = parts(omni_go_to(&pose, Vec2::new(3000.0, 0.0), -0.2, &g).unwrap());
        assert!((w + g.beta * 0.2).abs() < 1e-9);
        let (f, _, _) = parts(omni_go_to(&pose, Vec2::new(400.0, 0.0), 0.0, &g).unwrap());
        assert!((f - 1000.0).abs() < 1e-9, "{f}");
    }

    #[test]
    fn it_stops_once_there_and_facing_and_refuses_what_is_not_finite() {
        let g = gains();
        let pose = Pose::new(100.0, 100.0, 0.5);
        let here = Vec2::new(103.0, 100.0);
        assert_eq!(omni_go_to(&pose, here, 0.5, &g), Ok(RobotCommand::STOP));
        let (f, l, w) = parts(omni_go_to(&pose, here, 1.5, &g).unwrap());
        assert!(f == 0.0 && l == 0.0 && w > 0.0);
        let nan = Vec2::new(f64::NAN, 0.0);
        assert_eq!(omni_go_to(&pose, nan, 0.0, &g), Err(SkillError::NotFinite));
        assert_eq!(
            omni_go_to(&pose, here, f64::INFINITY, &g),
            Err(SkillError::NotFinite)
        );
    }
}
