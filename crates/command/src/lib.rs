//! The command server's parts (paper section 2): robot brains, possibly on other
//! machines, reach their robot bodies only through the command server, which owns the
//! one serial link to the radio, translates their commands and sends them by radio.
//!
//! # Layout
//!
//! - [`protocol`]: the agent protocol, one authenticated UDP datagram per command.
//! - [`envelope`]: signed variable-length messages: world models for the agents, team
//!   decisions reported back.
//! - [`admission`]: which datagrams the server acts on (keys, registration, replays,
//!   staleness), counted by reason, and commands brought within the robot's limits.
//! - [`server`]: the command server over UDP, lock-step with the simulation, and the
//!   agent's side of the link.
//! - [`radio`]: radio frames with robot identification codes and checksums, and the
//!   40 kbit/s half-duplex link that delays and drops them as its bandwidth allows.

pub mod admission;
pub mod envelope;
pub mod protocol;
pub mod radio;
pub mod server;

pub use admission::{Admission, Rejections};
pub use envelope::{Envelope, EnvelopeKind};
pub use protocol::{AgentCommand, DecodeError, TeamKey};
pub use radio::{LinkConfig, RadioLink, WheelCommand};
pub use server::{
    AgentLink, AgentServer, Exchange, FromServer, RobotStatus, ServerConfig, ServerStatus,
};
