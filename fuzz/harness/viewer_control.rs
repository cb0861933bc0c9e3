//! What a viewer client sends over the websocket, and a match recording's lines.
use viewer::message::{Control, ServerMessage, SPEEDS};

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Some(control) = Control::parse(text) {
        // Whatever parses is within range.
        match control {
            Control::Speed { speed } => assert!((SPEEDS.0..=SPEEDS.1).contains(&speed)),
            Control::Seek { t } => assert!(t.is_finite()),
            Control::Drive { forward, turn } => {
                assert!(forward.abs() <= 1.0 && turn.abs() <= 1.0)
            }
            Control::Pause | Control::Play | Control::Step => {}
        }
    }
    let _ = serde_json::from_str::<ServerMessage>(text);
}
