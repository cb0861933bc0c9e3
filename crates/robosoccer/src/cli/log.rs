//! `robosoccer log`: SSL log files read back (info, dump) and published again (replay).

use super::fail;
use clap::Subcommand;
use ssl_bridge::log_tools;
use std::io::{BufWriter, Write};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Subcommand)]
pub enum LogCommand {
    /// How many records of each type, the time they span, whether the file is indexed.
    Info {
        file: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Every record: offset, timestamp, type, size, and (with --json) the decoded message.
    Dump {
        file: PathBuf,
        #[arg(long)]
        json: bool,
    },
    /// Publish a log's vision, tracker and referee records again, at the recorded pace
    /// times --speed (0: as fast as possible).
    Replay {
        file: PathBuf,
        /// Where the vision (and tracker) packets go.
        #[arg(long, default_value = "224.5.23.2:10006")]
        to: SocketAddr,
        /// Where the referee packets go.
        #[arg(long, default_value = "224.5.23.1:10003")]
        referee_to: SocketAddr,
        #[arg(long, default_value_t = 1.0)]
        speed: f64,
    },
}

pub fn run(command: LogCommand) -> ExitCode {
    let (file, json, dump) = match command {
        LogCommand::Info { file, json } => (file, json, false),
        LogCommand::Dump { file, json } => (file, json, true),
        LogCommand::Replay {
            file,
            to,
            referee_to,
            speed,
        } => {
            return match log_tools::publish(&file, to, referee_to, speed) {
                Ok((sent, took)) => {
                    eprintln!(
                        "{}: {sent} records replayed in {:.1} s",
                        file.display(),
                        took.as_secs_f64()
                    );
                    ExitCode::SUCCESS
                }
                Err(
                    e @ (log_tools::LogToolError::Read { .. }
                    | log_tools::LogToolError::Send { .. }),
                ) => fail(e, 1),
                Err(e) => fail(e, 2),
            };
        }
    };
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let walked = log_tools::walk(&file, |record| {
        // A closed pipe ends the dump quietly.
        !dump || writeln!(out, "{}", log_tools::record_line(record, json)).is_ok()
    });
    let info = match walked {
        Ok(info) => info,
        Err(e) => return fail(e, 2),
    };
    if !dump {
        let text = if json {
            // Through a JSON map, so the keys come in the order they always did.
            let value = serde_json::to_value(&info).unwrap_or_default();
            format!("{value}\n")
        } else {
            info.summary()
        };
        let _ = write!(out, "{text}");
    }
    let _ = out.flush();
    match &info.error {
        Some(e) => fail(format!("{}: {e}", info.file), 1),
        None => ExitCode::SUCCESS,
    }
}
