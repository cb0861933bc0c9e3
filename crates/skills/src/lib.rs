//! Single-agent skills (paper section 4.1).
//!
//! # Layout
//!
//! - [`reactive_control`]: the reactive non-holonomic control law and go-to-point.

pub mod reactive_control;

pub use reactive_control::{go_to_point, within_limits, ControlGains, SkillError};
