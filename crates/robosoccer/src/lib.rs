//! The wiring of robosoccer: the paper's Figure 2 loop closed on one machine.
//!
//! The binary (`src/main.rs`) only parses arguments and calls into this library.
//!
//! # Layout
//!
//! - [`agents`]: robot brains as separate processes behind the command server
//!   (`--agents process`, `robosoccer agent`, `robosoccer server`).
//! - [`game`]: one match: simulator, referee, perception, one tracker and one set of
//!   brains per team, frame by frame; and its report.
//! - [`report`]: the match report as JSON and as a human summary.
//! - [`scenario`]: skill scenarios over many seeded trials (`robosoccer scenario`).
//! - [`track`]: tracking a recorded stream of detection frames (`robosoccer track`).
//! - [`camera_io`]: rendering test frames, detecting objects in images, overlays
//!   (`robosoccer vision`).
//! - [`figures`]: the skills drawn as the paper's Figures 3 to 5 (`robosoccer plot`).
//! - [`bench`]: whole-pipeline speed figures (`robosoccer bench`).
//! - [`ssl_log`]: our matches written as SSL log files (`robosoccer match --log`).
//! - [`ssl_sim`]: our simulator as an SSL simulator for others (`robosoccer sim --serve`).
//! - [`ssl_play`]: a team as an SSL client (`robosoccer play`).
//! - [`tournament`]: many seeded matches in parallel, standings with confidence
//!   intervals, shards and their merging (`robosoccer tournament`).
//! - [`view`]: matches in the web viewer, live (`match --view`, the joystick of
//!   `match --drive`) and recorded (`match --record`, `robosoccer view FILE`).

pub mod agents;
pub mod bench;
pub mod camera_io;
pub mod figures;
pub mod game;
pub mod report;
pub mod scenario;
pub mod ssl_log;
pub mod ssl_play;
pub mod ssl_sim;
pub mod tournament;
pub mod track;
pub mod view;

pub use game::{Match, MatchConfig, MatchError, Perception};
pub use report::MatchReport;
