//! `robosoccer server`: the command server for a match whose brains are agent processes
//! started elsewhere (`robosoccer agent`).

use super::args::{parse_positive, FixtureArgs, MatchOptions, ServerOptions};
use super::fail;
use clap::Args;
use engine::agents::Agents;
use engine::{Match, MatchConfig};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ServerArgs {
    #[command(flatten)]
    fixture: FixtureArgs,
    #[command(flatten)]
    options: MatchOptions,
    #[command(flatten)]
    server: ServerOptions,
    /// Where the server listens for agents.
    #[arg(long, default_value = "127.0.0.1:10400")]
    listen: SocketAddr,
    /// Files holding each team's key (hex): blue's, then yellow's.
    #[arg(long, value_name = "FILE", required = true)]
    blue_key_file: PathBuf,
    #[arg(long, value_name = "FILE", required = true)]
    yellow_key_file: PathBuf,
    /// How long to wait for every agent to join, seconds.
    #[arg(long, default_value_t = 60.0, value_parser = parse_positive)]
    join_wait: f64,
    #[arg(long)]
    json: bool,
}

pub fn run(args: ServerArgs) -> ExitCode {
    let read_key = |path: &PathBuf| {
        std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let keys = match (
        read_key(&args.blue_key_file),
        read_key(&args.yellow_key_file),
    ) {
        (Ok(b), Ok(y)) => [b.trim().to_string(), y.trim().to_string()],
        (Err(e), _) | (_, Err(e)) => return fail(e, 2),
    };
    let agents = Agents::External {
        server: args.server.config(args.listen, args.fixture.seed),
        keys,
        join_wait: std::time::Duration::from_secs_f64(args.join_wait),
    };
    let config = match args.options.apply(MatchConfig {
        agents,
        ..args.fixture.config()
    }) {
        Ok(config) => config,
        Err(e) => return fail(e, 2),
    };
    let game = match Match::new(config) {
        Ok(game) => game,
        Err(e) => return fail(e, 2),
    };
    let report = game.run(|_| {});
    if args.json {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.summary());
    }
    ExitCode::SUCCESS
}
