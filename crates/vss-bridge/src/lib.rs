//! robosoccer in IEEE Very Small Size Soccer, the league the paper's robots play today:
//! the CMUnited-97 team as a FIRASim client under VSSReferee, and our simulator as a
//! drop-in FIRASim for any VSS software.
//!
//! - [`play`]: `robosoccer play --simulator firasim` (`--record FILE`: the game as our
//!   match log, [`viewer::game_log`]).
//! - [`placement`]: where our robots stand at VSSReferee's restarts.
//! - [`serve`]: `robosoccer sim --serve --protocol firasim`.

pub mod placement;
pub mod play;
pub mod serve;
