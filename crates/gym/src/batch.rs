//! Many environments of one kind stepped together: one call steps all of them in rayon
//! threads, reading one action row per environment and writing one observation row,
//! reward and end flags per environment into flat buffers (numpy arrays, from Python).
//!
//! An environment whose episode ended is reset by the next call instead of stepped
//! (Gymnasium's "next step" autoreset): that call gives its first observation, a zero
//! reward and no end flags, and ignores its action.

use crate::env::{Env, EnvError, Step};
use rayon::prelude::*;

pub struct Batch<E: Env> {
    envs: Vec<E>,
    needs_reset: Vec<bool>,
}

/// Where [`Batch::step`] writes: one row or number per environment.
pub struct Outputs<'a> {
    pub observations: &'a mut [f32],
    pub rewards: &'a mut [f64],
    pub terminated: &'a mut [bool],
    pub truncated: &'a mut [bool],
}

impl<E: Env> Batch<E> {
    /// `envs` must not be empty; all of one configuration.
    pub fn new(envs: Vec<E>) -> Result<Batch<E>, EnvError> {
        if envs.is_empty() {
            return Err(EnvError::Config(
                "a batch needs at least one environment".into(),
            ));
        }
        let n = envs.len();
        Ok(Batch {
            envs,
            needs_reset: vec![false; n],
        })
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    pub fn observation_len(&self) -> usize {
        self.envs[0].observation_len()
    }

    pub fn action_len(&self) -> usize {
        self.envs[0].action_len()
    }

    pub fn envs(&self) -> &[E] {
        &self.envs
    }

    /// Resets every environment, environment i with `seed + i` (or going on with its
    /// own seed stream), and writes the observations.
    pub fn reset(&mut self, seed: Option<u64>, observations: &mut [f32]) {
        let len = self.observation_len();
        self.envs
            .par_iter_mut()
            .zip(observations.par_chunks_mut(len))
            .enumerate()
            .for_each(|(i, (env, obs))| {
                env.reset(seed.map(|s| s.wrapping_add(i as u64)));
                env.observe(obs);
            });
        self.needs_reset.iter_mut().for_each(|r| *r = false);
    }

    /// Steps every environment with its row of `actions`.
    pub fn step(&mut self, actions: &[f64], out: Outputs<'_>) -> Result<(), EnvError> {
        let (n, olen, alen) = (self.len(), self.observation_len(), self.action_len());
        if actions.len() != n * alen {
            return Err(EnvError::ActionLength(actions.len(), n * alen));
        }
        let results: Vec<Result<Step, EnvError>> = self
            .envs
            .par_iter_mut()
            .zip(self.needs_reset.par_iter_mut())
            .zip(actions.par_chunks(alen))
            .zip(out.observations.par_chunks_mut(olen))
            .map(|(((env, reset), action), obs)| {
                let step = if *reset {
                    env.reset(None);
                    Ok(Step::default())
                } else {
                    env.step(action)
                };
                if let Ok(s) = &step {
                    *reset = s.terminated || s.truncated;
                }
                env.observe(obs);
                step
            })
            .collect();
        for (i, result) in results.into_iter().enumerate() {
            let step = result?;
            out.rewards[i] = step.reward;
            out.terminated[i] = step.terminated;
            out.truncated[i] = step.truncated;
        }
        Ok(())
    }
}
