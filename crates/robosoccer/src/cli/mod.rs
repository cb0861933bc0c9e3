//! The subcommands: each module parses its own arguments and calls the library crates;
//! [`args`] holds the argument groups that several of them share.

pub mod agent;
pub mod args;
pub mod bench;
pub mod game;
pub mod log;
pub mod play;
pub mod scenario;
pub mod server;
pub mod sim;
pub mod tournament;
pub mod track;
pub mod tune;
pub mod view;
pub mod vision;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use std::fmt::Display;
use std::io::Write;
use std::net::SocketAddr;
use std::process::ExitCode;

/// Says `error: MESSAGE` on one line and gives the exit code: 2 for what the user asked
/// (flags, files, addresses), 1 for what went wrong on the way.
pub fn fail(message: impl Display, code: u8) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(code)
}

/// A progress bar counting games (`tournament`, `tune`).
pub fn games_bar(len: u64) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} games, {elapsed} elapsed, {eta} left",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// Says where the viewer is, at once (scripts and tests wait for the line).
pub fn announce(addr: SocketAddr, more: &str) {
    println!("viewer: http://{addr}/{more}");
    let _ = std::io::stdout().flush();
}

/// What `robosoccer` with no arguments prints: the commands grouped by task, with an
/// example each.
pub const OVERVIEW: &str = "\
robosoccer: the CMUnited-97 small-size robot soccer team, simulated and SSL-ready

Play and watch a match
  match                 one match: robosoccer match --home cmunited --away chaser
  match --view          in the browser: robosoccer match --view (http://127.0.0.1:8080/)
  view FILE             replay a recording: robosoccer view match.jsonl

Tournaments and ablations
  tournament            robosoccer tournament --away chaser,idle --games 100
  without an idea       robosoccer tournament --home-without passing --games 100
  tune                  CMA-ES over the agreement: robosoccer tune --space space.toml

Talk to other systems
  play                  a team in grSim: robosoccer play --team blue --vision 224.5.23.2:10020
  sim --serve           our simulator for other software: robosoccer sim --serve
  log                   SSL log files: robosoccer log info game.log
  server, agent         brains as processes: robosoccer match --agents process

Vision and tracking tools
  vision                robosoccer vision render --out frames/; robosoccer vision detect frames/*.png
  track                 robosoccer track detections.jsonl
  scenario, plot        robosoccer scenario intercept; robosoccer plot avoid --out avoid.png
  bench                 robosoccer bench

`robosoccer help COMMAND` tells every option of a command.
";

/// One line for a parse error: what was wrong and, where there is a list, the choices.
pub fn one_line(err: &clap::Error, commands: &clap::Command) -> String {
    let arg = match err.get(ContextKind::InvalidArg) {
        Some(ContextValue::String(s)) => s.clone(),
        _ => String::new(),
    };
    let value = match err.get(ContextKind::InvalidValue) {
        Some(ContextValue::String(s)) => s.clone(),
        _ => String::new(),
    };
    match err.kind() {
        ErrorKind::InvalidValue => {
            let valid = match err.get(ContextKind::ValidValue) {
                Some(ContextValue::Strings(v)) => v.join(", "),
                _ => String::new(),
            };
            if valid.is_empty() {
                format!("error: missing value for {arg}")
            } else {
                format!("error: invalid value '{value}' for {arg} (valid: {valid})")
            }
        }
        ErrorKind::ValueValidation => {
            let reason = std::error::Error::source(err)
                .map(|e| e.to_string())
                .unwrap_or_default();
            format!("error: invalid value '{value}' for {arg}: {reason}")
        }
        ErrorKind::InvalidSubcommand => {
            let valid: Vec<String> = commands
                .get_subcommands()
                .map(|c| c.get_name().to_string())
                .collect();
            let name = match err.get(ContextKind::InvalidSubcommand) {
                Some(ContextValue::String(s)) => s.clone(),
                _ => String::new(),
            };
            format!(
                "error: unknown command '{name}' (valid: {})",
                valid.join(", ")
            )
        }
        _ => {
            let text = err.render().to_string();
            let first = text.lines().next().unwrap_or("error").to_string();
            let valid = match err
                .get(ContextKind::ValidSubcommand)
                .or(err.get(ContextKind::SuggestedArg))
            {
                Some(ContextValue::Strings(v)) if !v.is_empty() => {
                    format!(" (valid: {})", v.join(", "))
                }
                Some(ContextValue::String(s)) => format!(" (did you mean {s}?)"),
                _ => String::new(),
            };
            format!("{first}{valid}")
        }
    }
}
