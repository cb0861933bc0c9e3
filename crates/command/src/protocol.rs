//! The agent protocol: one UDP datagram per command, from a robot's brain to the command
//! server, authenticated with HMAC-SHA256 under the team's key.
//!
//! Version 1, all integers little-endian, 72 bytes:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 4 | magic `RSAC` |
//! | 4 | 1 | version, 1 |
//! | 5 | 1 | team: 0 blue, 1 yellow |
//! | 6 | 1 | robot number |
//! | 7 | 1 | command kind: 0 velocity (`a` = v mm/s, `b` = omega rad/s), 1 wheels (`a` = left, `b` = right, mm/s) |
//! | 8 | 8 | sequence number (u64), strictly increasing per robot |
//! | 16 | 8 | camera frame the command answers (u64) |
//! | 24 | 8 | `a` (f64) |
//! | 32 | 8 | `b` (f64) |
//! | 40 | 32 | HMAC-SHA256 over bytes 0..40 with the team's key |

use field::{RobotCommand, RobotId, TeamColor};
use hmac::{Hmac, Mac};
use sha2::Sha256;

pub const MAGIC: [u8; 4] = *b"RSAC";
pub const VERSION: u8 = 1;
/// The length of a version 1 command datagram.
pub const COMMAND_LEN: usize = 72;
const SIGNED_LEN: usize = 40;

type HmacSha256 = Hmac<Sha256>;

/// A team's shared secret: every brain of the team and the server hold it.
#[derive(Clone, PartialEq, Eq)]
pub struct TeamKey(Vec<u8>);

impl TeamKey {
    pub fn new(bytes: impl Into<Vec<u8>>) -> TeamKey {
        TeamKey(bytes.into())
    }

    fn mac(&self) -> HmacSha256 {
        // HMAC takes keys of any length.
        <HmacSha256 as Mac>::new_from_slice(&self.0).unwrap_or_else(|_| unreachable!())
    }

    /// The HMAC-SHA256 tag of `bytes`.
    pub fn tag(&self, bytes: &[u8]) -> [u8; 32] {
        let mut mac = self.mac();
        mac.update(bytes);
        mac.finalize().into_bytes().into()
    }

    /// True when `tag` is the tag of `bytes` (compared in constant time).
    pub fn verify(&self, bytes: &[u8], tag: &[u8]) -> bool {
        let mut mac = self.mac();
        mac.update(bytes);
        mac.verify_slice(tag).is_ok()
    }
}

impl std::fmt::Debug for TeamKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "TeamKey({} bytes)", self.0.len())
    }
}

/// One brain's command for its robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentCommand {
    pub robot: RobotId,
    pub seq: u64,
    pub frame: u64,
    pub command: RobotCommand,
}

/// Why a datagram is not a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    #[error("{0} bytes, a command has {COMMAND_LEN}")]
    Length(usize),
    #[error("not a robosoccer command (bad magic)")]
    Magic,
    #[error("protocol version {0}, this server speaks {VERSION}")]
    Version(u8),
    #[error("team byte {0} is neither blue (0) nor yellow (1)")]
    Team(u8),
    #[error("command kind {0} is neither velocity (0) nor wheels (1)")]
    Kind(u8),
    #[error("the authentication tag does not match")]
    Tag,
    #[error("the command holds a number that is not finite")]
    NotFinite,
}

impl AgentCommand {
    /// The datagram for this command, signed with `key`.
    pub fn encode(&self, key: &TeamKey) -> [u8; COMMAND_LEN] {
        let mut out = [0u8; COMMAND_LEN];
        out[0..4].copy_from_slice(&MAGIC);
        out[4] = VERSION;
        out[5] = match self.robot.team {
            TeamColor::Blue => 0,
            TeamColor::Yellow => 1,
        };
        out[6] = self.robot.number;
        let (kind, a, b) = match self.command {
            RobotCommand::Velocity { v, omega } => (0, v, omega),
            RobotCommand::Wheels { left, right } => (1, left, right),
            // Version 1 carries two numbers, for the paper's differential drives: an omni
            // robot's command travels as its forward and turning parts.
            RobotCommand::Local { forward, omega, .. } => (0, forward, omega),
        };
        out[7] = kind;
        out[8..16].copy_from_slice(&self.seq.to_le_bytes());
        out[16..24].copy_from_slice(&self.frame.to_le_bytes());
        out[24..32].copy_from_slice(&a.to_le_bytes());
        out[32..40].copy_from_slice(&b.to_le_bytes());
        let mut mac = key.mac();
        mac.update(&out[..SIGNED_LEN]);
        out[SIGNED_LEN..].copy_from_slice(&mac.finalize().into_bytes());
        out
    }

    /// The team a datagram claims to come from, read before its tag is checked (to pick
    /// the key); `None` for anything that is not a version 1 command.
    pub fn claimed_team(bytes: &[u8]) -> Option<TeamColor> {
        if bytes.len() != COMMAND_LEN || bytes[0..4] != MAGIC || bytes[4] != VERSION {
            return None;
        }
        match bytes[5] {
            0 => Some(TeamColor::Blue),
            1 => Some(TeamColor::Yellow),
            _ => None,
        }
    }

    /// Parses and authenticates a datagram. Never panics, whatever the bytes.
    pub fn decode(bytes: &[u8], key: &TeamKey) -> Result<AgentCommand, DecodeError> {
        if bytes.len() != COMMAND_LEN {
            return Err(DecodeError::Length(bytes.len()));
        }
        if bytes[0..4] != MAGIC {
            return Err(DecodeError::Magic);
        }
        if bytes[4] != VERSION {
            return Err(DecodeError::Version(bytes[4]));
        }
        let mut mac = key.mac();
        mac.update(&bytes[..SIGNED_LEN]);
        // Constant-time comparison of the tag.
        mac.verify_slice(&bytes[SIGNED_LEN..])
            .map_err(|_| DecodeError::Tag)?;
        let team = match bytes[5] {
            0 => TeamColor::Blue,
            1 => TeamColor::Yellow,
            other => return Err(DecodeError::Team(other)),
        };
        let u64_at = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[i..i + 8]);
            u64::from_le_bytes(b)
        };
        let f64_at = |i: usize| f64::from_bits(u64_at(i));
        let (a, b) = (f64_at(24), f64_at(32));
        if !(a.is_finite() && b.is_finite()) {
            return Err(DecodeError::NotFinite);
        }
        let command = match bytes[7] {
            0 => RobotCommand::Velocity { v: a, omega: b },
            1 => RobotCommand::Wheels { left: a, right: b },
            other => return Err(DecodeError::Kind(other)),
        };
        Ok(AgentCommand {
            robot: RobotId::new(team, bytes[6]),
            seq: u64_at(8),
            frame: u64_at(16),
            command,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn command() -> AgentCommand {
        AgentCommand {
            robot: RobotId::new(TeamColor::Yellow, 3),
            seq: 42,
            frame: 1234,
            command: RobotCommand::Wheels {
                left: 250.0,
                right: -125.5,
            },
        }
    }

    #[test]
    fn a_command_round_trips_under_its_key_only() {
        let key = TeamKey::new(b"yellow secret".to_vec());
        let bytes = command().encode(&key);
        assert_eq!(AgentCommand::decode(&bytes, &key), Ok(command()));
        assert_eq!(AgentCommand::claimed_team(&bytes), Some(TeamColor::Yellow));
        let other = TeamKey::new(b"guess".to_vec());
        assert_eq!(AgentCommand::decode(&bytes, &other), Err(DecodeError::Tag));
    }

    #[test]
    fn any_changed_byte_breaks_the_tag_or_the_frame() {
        let key = TeamKey::new(b"k".to_vec());
        let bytes = command().encode(&key);
        for i in 0..COMMAND_LEN {
            let mut forged = bytes;
            forged[i] ^= 0x01;
            assert!(AgentCommand::decode(&forged, &key).is_err(), "byte {i}");
        }
        assert_eq!(
            AgentCommand::decode(&bytes[..71], &key),
            Err(DecodeError::Length(71))
        );
    }

    proptest! {
        #[test]
        fn random_datagrams_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
            let key = TeamKey::new(b"k".to_vec());
            let _ = AgentCommand::claimed_team(&bytes);
            prop_assert!(AgentCommand::decode(&bytes, &key).is_err() || bytes.len() == COMMAND_LEN);
        }

        #[test]
        fn commands_round_trip(seq in any::<u64>(), frame in any::<u64>(), n in 0u8..12,
                               a in -2000.0f64..2000.0, b in -2000.0f64..2000.0, wheels in any::<bool>()) {
            let key = TeamKey::new(b"team".to_vec());
            let c = AgentCommand {
                robot: RobotId::new(TeamColor::Blue, n),
                seq,
                frame,
                command: if wheels { RobotCommand::Wheels { left: a, right: b } } else { RobotCommand::Velocity { v: a, omega: b } },
            };
            prop_assert_eq!(AgentCommand::decode(&c.encode(&key), &key), Ok(c));
        }
    }
}
