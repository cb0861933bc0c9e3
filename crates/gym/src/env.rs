//! What every environment offers a learner: reset with a seed, observe into a buffer,
//! step with one row of numbers as the action.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What one step gave.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Step {
    pub reward: f64,
    /// The episode ended by its own rules (a taker touched the ball, a goal).
    pub terminated: bool,
    /// The episode was cut off by its time limit.
    pub truncated: bool,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvError {
    #[error("action {0} is not one of 0..{1}")]
    BadAction(f64, usize),
    #[error("action holds {0} numbers, expected {1}")]
    ActionLength(usize, usize),
    #[error("action value {0} is not finite")]
    NotFinite(f64),
    #[error("the episode is over: reset the environment before stepping it")]
    EpisodeOver,
    #[error("{0}")]
    Config(String),
}

/// A learning environment stepped by one row of numbers.
pub trait Env: Send {
    /// Numbers in one observation.
    fn observation_len(&self) -> usize;
    /// Numbers in one action row.
    fn action_len(&self) -> usize;
    /// Starts an episode. `Some(seed)` restarts the environment's seed stream (the same
    /// seed gives the same episodes); `None` goes on with the stream.
    fn reset(&mut self, seed: Option<u64>);
    /// Writes the current observation into `out` (`observation_len` numbers).
    fn observe(&self, out: &mut [f32]);
    fn step(&mut self, action: &[f64]) -> Result<Step, EnvError>;
}

/// The seed stream of an environment: one seed per episode, drawn from the seed given
/// at the last reset.
#[derive(Debug, Clone)]
pub(crate) struct Seeds(ChaCha8Rng);

impl Seeds {
    pub fn new(seed: u64) -> Seeds {
        Seeds(ChaCha8Rng::seed_from_u64(seed))
    }

    /// The next episode's seed, after restarting the stream at `seed` if given.
    pub fn episode(&mut self, seed: Option<u64>) -> u64 {
        if let Some(s) = seed {
            *self = Seeds::new(s);
        }
        self.0.next_u64()
    }
}

/// The one number of a discrete action row, checked against `0..n`.
pub(crate) fn discrete(action: &[f64], n: usize) -> Result<usize, EnvError> {
    let [a] = action else {
        return Err(EnvError::ActionLength(action.len(), 1));
    };
    if !a.is_finite() || a.fract() != 0.0 || *a < 0.0 || *a >= n as f64 {
        return Err(EnvError::BadAction(*a, n));
    }
    Ok(*a as usize)
}

/// The numbers of a continuous action row, checked for length and finiteness.
pub(crate) fn continuous(action: &[f64], len: usize) -> Result<&[f64], EnvError> {
    if action.len() != len {
        return Err(EnvError::ActionLength(action.len(), len));
    }
    if let Some(a) = action.iter().find(|a| !a.is_finite()) {
        return Err(EnvError::NotFinite(*a));
    }
    Ok(action)
}
