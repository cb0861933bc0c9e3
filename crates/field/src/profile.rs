//! Field profiles: every number that describes the world a match is played in.
//!
//! A [`Profile`] bundles the field geometry, the robot model, the markers the camera sees
//! and the match rules. Code reads these values from a profile, never from literals; the
//! numbers are those of `shared/spec/world.md` (the RoboCup-97 table and the CMUnited-97
//! robots, plus today's SSL divisions B and A) and of IEEE Very Small Size Soccer
//! (`shared/vss-protocol/README.md`: the fields FIRASim plays on, its 75 mm robots and
//! its golf ball).

use crate::camera::Calibration;
use crate::geometry::{Pose, Vec2};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The named profiles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FieldProfile {
    /// The RoboCup-97 small-size field: a table-tennis table with walls (the default).
    #[serde(rename = "robocup97")]
    Robocup97,
    /// SSL division B: 9 x 6 m, no walls on the field line.
    #[serde(rename = "ssl-b")]
    SslB,
    /// SSL division A: 12 x 9 m, no walls on the field line.
    #[serde(rename = "ssl-a")]
    SslA,
    /// VSS 3 a side (FIRASim's "Division B"): 1500 x 1300 mm, walled, 75 mm robots.
    #[serde(rename = "vss-3v3")]
    Vss3v3,
    /// VSS 5 a side (FIRASim's "Division A"): 2200 x 1800 mm, walled, 75 mm robots.
    #[serde(rename = "vss-5v5")]
    Vss5v5,
}

/// A profile name that is none of [`FieldProfile::NAMES`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown field profile '{0}' (valid: robocup97, ssl-b, ssl-a, vss-3v3, vss-5v5)")]
pub struct UnknownProfile(pub String);

impl FieldProfile {
    pub const ALL: [FieldProfile; 5] = [
        FieldProfile::Robocup97,
        FieldProfile::SslB,
        FieldProfile::SslA,
        FieldProfile::Vss3v3,
        FieldProfile::Vss5v5,
    ];
    pub const NAMES: [&'static str; 5] = ["robocup97", "ssl-b", "ssl-a", "vss-3v3", "vss-5v5"];

    pub fn name(self) -> &'static str {
        match self {
            FieldProfile::Robocup97 => "robocup97",
            FieldProfile::SslB => "ssl-b",
            FieldProfile::SslA => "ssl-a",
            FieldProfile::Vss3v3 => "vss-3v3",
            FieldProfile::Vss5v5 => "vss-5v5",
        }
    }

    /// The full set of values for this profile.
    pub fn profile(self) -> Profile {
        Profile::of(self)
    }
}

impl FromStr for FieldProfile {
    type Err = UnknownProfile;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        FieldProfile::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| UnknownProfile(s.to_string()))
    }
}

impl fmt::Display for FieldProfile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What stops the ball at the edge of the playing area.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Boundary {
    /// Walls on the field line all round (RoboCup-97), with triangular corner pieces whose
    /// two legs are `corner` mm long: the ball can leave only into a goal.
    Walls { corner: f64 },
    /// No wall on the field line; a boundary wall `margin` mm outside it (SSL run-off).
    /// A ball over the field line is out of play, a referee matter.
    RunOff { margin: f64 },
}

/// The playing surface, in millimetres, centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Along x, goal line to goal line.
    pub length: f64,
    /// Along y, side line to side line.
    pub width: f64,
    /// Between the posts.
    pub goal_width: f64,
    /// From the goal line to the back of the goal.
    pub goal_depth: f64,
    pub boundary: Boundary,
    pub center_circle_radius: f64,
    pub line_width: f64,
    /// The goal (defense) area in front of each goal: depth along x, width along y.
    pub goal_area_depth: f64,
    pub goal_area_width: f64,
}

impl Field {
    pub fn half_length(&self) -> f64 {
        self.length / 2.0
    }

    pub fn half_width(&self) -> f64 {
        self.width / 2.0
    }

    /// Centre of the goal line at the end `sign` (+1 or -1) of the x axis.
    pub fn goal_center(&self, sign: f64) -> Vec2 {
        Vec2::new(sign * self.half_length(), 0.0)
    }

    /// True when `p` lies on the field (inside the field lines).
    pub fn contains(&self, p: Vec2) -> bool {
        p.x.abs() <= self.half_length() && p.y.abs() <= self.half_width()
    }

    /// Half extents of the area the simulated walls enclose (excluding the goals).
    pub fn enclosure_half_extents(&self) -> Vec2 {
        match self.boundary {
            Boundary::Walls { .. } => Vec2::new(self.half_length(), self.half_width()),
            Boundary::RunOff { margin } => {
                Vec2::new(self.half_length() + margin, self.half_width() + margin)
            }
        }
    }
}

/// The physical body a robot is built on (paper section 2: three frame sizes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotFrame {
    /// 120 x 120 mm.
    Base,
    /// 180 mm long (along the heading) x 100 mm wide: the goalkeeper's frame.
    Elongated,
    /// 120 mm long x 150 mm wide.
    Wide,
    /// 75 x 75 mm: the VSS robot (at most a 75 mm cube), goalkeeper included.
    Cube,
    /// The SSL robot: a cylinder 180 mm across (grSim's, the ER-Force simulator's and the
    /// rules' largest), goalkeeper included. Brains that drive through the ball reach it
    /// at its rim, 90 mm from the centre; obstacles keep 90 mm, not a square's corners.
    Round,
}

impl RobotFrame {
    /// Extent along the heading, mm.
    pub fn length(self) -> f64 {
        match self {
            RobotFrame::Base => 120.0,
            RobotFrame::Elongated => 180.0,
            RobotFrame::Wide => 120.0,
            RobotFrame::Cube => 75.0,
            RobotFrame::Round => 180.0,
        }
    }

    /// Extent across the heading, mm.
    pub fn width(self) -> f64 {
        match self {
            RobotFrame::Base => 120.0,
            RobotFrame::Elongated => 100.0,
            RobotFrame::Wide => 150.0,
            RobotFrame::Cube => 75.0,
            RobotFrame::Round => 180.0,
        }
    }

    /// Radius of the circle that encloses the frame.
    pub fn bounding_radius(self) -> f64 {
        match self {
            RobotFrame::Round => self.length() / 2.0,
            _ => (self.length().powi(2) + self.width().powi(2)).sqrt() / 2.0,
        }
    }

    /// True for a round body (the sim makes it a cylinder, not a box).
    pub fn is_round(self) -> bool {
        self == RobotFrame::Round
    }
}

/// Which frames the robots of a profile are built on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Frames {
    /// Every field player's frame.
    pub player: RobotFrame,
    /// The goalkeeper's (robot 0 of a team that plays one).
    pub goalkeeper: RobotFrame,
}

/// A differential-drive robot: the CMUnited-97 one, the SSL one (driven as a
/// differential-drive robot), or the VSS one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RobotModel {
    /// Distance between the two wheels, mm.
    pub wheel_base: f64,
    /// Wheel radius, mm, where the robot is known to that detail (the VSS robot: wheel
    /// speeds on its wire are in rad/s); `None` for the CMUnited-97 robots.
    pub wheel_radius: Option<f64>,
    /// Top wheel speed, mm/s (for the CMUnited-97 robot, from the paper's 30 mm-per-frame
    /// association bound).
    pub top_speed: f64,
    /// Bound on each wheel speed controller's acceleration, mm/s^2 ...
    pub wheel_acceleration: f64,
    /// ... and on its deceleration towards a slower speed of the same sense, mm/s^2
    /// (`None`: the same; FIRASim's VSS robot brakes about five times harder than it
    /// speeds up).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_braking: Option<f64>,
    /// The speed the skills drive at on a straight path (the control law's base speed
    /// `alpha`), mm/s: at most the top speed, the rest is left for turning.
    pub cruise_speed: f64,
    /// kg.
    pub mass: f64,
    /// Tyre-to-floor friction coefficient: bounds the force the wheels can push with.
    pub traction: f64,
    /// A robot that has heard no command for this long stops, seconds.
    pub command_timeout: f64,
    /// The fastest kick of the robot's kicker, mm/s; `None` for robots without one (the
    /// CMUnited-97 and VSS robots knock the ball by driving through it).
    pub kick_speed: Option<f64>,
    /// The robot drives in any direction (the SSL robot's omni wheels) and takes
    /// [`crate::RobotCommand::Local`] with a sideways part; `false` for the paper's and
    /// VSS's differential drives.
    #[serde(default)]
    pub omni: bool,
}

impl RobotModel {
    /// The wheel speed a controller reaches from `current` towards `target` in `dt`
    /// seconds, bounded by the acceleration or, slowing in the same sense, the braking.
    pub fn ramp_wheel(&self, current: f64, target: f64, dt: f64) -> f64 {
        let slowing = target * current >= 0.0 && target.abs() < current.abs();
        let bound = match self.wheel_braking {
            Some(braking) if slowing => braking,
            _ => self.wheel_acceleration,
        };
        current + (target - current).clamp(-bound * dt, bound * dt)
    }

    /// Top rotational speed, rad/s: both wheels at top speed in opposite directions.
    pub fn top_angular_speed(&self) -> f64 {
        2.0 * self.top_speed / self.wheel_base
    }
}

/// The ball and how it rolls on this surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BallSpec {
    pub diameter: f64,
    /// kg.
    pub mass: f64,
    /// Deceleration while rolling, mm/s^2 (a constant-deceleration model, unlike the
    /// tracker's multiplicative friction, so that the tracker is tested against a model it
    /// does not share).
    pub rolling_deceleration: f64,
    /// Deceleration while sliding after a hit (friction coefficient times g), mm/s^2.
    pub sliding_deceleration: f64,
    /// After a hit the ball slides until its speed has dropped to this fraction of the
    /// speed it was hit to (5/7 for a solid sphere struck at its centre's height).
    pub rolling_fraction: f64,
    /// Coefficient of restitution against the walls.
    pub wall_restitution: f64,
    /// Coefficient of restitution against a robot's frame.
    pub robot_restitution: f64,
    /// Fastest the ball is ever sent on this field, mm/s: by a knock where robots carry
    /// no kicker, by a kick (the SSL rules' 6.5 m/s) where they do. The trackers search
    /// this far for a ball that has changed course.
    pub top_speed: f64,
}

impl BallSpec {
    pub fn radius(&self) -> f64 {
        self.diameter / 2.0
    }
}

/// What the overhead camera sees on top of the robots.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Markers {
    /// The team circle at the robot's centre, mm.
    pub team_circle_diameter: f64,
    /// Our robots' pink orientation patch, mm.
    pub patch_diameter: f64,
    /// Distance of the patch centre ahead of the robot centre along its heading, mm.
    pub patch_offset: f64,
}

/// The match rules the embedded referee applies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rules {
    /// Seconds per half.
    pub half_duration: f64,
    pub halves: u32,
    /// A ball that has not moved more than this (mm) ...
    pub stuck_ball_distance: f64,
    /// ... for this long (s) is stuck and placed on the centre line.
    pub stuck_ball_time: f64,
}

impl Rules {
    pub fn match_duration(&self) -> f64 {
        self.half_duration * self.halves as f64
    }

    /// The rules where nobody places a stuck ball (another league's referee, or none):
    /// a team must not wait for that restart.
    pub fn without_stuck_ball(self) -> Rules {
        Rules {
            stuck_ball_time: f64::INFINITY,
            ..self
        }
    }
}

/// Everything that describes the world of one field profile.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    pub name: FieldProfile,
    pub field: Field,
    pub ball: BallSpec,
    pub robot: RobotModel,
    pub markers: Markers,
    pub rules: Rules,
    pub robots_per_team: usize,
    /// The camera's frame rate, frames per second.
    pub camera_rate: f64,
    pub frames: Frames,
    /// The one overhead camera that sees this field whole (image size and calibration);
    /// `None` where one camera cannot resolve the markers (the SSL fields, which real
    /// SSL sees with several cameras): camera perception is not offered there.
    pub camera: Option<Calibration>,
}

impl Profile {
    pub fn of(name: FieldProfile) -> Profile {
        let cmunited_robot = RobotModel {
            wheel_base: 94.0,
            wheel_radius: None,
            top_speed: 900.0,
            wheel_acceleration: 2500.0,
            wheel_braking: None,
            cruise_speed: 900.0,
            mass: 0.68,
            traction: 0.8,
            command_timeout: 0.5,
            kick_speed: None,
            omni: false,
        };
        // FIRASim's robot: a 75 mm cube with 20 mm wheels on the body's sides, 1 kg. Its
        // speed is VSS's (about 1.5 m/s), kept under the association bound of 30 mm a
        // frame at the VSS camera's rate.
        let vss_robot = RobotModel {
            wheel_base: 75.0,
            wheel_radius: Some(20.0),
            top_speed: 1500.0,
            // Measured in FIRASim (docs/vss.md): the speed rises about 20 mm/s a 16 ms
            // step whatever the wheel command, and falls about 7 m/s^2 when braking.
            wheel_acceleration: 1250.0,
            wheel_braking: Some(7000.0),
            // The speed the team was measured at in VSS (docs/vss.md).
            cruise_speed: 900.0,
            mass: 1.0,
            traction: 0.8,
            command_timeout: 0.5,
            kick_speed: None,
            omni: false,
        };
        // An SSL robot: omni wheels, so it drives in any direction; its forward and
        // turning parts as a differential drive's with wheels at its rim (160 mm apart on a
        // 180 mm body); the speed and acceleration of today's SSL robots, of the order of
        // 2 m/s and 3 m/s^2 (grSim's and real ones go faster still), and a kicker up to the
        // rules' 6.5 m/s.
        let ssl_robot = RobotModel {
            wheel_base: 160.0,
            wheel_radius: None,
            top_speed: 2000.0,
            wheel_acceleration: 3000.0,
            wheel_braking: None,
            cruise_speed: 2000.0,
            mass: 2.5,
            traction: 0.8,
            command_timeout: 0.5,
            kick_speed: Some(6500.0),
            omni: true,
        };
        let cmunited_frames = Frames {
            player: RobotFrame::Base,
            goalkeeper: RobotFrame::Elongated,
        };
        let ssl_frames = Frames {
            player: RobotFrame::Round,
            goalkeeper: RobotFrame::Round,
        };
        let vss_frames = Frames {
            player: RobotFrame::Cube,
            goalkeeper: RobotFrame::Cube,
        };
        let cmunited_markers = Markers {
            team_circle_diameter: 50.0,
            patch_diameter: 30.0,
            patch_offset: 45.0,
        };
        // The same scheme shrunk onto a 75 mm top: the patch touches the team circle's
        // edge and ends at the robot's front.
        let vss_markers = Markers {
            team_circle_diameter: 34.0,
            patch_diameter: 20.0,
            patch_offset: 27.0,
        };
        let rules = Rules {
            half_duration: 300.0,
            halves: 2,
            stuck_ball_distance: 50.0,
            stuck_ball_time: 10.0,
        };
        // VSSReferee: halves of 300 s, a ball that hardly moves for 5 s is restarted.
        let vss_rules = Rules {
            stuck_ball_time: 5.0,
            ..rules
        };
        let golf_ball = |diameter, mass, top_speed| BallSpec {
            diameter,
            mass,
            rolling_deceleration: 350.0,
            sliding_deceleration: 1500.0,
            rolling_fraction: 5.0 / 7.0,
            wall_restitution: 0.7,
            robot_restitution: 0.5,
            top_speed,
        };
        let cmunited = (
            cmunited_robot,
            cmunited_frames,
            cmunited_markers,
            rules,
            30.0,
        );
        // The SSL robots are round and larger.
        let ssl = (ssl_robot, ssl_frames, cmunited_markers, rules, 30.0);
        // FIRASim steps 16 ms at a time and sends one frame a step.
        let vss = (vss_robot, vss_frames, vss_markers, vss_rules, 62.5);
        // An overhead camera of 640 x 480 px centred on the field at `px_per_mm`.
        let camera = |px_per_mm: f64| {
            Some(Calibration {
                homography: [px_per_mm, 0.0, 320.0, 0.0, -px_per_mm, 240.0, 0.0, 0.0, 1.0],
                ..Calibration::default()
            })
        };
        let (field, ball, robots_per_team, (robot, frames, markers, rules, camera_rate), camera) =
            match name {
                FieldProfile::Robocup97 => (
                    Field {
                        length: 2740.0,
                        width: 1525.0,
                        goal_width: 500.0,
                        goal_depth: 180.0,
                        boundary: Boundary::Walls { corner: 30.0 },
                        center_circle_radius: 250.0,
                        line_width: 10.0,
                        goal_area_depth: 150.0,
                        goal_area_width: 800.0,
                    },
                    golf_ball(42.7, 0.046, 3000.0),
                    5,
                    cmunited,
                    Some(Calibration::default()),
                ),
                FieldProfile::SslB => (
                    Field {
                        length: 9000.0,
                        width: 6000.0,
                        goal_width: 1000.0,
                        goal_depth: 180.0,
                        boundary: Boundary::RunOff { margin: 300.0 },
                        center_circle_radius: 500.0,
                        line_width: 10.0,
                        goal_area_depth: 1000.0,
                        goal_area_width: 2000.0,
                    },
                    golf_ball(43.0, 0.046, 6500.0),
                    6,
                    ssl,
                    None,
                ),
                FieldProfile::SslA => (
                    Field {
                        length: 12000.0,
                        width: 9000.0,
                        goal_width: 1800.0,
                        goal_depth: 180.0,
                        boundary: Boundary::RunOff { margin: 300.0 },
                        center_circle_radius: 500.0,
                        line_width: 10.0,
                        goal_area_depth: 1800.0,
                        goal_area_width: 3600.0,
                    },
                    golf_ball(43.0, 0.046, 6500.0),
                    11,
                    ssl,
                    None,
                ),
                // VSS fields are walled all round with 70 mm corner triangles (the VSS
                // rules; FIRASim's corner walls come close); the goal area is FIRASim's
                // penalty area.
                FieldProfile::Vss3v3 => (
                    Field {
                        length: 1500.0,
                        width: 1300.0,
                        goal_width: 400.0,
                        goal_depth: 100.0,
                        boundary: Boundary::Walls { corner: 70.0 },
                        center_circle_radius: 200.0,
                        line_width: 3.0,
                        goal_area_depth: 150.0,
                        goal_area_width: 700.0,
                    },
                    golf_ball(43.0, 0.043, 3000.0),
                    3,
                    vss,
                    // 1700 x 1300 mm with the goals: 578 x 442 px.
                    camera(0.34),
                ),
                FieldProfile::Vss5v5 => (
                    Field {
                        length: 2200.0,
                        width: 1800.0,
                        goal_width: 400.0,
                        goal_depth: 150.0,
                        boundary: Boundary::Walls { corner: 70.0 },
                        center_circle_radius: 250.0,
                        line_width: 3.0,
                        goal_area_depth: 150.0,
                        goal_area_width: 500.0,
                    },
                    golf_ball(43.0, 0.043, 3000.0),
                    5,
                    vss,
                    // 2500 x 1800 mm with the goals: 600 x 432 px.
                    camera(0.24),
                ),
            };
        Profile {
            name,
            field,
            ball,
            robot,
            markers,
            rules,
            robots_per_team,
            camera_rate,
            frames,
            camera,
        }
    }

    /// Seconds between two camera frames.
    pub fn frame_period(&self) -> f64 {
        1.0 / self.camera_rate
    }

    /// Default kick-off positions for `count` robots of a team that attacks +x (mirror
    /// them for the other end). Robot 0 stands in front of its own goal; the kicking team
    /// puts robot 1 just behind the ball; everyone else waits in its own half outside the
    /// centre circle, spread across the field.
    pub fn default_kickoff_positions(&self, count: usize, kicking: bool) -> Vec<Pose> {
        let f = &self.field;
        let margin = self.frames.goalkeeper.bounding_radius() + 20.0;
        let mut poses = Vec::with_capacity(count);
        if count == 0 {
            return poses;
        }
        poses.push(Pose::new(
            -f.half_length() + self.frames.goalkeeper.width(),
            0.0,
            std::f64::consts::FRAC_PI_2,
        ));
        let mut others = count - 1;
        if kicking && others > 0 {
            let behind = self.ball.radius() + self.frames.player.length() / 2.0 + 15.0;
            poses.push(Pose::new(-behind, 0.0, 0.0));
            others -= 1;
        }
        // Spread the rest on two lines across the own half: a back line and a front line
        // just outside the centre circle.
        let back_x = -f.half_length() * 0.55;
        let front_x = -(f.center_circle_radius + margin).min(f.half_length() * 0.35);
        let front = others / 2;
        let back = others - front;
        let spread = |n: usize, i: usize| -> f64 {
            let usable = f.width - 2.0 * margin;
            -usable / 2.0 + usable * (i as f64 + 0.5) / n as f64
        };
        for i in 0..back {
            poses.push(Pose::new(back_x, spread(back, i), 0.0));
        }
        for i in 0..front {
            let y = spread(front, i);
            // Keep the front line out of the centre circle.
            let x = if y.abs() < f.center_circle_radius + margin {
                front_x
            } else {
                -margin
            };
            poses.push(Pose::new(x, y, 0.0));
        }
        poses
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_parse_by_name() {
        for p in FieldProfile::ALL {
            assert_eq!(p.name().parse::<FieldProfile>(), Ok(p));
        }
        let err = "mars".parse::<FieldProfile>().unwrap_err();
        assert!(err
            .to_string()
            .contains("robocup97, ssl-b, ssl-a, vss-3v3, vss-5v5"));
    }

    #[test]
    fn a_wheel_speeds_up_by_the_acceleration_and_slows_by_the_braking() {
        let vss = FieldProfile::Vss3v3.profile().robot;
        let dt = 0.016;
        // FIRASim's 20 mm/s a step up; braking about 7 m/s^2 (112 mm/s a step).
        assert!((vss.ramp_wheel(0.0, 900.0, dt) - 20.0).abs() < 1e-9);
        assert!((vss.ramp_wheel(900.0, 0.0, dt) - 788.0).abs() < 1e-9);
        // Reversing is not braking: from +100 towards -900 at the acceleration.
        assert!((vss.ramp_wheel(100.0, -900.0, dt) - 80.0).abs() < 1e-9);
        // Without a braking figure both ways are the acceleration; never past the target.
        let ssl = FieldProfile::SslB.profile().robot;
        assert_eq!(ssl.wheel_braking, None);
        assert!((ssl.ramp_wheel(900.0, 0.0, dt) - 852.0).abs() < 1e-9);
        assert_eq!(ssl.ramp_wheel(10.0, 0.0, dt), 0.0);
    }

    #[test]
    fn robocup97_is_the_table_tennis_table() {
        let p = FieldProfile::Robocup97.profile();
        assert_eq!(p.field.length, 2740.0);
        assert_eq!(p.field.width, 1525.0);
        assert_eq!(p.robots_per_team, 5);
        // The association bound: under 30 mm per frame at 30 frames/s.
        assert!(p.robot.top_speed / p.camera_rate <= 30.0);
    }

    #[test]
    fn kickoff_positions_are_in_the_own_half_and_apart() {
        for name in FieldProfile::ALL {
            let p = name.profile();
            for kicking in [true, false] {
                let poses = p.default_kickoff_positions(p.robots_per_team, kicking);
                assert_eq!(poses.len(), p.robots_per_team);
                for (i, a) in poses.iter().enumerate() {
                    assert!(a.position.x < 0.0, "{name} {i} {a:?}");
                    assert!(p.field.contains(a.position));
                    if !kicking {
                        assert!(a.position.norm() > p.field.center_circle_radius);
                    }
                    for b in &poses[i + 1..] {
                        assert!((a.position - b.position).norm() > 150.0, "{name}");
                    }
                }
            }
        }
    }
}
