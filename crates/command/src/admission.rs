//! Admission: which datagrams the command server acts on. A command is executed only
//! when it parses, carries a valid tag under its team's key, is for a robot that team has
//! registered, has a sequence number above the last one accepted for that robot (no
//! replays), answers a recent camera frame, and holds finite numbers; everything else is
//! dropped and counted by reason. Accepted commands are brought within the robot's
//! limits.

use crate::protocol::{AgentCommand, DecodeError, TeamKey};
use field::{RobotCommand, RobotId, RobotModel, TeamColor};
use serde::Serialize;
use std::collections::HashMap;

/// Why datagrams were dropped, counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Rejections {
    /// Not a version 1 command: wrong length, magic, version, team, kind.
    pub malformed: u64,
    /// The tag does not match the key of the team the datagram claims.
    pub forged: u64,
    /// A sequence number at or below one already accepted for the robot.
    pub replayed: u64,
    /// Answering a camera frame older than the allowed lag.
    pub out_of_date: u64,
    /// For a robot that its team did not register.
    pub unregistered: u64,
    /// Numbers that are not finite.
    pub not_finite: u64,
}

impl Rejections {
    pub fn total(&self) -> u64 {
        self.malformed
            + self.forged
            + self.replayed
            + self.out_of_date
            + self.unregistered
            + self.not_finite
    }
}

/// The server's gate for agent datagrams.
#[derive(Debug, Clone)]
pub struct Admission {
    keys: HashMap<TeamColor, TeamKey>,
    registered: Vec<RobotId>,
    last_seq: HashMap<RobotId, u64>,
    /// Commands answering frames more than this many frames old are out of date.
    pub max_frame_lag: u64,
    model: RobotModel,
    rejections: Rejections,
    accepted: u64,
}

impl Admission {
    pub fn new(model: RobotModel, max_frame_lag: u64) -> Admission {
        Admission {
            keys: HashMap::new(),
            registered: Vec::new(),
            last_seq: HashMap::new(),
            max_frame_lag,
            model,
            rejections: Rejections::default(),
            accepted: 0,
        }
    }

    /// Registers `robots` of `team`, whose brains sign with `key`.
    pub fn register(&mut self, team: TeamColor, key: TeamKey, robots: &[u8]) {
        self.keys.insert(team, key);
        self.registered
            .extend(robots.iter().map(|&n| RobotId::new(team, n)));
    }

    pub fn rejections(&self) -> &Rejections {
        &self.rejections
    }

    pub fn accepted(&self) -> u64 {
        self.accepted
    }

    /// Counts a datagram of another message kind that was malformed.
    pub fn count_malformed(&mut self) {
        self.rejections.malformed += 1;
    }

    /// Counts a datagram of another message kind whose tag did not match.
    pub fn count_forged(&mut self) {
        self.rejections.forged += 1;
    }

    /// Counts a datagram of another message kind for an unregistered robot.
    pub fn count_unregistered(&mut self) {
        self.rejections.unregistered += 1;
    }

    /// Admits one datagram received while the server is at camera frame `frame`: the
    /// command to execute, already within the robot's limits, or `None` (counted).
    pub fn admit(&mut self, bytes: &[u8], frame: u64) -> Option<AgentCommand> {
        let Some(team) = AgentCommand::claimed_team(bytes) else {
            self.rejections.malformed += 1;
            return None;
        };
        let Some(key) = self.keys.get(&team) else {
            self.rejections.unregistered += 1;
            return None;
        };
        let command = match AgentCommand::decode(bytes, key) {
            Ok(c) => c,
            Err(DecodeError::Tag) => {
                self.rejections.forged += 1;
                return None;
            }
            Err(DecodeError::NotFinite) => {
                self.rejections.not_finite += 1;
                return None;
            }
            Err(_) => {
                self.rejections.malformed += 1;
                return None;
            }
        };
        if !self.registered.contains(&command.robot) {
            self.rejections.unregistered += 1;
            return None;
        }
        if self
            .last_seq
            .get(&command.robot)
            .is_some_and(|&last| command.seq <= last)
        {
            self.rejections.replayed += 1;
            return None;
        }
        if command.frame > frame || frame - command.frame > self.max_frame_lag {
            self.rejections.out_of_date += 1;
            return None;
        }
        self.last_seq.insert(command.robot, command.seq);
        self.accepted += 1;
        Some(AgentCommand {
            command: clamp(command.command, &self.model),
            ..command
        })
    }
}

/// Wheel speeds within the robot's top speed, the ratio between them kept (so the
/// robot still turns the way it was asked to).
pub fn clamp(command: RobotCommand, model: &RobotModel) -> RobotCommand {
    let (left, right) = command.wheel_speeds(model.wheel_base);
    if !(left.is_finite() && right.is_finite()) {
        // Finite but so large that the wheel speeds overflow (found by fuzzing: the
        // scaling below made NaN of them): no direction to keep, the robot stops.
        return RobotCommand::STOP;
    }
    let top = model.top_speed;
    let k = (top / left.abs().max(right.abs()).max(1e-9)).min(1.0);
    RobotCommand::Wheels {
        left: left * k,
        right: right * k,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use field::FieldProfile;

    fn gate() -> (Admission, TeamKey) {
        let model = FieldProfile::Robocup97.profile().robot;
        let mut gate = Admission::new(model, 3);
        let key = TeamKey::new(b"blue key".to_vec());
        gate.register(TeamColor::Blue, key.clone(), &[0, 1, 2, 3, 4]);
        (gate, key)
    }

    fn command(robot: u8, seq: u64, frame: u64) -> AgentCommand {
        AgentCommand {
            robot: RobotId::new(TeamColor::Blue, robot),
            seq,
            frame,
            command: RobotCommand::Wheels {
                left: 2000.0,
                right: 1000.0,
            },
        }
    }

    #[test]
    fn a_good_command_is_admitted_and_clamped() {
        let (mut gate, key) = gate();
        let c = gate.admit(&command(1, 1, 10).encode(&key), 10).unwrap();
        let RobotCommand::Wheels { left, right } = c.command else {
            panic!("{c:?}")
        };
        assert!((left - 900.0).abs() < 1e-9 && (right - 450.0).abs() < 1e-9);
        assert_eq!(gate.accepted(), 1);
    }

    #[test]
    fn forged_replayed_stale_and_foreign_commands_are_dropped_and_counted() {
        let (mut gate, key) = gate();
        let intruder = TeamKey::new(b"not the key".to_vec());
        assert!(gate
            .admit(&command(1, 1, 10).encode(&intruder), 10)
            .is_none());
        assert_eq!(gate.rejections().forged, 1);
        let good = command(1, 5, 10).encode(&key);
        assert!(gate.admit(&good, 10).is_some());
        // The same datagram again, and an older sequence number.
        assert!(gate.admit(&good, 11).is_none());
        assert!(gate.admit(&command(1, 4, 11).encode(&key), 11).is_none());
        assert_eq!(gate.rejections().replayed, 2);
        // Answering a frame long gone.
        assert!(gate.admit(&command(1, 6, 2).encode(&key), 11).is_none());
        assert_eq!(gate.rejections().out_of_date, 1);
        // A robot the team did not register, and a team that registered nobody.
        assert!(gate.admit(&command(7, 1, 11).encode(&key), 11).is_none());
        let yellow = AgentCommand {
            robot: RobotId::new(TeamColor::Yellow, 1),
            ..command(1, 1, 11)
        };
        assert!(gate.admit(&yellow.encode(&key), 11).is_none());
        assert_eq!(gate.rejections().unregistered, 2);
        assert!(gate.admit(b"hello", 11).is_none());
        assert_eq!(gate.rejections().malformed, 1);
        assert_eq!(gate.rejections().total(), 7);
        assert_eq!(gate.accepted(), 1);
    }
}
