//! `robosoccer match`: one match, headless or in the viewer, and the files it writes.

use super::args::{parse_view_speed, FixtureArgs, MatchOptions, ServerOptions};
use super::{announce, fail};
use clap::{Args, ValueEnum};
use engine::agents::Agents;
use engine::writers::{DetectionsWriter, Writers};
use engine::{Match, MatchConfig, Perception};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Clone, Copy, ValueEnum)]
pub enum AgentsArg {
    /// Every brain in this process.
    Inprocess,
    /// One `robosoccer agent` process per robot on loopback, behind the command server.
    Process,
}

#[derive(Args)]
pub struct MatchArgs {
    #[command(flatten)]
    fixture: FixtureArgs,
    #[command(flatten)]
    options: MatchOptions,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Pace the match to the wall clock.
    #[arg(long)]
    realtime: bool,
    /// Where the robots' brains run.
    #[arg(long, value_enum, default_value = "inprocess")]
    agents: AgentsArg,
    #[command(flatten)]
    server: ServerOptions,
    /// Write every frame's detections to FILE, one JSON object per line (for
    /// `robosoccer track`; `detections` perception).
    #[arg(long, value_name = "FILE")]
    detections_out: Option<PathBuf>,
    /// Write the match as an SSL log file: vision (type 4) every frame, referee (type 3)
    /// ten times a second (`robosoccer log`, the SSL log tools).
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    /// Watch the match in the web viewer at ADDR (127.0.0.1:8080 when no ADDR is given):
    /// it plays in real time, at the speed chosen in the page, and the page stays up
    /// after the final whistle (Ctrl-C ends it).
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8080")]
    view: Option<SocketAddr>,
    /// Hand home (blue) robot ROBOT to the keyboard: arrow keys in the page and in the
    /// terminal; the match plays in real time.
    #[arg(long, value_name = "ROBOT")]
    drive: Option<u8>,
    /// Write our match log: the scene and every frame as the viewer draws it, one JSON
    /// object a line (`robosoccer view FILE`).
    #[arg(long, value_name = "FILE")]
    record: Option<PathBuf>,
    /// The viewer's starting speed, match seconds per wall second (0.25 to 8; the page
    /// changes it).
    #[arg(long, default_value_t = 1.0, value_parser = parse_view_speed)]
    speed: f64,
}

pub fn run(args: MatchArgs) -> ExitCode {
    let agents = match args.agents {
        AgentsArg::Inprocess => Agents::InProcess,
        AgentsArg::Process => match std::env::current_exe() {
            Ok(program) => Agents::Process {
                program,
                server: args
                    .server
                    .config(SocketAddr::from(([127, 0, 0, 1], 0)), args.fixture.seed),
            },
            Err(e) => {
                return fail(
                    format!("cannot find the robosoccer binary to start agents: {e}"),
                    2,
                )
            }
        },
    };
    let config = match args.options.apply(MatchConfig {
        realtime: args.realtime,
        agents,
        ..args.fixture.config()
    }) {
        Ok(config) => config,
        Err(e) => return fail(e, 2),
    };
    if args.detections_out.is_some() && config.perception == Perception::Truth {
        return fail(
            "--detections-out needs --perception detections or camera",
            2,
        );
    }
    // Files are opened before the match starts, so a bad path costs no match.
    let create = |path: &PathBuf| {
        File::create(path)
            .map(BufWriter::new)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    };
    let mut writers = Writers::default();
    if let Some(path) = &args.detections_out {
        match create(path) {
            Ok(file) => writers.add(path.clone(), Box::new(DetectionsWriter::new(file))),
            Err(e) => return fail(e, 2),
        }
    }
    if let Some(path) = &args.log {
        match create(path).and_then(|file| {
            ssl_bridge::log::SslLog::new(file)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        }) {
            Ok(log) => writers.add(path.clone(), Box::new(log)),
            Err(e) => return fail(e, 2),
        }
    }
    let game = match Match::new(config) {
        Ok(game) => game,
        Err(e) => return fail(e, 2),
    };
    let robots = game.profile().robots_per_team;
    if let Some(n) = args.drive.filter(|&n| n as usize >= robots) {
        return fail(
            format!("--drive {n}: the home team has robots 0 to {}", robots - 1),
            2,
        );
    }
    let driven = args
        .drive
        .map(|n| field::RobotId::new(field::TeamColor::Blue, n));
    if let Some(path) = &args.record {
        match create(path).and_then(|file| {
            viewer::live::MatchLog::new(file, &game, driven)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))
        }) {
            Ok(log) => writers.add(path.clone(), Box::new(log)),
            Err(e) => return fail(e, 2),
        }
    }
    let live = args.view.is_some() || args.drive.is_some();
    let mut progress = Progress::new(game.duration(), !live);
    let mut after_frame = |game: &Match| {
        writers.write_frame(game);
        progress.show(game.time());
    };
    let mut lingering = None;
    let report = if live {
        let options = viewer::live::LiveOptions {
            view: args.view,
            drive: args.drive,
            terminal_keys: true,
            speed: args.speed,
        };
        match viewer::live::live(game, &options, &mut after_frame, |addr| announce(addr, "")) {
            Ok((report, viewer)) => {
                lingering = viewer;
                report
            }
            Err(e) => return fail(e, 2),
        }
    } else {
        game.run(&mut after_frame)
    };
    progress.finish();
    if let Err(e) = writers.finish() {
        return fail(e, 1);
    }
    if args.json {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.summary());
    }
    if let Some(viewer) = lingering {
        let _ = std::io::stdout().flush();
        eprintln!(
            "the match is over; the viewer stays at http://{}/ (Ctrl-C ends it)",
            viewer.addr()
        );
        loop {
            // Nobody can change a finished match: controls are read and dropped.
            let _ = viewer.take_controls();
            std::thread::sleep(std::time::Duration::from_millis(200));
        }
    }
    ExitCode::SUCCESS
}

/// A progress bar on the terminal, shown only for runs that last more than a second.
struct Progress {
    bar: ProgressBar,
    started: Instant,
    may_show: bool,
    shown: bool,
}

impl Progress {
    fn new(duration: f64, may_show: bool) -> Progress {
        let bar = ProgressBar::with_draw_target(
            Some((duration * 1000.0) as u64),
            ProgressDrawTarget::hidden(),
        );
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {msg} simulated, {elapsed} elapsed")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Progress {
            bar,
            started: Instant::now(),
            may_show,
            shown: false,
        }
    }

    fn show(&mut self, t: f64) {
        if self.may_show && !self.shown && self.started.elapsed().as_secs_f64() > 1.0 {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        self.bar.set_position((t * 1000.0) as u64);
        self.bar.set_message(format!("{t:.0} s"));
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
