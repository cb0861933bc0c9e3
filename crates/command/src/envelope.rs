//! Signed variable-length messages: the world model the server sends each agent every
//! frame, and the team decisions an agent reports back. Version 1, little-endian:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 4 | magic: `RSWM` (world model, server to agent) or `RSAE` (agent events) |
//! | 4 | 1 | version, 1 |
//! | 5 | 1 | team: 0 blue, 1 yellow |
//! | 6 | 1 | robot number |
//! | 7 | 1 | reserved, 0 |
//! | 8 | 8 | camera frame (u64) |
//! | 16 | 4 | payload length n (u32) |
//! | 20 | n | payload (JSON) |
//! | 20 + n | 32 | HMAC-SHA256 over bytes 0..20 + n with the team's key |

use crate::protocol::TeamKey;
use field::{RobotId, TeamColor};

/// What an envelope carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvelopeKind {
    WorldModel,
    AgentEvents,
}

impl EnvelopeKind {
    fn magic(self) -> [u8; 4] {
        match self {
            EnvelopeKind::WorldModel => *b"RSWM",
            EnvelopeKind::AgentEvents => *b"RSAE",
        }
    }
}

/// Payloads larger than this are refused (a UDP datagram holds 65 507 bytes).
pub const MAX_PAYLOAD: usize = 60_000;

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Envelope {
    pub kind: EnvelopeKind,
    pub robot: RobotId,
    pub frame: u64,
    pub payload: Vec<u8>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum EnvelopeError {
    #[error("too short or inconsistent length")]
    Length,
    #[error("not a robosoccer envelope of the expected kind")]
    Magic,
    #[error("unknown version or team")]
    Header,
    #[error("the authentication tag does not match")]
    Tag,
}

impl Envelope {
    pub fn encode(&self, key: &TeamKey) -> Vec<u8> {
        let mut out = Vec::with_capacity(52 + self.payload.len());
        out.extend_from_slice(&self.kind.magic());
        out.push(crate::protocol::VERSION);
        out.push(match self.robot.team {
            TeamColor::Blue => 0,
            TeamColor::Yellow => 1,
        });
        out.push(self.robot.number);
        out.push(0);
        out.extend_from_slice(&self.frame.to_le_bytes());
        out.extend_from_slice(&(self.payload.len() as u32).to_le_bytes());
        out.extend_from_slice(&self.payload);
        let tag = key.tag(&out);
        out.extend_from_slice(&tag);
        out
    }

    /// Parses and authenticates an envelope of `kind`. Never panics.
    pub fn decode(
        bytes: &[u8],
        kind: EnvelopeKind,
        key: &TeamKey,
    ) -> Result<Envelope, EnvelopeError> {
        if bytes.len() < 52 {
            return Err(EnvelopeError::Length);
        }
        if bytes[0..4] != kind.magic() {
            return Err(EnvelopeError::Magic);
        }
        let n = u32::from_le_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]) as usize;
        if n > MAX_PAYLOAD || bytes.len() != 52 + n {
            return Err(EnvelopeError::Length);
        }
        if !key.verify(&bytes[..20 + n], &bytes[20 + n..]) {
            return Err(EnvelopeError::Tag);
        }
        let team = match (bytes[4], bytes[5]) {
            (crate::protocol::VERSION, 0) => TeamColor::Blue,
            (crate::protocol::VERSION, 1) => TeamColor::Yellow,
            _ => return Err(EnvelopeError::Header),
        };
        let mut frame = [0u8; 8];
        frame.copy_from_slice(&bytes[8..16]);
        Ok(Envelope {
            kind,
            robot: RobotId::new(team, bytes[6]),
            frame: u64::from_le_bytes(frame),
            payload: bytes[20..20 + n].to_vec(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn envelopes_round_trip_and_refuse_other_keys_and_kinds() {
        let key = TeamKey::new(b"k".to_vec());
        let e = Envelope {
            kind: EnvelopeKind::WorldModel,
            robot: RobotId::new(TeamColor::Blue, 2),
            frame: 77,
            payload: br#"{"t": 1.0}"#.to_vec(),
        };
        let bytes = e.encode(&key);
        assert_eq!(
            Envelope::decode(&bytes, EnvelopeKind::WorldModel, &key),
            Ok(e)
        );
        assert_eq!(
            Envelope::decode(&bytes, EnvelopeKind::AgentEvents, &key),
            Err(EnvelopeError::Magic)
        );
        let other = TeamKey::new(b"x".to_vec());
        assert_eq!(
            Envelope::decode(&bytes, EnvelopeKind::WorldModel, &other),
            Err(EnvelopeError::Tag)
        );
        assert_eq!(
            Envelope::decode(&bytes[..bytes.len() - 1], EnvelopeKind::WorldModel, &key),
            Err(EnvelopeError::Length)
        );
    }

    proptest! {
        #[test]
        fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
            let key = TeamKey::new(b"k".to_vec());
            prop_assert!(Envelope::decode(&bytes, EnvelopeKind::AgentEvents, &key).is_err());
        }
    }
}
