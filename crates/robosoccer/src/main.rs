//! The `robosoccer` command: it parses the command line and hands each subcommand to its
//! module in [`cli`]; the work is done in the library crates (see the README's layout).

mod cli;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "robosoccer",
    version,
    about = "CMUnited-97 small-size robot soccer, simulated and SSL-ready"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Play one match headless and report it.
    Match(cli::game::MatchArgs),
    /// Measure whole-pipeline speed: simulated seconds per wall second.
    Bench(cli::bench::BenchArgs),
    /// Track a recorded stream of detection frames (JSON lines) and print the tracks.
    Track(cli::track::TrackArgs),
    /// The overhead camera and the colour vision pipeline.
    #[command(subcommand)]
    Vision(cli::vision::VisionCommand),
    /// Run a skill scenario over seeded random trials in the simulator.
    Scenario(cli::scenario::ScenarioArgs),
    /// Draw one trial of a skill as the paper's figures do.
    Plot(cli::scenario::PlotArgs),
    /// Our simulator as an SSL simulator for other software (`sim --serve`).
    Sim(cli::sim::SimArgs),
    /// A team as an SSL client: SSL vision and referee in, robot commands to an SSL
    /// simulator (grSim, the ER-Force simulator, `robosoccer sim --serve`).
    Play(cli::play::PlayArgs),
    /// Read SSL log files (plain or gzip): `log info FILE`, `log dump FILE`.
    #[command(subcommand)]
    Log(cli::log::LogCommand),
    /// Run the command server for a match whose brains are agent processes started
    /// elsewhere (`robosoccer agent`), and report the match.
    Server(cli::server::ServerArgs),
    /// One robot's brain as its own process, playing through a command server.
    Agent(cli::agent::AgentArgs),
    /// Replay a recorded match in the web viewer: our match log (`match --record`) or
    /// an SSL log file.
    View(cli::view::ViewArgs),
    /// Play many seeded matches against one or more opponents, in parallel, and report
    /// the standings (`tournament merge FILES...` adds up shard reports).
    Tournament(cli::tournament::TournamentArgs),
    /// Tune the locker-room agreement with CMA-ES: candidates scored by seeded
    /// tournaments, the best evaluated on fresh seeds (`--shard`, `--merge` to spread it).
    Tune(cli::tune::TuneArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            if matches!(
                err.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = err.print();
                return if err.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    ExitCode::from(2)
                } else {
                    ExitCode::SUCCESS
                };
            }
            eprintln!("{}", cli::one_line(&err, &Cli::command()));
            return ExitCode::from(2);
        }
    };
    let Some(command) = cli.command else {
        print!("{}", cli::OVERVIEW);
        return ExitCode::SUCCESS;
    };
    match command {
        Command::Match(args) => cli::game::run(args),
        Command::Bench(args) => cli::bench::run(args),
        Command::Track(args) => cli::track::run(args),
        Command::Vision(command) => cli::vision::run(command),
        Command::Scenario(args) => cli::scenario::run(args),
        Command::Plot(args) => cli::scenario::plot(args),
        Command::Sim(args) => cli::sim::run(args),
        Command::Play(args) => cli::play::run(args),
        Command::Log(command) => cli::log::run(command),
        Command::Server(args) => cli::server::run(args),
        Command::Agent(args) => cli::agent::run(args),
        Command::View(args) => cli::view::run(args),
        Command::Tournament(args) => cli::tournament::run(args),
        Command::Tune(args) => cli::tune::run(args),
    }
}
