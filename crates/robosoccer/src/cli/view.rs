//! `robosoccer view FILE`: a recorded match in the web viewer.

use super::args::parse_view_speed;
use super::{announce, fail};
use clap::Args;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct ViewArgs {
    /// Our match log (`match --record FILE`) or an SSL log file (plain or gzip).
    file: PathBuf,
    /// Where the page is served.
    #[arg(long, default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// The starting speed, match seconds per wall second (0.25 to 8).
    #[arg(long, default_value_t = 1.0, value_parser = parse_view_speed)]
    speed: f64,
}

pub fn run(args: ViewArgs) -> ExitCode {
    let recording = match viewer::load_recording(&args.file) {
        Ok(recording) => recording,
        Err(e) => return fail(e, 2),
    };
    let frames = recording.frames.len();
    let announced = |addr| announce(addr, &format!(" ({frames} frames)"));
    match viewer::recording::replay(&recording, args.addr, args.speed, announced, || false) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e, 2),
    }
}
