//! What travels over the websocket, as JSON: the server sends one `scene` message when a
//! client connects (and again when it changes) and a `frame` message per frame drawn;
//! a client sends [`Control`] messages. A recording (`robosoccer match --record`) is the
//! server's messages, one per line.

use field::{Field, RobotId, TeamColor};
use serde::{Deserialize, Serialize};
use team::Thought;

/// What does not change during a match: the field, the teams, what can be shown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    pub title: String,
    pub field: Field,
    pub ball_radius: f64,
    /// Blue's and yellow's team names.
    pub teams: [String; 2],
    /// Seconds of match.
    pub duration: f64,
    /// `live` or `replay`.
    pub source: String,
    /// The recording's extent and its events to jump to (replays).
    pub timeline: Option<Timeline>,
    /// The robot handed to the keyboard.
    pub driven: Option<RobotId>,
    /// The camera's top view is served at `/camera.png`, covering `camera_extent`
    /// (`[x_min, y_min, x_max, y_max]`, mm).
    pub camera_extent: Option<[f64; 4]>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    pub start: f64,
    pub end: f64,
    pub events: Vec<EventView>,
}

/// One frame as the page draws it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// Match time, s.
    pub t: f64,
    /// Blue's and yellow's goals.
    pub score: [u32; 2],
    pub paused: bool,
    /// Match seconds per wall second.
    pub speed: f64,
    pub robots: Vec<RobotView>,
    pub ball: Option<[f64; 2]>,
    /// The ball's path predicted by the tracker's friction EKF, a point every 0.1 s.
    #[serde(default)]
    pub predicted: Vec<[f64; 2]>,
    /// The latest events, newest last.
    #[serde(default)]
    pub events: Vec<EventView>,
    /// What vision reported this frame (`detections` and `camera` perception).
    #[serde(default)]
    pub detections: Option<Detections>,
    /// The number of the camera image at `/camera.png` that belongs to this frame.
    #[serde(default)]
    pub camera: Option<u64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotView {
    pub team: TeamColor,
    pub id: u8,
    pub x: f64,
    pub y: f64,
    pub heading: Option<f64>,
    /// Body size, mm (along and across the heading).
    pub length: f64,
    pub width: f64,
    /// What its brain made of the frame: position, mode, targets, kick.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thought: Option<Thought>,
    /// Driven from the keyboard.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub driven: bool,
    /// The command its team sent it this frame, as its left and right wheel speeds, mm/s
    /// (a team playing elsewhere: `play --record`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheels: Option<[f64; 2]>,
    /// The sideways part of that command (an omnidirectional robot's, towards its left),
    /// mm/s; absent when it drove none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sideways: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EventView {
    pub t: f64,
    /// `goal`, `pass`, `kickoff`, `stuck_ball`, `ball_out`, `half_time`, `role_switch`,
    /// `formation_switch`.
    pub kind: String,
    pub text: String,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Detections {
    pub balls: Vec<[f64; 2]>,
    /// `[x, y]` of each robot detection, with its team.
    pub robots: Vec<(TeamColor, [f64; 2])>,
}

/// A message from the server.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum ServerMessage {
    Scene(Scene),
    Frame(Frame),
}

/// What a person watching asks for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase")]
pub enum Control {
    Pause,
    Play,
    /// Match seconds per wall second, 0.25 to 8.
    Speed {
        speed: f64,
    },
    /// One frame forward (and pause).
    Step,
    /// Go to match time `t` (replays).
    Seek {
        t: f64,
    },
    /// The joystick: `forward` and `turn` from -1 to 1.
    Drive {
        forward: f64,
        turn: f64,
    },
}

/// The slowest and fastest speeds the page offers.
pub const SPEEDS: (f64, f64) = (0.25, 8.0);

impl Control {
    /// A control from a client's text, checked: `None` for anything malformed or out of
    /// range.
    pub fn parse(text: &str) -> Option<Control> {
        let control: Control = serde_json::from_str(text).ok()?;
        let unit = |v: f64| v.is_finite() && v.abs() <= 1.0;
        let ok = match control {
            Control::Speed { speed } => (SPEEDS.0..=SPEEDS.1).contains(&speed),
            Control::Seek { t } => t.is_finite(),
            Control::Drive { forward, turn } => unit(forward) && unit(turn),
            Control::Pause | Control::Play | Control::Step => true,
        };
        ok.then_some(control)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_are_checked() {
        assert_eq!(Control::parse(r#"{"type":"pause"}"#), Some(Control::Pause));
        assert_eq!(
            Control::parse(r#"{"type":"speed","speed":2}"#),
            Some(Control::Speed { speed: 2.0 })
        );
        for bad in [
            "",
            "null",
            "{}",
            r#"{"type":"speed","speed":100}"#,
            r#"{"type":"speed","speed":"fast"}"#,
            r#"{"type":"drive","forward":2,"turn":0}"#,
            r#"{"type":"explode"}"#,
            "\u{0}\u{1}garbage",
        ] {
            assert_eq!(Control::parse(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn messages_are_tagged_by_type() {
        let text = serde_json::to_string(&ServerMessage::Frame(Frame {
            t: 1.5,
            ..Frame::default()
        }))
        .unwrap_or_default();
        assert!(text.starts_with(r#"{"type":"frame","t":1.5"#), "{text}");
        let back: ServerMessage =
            serde_json::from_str(&text).unwrap_or(ServerMessage::Frame(Frame::default()));
        assert!(matches!(back, ServerMessage::Frame(f) if f.t == 1.5));
    }
}
