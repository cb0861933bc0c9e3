//! The command server soak (docs/robustness.md): a million hostile datagrams over loopback
//! while the server serves a real agent, memory sampled along the way.
//!
//! `cargo run --release -p robosoccer-command --example soak_server -- [COUNT] [SEED]`
#[path = "../tests/soak/mod.rs"]
mod soak;

fn main() -> std::process::ExitCode {
    let mut args = std::env::args().skip(1);
    let count: u64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let seed: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1);
    match soak::flood(count, (count / 20).max(1), seed) {
        Ok(f) => {
            println!(
                "sent {} datagrams in {} frames: {} agent commands accepted, {} datagrams refused",
                f.sent, f.frames, f.accepted, f.rejected
            );
            println!(
                "rss kB every {} datagrams: {:?}",
                (count / 20).max(1),
                f.rss_kb
            );
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}
