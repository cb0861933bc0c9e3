//! The tools around the team: what a developer runs to check one part of the paper at a
//! time, apart from whole matches.
//!
//! # Layout
//!
//! - [`scenario`]: the single-agent skills of Section 4.1 (go to a point, obstacle
//!   avoidance, unsticking, ball collection, interception) over many seeded trials
//!   (`robosoccer scenario`), through the loop's latency if asked (`senses`).
//! - [`figures`]: those skills drawn as the paper's Figures 3 to 5 (`robosoccer plot`).
//! - [`images`]: camera frames as image files, for the colour vision of Section 3.1:
//!   rendering test frames with their truth, detecting objects in images, overlays and
//!   colour calibration (`robosoccer vision`).
//! - [`bench`](mod@bench): speed figures of the whole loop and of its parts, and identity keeping
//!   of the association methods of Section 3.2 (`robosoccer bench`).

pub mod bench;
pub mod figures;
pub mod images;
pub mod scenario;
mod senses;
