//! `robosoccer track`: a recorded stream of detection frames (JSON lines or an SSL log)
//! tracked offline.

use super::args::{field_names, field_profile, parse_horizon};
use super::fail;
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use tracking::recorded::{self, TrackedFrame};
use tracking::{Association, TrackerConfig};

#[derive(Args)]
pub struct TrackArgs {
    /// Detection frames, one JSON object per line (`-` for standard input), or with
    /// --log an SSL log file.
    input: PathBuf,
    /// The input is an SSL log file (plain or gzip): its vision records are tracked.
    #[arg(long)]
    log: bool,
    /// Predict the ball this many seconds ahead.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.5, value_parser = parse_horizon)]
    predict: f64,
    /// How detections are matched to robots.
    #[arg(long, default_value = "gated", value_parser = PossibleValuesParser::new(Association::NAMES).try_map(|s| s.parse::<Association>()))]
    assoc: Association,
    /// Field profile (the frame rate and the robots' top speed).
    #[arg(long, default_value = "robocup97", value_parser = field_names())]
    field: String,
    /// Robots per team to look for at the start (default: the field profile's).
    #[arg(long, value_name = "N")]
    robots: Option<usize>,
    /// Print one JSON object per frame instead of a line of text.
    #[arg(long)]
    json: bool,
}

pub fn run(args: TrackArgs) -> ExitCode {
    let profile = match field_profile(&args.field) {
        Ok(f) => f.profile(),
        Err(e) => return fail(e, 2),
    };
    let config = TrackerConfig {
        association: args.assoc,
        ..TrackerConfig::for_profile(&profile)
    };
    let name = args.input.display().to_string();
    let log = if args.log {
        match ssl::log::open(&args.input) {
            Ok(log) => Some(log),
            Err(e) => return fail(format!("{name}: {e}"), 2),
        }
    } else {
        None
    };
    let reader: Box<dyn BufRead> = if log.is_some() {
        Box::new(std::io::empty())
    } else if name == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        match File::open(&args.input) {
            Ok(file) => Box::new(BufReader::new(file)),
            Err(e) => return fail(format!("cannot read {name}: {e}"), 2),
        }
    };
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut broken_pipe = false;
    let per_team = args.robots.unwrap_or(profile.robots_per_team);
    let mut emit = |frame: &TrackedFrame| {
        let line = if args.json {
            serde_json::to_string(frame).unwrap_or_default()
        } else {
            frame.summary()
        };
        if !broken_pipe && writeln!(out, "{line}").is_err() {
            broken_pipe = true;
        }
    };
    let result = match log {
        Some(log) => recorded::track_frames(
            ssl::convert::log_frames(log),
            &profile,
            config,
            args.predict,
            per_team,
            &mut emit,
        ),
        None => recorded::track_lines(reader, &profile, config, args.predict, per_team, &mut emit),
    };
    let _ = out.flush();
    match result {
        Ok(skipped) if skipped.is_empty() => ExitCode::SUCCESS,
        Ok(skipped) => {
            for s in &skipped {
                eprintln!("{name}:{}: skipped: {}", s.line, s.reason);
            }
            let what = if args.log { "record" } else { "line" };
            eprintln!("{name}: {} {what}(s) skipped", skipped.len());
            ExitCode::from(1)
        }
        Err(e) => fail(format!("reading {name}: {e}"), 2),
    }
}
