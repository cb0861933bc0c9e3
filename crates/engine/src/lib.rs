//! The match engine: the paper's Figure 2 loop closed on one machine, one match at a time
//! or many in parallel.
//!
//! # Layout
//!
//! - [`game`]: one match (Section 2 of the paper, Figure 2): simulator, referee,
//!   perception (truth, noisy detections, or the camera and colour vision), one tracker
//!   and one set of brains per team, frame by frame.
//! - [`report`]: the match report, as JSON (`robosoccer match --json`) and as a summary.
//! - [`tournament`]: many seeded matches in parallel, standings with 95 % intervals,
//!   shards and their merging (`robosoccer tournament`).
//! - [`agents`]: brains as separate processes behind the command server (Section 2: "brains
//!   from networked machines" talk to their bodies through it): `match --agents process`,
//!   `robosoccer agent`, `robosoccer server`.
//! - [`writers`]: the files a match writes frame by frame (detections, SSL log, our match
//!   log), each failing on its own.
//!
//! The bridges to other systems (`ssl-bridge`), the tools (`tools`) and the viewer build on
//! [`Match`]; none of them reaches into its internals.

pub mod agents;
pub mod game;
pub mod report;
pub mod tournament;
pub mod writers;

pub use game::{Match, MatchConfig, MatchError, Perception};
pub use report::MatchReport;
