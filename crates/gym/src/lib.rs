//! Learning environments of robosoccer, in Rust, so that a step costs a learner no work
//! in Python beyond the call (issue 18). The paper ends on machine learning ("we are
//! planning on enhancing the robot's behaviors by using machine learning techniques");
//! these are the environments a learner would train in, built on the paper's skills
//! (section 4.1) and its goalkeeper (section 4.2).
//!
//! # Layout
//!
//! - [`env`](mod@env): what every environment offers a learner ([`Env`]: reset with a seed,
//!   observe into a buffer, step with an action row) and its errors.
//! - [`keepaway`]: the Stone-Sutton-Kuhlmann keepaway benchmark at our robots' scale
//!   (keepers against takers in a square region, macro-actions hold and pass), with the
//!   benchmark's random and hand-coded keeper policies and its takers.
//! - [`score`]: one attacker driven by its wheel speeds against our goalkeeper.
//! - [`soccer`]: a whole match in which one side's robots (or both sides') are agents,
//!   with wheel-speed actions or the skills as macro-actions.
//! - [`batch`]: many environments of one kind stepped together in threads, reset
//!   automatically when an episode ends.
//! - `frame`: the geometry and normalisation the observations share.

pub mod batch;
pub mod env;
mod frame;
pub mod keepaway;
pub mod score;
pub mod soccer;

pub use batch::Batch;
pub use env::{Env, EnvError, Step};
pub use keepaway::{Keepaway, KeepawayConfig, KeeperPolicy};
pub use score::{Score, ScoreConfig};
pub use soccer::{ActionMode, Controlled, Soccer, SoccerConfig};
