//! robosoccer and the RoboCup Small Size League: the team meets other teams' systems
//! through the league's protocols (the `ssl` crate has the wire format).
//!
//! # Layout
//!
//! - [`play`]: a team as an SSL client (`robosoccer play`): SSL vision and the game
//!   controller in, the paper's tracking (Section 3.2-3.3) and brains (Section 4) on it,
//!   commands out to grSim, the ER-Force simulator or `sim --serve`.
//! - [`serve`]: our simulator as an SSL simulator for other software (`robosoccer sim
//!   --serve`).
//! - [`log`]: our matches written as SSL log files (`robosoccer match --log`).
//! - [`log_tools`]: SSL log files read back: info, dump, publish again (`robosoccer log`).
//!
//! The next league's bridge (VSS: FIRASim, VSSReferee) belongs beside this one, in
//! `crates/vss-bridge`.

pub mod log;
pub mod log_tools;
pub mod play;
pub mod serve;
