//! `robosoccer scenario` and `robosoccer plot`: the skills over seeded trials, and one
//! trial drawn as the paper's figures draw it.

use super::args::parse_seed;
use super::fail;
use clap::{Args, ValueEnum};
use skills::ControlGains;
use std::path::PathBuf;
use std::process::ExitCode;
use tools::scenario::{self, Traced};

#[derive(Clone, Copy, ValueEnum)]
enum ScenarioName {
    Goto,
    Avoid,
    AvoidMoving,
    Unstick,
    Collect,
    CollectMoving,
    Intercept,
}

#[derive(Args)]
pub struct ScenarioArgs {
    /// The scenario.
    #[arg(value_enum)]
    name: ScenarioName,
    #[arg(long, default_value_t = 100)]
    trials: usize,
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
    /// Control gains (TOML: alpha, beta, beta0, slow_radius, arrival_tolerance; any key
    /// alone, the rest defaults).
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
    /// The loop's latency, as for `match --latency`: the skill decides on what it saw
    /// that long ago, carried on to when its command acts (a perfect tracker's
    /// prediction), and its commands reach the wheels later.
    #[arg(long, value_name = "SPEC", default_value = "0", value_parser = super::args::parse_latency)]
    latency: sim::Latency,
    /// Print one JSON object instead of a summary line.
    #[arg(long)]
    json: bool,
}

pub fn run(args: ScenarioArgs) -> ExitCode {
    let gains = match &args.gains {
        None => ControlGains::default(),
        Some(path) => match std::fs::read_to_string(path)
            .map_err(|e| e.to_string())
            .and_then(|text| {
                toml::from_str::<ControlGains>(&text).map_err(|e| e.message().to_string())
            }) {
            Ok(g) => g,
            Err(e) => return fail(format!("{}: {e}", path.display()), 2),
        },
    };
    let (trials, seed, latency) = (args.trials, args.seed, args.latency);
    let report = match args.name {
        ScenarioName::Goto => scenario::goto(trials, seed, &gains, latency),
        ScenarioName::Avoid => scenario::avoid(trials, seed, false, &gains, latency),
        ScenarioName::AvoidMoving => scenario::avoid(trials, seed, true, &gains, latency),
        ScenarioName::Unstick => scenario::unstick(trials, seed, &gains, latency),
        ScenarioName::Collect => scenario::collect(trials, seed, false, &gains, latency),
        ScenarioName::CollectMoving => scenario::collect(trials, seed, true, &gains, latency),
        ScenarioName::Intercept => scenario::intercept(trials, seed, &gains, latency),
    };
    if args.json {
        println!("{}", serde_json::to_string(&report).unwrap_or_default());
    } else {
        println!(
            "{}: {} of {} trials ({:.1} %), {:.2} s on average; {}",
            report.scenario,
            report.successes,
            report.trials,
            100.0 * report.success_rate,
            report.mean_time_s,
            serde_json::Value::Object(report.figures.clone())
        );
    }
    ExitCode::SUCCESS
}

#[derive(Clone, Copy, ValueEnum)]
enum PlotName {
    Control,
    Collect,
    Intercept,
    Avoid,
}

#[derive(Args)]
pub struct PlotArgs {
    #[arg(value_enum)]
    name: PlotName,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
}

pub fn plot(args: PlotArgs) -> ExitCode {
    let kind = match args.name {
        PlotName::Control => Traced::Control,
        PlotName::Collect => Traced::Collect,
        PlotName::Intercept => Traced::Intercept,
        PlotName::Avoid => Traced::Avoid,
    };
    match tools::figures::plot(kind, args.seed, &args.out) {
        Ok(t) => {
            println!("wrote {} ({} frames)", args.out.display(), t.robot.len());
            ExitCode::SUCCESS
        }
        Err(e) => fail(e, 1),
    }
}
