//! Steps a second of the environments in Rust, without Python: one Score-v0 on one
//! thread, and a batch of them on every core.
//! `cargo run --release -p robosoccer-gym --example gym_bench -- [SECONDS] [ENVS]`

use gym::batch::Outputs;
use gym::{Batch, Env, Score, ScoreConfig};
use std::time::Instant;

fn main() -> Result<(), gym::EnvError> {
    let mut args = std::env::args().skip(1);
    let seconds: f64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(3.0);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(64);
    let mut env = Score::new(ScoreConfig::default(), 1)?;
    let mut obs = vec![0.0; env.observation_len()];
    let (start, mut steps) = (Instant::now(), 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        let s = env.step(&[0.8, 0.9])?;
        env.observe(&mut obs);
        if s.terminated || s.truncated {
            env.reset(None);
        }
        steps += 1;
    }
    let single = steps as f64 / start.elapsed().as_secs_f64();
    println!("score, one env:        {single:9.0} steps/s");

    let envs = (0..n as u64)
        .map(|i| Score::new(ScoreConfig::default(), i))
        .collect::<Result<Vec<_>, _>>()?;
    let mut batch = Batch::new(envs)?;
    let mut obs = vec![0.0; n * batch.observation_len()];
    let actions: Vec<f64> = (0..n).flat_map(|_| [0.8, 0.9]).collect();
    let (mut rewards, mut term, mut trunc) = (vec![0.0; n], vec![false; n], vec![false; n]);
    batch.reset(Some(1), &mut obs);
    let (start, mut steps) = (Instant::now(), 0u64);
    while start.elapsed().as_secs_f64() < seconds {
        batch.step(
            &actions,
            Outputs {
                observations: &mut obs,
                rewards: &mut rewards,
                terminated: &mut term,
                truncated: &mut trunc,
            },
        )?;
        steps += n as u64;
    }
    let vector = steps as f64 / start.elapsed().as_secs_f64();
    println!(
        "score, batch of {n}:    {vector:9.0} steps/s ({} threads)",
        rayon::current_num_threads()
    );
    Ok(())
}
