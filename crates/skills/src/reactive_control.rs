//! Reactive non-holonomic control (paper section 4.1, "Non-holonomic path generation").
//!
//! The paper gives, for the target at angle `theta` relative to the heading,
//! `(v, theta_dot) = (alpha sin theta, beta cos theta)` when `|theta| < pi/4` or
//! `|theta| > 3pi/4`, and `(0, sgn(theta) beta_0)` otherwise. Read literally, a target
//! straight ahead (`theta = 0`) would give no forward speed and full rotation, which
//! cannot be what the text describes ("the control rules allow for both forward and
//! backward movements, whichever one is most efficient"). The law the text describes is:
//!
//! - speed following `cos theta`: `v = alpha cos theta`, positive (forwards) for a target
//!   ahead, negative (backwards) for a target behind: heading independence;
//! - a turn that brings the nearer *end* onto the target: the angle of the target from
//!   the nearer end is `theta` when driving forwards and `theta - pi` (normalised) when
//!   driving backwards, and `sin(theta - pi) = -sin theta`, so
//!   `theta_dot = beta sin theta sgn(cos theta)`. Near the target direction this is a
//!   proportional turn towards it for either end, so both directions are stable.
//!
//! In the dead zone (`pi/4 <= |theta| <= 3pi/4`) the robot turns in place, towards the
//! nearer end. Go-to-point adds a slow-down near the target and an arrival tolerance.
//! The dead zone's edge is a parameter ([`ControlParams::dead_zone`], the paper's pi/4 by
//! default): a robot that regains speed slowly (FIRASim's) loses less by turning on an
//! arc than by stopping to turn.

use field::{normalize_angle, Pose, RobotCommand, RobotModel, Vec2};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_4, PI};

/// Gains of the reactive controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlGains {
    /// Base translational velocity `alpha`, mm/s.
    pub alpha: f64,
    /// Base rotational velocity `beta`, rad/s.
    pub beta: f64,
    /// In-place rotational velocity `beta_0`, rad/s.
    pub beta0: f64,
    /// Distance from the target below which the robot slows down, mm.
    pub slow_radius: f64,
    /// Distance from the target at which it has arrived, mm.
    pub arrival_tolerance: f64,
    /// Targets further off either end than this turn the robot in place, rad (the
    /// paper's pi/4; at most pi/2).
    pub dead_zone: f64,
    /// How an omnidirectional robot slows down within `slow_radius` ([`crate::omni`]):
    /// false, in proportion to the distance left (the go-to-point slow-down); true, as
    /// the square root of it, the speed from which a constant deceleration stops it
    /// there, so that it covers the last few hundred millimetres several times faster.
    pub braking: bool,
}

impl Default for ControlGains {
    fn default() -> Self {
        ControlGains {
            alpha: 900.0,
            beta: 8.0,
            beta0: 6.0,
            slow_radius: 200.0,
            arrival_tolerance: 10.0,
            dead_zone: FRAC_PI_4,
            braking: false,
        }
    }
}

impl ControlGains {
    /// The defaults for `model`: its cruise speed as the base speed, and a slow-down
    /// radius that leaves room to stop from it (with a margin of a fifth), never under
    /// the default's 200 mm.
    pub fn for_robot(model: &RobotModel) -> ControlGains {
        let defaults = ControlGains::default();
        let stopping = model.cruise_speed.powi(2) / (2.0 * model.wheel_acceleration);
        ControlGains {
            alpha: model.cruise_speed,
            slow_radius: defaults.slow_radius.max(1.2 * stopping),
            ..defaults
        }
    }
}

/// The controller's choices that do not follow from the robot (the locker-room
/// agreement's `[control]` table): every key optional, these are the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControlParams {
    /// [`ControlGains::dead_zone`], rad.
    pub dead_zone: f64,
    /// [`ControlGains::braking`] for omnidirectional robots (beyond the paper, whose
    /// robots were differential drives: no effect on them).
    pub omni_braking: bool,
}

impl Default for ControlParams {
    fn default() -> Self {
        ControlParams {
            dead_zone: FRAC_PI_4,
            omni_braking: true,
        }
    }
}

impl ControlParams {
    /// The gains for `model` ([`ControlGains::for_robot`]) with these choices.
    pub fn gains_for(&self, model: &RobotModel) -> ControlGains {
        ControlGains {
            dead_zone: self.dead_zone.clamp(0.0, PI / 2.0),
            braking: self.omni_braking,
            ..ControlGains::for_robot(model)
        }
    }
}

/// The paper's control law for a target at angle `theta` from the heading:
/// (translational, rotational) velocity.
pub fn reactive_velocity(theta: f64, gains: &ControlGains) -> (f64, f64) {
    let theta = normalize_angle(theta);
    if theta.abs() < gains.dead_zone || theta.abs() > PI - gains.dead_zone {
        let c = theta.cos();
        (gains.alpha * c, gains.beta * theta.sin() * c.signum())
    } else {
        // Turn in place towards whichever end is nearer: the front for |theta| < pi/2.
        let towards_front = theta.abs() < PI / 2.0;
        let sign = if towards_front {
            theta.signum()
        } else {
            -theta.signum()
        };
        (0.0, sign * gains.beta0)
    }
}

/// A request a skill cannot act on.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SkillError {
    #[error("the target is not a finite point")]
    NotFinite,
}

/// Drives from `pose` to `target`, slowing down within the slow radius and stopping
/// within the arrival tolerance. A target that is not a finite point is refused, so that
/// it never reaches the wheels.
pub fn go_to_point(
    pose: &Pose,
    target: Vec2,
    gains: &ControlGains,
) -> Result<RobotCommand, SkillError> {
    if !(target.x.is_finite() && target.y.is_finite()) {
        return Err(SkillError::NotFinite);
    }
    let to_target = target - pose.position;
    let distance = to_target.norm();
    if !distance.is_finite() || distance <= gains.arrival_tolerance {
        return Ok(RobotCommand::STOP);
    }
    let theta = normalize_angle(to_target.y.atan2(to_target.x) - pose.heading);
    let (v, omega) = reactive_velocity(theta, gains);
    let scale = (distance / gains.slow_radius).min(1.0);
    Ok(RobotCommand::Velocity {
        v: v * scale.max(0.15),
        omega,
    })
}

/// Go-to-point with a final heading: drives to `target`, then turns in place until the
/// robot faces `heading` (within `tolerance` rad).
pub fn go_to_pose(
    pose: &Pose,
    target: Vec2,
    heading: f64,
    tolerance: f64,
    gains: &ControlGains,
) -> Result<RobotCommand, SkillError> {
    if !heading.is_finite() {
        return Err(SkillError::NotFinite);
    }
    let drive = go_to_point(pose, target, gains)?;
    if drive != RobotCommand::STOP {
        return Ok(drive);
    }
    let error = normalize_angle(heading - pose.heading);
    if error.abs() <= tolerance {
        return Ok(RobotCommand::STOP);
    }
    // Proportional near the end so as not to overshoot, in-place speed elsewhere.
    let omega = (gains.beta * error).clamp(-gains.beta0, gains.beta0);
    Ok(RobotCommand::Velocity { v: 0.0, omega })
}

/// `command` brought within `model`'s limits: both wheels scaled down together (so the
/// path's curvature is kept) until neither exceeds the top speed. An omni robot keeps a
/// [`RobotCommand::Local`], scaled as a whole until its speed in any direction plus its
/// turn at the rim is within the top speed; a differential drive gets its wheels.
pub fn within_limits(command: RobotCommand, model: &RobotModel) -> RobotCommand {
    if !command.is_finite() {
        return RobotCommand::STOP;
    }
    if let (
        RobotCommand::Local {
            forward,
            left,
            omega,
        },
        true,
    ) = (command, model.omni)
    {
        let fastest = forward.hypot(left) + omega.abs() * model.wheel_base / 2.0;
        let k = if fastest > model.top_speed {
            model.top_speed / fastest
        } else {
            1.0
        };
        return RobotCommand::Local {
            forward: forward * k,
            left: left * k,
            omega: omega * k,
        };
    }
    let (left, right) = command.wheel_speeds(model.wheel_base);
    let fastest = left.abs().max(right.abs());
    if fastest <= model.top_speed {
        return RobotCommand::Wheels { left, right };
    }
    let k = model.top_speed / fastest;
    RobotCommand::Wheels {
        left: left * k,
        right: right * k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gains_for_a_robot_drive_at_its_cruise_speed_and_leave_room_to_stop() {
        let cmunited = field::FieldProfile::Robocup97.profile().robot;
        assert_eq!(ControlGains::for_robot(&cmunited), ControlGains::default());
        let ssl = field::FieldProfile::SslB.profile().robot;
        let g = ControlGains::for_robot(&ssl);
        assert_eq!(g.alpha, ssl.cruise_speed);
        assert!(g.slow_radius >= ssl.cruise_speed.powi(2) / (2.0 * ssl.wheel_acceleration));
    }

    #[test]
    fn a_target_ahead_gives_full_forward_speed() {
        let g = ControlGains::default();
        let (v, w) = reactive_velocity(0.0, &g);
        assert_eq!(v, g.alpha);
        assert_eq!(w, 0.0);
    }

    #[test]
    fn a_target_behind_drives_backwards_turning_the_rear_onto_it() {
        let g = ControlGains::default();
        // Target behind and slightly to the left (counter-clockwise of the rear's
        // direction would be theta > pi, i.e. theta = -(pi - 0.1)).
        let (v, w) = reactive_velocity(PI - 0.1, &g);
        assert!(v < -0.99 * g.alpha);
        // The rear points at pi; the target at pi - 0.1 is clockwise of it.
        assert!(w < 0.0);
        let (v, w) = reactive_velocity(-(PI - 0.1), &g);
        assert!(v < 0.0 && w > 0.0);
    }

    #[test]
    fn a_wider_dead_zone_edge_turns_on_an_arc_where_the_paper_turns_in_place() {
        let model = field::FieldProfile::Vss3v3.profile().robot;
        let paper = ControlParams::default().gains_for(&model);
        let arcs = ControlParams {
            dead_zone: 1.1,
            ..ControlParams::default()
        }
        .gains_for(&model);
        // 60 degrees off the front: in the paper's dead zone, not in the narrower one.
        let theta = 60f64.to_radians();
        let (v, omega) = reactive_velocity(theta, &paper);
        assert_eq!(v, 0.0);
        assert_eq!(omega, paper.beta0);
        let (v, omega) = reactive_velocity(theta, &arcs);
        assert!((v - arcs.alpha * theta.cos()).abs() < 1e-9, "{v}");
        assert!(omega > 0.0);
        // The same for the rear end, driving backwards.
        let (v, _) = reactive_velocity(PI - theta, &arcs);
        assert!(v < 0.0);
        // The edge never passes pi/2, where both ends are as far.
        assert_eq!(
            ControlParams {
                dead_zone: 3.0,
                ..ControlParams::default()
            }
            .gains_for(&model)
            .dead_zone,
            PI / 2.0
        );
    }

    #[test]
    fn a_target_that_is_not_a_point_is_refused() {
        let g = ControlGains::default();
        let pose = Pose::new(0.0, 0.0, 0.0);
        for bad in [Vec2::new(f64::NAN, 0.0), Vec2::new(0.0, f64::INFINITY)] {
            assert_eq!(go_to_point(&pose, bad, &g), Err(SkillError::NotFinite));
        }
        assert!(go_to_point(&pose, Vec2::new(500.0, 0.0), &g).is_ok());
    }

    #[test]
    fn commands_are_brought_within_the_wheels_limits() {
        let model = field::FieldProfile::Robocup97.profile().robot;
        let c = within_limits(
            RobotCommand::Velocity {
                v: 900.0,
                omega: 8.0,
            },
            &model,
        );
        let (l, r) = c.wheel_speeds(model.wheel_base);
        assert!(l.abs() <= model.top_speed + 1e-9 && r.abs() <= model.top_speed + 1e-9);
        // The curvature is kept.
        assert!(((r - l) / model.wheel_base / ((l + r) / 2.0) - 8.0 / 900.0).abs() < 1e-9);
        assert_eq!(
            within_limits(
                RobotCommand::Velocity {
                    v: f64::NAN,
                    omega: 0.0
                },
                &model
            ),
            RobotCommand::STOP
        );
    }

    #[test]
    fn an_omni_robot_keeps_its_sideways_speed_within_the_top_speed_and_a_wheel_pair_drops_it() {
        let ssl = field::FieldProfile::SslB.profile().robot;
        let fast = RobotCommand::Local {
            forward: 3000.0,
            left: 4000.0,
            omega: 2.0,
        };
        let (f, l, w) = within_limits(fast, &ssl).local_velocity(ssl.wheel_base);
        // The direction and the turn's share are kept.
        assert!((l / f - 4.0 / 3.0).abs() < 1e-9 && w > 0.0);
        assert!((f.hypot(l) + w * ssl.wheel_base / 2.0 - ssl.top_speed).abs() < 1e-6);
        let slow = RobotCommand::Local {
            forward: 100.0,
            left: -200.0,
            omega: 0.5,
        };
        assert_eq!(within_limits(slow, &ssl), slow);
        let paper = field::FieldProfile::Robocup97.profile().robot;
        assert!(matches!(
            within_limits(slow, &paper),
            RobotCommand::Wheels { .. }
        ));
    }

    #[test]
    fn at_the_target_it_turns_to_the_final_heading() {
        let g = ControlGains::default();
        let pose = Pose::new(100.0, 0.0, 0.0);
        let here = Vec2::new(100.0, 0.0);
        match go_to_pose(&pose, here, 1.0, 0.05, &g).unwrap() {
            RobotCommand::Velocity { v, omega } => assert!(v == 0.0 && omega > 0.0),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            go_to_pose(&pose, here, 0.01, 0.05, &g).unwrap(),
            RobotCommand::STOP
        );
        assert!(go_to_pose(&pose, here, f64::NAN, 0.05, &g).is_err());
    }

    #[test]
    fn a_target_to_the_side_turns_in_place() {
        let g = ControlGains::default();
        assert_eq!(reactive_velocity(PI / 2.0 - 0.1, &g), (0.0, g.beta0));
        assert_eq!(reactive_velocity(-(PI / 2.0 - 0.1), &g), (0.0, -g.beta0));
        // Past the side, the rear is nearer: turn the rear towards the target.
        assert_eq!(reactive_velocity(PI / 2.0 + 0.1, &g), (0.0, -g.beta0));
    }
}
