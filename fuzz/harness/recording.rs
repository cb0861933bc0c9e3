//! Match recordings as the viewer replays them (`robosoccer view FILE`): our match log
//! (`match --record`, one message a line) or an SSL log file, plain or gzip.

/// One input, as the fuzzer and the corpus test feed it: panics only where a reader
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    if let Ok(recording) = viewer::read_recording(std::io::Cursor::new(data), "fuzz input") {
        // What is accepted has frames, in time order, on a timeline that spans them.
        assert!(!recording.frames.is_empty());
        assert!(recording
            .frames
            .windows(2)
            .all(|w| w[0].t <= w[1].t || w[1].t.is_nan()));
        assert!(recording.scene.timeline.is_some());
    }
}
