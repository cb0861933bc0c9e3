//! `robosoccer tune`: the paper's next step, learning, as a search over the locker-room
//! agreement (section 4.2: the positions, formations and constants every robot knows
//! before the match). CMA-ES proposes agreements; each is scored by the mean goal
//! difference of seeded tournaments against a list of opponents, every candidate of a
//! generation on the same seeds; the best agreement is evaluated on seeds never used
//! while tuning.
//!
//! # Layout
//!
//! - [`space`]: the search-space file (which numbers, which bounds) and the agreement a
//!   point stands for.
//! - [`search`]: CMA-ES asked and told through a history, so that a tune resumes and
//!   shards.
//! - [`tuner`]: the games: generations, shards and their merge, the final evaluation.
//! - [`files`]: the tune's directory (state, parts, best agreement, final report).
//! - [`curve`]: the learning curve as a PNG.

pub mod curve;
pub mod files;
pub mod search;
pub mod space;
pub mod tuner;

pub use space::{Param, SearchSpace, SpaceError};
pub use tuner::{
    describe, FinalEvaluation, Generation, Part, Setup, Step, TuneError, TuneState, Tuner,
};
