//! `robosoccer sim --serve`: our simulator as an SSL simulator for other software.

use super::args::{field_names, field_profile, parse_duration, parse_positive, parse_seed};
use super::fail;
use clap::{Args, ValueEnum};
use std::net::SocketAddr;
use std::process::ExitCode;

#[derive(Args)]
pub struct SimArgs {
    /// Serve: publish SSL vision and referee, take RobotControl (required: the only mode).
    #[arg(long, required = true)]
    serve: bool,
    /// The protocol served: SSL (vision, referee, simulation protocol, grSim packets) or
    /// FIRASim's (Environment out, Packet in).
    #[arg(long, value_enum, default_value = "ssl")]
    protocol: Protocol,
    #[arg(long, default_value = "robocup97", value_parser = field_names())]
    field: String,
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
    /// Match length in seconds (default: the profile's).
    #[arg(long, value_parser = parse_duration)]
    duration: Option<f64>,
    /// Where detections go: a multicast group or unicast addresses, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "224.5.23.2:10020")]
    vision_to: Vec<SocketAddr>,
    /// Where the referee's messages go, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "224.5.23.1:10003")]
    referee_to: Vec<SocketAddr>,
    /// Where blue's and yellow's RobotControl are received.
    #[arg(long, default_value = "127.0.0.1:10301")]
    blue_control: SocketAddr,
    #[arg(long, default_value = "127.0.0.1:10302")]
    yellow_control: SocketAddr,
    /// Where SimulatorCommand (teleports, simulation speed) is received.
    #[arg(long, default_value = "127.0.0.1:10300")]
    simulator_control: SocketAddr,
    /// Where grSim packets (commands, replacements) are received.
    #[arg(long, default_value = "127.0.0.1:20011")]
    grsim: SocketAddr,
    /// FIRASim: where each Environment goes, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "224.0.0.1:10002")]
    environment_to: Vec<SocketAddr>,
    /// FIRASim: where Packets (wheel commands, replacements) are received.
    #[arg(long, default_value = "0.0.0.0:20011")]
    packets: SocketAddr,
    /// Simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0, value_parser = parse_positive)]
    speed: f64,
    /// Wait each frame (up to 200 ms) for the commands of every team heard from so far.
    #[arg(long)]
    lockstep: bool,
    /// Where the detections come from: truth with noise, or the simulated camera and
    /// colour vision (robocup97).
    #[arg(long, value_enum, default_value = "detections")]
    vision: ServeVision,
    /// The network interface (IPv4 address) for multicast.
    #[arg(long)]
    interface: Option<std::net::Ipv4Addr>,
    /// Faults struck on the published vision (SSL detections, FIRASim environments) and
    /// on blue's commands, as for `match --faults` but without brain-crash.
    #[arg(long, value_name = "SPEC", default_value = "", value_parser = super::args::parse_faults)]
    faults: faults::FaultSpec,
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Protocol {
    Ssl,
    Firasim,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ServeVision {
    Detections,
    Camera,
}

pub fn run(args: SimArgs) -> ExitCode {
    let field = match field_profile(&args.field) {
        Ok(f) => f,
        Err(e) => return fail(e, 2),
    };
    if args.protocol == Protocol::Firasim {
        return serve_firasim(args, field);
    }
    let config = ssl_bridge::serve::ServeConfig {
        field,
        seed: args.seed,
        vision_to: args.vision_to,
        referee_to: args.referee_to,
        control: [args.blue_control, args.yellow_control],
        simulator_control: args.simulator_control,
        grsim: args.grsim,
        speed: args.speed,
        duration: args.duration,
        noise: sim::DetectionNoise::default(),
        interface: args.interface,
        lockstep: args.lockstep,
        camera: args.vision == ServeVision::Camera,
        faults: args.faults,
    };
    match ssl_bridge::serve::serve(&config) {
        Ok(report) => {
            if args.json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                println!(
                    "served {} frames; blue {} - {} yellow; commands applied: blue {}, yellow {}; {} bad datagrams",
                    report.frames, report.score[0], report.score[1], report.commands[0], report.commands[1], report.bad_datagrams
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(e, 2),
    }
}

/// `sim --serve --protocol firasim`: our simulator as a drop-in FIRASim.
fn serve_firasim(args: SimArgs, field: field::FieldProfile) -> ExitCode {
    if args.vision == ServeVision::Camera {
        return fail("--vision camera is for the SSL protocol", 2);
    }
    let config = vss_bridge::serve::ServeConfig {
        field,
        seed: args.seed,
        environment_to: args.environment_to,
        commands: args.packets,
        speed: args.speed,
        lockstep: args.lockstep,
        duration: args.duration,
        interface: args.interface,
        faults: args.faults,
    };
    match vss_bridge::serve::serve(&config) {
        Ok(report) => {
            if args.json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                println!(
                    "served {} steps ({:.0} a second); blue {} - {} yellow; wheel commands: blue {}, yellow {}; {} replacements, {} bad datagrams",
                    report.steps, report.steps_per_second, report.goals[0], report.goals[1], report.commands[0], report.commands[1], report.replacements, report.bad_datagrams
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => fail(e, 2),
    }
}
