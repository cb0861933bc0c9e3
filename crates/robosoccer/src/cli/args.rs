//! Argument groups that several subcommands share, defined once and flattened in, and the
//! value parsers behind them.

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use command::ServerConfig;
use engine::{MatchConfig, Perception};
use field::{FieldProfile, TeamColor};
use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use team::{Ablations, LockerRoom, TeamOptions};
use tracking::Association;

/// Who plays, with which seed, for how long: `match`, `bench`, `server`.
#[derive(Args)]
pub struct FixtureArgs {
    /// Home team (plays blue, kicks off).
    #[arg(long, default_value = "cmunited", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    pub home: String,
    /// Away team (plays yellow).
    #[arg(long, default_value = "chaser", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    pub away: String,
    /// Seed of every random choice: the same seed gives the same match.
    #[arg(long, default_value_t = 1, value_parser = parse_seed)]
    pub seed: u64,
    /// Match length in seconds (default: the profile's, 600).
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true, value_parser = parse_duration)]
    pub duration: Option<f64>,
}

impl FixtureArgs {
    pub fn config(&self) -> MatchConfig {
        MatchConfig {
            home: self.home.clone(),
            away: self.away.clone(),
            seed: self.seed,
            duration: self.duration,
            ..MatchConfig::default()
        }
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum PerceptionArg {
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

/// How a match is played: field, perception, tracking and the teams' options; `match`,
/// `tournament`, `server`.
#[derive(Args)]
pub struct MatchOptions {
    /// Field profile.
    #[arg(long, default_value = "robocup97", value_parser = PossibleValuesParser::new(FieldProfile::NAMES))]
    pub field: String,
    /// What the agents perceive.
    #[arg(long, value_enum, default_value = "detections")]
    pub perception: PerceptionArg,
    /// How the trackers match detections to robots.
    #[arg(long, default_value = "gated", value_parser = PossibleValuesParser::new(Association::NAMES).try_map(|s| s.parse::<Association>()))]
    pub assoc: Association,
    /// Ideas the home team plays without (cmunited): a comma-separated list of passing,
    /// prediction, avoidance, role-switching, formation-switching.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    pub home_without: Ablations,
    /// Ideas the away team plays without (cmunited), as for --home-without.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    pub away_without: Ablations,
    /// A locker-room agreement (TOML) for every cmunited team, instead of the shipped
    /// one (`crates/team/cmunited97.toml`); the away team's too unless
    /// --away-team-config says otherwise.
    #[arg(long, value_name = "FILE")]
    pub team_config: Option<PathBuf>,
    /// A locker-room agreement for the away team alone (cmunited; default: as
    /// --team-config): a tuned agreement against the shipped one.
    #[arg(long, value_name = "FILE")]
    pub away_team_config: Option<PathBuf>,
    /// Faults struck on the home team's camera feed, radio and brains, comma-separated:
    /// vision-dropout=0.3, blackout=2s@60s, jitter=10ms, latency-spike=200ms@90s[+3s],
    /// dead-robot=3@120s, radio-burst=0.5s/10s, brain-crash=2@30s.
    #[arg(long, value_name = "SPEC", default_value = "", value_parser = parse_faults)]
    pub faults: faults::FaultSpec,
    /// Latency for both teams: 0, paper (the paper's hardware: 67 ms from exposure to
    /// world model, 17 ms plus up to 8 ms to the wheels), MS (exposure to world model), or
    /// vision=MS,command=MS,jitter=MS.
    #[arg(long, value_name = "SPEC", default_value = "0", value_parser = parse_latency)]
    pub latency: sim::Latency,
}

impl MatchOptions {
    /// Fills in `config` from these options; the error is one line for the user.
    pub fn apply(&self, config: MatchConfig) -> Result<MatchConfig, String> {
        let field: FieldProfile = self.field.parse().map_err(|e| format!("{e}"))?;
        let agreement = self
            .team_config
            .as_deref()
            .map(load_agreement)
            .transpose()?;
        let away_agreement = match &self.away_team_config {
            Some(path) => Some(load_agreement(path)?),
            None => agreement.clone(),
        };
        Ok(MatchConfig {
            field,
            perception: self.perception.into(),
            association: self.assoc,
            faults: self.faults.clone(),
            latency: self.latency,
            // Teams without an agreement (chaser, ...) ignore one (`team::team_by_name`):
            // a tournament's away agreement is for its cmunited opponents.
            teams: [
                TeamOptions {
                    without: self.home_without,
                    agreement,
                },
                TeamOptions {
                    without: self.away_without,
                    agreement: away_agreement,
                },
            ],
            ..config
        })
    }
}

/// One team playing on its own (`play`, `agent`): which brain, and its options.
#[derive(Args)]
pub struct TeamArgs {
    /// Which team's brain to run.
    #[arg(long, default_value = "cmunited", value_parser = PossibleValuesParser::new(team::TEAM_NAMES))]
    pub team_name: String,
    /// Ideas switched off (cmunited), as for `match --home-without`.
    #[arg(long, value_name = "LIST", default_value = "", value_parser = parse_ablations)]
    pub without: Ablations,
    /// The locker-room agreement (cmunited).
    #[arg(long, value_name = "FILE")]
    pub team_config: Option<PathBuf>,
}

impl TeamArgs {
    pub fn options(&self) -> Result<TeamOptions, String> {
        Ok(TeamOptions {
            without: self.without,
            agreement: self
                .team_config
                .as_deref()
                .map(load_agreement)
                .transpose()?,
        })
    }
}

pub fn parse_latency(text: &str) -> Result<sim::Latency, String> {
    sim::Latency::parse(text).map_err(|e| e.to_string())
}

pub fn parse_faults(text: &str) -> Result<faults::FaultSpec, String> {
    faults::FaultSpec::parse(text).map_err(|e| e.to_string())
}

/// The locker-room agreement in the TOML file at `path`.
pub fn load_agreement(path: &Path) -> Result<LockerRoom, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    // The agreement is for the paper's five robots, whatever the field.
    LockerRoom::parse(&text, 5).map_err(|e| format!("{}: {e}", path.display()))
}

/// The command server's options, shared by `match --agents process` and `server`.
#[derive(Args)]
pub struct ServerOptions {
    /// A robot whose brain has been silent this long (simulated ms) is stopped.
    #[arg(long, default_value_t = 100.0, value_name = "MS", value_parser = parse_positive)]
    pub silence_ms: f64,
    /// Drop this fraction of the agents' datagrams on purpose (fault tests), 0 to 1.
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION", value_parser = parse_fraction)]
    pub drop_datagrams: f64,
}

impl ServerOptions {
    pub fn config(&self, listen: SocketAddr, seed: u64) -> ServerConfig {
        ServerConfig {
            listen,
            silence: self.silence_ms / 1000.0,
            drop_fraction: self.drop_datagrams,
            drop_seed: seed,
            ..ServerConfig::default()
        }
    }
}

/// `--team blue|yellow`.
pub fn team_color(name: &str) -> TeamColor {
    if name == "blue" {
        TeamColor::Blue
    } else {
        TeamColor::Yellow
    }
}

/// The parser of `--team`.
pub fn team_colors() -> PossibleValuesParser {
    PossibleValuesParser::new(["blue", "yellow"])
}

/// The parser of `--field`.
pub fn field_names() -> PossibleValuesParser {
    PossibleValuesParser::new(FieldProfile::NAMES)
}

/// The profile named `name` (already checked by the parser).
pub fn field_profile(name: &str) -> Result<FieldProfile, String> {
    name.parse::<FieldProfile>().map_err(|e| e.to_string())
}

pub fn parse_ablations(s: &str) -> Result<Ablations, String> {
    Ablations::parse(s).map_err(|e| e.to_string())
}

pub fn parse_seed(s: &str) -> Result<u64, String> {
    s.parse::<u64>()
        .map_err(|_| format!("expected a whole number from 0 to {}", u64::MAX))
}

pub fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err("expected a positive number".to_string()),
    }
}

pub fn parse_fraction(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if (0.0..=1.0).contains(&d) => Ok(d),
        _ => Err("expected a number from 0 to 1".to_string()),
    }
}

pub fn parse_horizon(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d >= 0.0 => Ok(d),
        _ => Err("expected a number of seconds, 0 or more".to_string()),
    }
}

pub fn parse_view_speed(s: &str) -> Result<f64, String> {
    let (slowest, fastest) = viewer::message::SPEEDS;
    match s.parse::<f64>() {
        Ok(v) if (slowest..=fastest).contains(&v) => Ok(v),
        _ => Err(format!("expected a speed from {slowest} to {fastest}")),
    }
}

pub fn parse_duration(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(d) if d.is_finite() && d > 0.0 => Ok(d),
        _ => Err("expected a positive number of seconds".to_string()),
    }
}
