//! The `robosoccer` command: argument parsing and wiring only; the work is in the
//! library crates.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::{Args, CommandFactory, Parser, Subcommand, ValueEnum};
use command::ServerConfig;
use field::FieldProfile;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use robosoccer::agents::Agents;
use robosoccer::tournament::{self, Shard};
use robosoccer::{bench, camera_io, scenario, track, view, Match, MatchConfig, Perception};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use team::{Ablations, LockerRoom, TeamOptions};
use tracking::{Association, TrackerConfig};

#[derive(Parser)]
#[command(
    name = "robosoccer",
    version,
    about = "CMUnited-97 small-size robot soccer, simulated and SSL-ready"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Play one match headless and report it.
    Match(MatchArgs),
    /// Measure whole-pipeline speed: simulated seconds per wall second.
    Bench(BenchArgs),
    /// Track a recorded stream of detection frames (JSON lines) and print the tracks.
    Track(TrackArgs),
    /// The overhead camera and the colour vision pipeline.
    #[command(subcommand)]
    Vision(VisionCommand),
    /// Run a skill scenario over seeded random trials in the simulator.
    Scenario(ScenarioArgs),
    /// Draw one trial of a skill as the paper's figures do.
    Plot(PlotArgs),
    /// Our simulator as an SSL simulator for other software (`sim --serve`).
    Sim(SimArgs),
    /// A team as an SSL client: SSL vision and referee in, robot commands to an SSL
    /// simulator (grSim, the ER-Force simulator, `robosoccer sim --serve`).
    Play(PlayArgs2),
    /// Read SSL log files (plain or gzip): `log info FILE`, `log dump FILE`.
    #[command(subcommand)]
    Log(LogCommand),
    /// Run the command server for a match whose brains are agent processes started
    /// elsewhere (`robosoccer agent`), and report the match.
    Server(ServerArgs),
    /// One robot's brain as its own process, playing through a command server.
    Agent(AgentArgs),
    /// Replay a recorded match in the web viewer: our match log (`match --record`) or
    /// an SSL log file.
    View(ViewArgs),
    /// Play many seeded matches against one or more opponents, in parallel, and report
    /// the standings (`tournament merge FILES...` adds up shard reports).
    Tournament(TournamentArgs),
}

#[derive(Args)]
struct SimArgs {
    /// Serve: publish SSL vision and referee, take RobotControl (required: the only mode).
    #[arg(long, required = true)]
    serve: bool,
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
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
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ServeVision {
    Detections,
    Camera,
}

#[derive(Clone, Copy, ValueEnum)]
enum SimulatorArg {
    /// The SSL simulation protocol (ER-Force simulator, grSim, `sim --serve`).
    SslSim,
    /// grSim's own packets.
    Grsim,
}

#[derive(Args)]
struct PlayArgs2 {
    #[arg(long, value_parser = PossibleValuesParser::new(["blue", "yellow"]))]
    team: String,
    #[arg(long, default_value = "cmunited", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    team_name: String,
    /// SSL vision (SSL_WrapperPacket), multicast group or unicast address to bind.
    #[arg(long, default_value = "224.5.23.2:10006")]
    vision: SocketAddr,
    /// The game controller's Referee stream; without one, plays as after FORCE_START.
    #[arg(long)]
    referee: Option<SocketAddr>,
    /// Where the robot commands go (default: the simulator's port for the team).
    #[arg(long)]
    commands: Option<SocketAddr>,
    #[arg(long, value_enum, default_value = "ssl-sim")]
    simulator: SimulatorArg,
    /// The field until the vision's geometry says otherwise.
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
    field: String,
    /// Stop after this many seconds of vision time.
    #[arg(long, value_parser = parse_duration)]
    duration: Option<f64>,
    /// Ideas switched off (cmunited).
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    without: Ablations,
    /// The network interface (IPv4 address) for multicast.
    #[arg(long)]
    interface: Option<std::net::Ipv4Addr>,
    /// Serve the web viewer at ADDR (127.0.0.1:8080 when no ADDR is given): the team's
    /// own picture of the game, with what its robots think.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8080")]
    view: Option<SocketAddr>,
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum LogCommand {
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

#[derive(Clone, Copy, ValueEnum)]
enum AgentsArg {
    /// Every brain in this process.
    Inprocess,
    /// One `robosoccer agent` process per robot on loopback, behind the command server.
    Process,
}

/// The command server's options, shared by `match --agents process` and `server`.
#[derive(Args)]
struct ServerOptions {
    /// A robot whose brain has been silent this long (simulated ms) is stopped.
    #[arg(long, default_value_t = 100.0, value_name = "MS", value_parser = parse_positive)]
    silence_ms: f64,
    /// Drop this fraction of the agents' datagrams on purpose (fault tests), 0 to 1.
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION", value_parser = parse_fraction)]
    drop_datagrams: f64,
}

impl ServerOptions {
    fn config(&self, listen: SocketAddr, seed: u64) -> ServerConfig {
        ServerConfig {
            listen,
            silence: self.silence_ms / 1000.0,
            drop_fraction: self.drop_datagrams,
            drop_seed: seed,
            ..ServerConfig::default()
        }
    }
}

#[derive(Args)]
struct ServerArgs {
    #[command(flatten)]
    game: GameArgs,
    #[command(flatten)]
    play: PlayArgs,
    #[command(flatten)]
    server: ServerOptions,
    /// Where the server listens for agents.
    #[arg(long, default_value = "127.0.0.1:10400")]
    listen: SocketAddr,
    /// Files holding each team's key (hex): blue's, then yellow's.
    #[arg(long, value_name = "FILE", required = true)]
    blue_key_file: PathBuf,
    #[arg(long, value_name = "FILE", required = true)]
    yellow_key_file: PathBuf,
    /// How long to wait for every agent to join, seconds.
    #[arg(long, default_value_t = 60.0, value_parser = parse_positive)]
    join_wait: f64,
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct AgentArgs {
    /// The command server.
    #[arg(long, default_value = "127.0.0.1:10400")]
    server: SocketAddr,
    #[arg(long, value_parser = PossibleValuesParser::new(["blue", "yellow"]))]
    team: String,
    /// The robot's number in its team.
    #[arg(long)]
    robot: u8,
    /// Which team's brain to run.
    #[arg(long, default_value = "cmunited", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    team_name: String,
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
    field: String,
    /// Ideas switched off (cmunited), as for `match --home-without`.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    without: Ablations,
    /// The locker-room agreement (cmunited).
    #[arg(long, value_name = "FILE")]
    team_config: Option<PathBuf>,
}

fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err("expected a positive number".to_string()),
    }
}

fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if (0.0..=1.0).contains(&d) => Ok(d),
        _ => Err("expected a number from 0 to 1".to_string()),
    }
}

#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
struct TournamentArgs {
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
    play: PlayArgs,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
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
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum PlotName {
    Control,
    Collect,
    Intercept,
    Avoid,
}

#[derive(Args)]
struct PlotArgs {
    #[arg(value_enum)]
    name: PlotName,
    /// The PNG to write.
    #[arg(long)]
    out: PathBuf,
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
}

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
struct ScenarioArgs {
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
    /// Print one JSON object instead of a summary line.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum VisionCommand {
    /// Render random scenes as PNG frames, each with its truth (JSON), and the matching
    /// vision configuration (calibration.toml).
    Render {
        #[arg(long, default_value_t = 1, value_parser = parse_seed)]
        seed: u64,
        /// How many frames.
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// Directory to write to (created if needed).
        #[arg(long)]
        out: PathBuf,
    },
    /// Suggest the colour boxes (TOML) from images and the truth files beside them
    /// (`frame-0001.png` with `frame-0001.json`, as `vision render` writes them).
    Calibrate {
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// Levels added round the range of the sampled pixels.
        #[arg(long, default_value_t = 12.0)]
        margin: f64,
    },
    /// Detect the robots and the ball in images.
    Detect {
        /// Images (PNG) of the configured camera's size.
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// Vision configuration (TOML); any section alone, the rest defaults.
        #[arg(long)]
        config: Option<PathBuf>,
        /// Print one JSON object per image instead of a summary line.
        #[arg(long)]
        json: bool,
        /// Draw what was found over the image, into this PNG (OUT-N.png for several).
        #[arg(long, value_name = "OUT.png")]
        overlay: Option<PathBuf>,
    },
}

#[derive(Args)]
struct TrackArgs {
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
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
    field: String,
    /// Robots per team to look for at the start (default: the field profile's).
    #[arg(long, value_name = "N")]
    robots: Option<usize>,
    /// Print one JSON object per frame instead of a line of text.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum PerceptionArg {
    Truth,
    Detections,
    Camera,
}

impl From<PerceptionArg> for Perception {
    fn from(p: PerceptionArg) -> Self {
        match p {
            PerceptionArg::Truth => Perception::Truth,
            PerceptionArg::Detections => Perception::Detections,
            PerceptionArg::Camera => Perception::Camera,
        }
    }
}

/// Who plays, with which seed, for how long: shared by `match` and `bench`.
#[derive(Args)]
struct GameArgs {
    /// Home team (plays blue, kicks off).
    #[arg(long, default_value = "chaser", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    home: String,
    /// Away team (plays yellow).
    #[arg(long, default_value = "chaser", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    away: String,
    /// Seed of every random choice: the same seed gives the same match.
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    seed: u64,
    /// Match length in seconds (default: the profile's, 600).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true, value_parser = parse_duration)]
    duration: Option<f64>,
}

/// How a match is played, shared by `match` and `tournament`.
#[derive(Args)]
struct PlayArgs {
    /// Field profile.
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
    field: String,
    /// What the agents perceive.
    #[arg(long, value_enum, default_value = "detections")]
    perception: PerceptionArg,
    /// How the trackers match detections to robots.
    #[arg(long, default_value = "gated", value_parser = PossibleValuesParser::new(Association::NAMES).try_map(|s| s.parse::<Association>()))]
    assoc: Association,
    /// Ideas the home team plays without (cmunited): a comma-separated list of passing,
    /// prediction, avoidance, role-switching, formation-switching.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    home_without: Ablations,
    /// Ideas the away team plays without (cmunited), as for --home-without.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    away_without: Ablations,
    /// A locker-room agreement (TOML) for every cmunited team, instead of the shipped
    /// one (`crates/team/cmunited97.toml`).
    #[arg(long, value_name = "FILE")]
    team_config: Option<PathBuf>,
}

impl PlayArgs {
    /// Fills in `config` from these options; the error is one line for the user.
    fn apply(&self, config: MatchConfig) -> Result<MatchConfig, String> {
        let field: FieldProfile = self.field.parse().map_err(|e| format!("{e}"))?;
        let agreement = match &self.team_config {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
                // The agreement is for the paper's five robots, whatever the field.
                Some(LockerRoom::parse(&text, 5).map_err(|e| format!("{}: {e}", path.display()))?)
            }
            None => None,
        };
        let options = |without: Ablations, name: &str| TeamOptions {
            without,
            agreement: agreement.clone().filter(|_| name == "cmunited"),
        };
        Ok(MatchConfig {
            field,
            perception: self.perception.into(),
            association: self.assoc,
            teams: [
                options(self.home_without, &config.home),
                options(self.away_without, &config.away),
            ],
            ..config
        })
    }
}

fn parse_ablations(s: &str) -> Result<Ablations, String> {
    Ablations::parse(s).map_err(|e| e.to_string())
}

#[derive(Args)]
struct MatchArgs {
    #[command(flatten)]
    game: GameArgs,
    #[command(flatten)]
    play: PlayArgs,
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

#[derive(Args)]
struct ViewArgs {
    /// Our match log (`match --record FILE`) or an SSL log file (plain or gzip).
    file: PathBuf,
    /// Where the page is served.
    #[arg(long, default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// The starting speed, match seconds per wall second (0.25 to 8).
    #[arg(long, default_value_t = 1.0, value_parser = parse_view_speed)]
    speed: f64,
}

#[derive(Args)]
struct BenchArgs {
    #[command(flatten)]
    game: GameArgs,
    /// Instead of speed: identity swaps per match for each association method at
    /// 5, 20 and 40 % missed detections.
    #[arg(long)]
    association: bool,
    /// Instead of matches: the cost of vision (and of rendering) per camera frame.
    #[arg(long, conflicts_with = "association")]
    vision: bool,
    /// Instead of matches: the cost of one robot's control decision (avoidance among 9
    /// others, control law, limits).
    #[arg(long, conflicts_with_all = ["association", "vision"])]
    skills: bool,
    /// Instead of matches: the cost of the whole home team's decision for one frame
    /// (five brains: roles, modes, pass and shot evaluation, skills).
    #[arg(long, conflicts_with_all = ["association", "vision", "skills"])]
    team: bool,
    /// Instead of matches: the command server's throughput on loopback and the radio
    /// link's command rate for five robots.
    #[arg(long, conflicts_with_all = ["association", "vision", "skills", "team"])]
    server: bool,
    /// Print one JSON object per mode.
    #[arg(long)]
    json: bool,
}

impl GameArgs {
    fn config(&self) -> MatchConfig {
        MatchConfig {
            home: self.home.clone(),
            away: self.away.clone(),
            seed: self.seed,
            duration: self.duration,
            ..MatchConfig::default()
        }
    }
}

fn parse_seed(s: &str) -> Result<u64, String> {
    s.parse::<u64>()
        .map_err(|_| format!("expected a whole number from 0 to {}", u64::MAX))
}

fn parse_horizon(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d >= 0.0 => Ok(d),
        _ => Err("expected a number of seconds, 0 or more".to_string()),
    }
}

fn parse_view_speed(s: &str) -> Result<f64, String> {
    let (slowest, fastest) = viewer::message::SPEEDS;
    match s.parse::<f64>() {
        Ok(v) if (slowest..=fastest).contains(&v) => Ok(v),
        _ => Err(format!("expected a speed from {slowest} to {fastest}")),
    }
}

fn parse_duration(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err("expected a positive number of seconds".to_string()),
    }
}

/// One line for a parse error: what was wrong and, where there is a list, the choices.
fn one_line(err: &clap::Error) -> String {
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
            let valid: Vec<String> = Cli::command()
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
            eprintln!("{}", one_line(&err));
            return ExitCode::from(2);
        }
    };
    match cli.command {
        Command::Match(args) => play_match(args),
        Command::Server(args) => run_server(args),
        Command::Log(command) => run_log(command),
        Command::View(args) => run_view(args),
        Command::Sim(args) => run_sim(args),
        Command::Play(args) => run_play(args),
        Command::Agent(args) => run_agent(args),
        Command::Tournament(args) => run_tournament(args),
        Command::Bench(args) => run_bench(args),
        Command::Track(args) => run_track(args),
        Command::Vision(VisionCommand::Render { seed, count, out }) => {
            vision_render(seed, count, &out)
        }
        Command::Plot(args) => {
            let kind = match args.name {
                PlotName::Control => scenario::Traced::Control,
                PlotName::Collect => scenario::Traced::Collect,
                PlotName::Intercept => scenario::Traced::Intercept,
                PlotName::Avoid => scenario::Traced::Avoid,
            };
            match robosoccer::figures::plot(kind, args.seed, &args.out) {
                Ok(t) => {
                    println!("wrote {} ({} frames)", args.out.display(), t.robot.len());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Scenario(args) => {
            let gains = match &args.gains {
                None => skills::ControlGains::default(),
                Some(path) => match std::fs::read_to_string(path)
                    .map_err(|e| e.to_string())
                    .and_then(|text| {
                        toml::from_str::<skills::ControlGains>(&text)
                            .map_err(|e| e.message().to_string())
                    }) {
                    Ok(g) => g,
                    Err(e) => {
                        eprintln!("error: {}: {e}", path.display());
                        return ExitCode::from(2);
                    }
                },
            };
            let (trials, seed) = (args.trials, args.seed);
            let report = match args.name {
                ScenarioName::Goto => scenario::goto(trials, seed, &gains),
                ScenarioName::Avoid => scenario::avoid(trials, seed, false, &gains),
                ScenarioName::AvoidMoving => scenario::avoid(trials, seed, true, &gains),
                ScenarioName::Unstick => scenario::unstick(trials, seed, &gains),
                ScenarioName::Collect => scenario::collect(trials, seed, false, &gains),
                ScenarioName::CollectMoving => scenario::collect(trials, seed, true, &gains),
                ScenarioName::Intercept => scenario::intercept(trials, seed, &gains),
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
        Command::Vision(VisionCommand::Calibrate { images, margin }) => {
            let pairs: Vec<(PathBuf, PathBuf)> = images
                .iter()
                .map(|i| (i.clone(), i.with_extension("json")))
                .collect();
            match camera_io::calibrate(&pairs, margin) {
                Ok(config) => {
                    print!("{}", config.to_toml());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(1)
                }
            }
        }
        Command::Vision(VisionCommand::Detect {
            images,
            config,
            json,
            overlay,
        }) => vision_detect(&images, config.as_deref(), json, overlay.as_deref()),
    }
}

fn field_profile(name: &str) -> Result<FieldProfile, ExitCode> {
    name.parse::<FieldProfile>().map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })
}

fn play_match(args: MatchArgs) -> ExitCode {
    let agents = match args.agents {
        AgentsArg::Inprocess => Agents::InProcess,
        AgentsArg::Process => match std::env::current_exe() {
            Ok(program) => Agents::Process {
                program,
                server: args
                    .server
                    .config(SocketAddr::from(([127, 0, 0, 1], 0)), args.game.seed),
            },
            Err(e) => {
                eprintln!("error: cannot find the robosoccer binary to start agents: {e}");
                return ExitCode::from(2);
            }
        },
    };
    let config = match args.play.apply(MatchConfig {
        realtime: args.realtime,
        agents,
        ..args.game.config()
    }) {
        Ok(config) => config,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if args.detections_out.is_some() && config.perception == Perception::Truth {
        eprintln!("error: --detections-out needs --perception detections or camera");
        return ExitCode::from(2);
    }
    let mut detections_out = match &args.detections_out {
        Some(path) => match File::create(path) {
            Ok(file) => Some((path.clone(), BufWriter::new(file))),
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    let mut ssl_log = match &args.log {
        Some(path) => match File::create(path) {
            Ok(file) => match robosoccer::ssl_log::SslLog::new(BufWriter::new(file)) {
                Ok(log) => Some((path.clone(), log)),
                Err(e) => {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return ExitCode::from(2);
                }
            },
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", path.display());
                return ExitCode::from(2);
            }
        },
        None => None,
    };
    let mut log_error = None;
    let mut write_error = None;
    let game = match Match::new(config) {
        Ok(game) => game,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let robots = game.profile().robots_per_team;
    if let Some(n) = args.drive.filter(|&n| n as usize >= robots) {
        eprintln!(
            "error: --drive {n}: the home team has robots 0 to {}",
            robots - 1
        );
        return ExitCode::from(2);
    }
    let driven = args
        .drive
        .map(|n| field::RobotId::new(field::TeamColor::Blue, n));
    let mut recorder = match &args.record {
        Some(path) => {
            let scene = view::scene_of(&game, driven);
            match File::create(path).and_then(|f| view::Recorder::new(BufWriter::new(f), &scene)) {
                Ok(recorder) => Some((path.clone(), recorder)),
                Err(e) => {
                    eprintln!("error: cannot write {}: {e}", path.display());
                    return ExitCode::from(2);
                }
            }
        }
        None => None,
    };
    let mut record_error = None;
    let live = args.view.is_some() || args.drive.is_some();
    // A progress bar appears only on a terminal, and only for runs that last.
    let bar = ProgressBar::with_draw_target(
        Some((game.duration() * 1000.0) as u64),
        ProgressDrawTarget::hidden(),
    );
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {msg} simulated, {elapsed} elapsed")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    let mut shown = false;
    let mut after_frame = |game: &Match| {
        if let (Some((_, recorder)), None) = (&mut recorder, &record_error) {
            if let Err(e) = recorder.record(&view::frame_of(game, false, 1.0, driven)) {
                record_error = Some(e);
            }
        }
        if let (Some((_, out)), Some(frame), None) =
            (&mut detections_out, game.last_detections(), &write_error)
        {
            let line = serde_json::to_string(frame).unwrap_or_default();
            if let Err(e) = writeln!(out, "{line}") {
                write_error = Some(e);
            }
        }
        if let (Some((_, log)), None) = (&mut ssl_log, &log_error) {
            if let Err(e) = log.record(game) {
                log_error = Some(e);
            }
        }
        let t = game.time();
        if !live && !shown && started.elapsed().as_secs_f64() > 1.0 {
            bar.set_draw_target(ProgressDrawTarget::stderr());
            shown = true;
        }
        bar.set_position((t * 1000.0) as u64);
        bar.set_message(format!("{t:.0} s"));
    };
    let mut lingering = None;
    let report = if live {
        let options = view::LiveOptions {
            view: args.view,
            drive: args.drive,
            terminal_keys: true,
            speed: args.speed,
        };
        match view::live(game, &options, &mut after_frame, |addr| announce(addr, "")) {
            Ok((report, viewer)) => {
                lingering = viewer;
                report
            }
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
    } else {
        game.run(&mut after_frame)
    };
    bar.finish_and_clear();
    if let Some((path, recorder)) = recorder {
        if let Some(e) = record_error.or_else(|| recorder.finish().err()) {
            eprintln!("error: writing {}: {e}", path.display());
            return ExitCode::from(1);
        }
    }
    if let Some((path, mut out)) = detections_out {
        if let Some(e) = write_error.or_else(|| out.flush().err()) {
            eprintln!("error: writing {}: {e}", path.display());
            return ExitCode::from(1);
        }
    }
    if let Some((path, log)) = ssl_log {
        if let Some(e) = log_error.or_else(|| log.finish().and_then(|mut w| w.flush()).err()) {
            eprintln!("error: writing {}: {e}", path.display());
            return ExitCode::from(1);
        }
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

/// Says where the viewer is, at once (scripts and tests wait for the line).
fn announce(addr: SocketAddr, more: &str) {
    println!("viewer: http://{addr}/{more}");
    let _ = std::io::stdout().flush();
}

fn run_view(args: ViewArgs) -> ExitCode {
    let recording = match view::load_recording(&args.file) {
        Ok(recording) => recording,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let frames = recording.frames.len();
    let announced = |addr| announce(addr, &format!(" ({frames} frames)"));
    match view::replay(&recording, args.addr, args.speed, announced, || false) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_sim(args: SimArgs) -> ExitCode {
    let field = match field_profile(&args.field) {
        Ok(f) => f,
        Err(code) => return code,
    };
    let config = robosoccer::ssl_sim::ServeConfig {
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
    };
    match robosoccer::ssl_sim::serve(&config) {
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
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_play(args: PlayArgs2) -> ExitCode {
    let field = match field_profile(&args.field) {
        Ok(f) => f,
        Err(code) => return code,
    };
    let team = if args.team == "blue" {
        field::TeamColor::Blue
    } else {
        field::TeamColor::Yellow
    };
    let simulator = match args.simulator {
        SimulatorArg::SslSim => robosoccer::ssl_play::SimulatorKind::SslSim,
        SimulatorArg::Grsim => robosoccer::ssl_play::SimulatorKind::Grsim,
    };
    let default_port = match (simulator, team) {
        (robosoccer::ssl_play::SimulatorKind::Grsim, _) => 20011,
        (_, field::TeamColor::Blue) => 10301,
        (_, field::TeamColor::Yellow) => 10302,
    };
    if args.referee.is_none() {
        eprintln!("no referee stream (--referee): playing as after FORCE_START");
    }
    let config = robosoccer::ssl_play::PlayConfig {
        team,
        team_name: args.team_name,
        options: TeamOptions {
            without: args.without,
            agreement: None,
        },
        vision: args.vision,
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
    };
    match robosoccer::ssl_play::play(&config, |addr| announce(addr, "")) {
        Ok(report) => {
            if args.json {
                println!("{}", serde_json::to_string(&report).unwrap_or_default());
            } else {
                println!(
                    "{} vision packets ({:.1} Hz), {} referee packets, {} robot commands sent, field {}",
                    report.vision_packets, report.vision_rate_hz, report.referee_packets, report.commands_sent, report.field
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn replay_log(
    file: &std::path::Path,
    to: SocketAddr,
    referee_to: SocketAddr,
    speed: f64,
) -> ExitCode {
    let name = file.display().to_string();
    if !(speed.is_finite() && speed >= 0.0) {
        eprintln!("error: --speed must be 0 or more");
        return ExitCode::from(2);
    }
    let mut reader = match ssl::log::open(file) {
        Ok(reader) => reader,
        Err(e) => {
            eprintln!("error: {name}: {e}");
            return ExitCode::from(2);
        }
    };
    let sockets = (
        ssl::net::sender(to, None, 1),
        ssl::net::sender(referee_to, None, 1),
    );
    let (vision, referee) = match sockets {
        (Ok(v), Ok(r)) => (v, r),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: cannot send: {e}");
            return ExitCode::from(2);
        }
    };
    let started = Instant::now();
    let mut first = None;
    let mut sent = 0u64;
    loop {
        let record = match reader.next_record() {
            Ok(Some(r)) => r,
            Ok(None) => break,
            Err(e) => {
                eprintln!("error: {name}: {e}");
                return ExitCode::from(1);
            }
        };
        let socket = match record.kind {
            ssl::log::types::VISION_2014 | ssl::log::types::VISION_TRACKER_2020 => (&vision, to),
            ssl::log::types::REFBOX_2013 => (&referee, referee_to),
            _ => continue,
        };
        let t0 = *first.get_or_insert(record.timestamp_ns);
        if speed > 0.0 {
            let due = (record.timestamp_ns - t0) as f64 / 1e9 / speed;
            let ahead = due - started.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
            }
        }
        if let Err(e) = socket.0.send_to(&record.payload, socket.1) {
            eprintln!("error: sending to {}: {e}", socket.1);
            return ExitCode::from(1);
        }
        sent += 1;
    }
    eprintln!(
        "{name}: {sent} records replayed in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    ExitCode::SUCCESS
}

fn run_log(command: LogCommand) -> ExitCode {
    let (file, json, dump) = match command {
        LogCommand::Info { file, json } => (file, json, false),
        LogCommand::Dump { file, json } => (file, json, true),
        LogCommand::Replay {
            file,
            to,
            referee_to,
            speed,
        } => return replay_log(&file, to, referee_to, speed),
    };
    let name = file.display().to_string();
    let reader = match ssl::log::open(&file) {
        Ok(reader) => reader,
        Err(e) => {
            eprintln!("error: {name}: {e}");
            return ExitCode::from(2);
        }
    };
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut counts: std::collections::BTreeMap<i32, u64> = Default::default();
    let (mut first, mut last) = (None, None);
    let mut failure = None;
    let mut reader = reader;
    loop {
        let record = match reader.next_record() {
            Ok(Some(record)) => record,
            Ok(None) => break,
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        };
        *counts.entry(record.kind).or_insert(0) += 1;
        if record.kind != ssl::log::types::INDEX_2021 {
            first = first.or(Some(record.timestamp_ns));
            last = Some(record.timestamp_ns);
        }
        if dump {
            let line = if json {
                let message =
                    ssl::message_name(record.kind).and_then(|m| ssl::to_json(m, &record.payload));
                serde_json::json!({
                    "offset": record.offset,
                    "timestamp_ns": record.timestamp_ns,
                    "type": record.kind,
                    "type_name": ssl::log::type_name(record.kind),
                    "size": record.payload.len(),
                    "message": message,
                })
                .to_string()
            } else {
                format!(
                    "{:>10} {:>20} {:<32} {:>6}",
                    record.offset,
                    record.timestamp_ns,
                    ssl::log::type_name(record.kind),
                    record.payload.len()
                )
            };
            if writeln!(out, "{line}").is_err() {
                return ExitCode::SUCCESS;
            }
        }
    }
    let truncated = reader.truncated;
    if !dump {
        let indexed = std::fs::read(&file)
            .ok()
            .and_then(|bytes| ssl::log::read_index(&bytes))
            .map(|offsets| offsets.len());
        let span = match (first, last) {
            (Some(a), Some(b)) => (b - a) as f64 / 1e9,
            _ => 0.0,
        };
        if json {
            let types: serde_json::Map<String, serde_json::Value> = counts
                .iter()
                .map(|(k, n)| (ssl::log::type_name(*k).to_string(), (*n).into()))
                .collect();
            let _ = writeln!(
                out,
                "{}",
                serde_json::json!({
                    "file": name,
                    "records": counts.values().sum::<u64>(),
                    "types": types,
                    "first_timestamp_ns": first,
                    "last_timestamp_ns": last,
                    "span_s": span,
                    "indexed_records": indexed,
                    "truncated": truncated,
                    "error": failure,
                })
            );
        } else {
            let _ = writeln!(
                out,
                "{name}: {} records over {span:.3} s",
                counts.values().sum::<u64>()
            );
            for (k, n) in &counts {
                let _ = writeln!(out, "  {:<32} {n}", ssl::log::type_name(*k));
            }
            if let Some(n) = indexed {
                let _ = writeln!(out, "  indexed: {n} records");
            }
            if truncated {
                let _ = writeln!(out, "  cut short after the last whole record");
            }
        }
    }
    let _ = out.flush();
    match failure {
        Some(e) => {
            eprintln!("error: {name}: {e}");
            ExitCode::from(1)
        }
        None => ExitCode::SUCCESS,
    }
}

fn run_server(args: ServerArgs) -> ExitCode {
    let read_key = |path: &PathBuf| {
        std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))
    };
    let keys = match (
        read_key(&args.blue_key_file),
        read_key(&args.yellow_key_file),
    ) {
        (Ok(b), Ok(y)) => [b.trim().to_string(), y.trim().to_string()],
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let agents = Agents::External {
        server: args.server.config(args.listen, args.game.seed),
        keys,
        join_wait: std::time::Duration::from_secs_f64(args.join_wait),
    };
    let config = match args.play.apply(MatchConfig {
        agents,
        ..args.game.config()
    }) {
        Ok(config) => config,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let game = match Match::new(config) {
        Ok(game) => game,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let report = game.run(|_| {});
    if args.json {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.summary());
    }
    ExitCode::SUCCESS
}

fn run_agent(args: AgentArgs) -> ExitCode {
    let fail = |e: String| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    };
    let Ok(hex) = std::env::var(robosoccer::agents::KEY_VARIABLE) else {
        return fail(format!(
            "the team's key (hex) must be in the {} environment variable",
            robosoccer::agents::KEY_VARIABLE
        ));
    };
    let key = match robosoccer::agents::parse_key(&hex) {
        Ok(key) => key,
        Err(e) => return fail(e.to_string()),
    };
    let field = match field_profile(&args.field) {
        Ok(f) => f,
        Err(code) => return code,
    };
    let agreement = match &args.team_config {
        Some(path) => match std::fs::read_to_string(path) {
            Ok(text) => match LockerRoom::parse(&text, 5) {
                Ok(a) => Some(a),
                Err(e) => return fail(format!("{}: {e}", path.display())),
            },
            Err(e) => return fail(format!("cannot read {}: {e}", path.display())),
        },
        None => None,
    };
    let team = if args.team == "blue" {
        field::TeamColor::Blue
    } else {
        field::TeamColor::Yellow
    };
    let spec = robosoccer::agents::AgentSpec {
        robot: field::RobotId::new(team, args.robot),
        team_name: args.team_name,
        field,
        options: TeamOptions {
            without: args.without,
            agreement,
        },
    };
    match robosoccer::agents::run_agent(args.server, &spec, key) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => fail(e.to_string()),
    }
}

fn run_tournament(args: TournamentArgs) -> ExitCode {
    if let Some(TournamentCommand::Merge { files, json }) = args.merge {
        return merge_tournaments(&files, json);
    }
    let base = MatchConfig {
        home: args.home.clone(),
        seed: args.seed,
        duration: args.duration,
        ..MatchConfig::default()
    };
    let base = match args.play.apply(base) {
        Ok(config) => config,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let t = tournament::Tournament {
        base,
        opponents: args.away.clone(),
        games: args.games,
        shard: args.shard,
    };
    let total = (0..args.games).filter(|g| args.shard.plays(*g)).count() * args.away.len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} games, {elapsed} elapsed, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
    {
        Ok(pool) => pool,
        Err(e) => {
            eprintln!(
                "error: cannot start {} threads: {e}",
                args.jobs.unwrap_or(0)
            );
            return ExitCode::from(2);
        }
    };
    let result = pool.install(|| tournament::play(&t, || bar.inc(1)));
    bar.finish_and_clear();
    match result {
        Ok(report) => {
            if args.json {
                println!("{}", report.to_json());
            } else {
                println!("{}", report.table());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn merge_tournaments(files: &[PathBuf], json: bool) -> ExitCode {
    let mut reports = Vec::new();
    for path in files {
        let name = path.display().to_string();
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) => {
                eprintln!("error: cannot read {name}: {e}");
                return ExitCode::from(2);
            }
        };
        match serde_json::from_str::<tournament::TournamentReport>(&text) {
            Ok(report) => reports.push((name, report)),
            Err(e) => {
                eprintln!("error: {name}: not a tournament report: {e}");
                return ExitCode::from(2);
            }
        }
    }
    match tournament::merge(&reports) {
        Ok(report) => {
            if json {
                println!("{}", report.to_json());
            } else {
                println!("{}", report.table());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_track(args: TrackArgs) -> ExitCode {
    let profile = match field_profile(&args.field) {
        Ok(f) => f.profile(),
        Err(code) => return code,
    };
    let config = TrackerConfig {
        association: args.assoc,
        ..TrackerConfig::for_profile(&profile)
    };
    let name = args.input.display().to_string();
    let log = if args.log {
        match ssl::log::open(&args.input) {
            Ok(log) => Some(log),
            Err(e) => {
                eprintln!("error: {name}: {e}");
                return ExitCode::from(2);
            }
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
            Err(e) => {
                eprintln!("error: cannot read {name}: {e}");
                return ExitCode::from(2);
            }
        }
    };
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut broken_pipe = false;
    let per_team = args.robots.unwrap_or(profile.robots_per_team);
    let mut emit = |frame: &track::TrackedFrame| {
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
        Some(log) => track::track_frames(
            track::log_frames(log),
            &profile,
            config,
            args.predict,
            per_team,
            &mut emit,
        ),
        None => track::track_lines(reader, &profile, config, args.predict, per_team, &mut emit),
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
        Err(e) => {
            eprintln!("error: reading {name}: {e}");
            ExitCode::from(2)
        }
    }
}

fn vision_render(seed: u64, count: usize, out: &std::path::Path) -> ExitCode {
    match camera_io::render(seed, count, out) {
        Ok(files) => {
            println!("wrote {} files to {}", files.len(), out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}

fn vision_detect(
    images: &[PathBuf],
    config: Option<&std::path::Path>,
    json: bool,
    overlay: Option<&std::path::Path>,
) -> ExitCode {
    let config = match config {
        Some(path) => match vision::VisionConfig::load(path) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        },
        None => vision::VisionConfig::default(),
    };
    let mut vision = vision::Vision::new(config);
    let mut failed = 0;
    for (n, image) in images.iter().enumerate() {
        match camera_io::detect(&mut vision, image) {
            Ok((frame, detected)) => {
                if json {
                    println!("{}", serde_json::to_string(&detected).unwrap_or_default());
                } else {
                    println!(
                        "{}: {} ball(s), {} robot(s), {} region(s) rejected, {:.3} ms",
                        detected.image,
                        detected.sightings.balls.len(),
                        detected.sightings.robots.len(),
                        detected.sightings.rejected_regions,
                        detected.time_ms
                    );
                }
                if let Some(out) = overlay {
                    let path = if images.len() == 1 {
                        out.to_path_buf()
                    } else {
                        let stem = out
                            .file_stem()
                            .map(|s| s.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        out.with_file_name(format!("{stem}-{n}.png"))
                    };
                    if let Err(e) = camera_io::write_frame(
                        &path,
                        &camera_io::overlay(&frame, &detected.sightings),
                    ) {
                        eprintln!("error: {e}");
                        failed += 1;
                    }
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn run_bench(args: BenchArgs) -> ExitCode {
    let config = args.game.config();
    if args.server {
        let r = match bench::server(200_000) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        if args.json {
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            println!(
                "command server: {:.0} commands/s admitted on loopback ({} commands); radio at 40 kbit/s, 5 robots: {:.0} commands/s per robot addressed, {:.0} broadcast; 30 per robot {}",
                r.commands_per_s,
                r.commands,
                r.radio_rate_addressed,
                r.radio_rate_broadcast,
                if r.thirty_per_robot_fit { "fit" } else { "do not fit" }
            );
        }
        return ExitCode::SUCCESS;
    }
    if args.team {
        let r = match bench::team(&config.home, 100_000, config.seed) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        };
        if args.json {
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            println!(
                "team {}: {:.2} us per frame for all five brains, over {} frames",
                r.team, r.frame_us, r.frames
            );
        }
        return ExitCode::SUCCESS;
    }
    if args.skills {
        let r = bench::skills(1_000_000, config.seed);
        if args.json {
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            println!("skills: {:.3} us per control decision (avoidance among 9 robots), over {} decisions", r.decision_us, r.decisions);
        }
        return ExitCode::SUCCESS;
    }
    if args.vision {
        let r = bench::vision(100, 10, config.seed);
        if args.json {
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
        } else {
            println!(
                "vision: {:.3} ms per 640x480 frame ({:.0} frames/s); reading the frame once: {:.3} ms; rendering: {:.3} ms",
                r.vision_ms,
                1000.0 / r.vision_ms,
                r.read_once_ms,
                r.render_ms
            );
        }
        return ExitCode::SUCCESS;
    }
    if args.association {
        let methods = [
            Association::Greedy,
            Association::Gated,
            Association::Optimal,
        ];
        return match bench::association(&config, &methods, &[0.05, 0.2, 0.4]) {
            Ok(results) => {
                if !args.json {
                    println!(
                        "{:<8} {:>6} {:>6} {:>14}",
                        "method", "missed", "swaps", "robot-frames off"
                    );
                }
                for r in results {
                    if args.json {
                        println!("{}", serde_json::to_string(&r).unwrap_or_default());
                    } else {
                        println!(
                            "{:<8} {:>5.0}% {:>6} {:>13.2}%",
                            r.association,
                            100.0 * r.miss_rate,
                            r.swaps,
                            100.0 * r.wrong_robot_share
                        );
                    }
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        };
    }
    match bench::run(&config, &[Perception::Truth, Perception::Detections]) {
        Ok(results) => {
            for r in results {
                if args.json {
                    println!("{}", serde_json::to_string(&r).unwrap_or_default());
                } else {
                    println!(
                        "{:<10} {} vs {}: {:.0} s simulated in {:.3} s: {:.0} simulated s per wall s ({:.3} s per 600 s match)",
                        r.perception, r.home, r.away, r.sim_time_s, r.wall_time_s, r.speed, r.wall_s_per_600s_match
                    );
                }
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
