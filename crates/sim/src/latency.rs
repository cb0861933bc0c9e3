//! Latency in the loop (`--latency SPEC`): how long a camera frame takes from its exposure
//! to the team's world model, and a command from the team to the robot's wheels. The
//! paper's loop was never instant; the EKF's prediction (Section 3.3) is what bridges the
//! gap, by predicting the world on to the moment a command will act.
//!
//! SPEC is `0` (none), `paper` (the paper's hardware, [`Latency::PAPER`]), a bare number of
//! milliseconds (exposure to world model, commands instant: ER-Force's realism preset is
//! `35`), or comma-separated `vision=MS,command=MS,jitter=MS` (keys left out are zero).
//! Times take `ms` or `s`; a bare number is milliseconds.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The delays of one loop, seconds. Both teams play through the same delays.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Latency {
    /// From a frame's exposure to its detections reaching the tracker.
    pub vision: f64,
    /// From a command leaving the team to the robot's wheels acting on it.
    pub command: f64,
    /// Each command is later again by a uniform 0..jitter (a radio sending on its own
    /// cycle), and never overtakes the one sent before it. Frames come at the camera's
    /// even pace: uneven frames are a fault (`--faults jitter=`).
    pub jitter: f64,
}

impl Latency {
    /// No delay at all: the frame is the world model at once, the command the wheels.
    pub const NONE: Latency = Latency {
        vision: 0.0,
        command: 0.0,
        jitter: 0.0,
    };

    /// The paper's hardware, estimated (docs/match.md#latency): the frame grabber hands
    /// over a frame one frame period (1/30 s) after its exposure and vision spends one
    /// more on it; the command then crosses the serial link to the radio processor and
    /// the 40 kbit/s radio (some 25 bytes for five robots: about 17 ms with the robot's
    /// own controller), sent on the radio's own cycle, up to 8 ms later again.
    pub const PAPER: Latency = Latency {
        vision: 2.0 / 30.0,
        command: 0.017,
        jitter: 0.008,
    };

    pub fn is_none(&self) -> bool {
        *self == Latency::NONE
    }

    /// The mean time from an exposure to the wheels acting on what it showed, s.
    pub fn mean_loop(&self) -> f64 {
        self.vision + self.command + self.jitter / 2.0
    }

    /// The vision delay for a loop that decides once a camera frame: whole frames the
    /// detections wait before the team decides on them, and the rest, which the team's
    /// decision (and so its commands) comes later by. A team deciding on the frame `n`
    /// periods old and acting the rest later acts exactly `vision` after the exposure it
    /// saw, as a team deciding the moment the frame arrived would.
    pub fn split_vision(&self, frame_period: f64) -> (u32, f64) {
        // A period that is no number or not positive has no whole frames in it.
        if frame_period.is_nan() || frame_period <= 0.0 {
            return (0, self.vision);
        }
        // Within a nanosecond of a whole frame is that frame (times are sums of steps).
        let frames = ((self.vision + 1e-9) / frame_period).floor().max(0.0);
        (
            frames as u32,
            (self.vision - frames * frame_period).max(0.0),
        )
    }

    pub fn parse(text: &str) -> Result<Latency, LatencyError> {
        let text = text.trim();
        match text {
            "" | "0" | "none" => return Ok(Latency::NONE),
            "paper" => return Ok(Latency::PAPER),
            _ => {}
        }
        if !text.contains('=') {
            return Ok(Latency {
                vision: duration(text, "vision")?,
                ..Latency::NONE
            });
        }
        let mut latency = Latency::NONE;
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (key, value) = part
                .split_once('=')
                .ok_or_else(|| LatencyError::Form(part.to_string()))?;
            let slot = match key.trim() {
                "vision" => &mut latency.vision,
                "command" => &mut latency.command,
                "jitter" => &mut latency.jitter,
                other => return Err(LatencyError::Unknown(other.to_string())),
            };
            *slot = duration(value, key.trim())?;
        }
        Ok(latency)
    }
}

/// `MS`, `MSms` or `Ss`, at least zero and at most 10 s (longer is no loop).
fn duration(text: &str, what: &str) -> Result<f64, LatencyError> {
    let text = text.trim();
    let (number, scale) = if let Some(ms) = text.strip_suffix("ms") {
        (ms, 0.001)
    } else if let Some(s) = text.strip_suffix('s') {
        (s, 1.0)
    } else {
        (text, 0.001)
    };
    let value = number
        .trim()
        .parse::<f64>()
        .ok()
        .map(|v| v * scale)
        .filter(|v| v.is_finite() && (0.0..=10.0).contains(v))
        .ok_or_else(|| LatencyError::Value {
            what: what.to_string(),
            text: text.to_string(),
        })?;
    Ok(value)
}

impl fmt::Display for Latency {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_none() {
            return write!(f, "0");
        }
        let ms = |s: f64| (s * 1e6).round() / 1e3;
        write!(
            f,
            "vision={}ms,command={}ms,jitter={}ms",
            ms(self.vision),
            ms(self.command),
            ms(self.jitter)
        )
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LatencyError {
    #[error("latency '{0}' is not KEY=MS (vision, command, jitter)")]
    Form(String),
    #[error("unknown latency '{0}' (vision, command, jitter)")]
    Unknown(String),
    #[error("latency {what} '{text}' is not a time from 0 to 10 s (a bare number is ms)")]
    Value { what: String, text: String },
}

/// Times at which the items of one in-order link arrive: each `delay` plus a uniform
/// share of `jitter` after it was sent, and never before the one sent before it.
#[derive(Debug, Clone)]
pub struct InOrderLink {
    last_due: f64,
}

impl Default for InOrderLink {
    fn default() -> Self {
        InOrderLink {
            last_due: f64::NEG_INFINITY,
        }
    }
}

impl InOrderLink {
    /// When an item sent at `sent` arrives; `draw` is a uniform number in 0..1.
    pub fn due(&mut self, sent: f64, delay: f64, jitter: f64, draw: f64) -> f64 {
        let due = (sent + delay + jitter * draw).max(self.last_due);
        self.last_due = due;
        due
    }

    /// Forgets what was sent (a new half, a restart).
    pub fn reset(&mut self) {
        self.last_due = f64::NEG_INFINITY;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_to_their_delays() {
        assert_eq!(Latency::parse("0"), Ok(Latency::NONE));
        assert_eq!(Latency::parse(""), Ok(Latency::NONE));
        assert_eq!(Latency::parse("paper"), Ok(Latency::PAPER));
        assert_eq!(
            Latency::parse("35"),
            Ok(Latency {
                vision: 0.035,
                ..Latency::NONE
            })
        );
        let l = Latency::parse("vision=50ms, command=0.02s,jitter=5").expect("valid");
        assert!((l.vision - 0.05).abs() < 1e-12);
        assert!((l.command - 0.02).abs() < 1e-12);
        assert!((l.jitter - 0.005).abs() < 1e-12);
        assert_eq!(Latency::parse(&l.to_string()), Ok(l));
        assert_eq!(
            Latency::parse(&Latency::PAPER.to_string()).map(|p| (p.vision * 1e3).round()),
            Ok(67.0)
        );
    }

    #[test]
    fn bad_specs_are_refused_with_the_offending_part() {
        for bad in [
            "-5",
            "nan",
            "inf",
            "11s",
            "vision",
            "radio=5",
            "vision=fast",
            "5 ms ms",
        ] {
            let e = Latency::parse(bad).expect_err(bad);
            assert!(!e.to_string().is_empty());
        }
        assert_eq!(
            Latency::parse("radio=5"),
            Err(LatencyError::Unknown("radio".into()))
        );
    }

    #[test]
    fn vision_splits_into_whole_frames_and_a_rest_the_decision_waits() {
        let period = 1.0 / 30.0;
        assert_eq!(Latency::PAPER.split_vision(period), (2, 0.0));
        let (frames, rest) = Latency::parse("35").unwrap().split_vision(period);
        assert_eq!(frames, 1);
        assert!((rest - (0.035 - period)).abs() < 1e-12);
        assert_eq!(Latency::parse("10").unwrap().split_vision(period).0, 0);
        assert_eq!(Latency::NONE.split_vision(period), (0, 0.0));
    }

    #[test]
    fn an_in_order_link_never_lets_an_item_overtake_the_one_before() {
        let mut link = InOrderLink::default();
        let a = link.due(0.0, 0.05, 0.01, 1.0);
        let b = link.due(0.001, 0.05, 0.01, 0.0);
        assert!((a - 0.06).abs() < 1e-12);
        assert_eq!(b, a, "the second waits for the first");
        let c = link.due(1.0, 0.05, 0.01, 0.5);
        assert!((c - 1.055).abs() < 1e-12);
    }
}
