//! VSS datagrams as they arrive over UDP: FIRASim's environment and command packets,
//! VSSReferee's commands and the teams' placements, and the reflection-based JSON dump.
use vss::prost::Message;

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    // What play --simulator firasim reads.
    if let Ok(environment) = vss::Environment::decode(data) {
        // What decodes re-encodes to bytes that decode and encode to the same bytes
        // (compared as bytes: a NaN in a frame is not equal to itself).
        let bytes = environment.encode_to_vec();
        let again = vss::Environment::decode(&bytes[..]).map(|e| e.encode_to_vec());
        assert_eq!(again.ok(), Some(bytes));
    }
    // What sim --serve --protocol firasim reads.
    let _ = vss::Packet::decode(data);
    // What play --vss-referee reads, and what VSSReferee reads from the teams.
    let _ = vss::VssRefCommand::decode(data);
    let _ = vss::VssRefPlacement::decode(data);
    for name in [
        "fira_message.sim_to_ref.Environment",
        "fira_message.sim_to_ref.Packet",
        "vss_ref.ref_to_team.VSSRef_Command",
        "vss_ref.team_to_ref.VSSRef_Placement",
    ] {
        let _ = vss::to_json(name, data);
    }
}
