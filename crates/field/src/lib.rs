//! Shared vocabulary of robosoccer: the world of `shared/spec/world.md` as values.
//!
//! Every stage of the pipeline (the paper's Figure 2) speaks these types, so none of them
//! needs to depend on another stage to talk about a robot, a pose or a field.
//!
//! # Layout
//!
//! - [`geometry`]: vectors, poses, angles and the small geometric helpers every stage uses.
//! - [`profile`]: the field profiles (`robocup97`, `ssl-b`, `ssl-a`) bundling the field
//!   geometry, the robot model, the markers and the match rules.
//! - [`ids`]: team colours, robot ids and which end a team attacks.
//! - [`state`]: a snapshot of the world (ball and robots), true or estimated.
//! - [`camera`]: the overhead camera's calibration (field mm <-> pixels) and its frames.
//! - [`command`]: what an agent asks of its robot.
//! - [`detection`]: an unordered frame of detections, as a vision system reports it.

pub mod camera;
pub mod command;
pub mod detection;
pub mod geometry;
pub mod ids;
pub mod profile;
pub mod state;

pub use camera::{rgb_to_yuv, Calibration, CameraFrame, Palette};
pub use command::RobotCommand;
pub use detection::{BallDetection, DetectionFrame, RobotDetection};
pub use geometry::{normalize_angle, Pose, Vec2};
pub use ids::{RobotId, TeamColor};
pub use profile::{
    BallSpec, Boundary, Field, FieldProfile, Frames, Markers, Profile, RobotFrame, RobotModel,
    Rules, UnknownProfile,
};
pub use state::{BallState, RobotState, WorldState};
