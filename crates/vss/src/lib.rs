//! The IEEE Very Small Size Soccer protocols (`shared/vss-protocol`): our own protobuf
//! definitions of FIRASim's messages (environment, frames, field, wheel commands,
//! replacements) and VSSReferee's (commands to the teams, placements from them), compiled
//! by prost through protox, and the UDP endpoints with the league's default addresses.
//!
//! # Layout
//!
//! - [`proto`]: the generated messages, in their upstream packages (`fira_message`,
//!   `fira_message::sim_to_ref`, `vss_ref`, `vss_ref::ref_to_team`, `vss_ref::team_to_ref`).
//! - [`convert`]: FIRASim frames and fields to and from our field types.
//! - [`scalar`]: the messages of numbers only, encoded as upstream encodes them.
//! - [`net`]: the default addresses, and the SSL crate's UDP endpoints (multicast receivers
//!   with address and port reuse, senders), which serve VSS unchanged.

pub mod convert;
pub mod scalar;

/// The protobuf runtime the messages are built on (for `Message::encode_to_vec`).
pub use prost;

/// The generated messages. Units are FIRASim's: metres, m/s, radians in frames, wheel
/// speeds in rad/s, replacement orientations in degrees, `Environment::step` in ms.
pub mod proto {
    #![allow(clippy::all, missing_docs, non_camel_case_types)]
    include!(concat!(env!("OUT_DIR"), "/vss_include.rs"));
}

/// The messages under their short names.
pub use proto::fira_message::sim_to_ref::{
    Commands, Environment, Packet, Replacement, RobotReplacement,
};
pub use proto::fira_message::Frame;
pub use proto::vss_ref::ref_to_team::VssRefCommand;
pub use proto::vss_ref::team_to_ref::VssRefPlacement;
pub use proto::vss_ref::{Color, Foul, Half, Quadrant};
pub use scalar::{Ball, BallReplacement, Command, Field, RefRobot, Robot};

/// UDP endpoints for the VSS streams.
pub mod net {
    pub use ssl::net::{receive, receiver, sender};

    /// The league's default addresses (FIRASim and VSSReferee as shipped).
    pub mod defaults {
        /// FIRASim's `Environment`, one per step (multicast, TTL 1).
        pub const ENVIRONMENT: &str = "224.0.0.1:10002";
        /// FIRASim's command and replacement port (bound on any address).
        pub const COMMANDS_PORT: u16 = 20011;
        /// Where teams send their commands by default.
        pub const COMMANDS: &str = "127.0.0.1:20011";
        /// VSSReferee's commands to the teams.
        pub const REFEREE: &str = "224.5.23.2:10003";
        /// The teams' placements to VSSReferee.
        pub const PLACEMENT: &str = "224.5.23.2:10004";
    }
}

/// The encoded descriptor set of our definitions (for reflection in tests and tools).
pub const DESCRIPTORS: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/vss_descriptors.bin"));

/// Decodes `payload` as the message `name` (e.g. `fira_message.sim_to_ref.Environment`)
/// into protobuf JSON with the proto field names. `None` when the bytes are not such a
/// message.
pub fn to_json(name: &str, payload: &[u8]) -> Option<serde_json::Value> {
    ssl::to_json_in(DESCRIPTORS, name, payload)
}
