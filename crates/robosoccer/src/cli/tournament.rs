//! `robosoccer tournament`: many seeded matches in parallel, and shard reports merged.

use super::args::{parse_duration, parse_seed, MatchOptions};
use super::fail;
use clap::builder::PossibleValuesParser;
use clap::{Args, Subcommand};
use engine::tournament::{self, Shard, TournamentReport};
use engine::MatchConfig;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct TournamentArgs {
    #[command(subcommand)]
    merge: Option<TournamentCommand>,
    /// The team under test (plays blue, kicks off).
    #[arg(long, default_value = "cmunited", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    home: String,
    /// Opponents, comma-separated.
    #[arg(long, default_value = "chaser", value_delimiter = ',', value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    away: Vec<String>,
    /// Games per opponent.
    #[arg(long, default_value_t = 100)]
    games: u64,
    /// Threads (default: one per core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Seed of game 0; game g is played with seed S + g.
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
    /// Match length in seconds (default: the profile's, 600).
    #[arg(long, value_name = "SECONDS", value_parser = parse_duration)]
    duration: Option<f64>,
    /// Play only the games g with g % N == I (0 <= I < N).
    #[arg(long, value_name = "I/N", default_value = "0/1", value_parser = Shard::parse)]
    shard: Shard,
    #[command(flatten)]
    options: MatchOptions,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write the JSON report to FILE, whole or not at all (a temporary file renamed
    /// into place: a tournament killed before its end leaves no torn report to merge).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

#[derive(Subcommand)]
enum TournamentCommand {
    /// Add up the JSON reports of shards of one tournament.
    Merge {
        /// JSON files written by `tournament --shard I/N --json`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
        /// Also write the merged JSON report to FILE, whole or not at all.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
}

pub fn run(args: TournamentArgs) -> ExitCode {
    if let Some(TournamentCommand::Merge { files, json, out }) = args.merge {
        return merge(&files, json, out.as_deref());
    }
    let base = MatchConfig {
        home: args.home.clone(),
        seed: args.seed,
        duration: args.duration,
        ..MatchConfig::default()
    };
    let base = match args.options.apply(base) {
        Ok(config) => config,
        Err(e) => return fail(e, 2),
    };
    let t = tournament::Tournament {
        base,
        opponents: args.away.clone(),
        games: args.games,
        shard: args.shard,
    };
    let total = (0..args.games).filter(|g| args.shard.plays(*g)).count() * args.away.len();
    let bar = super::games_bar(total as u64);
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
    {
        Ok(pool) => pool,
        Err(e) => {
            return fail(
                format!("cannot start {} threads: {e}", args.jobs.unwrap_or(0)),
                2,
            )
        }
    };
    let result = pool.install(|| tournament::play(&t, || bar.inc(1)));
    bar.finish_and_clear();
    match result {
        Ok(report) => print(&report, args.json, args.out.as_deref()),
        Err(e) => fail(e, 2),
    }
}

/// Prints the report, and writes it to `out` if asked.
fn print(report: &TournamentReport, json: bool, out: Option<&Path>) -> ExitCode {
    if json {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.table());
    }
    if let Some(path) = out {
        if let Err(e) = engine::writers::write_atomically(path, report.to_json().as_bytes()) {
            return fail(format!("cannot write {}: {e}", path.display()), 1);
        }
    }
    ExitCode::SUCCESS
}

fn merge(files: &[PathBuf], json: bool, out: Option<&Path>) -> ExitCode {
    let mut reports = Vec::new();
    for path in files {
        let name = path.display().to_string();
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) => return fail(format!("cannot read {name}: {e}"), 2),
        };
        match serde_json::from_str::<TournamentReport>(&text) {
            Ok(report) => reports.push((name, report)),
            Err(e) => return fail(format!("{name}: not a tournament report: {e}"), 2),
        }
    }
    match tournament::merge(&reports) {
        Ok(report) => print(&report, json, out),
        Err(e) => fail(e, 2),
    }
}
