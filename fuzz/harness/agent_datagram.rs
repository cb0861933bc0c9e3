//! The agent protocol: command datagrams and world-model / event envelopes. Random bytes
//! never carry a valid HMAC, so each input is also tried signed with the team's key (the
//! tag appended over the input's own signed bytes), which reaches the decoding past the
//! tag check.
use command::protocol::{COMMAND_LEN, MAGIC};
use command::{Admission, AgentCommand, Envelope, EnvelopeKind, TeamKey};
use field::{FieldProfile, TeamColor};

/// One input, as the fuzzer and the corpus test feed it: panics only where a decoder
/// breaks (a panic inside it, or a property asserted here).
pub fn run(data: &[u8]) {
    let key = TeamKey::new(b"fuzz key".to_vec());
    let model = FieldProfile::Robocup97.profile().robot;
    let mut gate = Admission::new(model, 3);
    gate.register(TeamColor::Blue, key.clone(), &[0, 1, 2, 3, 4]);
    gate.register(TeamColor::Yellow, key.clone(), &[0, 1, 2, 3, 4]);

    let _ = AgentCommand::claimed_team(data);
    let _ = AgentCommand::decode(data, &key);
    let _ = gate.admit(data, 10);
    for kind in [EnvelopeKind::WorldModel, EnvelopeKind::AgentEvents] {
        let _ = Envelope::decode(data, kind, &key);
    }
    let _ = command::radio::receive(data, data.first().copied().unwrap_or(0));

    // Signed: a command datagram from the input's first 36 bytes after the magic.
    let mut signed = MAGIC.to_vec();
    signed.extend(data.iter().take(36));
    signed.resize(40, 0);
    let tag = key.tag(&signed);
    signed.extend_from_slice(&tag);
    debug_assert_eq!(signed.len(), COMMAND_LEN);
    if let Ok(c) = AgentCommand::decode(&signed, &key) {
        // What decodes, re-encodes to the same bytes.
        assert_eq!(c.encode(&key).as_slice(), signed.as_slice());
    }
    for frame in [0, 10, u64::MAX] {
        if let Some(c) = gate.admit(&signed, frame) {
            assert!(c.command.is_finite(), "admitted {c:?}");
        }
    }
    // Signed envelopes of both kinds, the payload length field made to fit.
    for magic in [*b"RSWM", *b"RSAE"] {
        let mut body = magic.to_vec();
        body.extend(data.iter().take(12));
        body.resize(16, 0);
        let payload = data.get(12..).unwrap_or_default();
        body.extend_from_slice(&(payload.len() as u32).to_le_bytes());
        body.extend_from_slice(payload);
        let tag = key.tag(&body);
        body.extend_from_slice(&tag);
        for kind in [EnvelopeKind::WorldModel, EnvelopeKind::AgentEvents] {
            let _ = Envelope::decode(&body, kind, &key);
        }
    }
}
