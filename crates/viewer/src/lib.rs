//! The web viewer: a page served from the binary that draws a match, live or recorded,
//! with what the team thinks (roles, active modes, the obstruction-free index of each
//! kick, intermediate targets of obstacle avoidance, the ball's predicted path).
//!
//! The viewer is a transport and a page: whoever plays the match (or a recording) sends
//! it a [`Scene`] and then a [`Frame`] per camera frame, and reads back what the people
//! watching asked for ([`Control`]: pause, speed, step, seek, the joystick). A recording
//! is the same stream of messages written to a file, one JSON object per line.
//!
//! # Layout
//!
//! - [`message`]: the scene, the frames and the controls, as they travel as JSON.
//! - [`server`]: the HTTP and websocket server (axum) and its counters.
//! - [`camera`]: the camera frame turned into a top view under the field drawing.
//! - [`live`]: a match of the engine (or a team's world model) as scenes and frames; the
//!   joystick; our match log written as it plays.
//! - [`game_log`]: a game a team played in someone else's simulator, written as our
//!   match log (`play --record`).
//! - [`recording`]: our match logs and SSL log files read back and replayed.
//! - `assets/`: the page (plain HTML, CSS and JavaScript, compiled into the binary).

pub mod camera;
pub mod game_log;
pub mod live;
pub mod message;
pub mod recording;
pub mod server;

pub use live::ViewError;
pub use message::{
    Control, Detections, EventView, Frame, RobotView, Scene, ServerMessage, Timeline,
};
pub use recording::{load_recording, read_recording, Recording};
pub use server::{Viewer, ViewerError, ViewerStats};
