//! The vision configuration (colour boxes, blob sizes, camera) as TOML.
use vision::VisionConfig;

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(config) = VisionConfig::parse(text, "fuzz.toml") {
        let _ = config.color_boxes();
        // What we accept, we write back and read again.
        let again = VisionConfig::parse(&config.to_toml(), "again.toml");
        assert!(again.is_ok(), "{again:?}");
    }
}
