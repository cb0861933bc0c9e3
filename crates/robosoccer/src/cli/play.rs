//! `robosoccer play`: a team as an SSL client of a simulator or a real field, or as a
//! FIRASim client (VSS).

use super::args::{
    field_names, field_profile, parse_duration, parse_latency, team_color, team_colors, TeamArgs,
};
use super::{announce, fail};
use clap::{Args, ValueEnum};
use field::TeamColor;
use ssl_bridge::play::{PlayConfig, SimulatorKind};
use std::net::SocketAddr;
use std::process::ExitCode;

#[derive(Clone, Copy, ValueEnum)]
enum SimulatorArg {
    /// The SSL simulation protocol (ER-Force simulator, grSim, `sim --serve`).
    SslSim,
    /// grSim's own packets.
    Grsim,
    /// FIRASim (VSS): Environment in, wheel speeds out.
    Firasim,
}

#[derive(Clone, Copy, ValueEnum)]
enum SideArg {
    /// The -x half.
    Negative,
    /// The +x half.
    Positive,
}

#[derive(Args)]
pub struct PlayArgs {
    #[arg(long, value_parser = team_colors())]
    team: String,
    #[command(flatten)]
    brain: TeamArgs,
    /// SSL vision (SSL_WrapperPacket), or FIRASim's Environment with `--simulator
    /// firasim`: multicast group or unicast address to bind (default 224.5.23.2:10006,
    /// FIRASim's 224.0.0.1:10002).
    #[arg(long)]
    vision: Option<SocketAddr>,
    /// The game controller's Referee stream; without one, plays as after FORCE_START.
    #[arg(long)]
    referee: Option<SocketAddr>,
    /// Where the robot commands go (default: the simulator's port for the team).
    #[arg(long)]
    commands: Option<SocketAddr>,
    #[arg(long, value_enum, default_value = "ssl-sim")]
    simulator: SimulatorArg,
    /// The field until the vision's geometry (FIRASim: its Field message) says otherwise
    /// (default robocup97; vss-3v3 with `--simulator firasim`).
    #[arg(long, value_parser = field_names())]
    field: Option<String>,
    /// VSSReferee's commands (FIRASim only; 224.5.23.2:10003 when no ADDR is given): obey
    /// STOP, HALT, GAME_ON and answer restarts with placements.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "224.5.23.2:10003")]
    vss_referee: Option<SocketAddr>,
    /// Where placements for VSSReferee go.
    #[arg(long, default_value = "224.5.23.2:10004")]
    vss_placement: SocketAddr,
    /// The half the team defends (FIRASim; default: where its robots stand at the first
    /// frame).
    #[arg(long, value_enum)]
    defend: Option<SideArg>,
    /// Stop after this many seconds of vision time.
    #[arg(long, value_parser = parse_duration)]
    duration: Option<f64>,
    /// The network interface (IPv4 address) for multicast.
    #[arg(long)]
    interface: Option<std::net::Ipv4Addr>,
    /// Serve the web viewer at ADDR (127.0.0.1:8080 when no ADDR is given): the team's
    /// own picture of the game, with what its robots think.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8080")]
    view: Option<SocketAddr>,
    /// Play without the kicker, as the paper's robots did (they knocked the ball by
    /// driving through it).
    #[arg(long)]
    no_kick: bool,
    /// The real loop's delays for the team to predict over, as for `match --latency`: it
    /// decides on its world model predicted to when its commands act, `vision` (for SSL
    /// vision, at least each packet's own capture-to-send time) plus `command` plus half
    /// of `jitter` after the capture. 0 decides on each frame as it was captured.
    #[arg(long, value_name = "SPEC", default_value = "0", value_parser = parse_latency)]
    latency: sim::Latency,
    /// Write the game as our match log: the scene, then every frame with the team's world
    /// model, each robot's position, mode and target, the wheel speeds sent, what the
    /// simulator's vision reported and the referee's commands, one JSON object a line
    /// (`robosoccer view FILE`).
    #[arg(long, value_name = "FILE")]
    record: Option<std::path::PathBuf>,
    #[arg(long)]
    json: bool,
}

pub fn run(args: PlayArgs) -> ExitCode {
    let default_field = match args.simulator {
        SimulatorArg::Firasim => "vss-3v3",
        _ => "robocup97",
    };
    let field = match field_profile(args.field.as_deref().unwrap_or(default_field)) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    let options = match args.brain.options() {
        Ok(options) => options,
        Err(e) => return fail(e, 2),
    };
    let team = team_color(&args.team);
    let simulator = match args.simulator {
        SimulatorArg::SslSim => SimulatorKind::SslSim,
        SimulatorArg::Grsim => SimulatorKind::Grsim,
        SimulatorArg::Firasim => return run_firasim(args, field, options, team),
    };
    if args.vss_referee.is_some() || args.defend.is_some() {
        return fail("--vss-referee and --defend are for --simulator firasim", 2);
    }
    let default_port = match (simulator, team) {
        (SimulatorKind::Grsim, _) => 20011,
        (_, TeamColor::Blue) => 10301,
        (_, TeamColor::Yellow) => 10302,
    };
    if args.referee.is_none() {
        eprintln!("no referee stream (--referee): playing as after FORCE_START");
    }
    let config = PlayConfig {
        team,
        team_name: args.brain.team_name,
        options,
        vision: args
            .vision
            .unwrap_or(SocketAddr::from(([224, 5, 23, 2], 10006))),
        referee: args.referee,
        commands: args
            .commands
            .unwrap_or(SocketAddr::from(([127, 0, 0, 1], default_port))),
        simulator,
        field,
        duration: args.duration,
        vision_timeout: std::time::Duration::from_secs(5),
        interface: args.interface,
        view: args.view,
        kick: !args.no_kick,
        latency: args.latency,
        record: args.record,
    };
    match ssl_bridge::play::play(&config, |addr| announce(addr, "")) {
        Ok(report) => {
            if let Some(e) = &report.record_error {
                eprintln!("error: {e} (the game played on)");
            }
            if args.json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                println!(
                    "{} vision packets ({:.1} Hz), {} referee packets, {} robot commands sent, field {}",
                    report.vision_packets, report.vision_rate_hz, report.referee_packets, report.commands_sent, report.field
                );
                let seen = &report.seen;
                println!(
                    "{} frames played, every own robot held in at least {:.1} % of them, {:.1} m travelled, goals seen {}-{}",
                    seen.frames_played,
                    100.0 * seen.worst_held_share(),
                    seen.own_travel_mm / 1000.0,
                    seen.goals_seen[0],
                    seen.goals_seen[1]
                );
            }
            recorded(
                config.record.as_deref(),
                report.recorded_frames,
                report.record_error.is_some(),
                args.json,
            )
        }
        Err(e) => fail(e, 2),
    }
}

/// Says where the match log went (`--record`, not with `--json`); a log that failed to
/// be written fails the run (the game itself played on).
fn recorded(path: Option<&std::path::Path>, frames: u64, failed: bool, json: bool) -> ExitCode {
    if let (Some(path), false) = (path, json) {
        println!("{frames} frames recorded in {}", path.display());
    }
    if failed {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// `play --simulator firasim`: a VSS team in FIRASim, under VSSReferee when asked.
fn run_firasim(
    args: PlayArgs,
    field: field::FieldProfile,
    options: team::TeamOptions,
    team: TeamColor,
) -> ExitCode {
    use vss_bridge::play::{PlayConfig, Side};
    if args.referee.is_some() || args.view.is_some() {
        return fail(
            "--referee and --view are for SSL simulators (VSS: --vss-referee)",
            2,
        );
    }
    let default = |addr: &str| addr.parse::<SocketAddr>().ok();
    let (Some(environment), Some(commands)) = (
        args.vision.or(default(vss::net::defaults::ENVIRONMENT)),
        args.commands.or(default(vss::net::defaults::COMMANDS)),
    ) else {
        return fail("bad default address", 2);
    };
    if args.vss_referee.is_none() {
        eprintln!("no referee (--vss-referee): playing throughout");
    }
    let config = PlayConfig {
        team,
        team_name: args.brain.team_name,
        options,
        environment,
        commands,
        referee: args.vss_referee.map(|r| (r, args.vss_placement)),
        defend: args.defend.map(|side| match side {
            SideArg::Negative => Side::Negative,
            SideArg::Positive => Side::Positive,
        }),
        field,
        duration: args.duration,
        timeout: std::time::Duration::from_secs(5),
        interface: args.interface,
        latency: args.latency,
        record: args.record,
    };
    match vss_bridge::play::play(&config) {
        Ok(report) => {
            if let Some(e) = &report.record_error {
                eprintln!("error: {e} (the game played on)");
            }
            if args.json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                println!(
                    "{} environments, {} referee commands, {} placements, {} wheel commands sent, field {}, goals {} - {}",
                    report.environments, report.referee_commands, report.placements_sent, report.commands_sent, report.field, report.goals[0], report.goals[1]
                );
            }
            recorded(
                config.record.as_deref(),
                report.recorded_frames,
                report.record_error.is_some(),
                args.json,
            )
        }
        Err(e) => fail(e, 2),
    }
}
