//! The locker-room agreement (team TOML: formations, positions, set plays).
use team::LockerRoom;

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for robots in [1, 5, 11] {
        if let Ok(agreement) = LockerRoom::parse(text, robots) {
            // An accepted agreement answers every question the team asks of it.
            for (diff, left) in [(-3, 10.0), (0, 300.0), (2, 0.0)] {
                let formation = agreement.formation_for(diff, left).to_string();
                let _ = agreement.kickoff_positions(&formation, true);
                let _ = agreement.kickoff_positions(&formation, false);
            }
        }
    }
}
