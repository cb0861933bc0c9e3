//! The simulator: the physical half of the paper's Figure 2 loop (radio -> robots ->
//! physics -> camera), so that the whole system can play on one machine.
//!
//! # Layout
//!
//! - [`Simulator`] (`world`): the rapier2d world stepped at a fixed rate, with the arena,
//!   the robots and the ball; commands in, [`field::WorldState`] snapshots out.
//! - `arena`: walls, corner pieces and the open goal boxes of a field profile.
//! - `robot`: the differential-drive model (two wheel speed controllers with bounded
//!   acceleration, traction-limited forces, command hold and timeout).
//! - `ball`: the golf ball's sliding-then-rolling deceleration.
//! - [`camera`]: the overhead camera's renderer, frames as a real camera would give them.
//! - [`referee`]: halves, goals, kick-offs, stuck and out-of-play balls, touches and passes.
//! - [`scenes`]: random placements of robots and ball, for test frames.
//! - [`latency`]: the delays from a camera exposure to the world model and from a
//!   command to the wheels (`--latency`).
//! - [`perception`]: what a noisy vision system would report of a snapshot (the
//!   `detections` perception mode).

mod arena;
mod ball;
pub mod camera;
pub mod latency;
pub mod perception;
pub mod referee;
mod robot;
pub mod scenes;
mod world;

pub use camera::{CameraNoise, Renderer};
pub use latency::Latency;
pub use perception::DetectionNoise;
pub use referee::{MatchEvent, MatchEventKind, Referee, TeamStats};
pub use world::{SimConfig, SimError, Simulator, Touch};
