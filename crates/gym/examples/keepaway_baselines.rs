//! Mean hold times of the benchmark's fixed keeper policies on `robosoccer/Keepaway-v0`:
//! `cargo run --release -p robosoccer-gym --example keepaway_baselines -- [EPISODES] [SEED]`
//! (the docs' table uses 200 episodes from seed 1 000 000).

use gym::keepaway::evaluate;
use gym::{KeepawayConfig, KeeperPolicy};

fn main() {
    let mut args = std::env::args().skip(1);
    let episodes = args.next().and_then(|a| a.parse().ok()).unwrap_or(200u64);
    let seed = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000u64);
    let config = KeepawayConfig::default();
    for name in KeeperPolicy::NAMES {
        let Ok(policy) = KeeperPolicy::parse(name) else {
            continue;
        };
        match evaluate(&config, policy, episodes, seed) {
            Ok(held) => {
                let n = held.len() as f64;
                let mean = held.iter().sum::<f64>() / n;
                let var = held.iter().map(|h| (h - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
                let half = 1.96 * (var / n).sqrt();
                println!("{name:12} {mean:6.2} s +- {half:.2} (95 %, {episodes} episodes)");
            }
            Err(e) => eprintln!("error: {e}"),
        }
    }
}
